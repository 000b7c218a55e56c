"""Steady states of the modulation equations, Kim & Seok (2010) Eqs. (38a)-(40) and Appendix B.

A limit cycle of the k-th approximation has constant amplitudes a_n and a constant
phase difference theta-hat = theta_1 - theta_2 (Eq. 38): both phases turn at the
same rate nu, and the cycle's frequency is omega + nu. By the phase invariance of
the modulation equations (shifting theta_1 and theta_2 together shifts the phase
grid), they depend on theta-hat only, so the reference theta-bar_2 of Eq. (39) is
immaterial and set to 0.

:func:`polar_rates` is the paper's system (39a)-(39c) in y = (a1, a2, theta-hat)
(the e^{-i theta-bar} of the printed (39b) is e^{-i theta-bar_2}). It is singular
where an amplitude vanishes (theta-hat is undefined there), which is exactly where
the Hopf branch starts. Continuation therefore uses an equivalent regular chart
(:func:`chart_rates`): relative to the phase of pair ``pivot``,

    u = (a_pivot, Re Z, Im Z),   Z = a_other e^{i (theta_other - theta_pivot)},
    da_pivot/dt = Re[2 S_pivot],  dZ/dt = 2 S_other - i nu Z,  nu = Im[2 S_pivot] / a_pivot,

with S_n = sum_k D_k A_n evaluated at theta_pivot = 0. This is the same 3-D flow
in other coordinates (a diffeomorphism for a_n > 0), smooth at a_other = 0, so its
steady states are those of (39a)-(39c) and the eigenvalues of its Jacobian at a
steady state are those of A' in Eq. (B.4) (similar matrices). For one pair the
system is the single equation da_1/dt = 0.
"""

from __future__ import annotations

import numpy as np

from ..continuation.problem import SEAM_MIN_REL_STEP, seam_steps
from .expansion import Expansion


def total_S(ex: Expansion, A: np.ndarray, order: int | None = None) -> np.ndarray:
    """S_n = sum_{k<=order} D_k A_n (epsilon = 1, Eq. 36b-c in complex form)."""
    return ex.terms(A, order).S.sum(axis=0)


def polar_rates(ex: Expansion, y: np.ndarray, order: int | None = None) -> np.ndarray:
    """Right-hand sides of Eqs. (39a)-(39c): (da1/dt, da2/dt, dtheta-hat/dt) at y = (a1, a2, theta-hat)."""
    a1, a2, th = (float(v) for v in y)
    A = np.array([a1 / 2 * np.exp(1j * th), a2 / 2])  # theta_1 = theta-hat + theta-bar_2, theta-bar_2 = 0
    S = total_S(ex, A, order)
    r1 = 2 * S[0] * np.exp(-1j * th)
    r2 = 2 * S[1]
    return np.array([r1.real, r2.real, r1.imag / a1 - r2.imag / a2])


def chart_amplitudes(u: np.ndarray, pivot: int, n_pairs: int = 2) -> np.ndarray:
    """Slow amplitudes A (b = +1 modes) of chart coordinates u, with theta_pivot = 0."""
    if n_pairs == 1:
        return np.array([u[0] / 2 + 0j])
    Z = u[1] + 1j * u[2]
    A = np.empty(2, dtype=complex)
    A[pivot] = u[0] / 2
    A[1 - pivot] = Z / 2
    return A


def chart_rates(ex: Expansion, u: np.ndarray, pivot: int = 0, order: int | None = None, with_nu: bool = False):
    """The regular chart of Eqs. (39a)-(39c): du/dt for u = (a_pivot, Re Z, Im Z) (one pair: u = (a1,))."""
    P = ex.sys.n_pairs
    u = np.asarray(u, dtype=float)
    A = chart_amplitudes(u, pivot, P)
    S = total_S(ex, A, order)
    r = 2 * S[pivot if P > 1 else 0]
    nu = r.imag / u[0]
    if P == 1:
        out = np.array([r.real])
    else:
        dZ = 2 * S[1 - pivot] - 1j * nu * (u[1] + 1j * u[2])
        out = np.array([r.real, dZ.real, dZ.imag])
    return (out, nu) if with_nu else out


def chart_rates_batch(ex: Expansion, U: np.ndarray, pivot: int = 0, order: int | None = None) -> np.ndarray:
    """:func:`chart_rates` for the rows of U (B, n), in one vectorised evaluation of the expansion."""
    U = np.atleast_2d(np.asarray(U, dtype=float))
    P = ex.sys.n_pairs
    A = np.array([chart_amplitudes(u, pivot, P) for u in U])
    S = ex.secular(A, order).sum(axis=1)
    r = 2 * S[:, pivot if P > 1 else 0]
    if P == 1:
        return r.real[:, None]
    nu = r.imag / U[:, 0]
    dZ = 2 * S[:, 1 - pivot] - 1j * nu * (U[:, 1] + 1j * U[:, 2])
    return np.column_stack([r.real, dZ.real, dZ.imag])


def chart_to_polar(u: np.ndarray, pivot: int) -> tuple[float, float, float]:
    """(a1, a2, theta-hat in [-pi, pi)) of chart coordinates; (a1, 0, 0) for one pair (u = (a1,))."""
    if len(u) == 1:
        return float(u[0]), 0.0, 0.0
    Z = u[1] + 1j * u[2]
    if pivot == 0:  # Z = a2 e^{i (theta_2 - theta_1)}
        a1, a2, th = u[0], abs(Z), -np.angle(Z)
    else:  # Z = a1 e^{i (theta_1 - theta_2)}
        a1, a2, th = abs(Z), u[0], np.angle(Z)
    return float(a1), float(a2), float((th + np.pi) % (2 * np.pi) - np.pi)


def polar_to_chart(a1: float, a2: float, theta_hat: float, pivot: int) -> np.ndarray:
    """Chart coordinates of (a1, a2, theta-hat)."""
    if pivot == 0:
        Z = a2 * np.exp(-1j * theta_hat)
        return np.array([a1, Z.real, Z.imag])
    Z = a1 * np.exp(1j * theta_hat)
    return np.array([a2, Z.real, Z.imag])


def jacobian_fd(fun, u: np.ndarray, rel: float = 1e-6, scale=None) -> np.ndarray:
    """Central-difference Jacobian of fun at u (step rel * max(|u_j|, scale_j))."""
    u = np.asarray(u, dtype=float)
    scale = np.abs(u).max() if scale is None else scale
    sc = np.broadcast_to(np.asarray(scale, dtype=float), u.shape)
    cols = []
    for j in range(u.size):
        h = rel * max(abs(u[j]), sc[j])
        up, um = u.copy(), u.copy()
        up[j] += h
        um[j] -= h
        cols.append((np.asarray(fun(up)) - np.asarray(fun(um))) / (2 * h))
    return np.column_stack(cols)


def stability_eigenvalues(ex: Expansion, u: np.ndarray, pivot: int = 0, order: int | None = None) -> np.ndarray:
    """Eigenvalues of the Jacobian of the steady-state flow at u (Lyapunov's indirect method, Eq. B.4)."""
    J = jacobian_fd(lambda w: chart_rates(ex, w, pivot, order), u)
    return np.linalg.eigvals(J)


# --------------------------------------------------------------------------- continuation problem
class SteadyProblem:
    """Steady states of the k-th approximation as a continuation problem G(u, lam) = 0.

    Parameters
    ----------
    systems : callable ``lam -> ModalSystem``
        The modal system at parameter lam (for the vehicle: the speed in km/h).
    order : int
        The approximation (1, 2 or 3): the modulation equations sum D_1..D_order.
    n_phase : int
        Phase-grid points.
    pivot : int
        Chart: the pair whose phase is the reference (0: u = (a1, Re Z, Im Z) with
        Z = a2 e^{-i theta-hat}; 1: u = (a2, Re W, Im W), W = a1 e^{i theta-hat}).
    a_scale : float
        Amplitude scale: the residual is du/dt / a_scale (1/s) and u_scale = a_scale.
    a_min : float
        Valid domain a_pivot > a_min (theta is undefined at zero amplitude; near the
        Hopf point the branch ends at this small amplitude).
    monitor_index : int, optional
        Physical state whose max |x| over the phase (reconstruction to the order,
        Eq. 36a) is the monitor; default the norm of the amplitudes.
    lam_scale : float
        Scale of lam for the continuation's arclength.
    y_limit_delta : float
        The physical limit (the problem's ``limit``): the order-0 flange argument of every dead band,
        max over the phase |s0 + Re(Y e^{i theta})| = |s0| + |Y|, at most this many of its clearances.
        Beyond it the flange spring pushes with several wheel loads and the model means nothing (the
        direct integration stops at the same bound); inf: no limit.
    """

    def __init__(self, systems, order: int, n_phase: int = 64, pivot: int = 0, a_scale: float = 1e-3,
                 a_min: float = 1e-5, monitor_index: int | None = None, lam_scale: float = 1.0, offset=None,
                 fine: int = 4096, y_limit_delta: float = np.inf):
        self.fine = int(fine)
        self.y_limit_delta = float(y_limit_delta)
        self.systems, self.order, self.n_phase, self.pivot = systems, int(order), int(n_phase), int(pivot)
        self.a_scale, self.a_min, self.monitor_index, self.lam_scale = a_scale, a_min, monitor_index, lam_scale
        self.offset = offset  # callable lam -> equilibrium value of the monitored state (default 0)
        self._ex: dict = {}

    def expansion(self, lam: float, order: int | None = None) -> Expansion:
        key = (round(float(lam), 9), self.order if order is None else int(order))
        ex = self._ex.get(key)
        if ex is None:
            if len(self._ex) > 2048:
                self._ex.clear()
            ex = Expansion(self.systems(float(lam)), key[1], self.n_phase, self.fine)
            self._ex[key] = ex
        return ex

    def residual(self, u, lam):
        return chart_rates(self.expansion(lam), np.asarray(u, float), self.pivot) / self.a_scale

    def jacobian(self, u, lam):
        """dG/du by central differences, all 2n points in one batch.

        The step is eps^(1/3) max(|u_j|, a_scale), cut near the onset of a flange contact (the problem's
        ``seams``, :func:`railhunt.continuation.problem.seam_steps`): there the exact contact force of F^(1)
        grows as the depth to the power 3/2, and a stencil across the onset would see a kink.
        """
        u = np.asarray(u, float)
        n = u.size
        ref = np.maximum(np.abs(u), self.a_scale)
        h = np.finfo(float).eps ** (1.0 / 3.0) * ref
        idx = np.arange(n)

        def stencil(h):
            U = np.repeat(u[None, :], 2 * n, axis=0)
            U[idx, idx] += h
            U[n + idx, idx] -= h
            return U

        U = stencil(h)
        if self.expansion(lam).sys.deadbands:
            m = self.seams_batch(np.vstack([u[None, :], U]), lam)
            h_cut = seam_steps(h, m[0], m[1:n + 1], m[n + 1:], SEAM_MIN_REL_STEP * ref)
            if np.any(h_cut != h):
                h = h_cut
                U = stencil(h)
        G = chart_rates_batch(self.expansion(lam), U, self.pivot) / self.a_scale
        return ((G[:n] - G[n:]) / (2 * h[:, None])).T

    def excursions(self, U, lam) -> np.ndarray:
        """(B, D): (|s0| + |Y|) / delta per row of U and dead band, the order-0 flange argument's largest
        excursion in clearances (:meth:`ModalSystem.deadband_arguments`)."""
        sysm = self.expansion(lam).sys
        U = np.atleast_2d(np.asarray(U, float))
        return np.array([[(abs(s0) + abs(Y)) / db.delta
                          for db, (s0, Y) in zip(sysm.deadbands, sysm.deadband_arguments(self.amplitudes(u)))]
                         for u in U]).reshape(len(U), len(sysm.deadbands))

    def seams_batch(self, U, lam) -> np.ndarray:
        """(B, D): excursion - 1, zero where a flange contact begins (the problem's ``seams``, batched)."""
        return self.excursions(U, lam) - 1.0

    def seams(self, u, lam) -> np.ndarray:
        """(D,): excursion - 1 of each dead band (negative inside the clearance, zero at grazing)."""
        return self.seams_batch(np.asarray(u, float)[None, :], lam)[0]

    def valid(self, u, lam) -> bool:
        return bool(u[0] > self.a_min)

    def flange_excursion(self, u, lam) -> float:
        """max over the dead bands of (|s0| + |Y|) / delta: the order-0 flange argument's largest excursion in
        clearances (:meth:`ModalSystem.deadband_arguments`); 0 without dead bands."""
        return float(self.excursions(u, lam).max(initial=0.0))

    def within_limit(self, u, lam) -> bool:
        """The problem's ``limit``: every flange argument within ``y_limit_delta`` clearances (:meth:`problem`
        sets no limit for an infinite one, so that no evaluation asks it)."""
        return self.flange_excursion(u, lam) <= self.y_limit_delta

    def amplitudes(self, u) -> np.ndarray:
        return chart_amplitudes(np.asarray(u, float), self.pivot, len(u) if len(u) == 1 else 2)

    def monitor(self, u, lam, order: int | None = None) -> float:
        """max over the phase of |x_index| (equilibrium value plus the k-th reconstruction, Eq. 36a)."""
        if self.monitor_index is None:
            return float(np.linalg.norm(2 * np.abs(self.amplitudes(u))))
        ex = self.expansion(lam, order)
        t = ex.terms(self.amplitudes(u))
        x = ex.component(t, self.monitor_index, ex.order)
        x0 = 0.0 if self.offset is None else float(self.offset(lam))
        return float(np.abs(x + x0).max())

    def names(self, n: int) -> tuple:
        if n == 1:
            return ("a1",)
        return ("a1", "ReZ", "ImZ") if self.pivot == 0 else ("a2", "ReW", "ImW")

    def problem(self, n: int):
        """The :class:`railhunt.continuation.Problem` of this chart (n = 1 for one pair, 3 for two)."""
        from ..continuation import Problem

        return Problem(residual=self.residual, jacobian=self.jacobian, monitor=self.monitor, names=self.names(n),
                       valid=self.valid, limit=self.within_limit if np.isfinite(self.y_limit_delta) else None,
                       u_scale=self.a_scale, lam_scale=self.lam_scale, seams=self.seams)

    def point(self, u, lam) -> dict:
        """Amplitudes, phase difference, frequency offset and the sizes of the orders at a steady state."""
        u = np.asarray(u, float)
        ex = self.expansion(lam)
        rates, nu = chart_rates(ex, u, self.pivot, with_nu=True)
        a1, a2, th = chart_to_polar(u, self.pivot)
        return dict(a1=a1, a2=a2, theta=th, nu=float(nu), omega=float(ex.sys.omega),
                    f_hz=float((ex.sys.omega + nu) / (2 * np.pi)))

    def order_sizes(self, u, lam, upto: int = 3) -> dict:
        """|D_k A|/|A| for k = 1..upto and max|xi^(j)|/max|xi^(0)| at the point (series diagnostics)."""
        ex = self.expansion(lam, upto)
        return ex.order_sizes(ex.terms(self.amplitudes(u)))
