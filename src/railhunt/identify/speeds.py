"""Linear critical speed of one parameter vector, fast enough to sit inside an optimiser.

The linear stage (:func:`railhunt.linear.run_linear`) tracks every oscillatory branch over a fine root-locus grid
and refines the crossing with eigenvectors; that costs ~0.5 s. An optimiser needs the same number thousands of
times, so here:

* the static equilibrium is solved once: on tangent track it does not depend on the speed (gravity only);
* the spectrum is that of the *lateral* block of A(V): at the symmetric equilibrium the mirror symmetry
  y -> -y decouples the lateral states (y, psi, phi and their rates, 42 of 62) from the vertical ones, and hunting
  is lateral; the decoupling is checked, not assumed;
* the critical speed is the lowest root of the oscillatory spectral abscissa
  ``s(V) = max Re(lambda)`` over lateral eigenvalues with ``Im(lambda) > 2 pi f_min``, bracketed by a coarse scan
  (or, warm-started, from a previous root) and refined by Brent's method.

The result is the same quantity as the linear stage's hunting speed whenever the lateral spectrum holds the
critical pair; every solution the identification keeps is checked again with the linear stage itself.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .. import dofs, linear
from ..params import kmh_to_ms

#: lateral states (y, psi, phi of every body and their rates)
_LAT = np.flatnonzero(dofs.lateral_mask())
_VERT = np.flatnonzero(~dofs.lateral_mask())


class NoCrossing(linear.ConvergenceError):
    """No oscillatory lateral eigenvalue crosses Re = 0 inside the searched speed window.

    ``unstable_at_start``: unstable already at the window's lowest speed (else stable throughout).
    """

    def __init__(self, message: str, unstable_at_start: bool):
        super().__init__(message)
        self.unstable_at_start = unstable_at_start


@dataclass(frozen=True)
class SpeedWindow:
    """Where the critical speed is searched (km/h): a coarse scan step, a root tolerance."""

    v_min_kmh: float = 60.0
    v_max_kmh: float = 1200.0
    step_kmh: float = 20.0
    tol_kmh: float = 1e-3
    min_freq_hz: float = 0.05

    def __post_init__(self):
        if not 0 < self.v_min_kmh < self.v_max_kmh:
            raise ValueError(f"speed window: need 0 < v_min_kmh < v_max_kmh, got {self.v_min_kmh}, {self.v_max_kmh}")
        if not 0 < self.step_kmh < self.v_max_kmh - self.v_min_kmh:
            raise ValueError(f"speed window: step_kmh = {self.step_kmh} must lie in (0, v_max - v_min)")


class Abscissa:
    """``s(V)``: the largest real part of the oscillatory lateral eigenvalues of A(V) for one parameter vector."""

    def __init__(self, model, p: np.ndarray, min_freq_hz: float = 0.05, eq_kw: dict | None = None,
                 check: bool = True):
        self.model = model
        self.p = np.ascontiguousarray(p, dtype=float)
        self.c = model.coefficients(self.p)
        self.x_eq = linear.equilibrium(model, self.p, kmh_to_ms(100.0), self.c, **(eq_kw or {}))
        self.wmin = 2 * math.pi * min_freq_hz
        self.evaluations = 0
        if check:
            self._check_decoupled()

    def _check_decoupled(self) -> None:
        A = self.jacobian(300.0)
        coupling = max(np.abs(A[np.ix_(_LAT, _VERT)]).max(), np.abs(A[np.ix_(_VERT, _LAT)]).max())
        if coupling > 1e-9 * np.abs(A).max():
            raise linear.ConvergenceError(
                f"lateral and vertical states are coupled at the equilibrium (largest coupling {coupling:.3e}): "
                "the lateral-block shortcut needs tangent track and a symmetric equilibrium")

    def jacobian(self, v_kmh: float) -> np.ndarray:
        return self.model.J(self.x_eq, self.p, kmh_to_ms(v_kmh), self.c)

    def lateral(self, v_kmh: float) -> np.ndarray:
        """The lateral block of A(V)."""
        return self.jacobian(v_kmh)[np.ix_(_LAT, _LAT)]

    def __call__(self, v_kmh: float) -> float:
        self.evaluations += 1
        lam = np.linalg.eigvals(self.lateral(v_kmh))
        osc = lam.real[lam.imag > self.wmin]
        return float(osc.max()) if osc.size else -math.inf

    def critical_pair(self, v_kmh: float):
        """The oscillatory lateral eigenvalue with the largest real part at ``v_kmh``, with its right and
        adjoint vectors (``chi^T phi = 1``)."""
        e = linear.eigen(self.lateral(v_kmh))
        osc = np.flatnonzero(e.lam.imag > self.wmin)
        j = osc[np.argmax(e.lam.real[osc])]
        return e.lam[j], e.phi[:, j], e.chi[:, j]


def _refine(s: Abscissa, lo: float, hi: float, tol: float) -> float:
    return float(brentq(s, lo, hi, xtol=tol, rtol=1e-12))


def critical_speed(model, p: np.ndarray, window: SpeedWindow = SpeedWindow(), guess_kmh: float | None = None,
                   eq_kw: dict | None = None) -> float:
    """Lowest speed (km/h) at which an oscillatory lateral eigenvalue reaches Re = 0.

    Parameters
    ----------
    model : CompiledModel
    p : ndarray
        Parameter vector (:data:`railhunt.params.MODEL_PARAMS` order).
    window : SpeedWindow
        Search window, coarse scan step and root tolerance.
    guess_kmh : float, optional
        A nearby earlier root (warm start): the bracket is grown from it, then the lowest root is confirmed by
        checking that ``s < 0`` on the coarse grid below it.

    Raises
    ------
    NoCrossing
        If the abscissa does not change sign inside the window (stable throughout, or unstable at ``v_min``).
    """
    s = Abscissa(model, p, window.min_freq_hz, eq_kw)
    lo_w, hi_w = window.v_min_kmh, window.v_max_kmh
    if guess_kmh is not None and lo_w < guess_kmh < hi_w:
        d = max(2.0, 0.01 * guess_kmh)
        lo, hi = max(lo_w, guess_kmh - d), min(hi_w, guess_kmh + d)
        s_lo, s_hi = s(lo), s(hi)
        while s_lo >= 0 and lo > lo_w:
            hi, s_hi = lo, s_lo
            lo = max(lo_w, lo - 2 * d)
            s_lo = s(lo)
            d *= 2
        while s_hi < 0 and hi < hi_w:
            lo, s_lo = hi, s_hi
            hi = min(hi_w, hi + 2 * d)
            s_hi = s(hi)
            d *= 2
        if s_lo < 0 <= s_hi:
            v = _refine(s, lo, hi, window.tol_kmh)
            # the lowest root: stable on a coarse grid below it
            below = np.arange(lo_w, lo, 2 * window.step_kmh)
            if all(s(x) < 0 for x in below[::-1]):
                return v
    grid = np.arange(lo_w, hi_w + 0.5 * window.step_kmh, window.step_kmh)
    prev_v, prev_s = grid[0], s(grid[0])
    if prev_s >= 0:
        raise NoCrossing(f"unstable already at {lo_w:.0f} km/h (Re lambda = {prev_s:.3e} 1/s)", True)
    for v in grid[1:]:
        sv = s(v)
        if sv >= 0:
            return _refine(s, prev_v, v, window.tol_kmh)
        prev_v, prev_s = v, sv
    raise NoCrossing(f"no oscillatory lateral eigenvalue crosses Re = 0 below {hi_w:.0f} km/h "
                     f"(largest real part there {prev_s:.3e} 1/s)", False)
