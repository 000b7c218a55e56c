"""Distances between solutions and branch polylines (scaled, angles mod 2 pi)."""

from __future__ import annotations

import numpy as np

from .newton import correct
from .problem import Scaled


def segment_distance(sc: Scaled, X: np.ndarray, A: np.ndarray, B: np.ndarray):
    """Distance from X to the segments [A_i, B_i], their unit directions and lengths (scaled units)."""
    D = sc.diff(X[None, :], A)
    S = sc.diff(B, A)
    L2 = np.sum(S * S, axis=1)
    t = np.clip(np.sum(D * S, axis=1) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    dist = np.linalg.norm(D - t[:, None] * S, axis=1)
    L = np.sqrt(L2)
    return dist, S / np.where(L > 0, L, 1.0)[:, None], L


def same_curve(sc: Scaled, Xa: np.ndarray, Xb: np.ndarray, X: np.ndarray, tol: float,
               newton_tol: float, xtol: float) -> bool:
    """Whether the solution X lies on the solution curve through the chord [Xa, Xb].

    The chord can be farther from the curve than ``tol`` (its sagitta), so X is
    compared with the curve's point on the hyperplane through X normal to the
    chord, found by one corrector solve from the chord.
    """
    seg = sc.diff(Xb, Xa)
    L = float(np.linalg.norm(seg))
    if not L > 0:
        return float(np.linalg.norm(sc.diff(X, Xa))) <= tol
    t = seg / L
    Xi = Xa + sc.diff(X, Xa)  # the image of X nearest the chord
    s = float(t @ (Xi - Xa))
    Xc, _ = correct(sc, Xa + s * t, t, Xa, s, newton_tol, xtol, 10)
    return Xc is not None and float(np.linalg.norm(sc.diff(Xc, Xi))) <= tol
