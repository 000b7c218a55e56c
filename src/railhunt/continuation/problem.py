"""The continuation problem G(u, lam) = 0: residual, derivatives, domain, scaling.

The problem is kept separate from the algorithm that follows it (BifurcationKit
style, docs/continuation.md). For the vehicle it is the steady-state system of
the modulation equations, Kim & Seok (2010) Eqs. (39a)-(39c) in
u = (a1, a2, theta-hat) with lam = the running speed; stability comes from the
Jacobian A' of Eq. (B.4).

All continuation arithmetic works in *scaled* coordinates
X = (u / u_scale, lam / lam_scale), so that the arclength, the step sizes and
the tolerances on steps are dimensionless. Residual tolerances stay in the units
of the residual.
"""

from __future__ import annotations

from dataclasses import dataclass
from collections.abc import Callable, Sequence

import numpy as np

_EPS3 = np.finfo(float).eps ** (1.0 / 3.0)  # central-difference step factor
#: near a seam, a central difference's step is at most this fraction of the distance to it ...
SEAM_STEP_FRACTION = 0.1
#: ... and at least this relative step (about sqrt(eps): below it rounding outweighs the seam's error)
SEAM_MIN_REL_STEP = 1e-8


def seam_steps(h: np.ndarray, m0: np.ndarray, m_plus: np.ndarray, m_minus: np.ndarray,
               h_min: np.ndarray) -> np.ndarray:
    """Central-difference steps that keep clear of the seams where G is only once differentiable.

    A seam is the zero set of a smooth function m (for the vehicle: where a wheelset's flange contact
    begins; the contact force grows as the depth to the power 3/2 there, so the second derivative of G is
    unbounded). A central difference whose stencil spans a seam, or reaches within its step of one, errs by
    the change of the Jacobian across the stencil, O(sqrt(h)) there, not by O(h^2); where the Jacobian is ill
    conditioned that stalls Newton. Each step is therefore cut to ``SEAM_STEP_FRACTION`` of
    the distance to the nearest seam along its coordinate, linearised from the seam functions at the
    stencil, but not below ``h_min`` (on a seam itself a difference over ``h_min`` errs by O(sqrt(h_min))
    of the curvature's scale). Away from seams the steps are ``h`` unchanged.

    Parameters
    ----------
    h : ndarray (k,)
        The default steps, one per coordinate differenced.
    m0 : ndarray (D,)
        The seam functions at the point.
    m_plus, m_minus : ndarray (k, D)
        The seam functions at the point plus and minus ``h`` along each coordinate.
    h_min : ndarray (k,)
        The smallest steps.

    Returns
    -------
    ndarray (k,)

    Examples
    --------
    A seam at x = 1e-6 from a point at 0, default step 1e-5:

    >>> seam_steps(np.array([1e-5]), np.array([-1e-6]), np.array([[9e-6]]), np.array([[-1.1e-5]]),
    ...            np.array([1e-9]))
    array([1.e-07])
    """
    h = np.asarray(h, dtype=float)
    m0 = np.asarray(m0, dtype=float).reshape(1, -1)
    if m0.size == 0:
        return h.copy()
    slope = np.abs(np.asarray(m_plus, dtype=float) - np.asarray(m_minus, dtype=float)) / (2.0 * h[:, None])
    with np.errstate(divide="ignore", invalid="ignore"):
        dist = np.where(slope > 0, np.abs(m0) / slope, np.inf).min(axis=1)
    return np.minimum(h, np.maximum(SEAM_STEP_FRACTION * dist, np.asarray(h_min, dtype=float)))


class ContinuationError(RuntimeError):
    """Newton or continuation failure; the message names lam and the residual history."""


@dataclass
class Problem:
    """A parametrised system G(u, lam) = 0 to be followed in lam.

    Parameters
    ----------
    residual : callable ``G(u, lam) -> (n,)``
        The steady-state residual (e.g. the right-hand sides of Eqs. (39a)-(39c)).
    jacobian : callable ``(u, lam) -> (n, n)``, optional
        dG/du. ``None``: central finite differences.
    dlam : callable ``(u, lam) -> (n,)``, optional
        dG/dlam. ``None``: central finite differences.
    stability_jacobian : callable ``(u, lam) -> (m, m)``, optional
        The matrix whose eigenvalues decide stability (Eq. (B.4)); default dG/du,
        i.e. G is taken as the right-hand side of du/dt = G(u, lam).
    monitor : callable ``(u, lam) -> float``, optional
        A scalar for bifurcation diagrams (e.g. y_max); default the Euclidean norm of u.
    names : tuple of str
        Names of the components of u (tables); default ``u0, u1, ...``.
    valid : callable ``(u, lam) -> bool``, optional
        The domain of the problem (e.g. amplitudes > 0). A branch stops with an
        ``"end"`` point on the boundary (located by bisection) when it leaves it.
    limit : callable ``(u, lam) -> bool``, optional
        A bound within the domain beyond which the problem means nothing (e.g. a
        displacement the model is not valid at): True inside. A branch ends there as
        at the domain's boundary, but its end's reason is ``"limit"``, not ``"valid"``.
    periodic : tuple of int
        Indices of angle components (period 2 pi) for deduplication, closed-loop
        detection and table output. During continuation angles stay unwrapped.
    u_scale : float or sequence of float
        Characteristic size of each component of u (e.g. 1e-3 m for amplitudes,
        1 rad for angles). Arclength, ``ds`` and step tolerances are measured in
        u / u_scale. Choose it so that the components are O(1).
    lam_scale : float
        Characteristic size of a change of lam (same role as u_scale).
    seams : callable ``(u, lam) -> (D,)``, optional
        Smooth functions whose zero sets are where G is only once differentiable (e.g. where a contact
        begins). The central differences of ``G_u`` (when ``jacobian`` is None) and ``G_lam`` (when
        ``dlam`` is None) then keep their steps clear of them (:func:`seam_steps`).
    """

    residual: Callable[[np.ndarray, float], np.ndarray]
    jacobian: Callable[[np.ndarray, float], np.ndarray] | None = None
    dlam: Callable[[np.ndarray, float], np.ndarray] | None = None
    stability_jacobian: Callable[[np.ndarray, float], np.ndarray] | None = None
    monitor: Callable[[np.ndarray, float], float] | None = None
    names: tuple[str, ...] = ()
    valid: Callable[[np.ndarray, float], bool] | None = None
    limit: Callable[[np.ndarray, float], bool] | None = None
    periodic: tuple[int, ...] = ()
    u_scale: float | Sequence[float] = 1.0
    lam_scale: float = 1.0
    seams: Callable[[np.ndarray, float], np.ndarray] | None = None

    # ------------------------------------------------------------------ evaluations (unscaled)
    def G(self, u: np.ndarray, lam: float) -> np.ndarray:
        """Residual as a 1-D float array (shape checked against u)."""
        g = np.asarray(self.residual(u, lam), dtype=float).reshape(-1)
        if g.shape != (len(u),):
            raise ValueError(f"residual returned shape {g.shape}, expected ({len(u)},) at lam = {lam!r}")
        return g

    def G_u(self, u: np.ndarray, lam: float) -> np.ndarray:
        """dG/du, analytic or by central differences (step eps^(1/3) max(|u_j|, u_scale_j), shorter near
        ``seams``)."""
        n = len(u)
        if self.jacobian is not None:
            J = np.asarray(self.jacobian(u, lam), dtype=float)
            if J.shape != (n, n):
                raise ValueError(f"jacobian returned shape {J.shape}, expected ({n}, {n}) at lam = {lam!r}")
            return J
        ref = np.maximum(np.abs(u), self.scales(n))
        h = _EPS3 * ref
        if self.seams is not None:
            m0 = self.seam_values(u, lam)
            E = np.diag(h)
            h = seam_steps(h, m0, np.array([self.seam_values(u + e, lam) for e in E]),
                           np.array([self.seam_values(u - e, lam) for e in E]), SEAM_MIN_REL_STEP * ref)
        J = np.empty((n, n))
        for j in range(n):
            up, um = u.copy(), u.copy()
            up[j] += h[j]
            um[j] -= h[j]
            J[:, j] = (self.G(up, lam) - self.G(um, lam)) / (2 * h[j])
        return J

    def G_lam(self, u: np.ndarray, lam: float) -> np.ndarray:
        """dG/dlam, analytic or by central differences (step eps^(1/3) max(|lam|, lam_scale), shorter near
        ``seams``)."""
        if self.dlam is not None:
            d = np.asarray(self.dlam(u, lam), dtype=float).reshape(-1)
            if d.shape != (len(u),):
                raise ValueError(f"dlam returned shape {d.shape}, expected ({len(u)},) at lam = {lam!r}")
            return d
        ref = max(abs(lam), abs(self.lam_scale))
        h = _EPS3 * ref
        if self.seams is not None:
            h = float(seam_steps(np.array([h]), self.seam_values(u, lam), self.seam_values(u, lam + h)[None, :],
                                 self.seam_values(u, lam - h)[None, :], np.array([SEAM_MIN_REL_STEP * ref]))[0])
        return (self.G(u, lam + h) - self.G(u, lam - h)) / (2 * h)

    def A_stab(self, u: np.ndarray, lam: float, G_u: np.ndarray | None = None) -> np.ndarray:
        """The stability matrix (Eq. (B.4)); ``G_u`` is reused when it is the default."""
        if self.stability_jacobian is None:
            return self.G_u(u, lam) if G_u is None else G_u
        A = np.atleast_2d(np.asarray(self.stability_jacobian(u, lam), dtype=float))
        if A.shape[0] != A.shape[1]:
            raise ValueError(f"stability_jacobian returned non-square shape {A.shape} at lam = {lam!r}")
        return A

    def seam_values(self, u: np.ndarray, lam: float) -> np.ndarray:
        """The seam functions at (u, lam) as a 1-D float array (empty without ``seams``)."""
        if self.seams is None:
            return np.zeros(0)
        return np.asarray(self.seams(u, lam), dtype=float).reshape(-1)

    def mon(self, u: np.ndarray, lam: float) -> float:
        """The monitor scalar (default |u|)."""
        if self.monitor is None:
            return float(np.linalg.norm(u))
        return float(self.monitor(u, lam))

    def in_domain(self, u: np.ndarray, lam: float) -> bool:
        """True inside the problem's domain (always True without ``valid``); the ``limit`` is not asked."""
        return self.valid is None or bool(self.valid(u, lam))

    def is_valid(self, u: np.ndarray, lam: float) -> bool:
        """True inside the problem's domain and its ``limit`` (always True without either)."""
        return self.in_domain(u, lam) and (self.limit is None or bool(self.limit(u, lam)))

    def exit_reason(self, u: np.ndarray, lam: float) -> str:
        """Why (u, lam) is outside: ``"limit"`` beyond the limit, else ``"valid"`` (the domain)."""
        return "limit" if self.limit is not None and not self.limit(u, lam) else "valid"

    # ------------------------------------------------------------------ bookkeeping
    def scales(self, n: int) -> np.ndarray:
        """u_scale broadcast to n components (validated positive)."""
        su = np.broadcast_to(np.asarray(self.u_scale, dtype=float), (n,)).copy()
        if not np.all(np.isfinite(su)) or np.any(su <= 0):
            raise ValueError(f"u_scale must be finite and positive, got {self.u_scale!r}")
        if not (np.isfinite(self.lam_scale) and self.lam_scale > 0):
            raise ValueError(f"lam_scale must be finite and positive, got {self.lam_scale!r}")
        return su

    def component_names(self, n: int) -> tuple[str, ...]:
        """``names`` if given (checked against n), else ``u0, u1, ...``."""
        if self.names:
            if len(self.names) != n:
                raise ValueError(f"names {self.names!r} has {len(self.names)} entries for n = {n} unknowns")
            return tuple(self.names)
        return tuple(f"u{j}" for j in range(n))


def wrap_angle(x):
    """Map angles to [-pi, pi)."""
    return (np.asarray(x) + np.pi) % (2 * np.pi) - np.pi


class Scaled:
    """G and its Jacobian in scaled coordinates X = (u / u_scale, lam / lam_scale).

    Internal to the continuation algorithm; the problem itself stays in its own units.
    """

    def __init__(self, problem: Problem, n: int):
        self.p = problem
        self.n = n
        self.su = problem.scales(n)
        self.sl = float(problem.lam_scale)
        self.s_all = np.append(self.su, self.sl)
        per = np.zeros(n + 1, dtype=bool)
        for j in problem.periodic:
            if not 0 <= j < n:
                raise ValueError(f"periodic index {j} out of range for n = {n}")
            per[j] = True
        self.per = per
        self.period = np.where(per, 2 * np.pi / self.s_all, np.inf)  # period in scaled units

    def X(self, u, lam) -> np.ndarray:
        return np.append(np.asarray(u, dtype=float) / self.su, lam / self.sl)

    def unscale(self, X) -> tuple[np.ndarray, float]:
        return X[: self.n] * self.su, float(X[self.n] * self.sl)

    def G(self, X) -> np.ndarray:
        u, lam = self.unscale(X)
        return self.p.G(u, lam)

    def J(self, X) -> tuple[np.ndarray, np.ndarray]:
        """(J_X, G_u): the n x (n+1) Jacobian in scaled coordinates and the unscaled dG/du."""
        u, lam = self.unscale(X)
        Gu = self.p.G_u(u, lam)
        Gl = self.p.G_lam(u, lam)
        return np.column_stack([Gu * self.su, Gl * self.sl]), Gu

    def diff(self, Xa, Xb) -> np.ndarray:
        """Xa - Xb with periodic components reduced to the nearest image (scaled units)."""
        d = np.asarray(Xa, dtype=float) - np.asarray(Xb, dtype=float)
        if self.per.any():
            P = self.period[self.per]
            d[..., self.per] = d[..., self.per] - P * np.round(d[..., self.per] / P)
        return d

    def valid(self, X) -> bool:
        u, lam = self.unscale(X)
        return self.p.is_valid(u, lam)

    def seams(self, X) -> np.ndarray:
        u, lam = self.unscale(X)
        return self.p.seam_values(u, lam)

    def in_domain(self, X) -> bool:
        u, lam = self.unscale(X)
        return self.p.in_domain(u, lam)

    def exit_reason(self, X) -> str:
        u, lam = self.unscale(X)
        return self.p.exit_reason(u, lam)
