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


def chart_to_polar(u: np.ndarray, pivot: int) -> tuple[float, float, float]:
    """(a1, a2, theta-hat in [-pi, pi)) of chart coordinates."""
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
