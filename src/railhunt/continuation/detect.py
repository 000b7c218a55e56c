"""Tangents, stability and special-point test functions along a branch.

Test functions evaluated at every accepted point (scaled coordinates X = (u, lam)):

* fold: the lam-component of the oriented unit tangent, tau_lam;
* branch point: det [[G_X], [tau^T]] (the bordered Jacobian; it changes sign at
  a simple branch point and not at a fold);
* Hopf: psi = prod_{i<j} (l_i + l_j) / (|l_i| + |l_j|) over the eigenvalues l of
  the stability matrix (the determinant of the bialternate product up to a
  positive factor). psi vanishes when a complex pair has zero real part (Hopf)
  and also for a real pair l, -l (a "neutral saddle", rejected after location).

A sign change between two consecutive points is located by Brent's method on the
arclength s of the local pseudo-arclength parametrisation from the first point
(each evaluation is a corrector solve and a fresh tangent), so a fold is found to
the precision of the corrector, not of the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .newton import NUMERIC_ERRORS, correct
from .problem import Scaled


@dataclass
class PointData:
    """Everything continuation needs to know about one solution X (scaled)."""

    X: np.ndarray
    tau: np.ndarray
    eig: np.ndarray          # stability eigenvalues, sorted by decreasing real part
    stable: bool
    n_unstable: int
    psi: float               # Hopf test function
    bp: float                # branch-point test function
    residual: float
    JX: np.ndarray | None = None  # the scaled Jacobian n x (n+1) there: the chord of the correctors started nearby


def tangent(JX: np.ndarray, tau_ref: np.ndarray | None) -> np.ndarray:
    """Unit null vector of the n x (n+1) Jacobian J_X, oriented so that tau . tau_ref > 0.

    Solves the bordered system [[J_X], [tau_ref^T]] t = e_{n+1}; falls back to the
    SVD null vector when that system is singular (exactly at a branch point).
    """
    n = JX.shape[0]
    if tau_ref is not None:
        try:
            t = np.linalg.solve(np.vstack([JX, tau_ref]), np.eye(n + 1)[n])
            if np.all(np.isfinite(t)) and np.linalg.norm(t) > 0:
                t = t / np.linalg.norm(t)
                return t if t @ tau_ref >= 0 else -t
        except np.linalg.LinAlgError:
            pass
    t = np.linalg.svd(JX)[2][-1]
    if tau_ref is not None and t @ tau_ref < 0:
        t = -t
    return t


def eigen_sorted(A: np.ndarray) -> np.ndarray:
    """Eigenvalues sorted by decreasing real part (ties: decreasing imaginary part)."""
    lam = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    order = np.lexsort((-lam.imag, -lam.real))
    return lam[order].astype(complex)


def stability(eig: np.ndarray, stab_tol: float) -> tuple[bool, int]:
    """(stable, number of eigenvalues with Re > +threshold), threshold = stab_tol max(1, max|l|)."""
    if eig.size == 0:
        return True, 0
    thr = stab_tol * max(1.0, float(np.max(np.abs(eig))))
    return bool(np.all(eig.real < -thr)), int(np.sum(eig.real > thr))


def stable_besides_zero(eig: np.ndarray, stab_tol: float) -> bool:
    """At a fold: whether every eigenvalue but the one nearest zero is stable (:func:`stability`). Only then is a
    side of the fold stable, the side where that eigenvalue is negative; otherwise a neighbouring point's stability
    comes from another event between it and the fold (two test-function sign changes within one step cancel)."""
    if eig.size == 0:
        return True
    return stability(np.delete(eig, int(np.argmin(np.abs(eig)))), stab_tol)[0]


def hopf_test(eig: np.ndarray) -> float:
    """psi = prod_{i<j} (l_i + l_j) / (|l_i| + |l_j|): real, bounded by 1 in modulus."""
    m = eig.size
    if m < 2:
        return 1.0
    i, j = np.triu_indices(m, 1)
    den = np.abs(eig[i]) + np.abs(eig[j])
    num = eig[i] + eig[j]
    fac = np.where(den > 0, num / np.where(den > 0, den, 1.0), 0.0)
    return float(np.prod(fac).real)


def hopf_pair(eig: np.ndarray, im_tol: float = 1e-8):
    """The pair (i, j) minimising |l_i + l_j| / (|l_i| + |l_j|) and whether it is a complex pair."""
    m = eig.size
    i, j = np.triu_indices(m, 1)
    den = np.abs(eig[i]) + np.abs(eig[j])
    q = np.abs(eig[i] + eig[j]) / np.where(den > 0, den, 1.0)
    k = int(np.argmin(q))
    a, b = eig[i[k]], eig[j[k]]
    scale = max(1.0, abs(a))
    is_complex = abs(a.imag) > im_tol * scale and abs(a - np.conj(b)) <= 1e-6 * scale
    return a, b, is_complex


def point_data(sc: Scaled, X: np.ndarray, tau_ref: np.ndarray | None, stab_tol: float,
               residual: float = np.nan, tau: np.ndarray | None = None) -> PointData:
    """Tangent, stability and the test functions at a solution X."""
    JX, Gu = sc.J(X)
    t = tangent(JX, tau_ref) if tau is None else tau
    u, lam = sc.unscale(X)
    A = sc.p.A_stab(u, lam, Gu)
    if not np.all(np.isfinite(A)):
        raise FloatingPointError(f"non-finite stability matrix at lam = {lam!r}")
    eig = eigen_sorted(A)
    st, nu = stability(eig, stab_tol)
    with np.errstate(all="ignore"):
        bp = float(np.linalg.det(np.vstack([JX, t])))
    return PointData(X=X, tau=t, eig=eig, stable=st, n_unstable=nu, psi=hopf_test(eig), bp=bp,
                     residual=residual, JX=JX)


class LocalChart:
    """Points X(s) on the hyperplanes tau_a . (X - X_a) = s through a base point X_a.

    Used to locate events and boundaries between two accepted points; results
    are cached by s.
    """

    def __init__(self, sc: Scaled, base: PointData, tol: float, xtol: float, max_iter: int, stab_tol: float,
                 chord: bool = False):
        self.sc, self.base = sc, base
        self.tol, self.xtol, self.max_iter, self.stab_tol = tol, xtol, max_iter, stab_tol
        self.chord = chord  # correct with the Jacobian of the point the predictor starts from (``correct``)
        self._cache: dict[float, PointData | None] = {0.0: base}

    def X(self, s: float) -> np.ndarray | None:
        pd = self.point(s)
        return None if pd is None else pd.X

    def point(self, s: float) -> PointData | None:
        """The solution on the hyperplane at s with its point data (None if the corrector fails)."""
        s = float(s)
        if s in self._cache:
            return self._cache[s]
        b = self.base
        X_pred, near = self.predictor(s)
        X, info = correct(self.sc, X_pred, b.tau, b.X, s, self.tol, self.xtol, self.max_iter,
                          near.JX if self.chord else None)
        pd = None
        if X is not None:
            try:
                pd = point_data(self.sc, X, b.tau, self.stab_tol, info["residual"])
            except NUMERIC_ERRORS:
                pd = None
        self._cache[s] = pd
        return pd

    def remember(self, s: float, pd: PointData) -> None:
        """Add a solution known to lie on the hyperplane at s (the step's own corrected point)."""
        self._cache[float(s)] = pd

    def predictor(self, s: float) -> tuple[np.ndarray, PointData]:
        """Start of the corrector at s and the solution it starts from: the tangent predictor from the solved
        point nearest s, moved along its tangent onto the hyperplane at s (from the base point when none is
        nearer). Inside a located event's bracket the nearest solution is close, so the corrector needs fewer
        iterations than from the base, and its Jacobian is the corrector's chord."""
        b = self.base
        t = min((t for t, p in self._cache.items() if p is not None), key=lambda t: abs(t - s))
        p = self._cache[t]
        d = float(b.tau @ p.tau)
        if t == 0.0 or d < 0.5:  # the tangent there is not across the hyperplanes: the base's predictor
            return b.X + s * b.tau, b
        return p.X + ((s - t) / d) * p.tau, p

    def locate_point(self, f, s_b: float, f_a: float, f_b: float, xtol: float):
        """Root of f(PointData) in (0, s_b) and the solution there: (s, PointData or None, located).

        Exactly at a branch point the bordered system is singular and the
        corrector may fail at the root itself; then the nearest point computed
        during the search (within 1e-6 s_b) is used. ``None`` only when no
        solution near the root could be computed.
        """
        s, ok = self.locate(f, s_b, f_a, f_b, xtol)
        pd = self.point(s)
        if pd is None:
            near = [(abs(t - s), t) for t, p in self._cache.items()
                    if p is not None and 0 < t < s_b and abs(t - s) <= 1e-6 * s_b]
            if near:
                s = min(near)[1]
                pd = self._cache[s]
        return s, pd, ok and pd is not None

    def locate(self, f, s_b: float, f_a: float, f_b: float, xtol: float) -> tuple[float, bool]:
        """Root of f(PointData) in (0, s_b) by Brent; falls back to linear interpolation.

        Returns (s, located): located is False when a corrector solve failed
        inside the interval and the interpolated root is returned instead.
        """
        def g(s):
            if s == 0.0:
                return f_a
            if s == s_b:
                return f_b
            pd = self.point(s)
            if pd is None:
                raise _LocateFailed
            return f(pd)

        try:
            return float(brentq(g, 0.0, s_b, xtol=xtol, rtol=4 * np.finfo(float).eps, maxiter=200)), True
        except (_LocateFailed, ValueError, RuntimeError):
            return float(s_b * f_a / (f_a - f_b)), False

    def bisect(self, ok, s_b: float, s_tol: float) -> tuple[float, float]:
        """Bracket (lo, hi), hi - lo <= s_tol, with ok(s, X(s)) true at lo and false at hi.

        Given ok at 0 and not at s_b.
        """
        lo, hi = 0.0, s_b
        while hi - lo > s_tol:
            mid = 0.5 * (lo + hi)
            X = self.X(mid)
            if X is not None and ok(mid, X):
                lo = mid
            else:
                hi = mid
        return lo, hi


class _LocateFailed(Exception):
    pass
