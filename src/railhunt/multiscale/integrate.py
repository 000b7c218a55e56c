"""Time integration: the modulation equations (36b)-(36c) and the reduced modal system (9).

Both with the classical fourth-order Runge-Kutta method (the paper's method,
Sec. 6.1). The modulation equations are integrated in (a_n, theta_n); the reduced
system (9) in the complex modal coordinates of the b = +1 members. The time series
of a physical state of the k-th approximation is the reconstruction (36a) at the
fast phase omega t plus the slow phases.
"""

from __future__ import annotations

import numpy as np

from .expansion import Expansion
from .system import ModalSystem


def rk4(fun, y0: np.ndarray, dt: float, n_steps: int, every: int = 1) -> np.ndarray:
    """Fixed-step RK4 of dy/dt = fun(y); states at every ``every``-th step, the first at t = 0."""
    y = np.array(y0, dtype=np.result_type(np.asarray(y0), float))
    out = [y.copy()]
    for k in range(1, n_steps + 1):
        k1 = fun(y)
        k2 = fun(y + 0.5 * dt * k1)
        k3 = fun(y + 0.5 * dt * k2)
        k4 = fun(y + dt * k3)
        y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(y)):
            raise FloatingPointError(f"rk4: non-finite state at t = {k * dt:.4f} s")
        if k % every == 0:
            out.append(y.copy())
    return np.array(out)


def modulation_flow(ex: Expansion, order: int | None = None):
    """d/dt (a_1..a_P, theta_1..theta_P) of the k-th approximation (Eqs. 36b, 36c)."""
    P = ex.sys.n_pairs

    def fun(y):
        da, dth = ex.rates(y[:P], y[P:], order)
        return np.concatenate([da, dth])

    return fun


def integrate_modulation(ex: Expansion, a0, theta0, t_end: float, dt: float, order: int | None = None, every: int = 1):
    """(t, a (T, P), theta (T, P)) of the modulation equations from (a0, theta0)."""
    P = ex.sys.n_pairs
    n = int(round(t_end / dt))
    Y = rk4(modulation_flow(ex, order), np.concatenate([np.asarray(a0, float), np.asarray(theta0, float)]), dt, n,
            every)
    t = np.arange(Y.shape[0]) * dt * every
    return t, Y[:, :P], Y[:, P:]


def integrate_amplitudes(ex: Expansion, A0, t_end: float, dt: float, order: int | None = None, every: int = 1,
                         method: str = "rk4", rtol: float = 1e-8, atol: float = 1e-12):
    """(t, a (T, P), theta (T, P)) from dA_n/dt = sum_k D_k A_n in complex form.

    The same flow as Eqs. (36b)-(36c) (A_n = (a_n/2) e^{i theta_n}), but regular where an
    amplitude vanishes, where the polar form divides by a_n. ``method="rk4"``: fixed step dt;
    ``"lsoda"``: scipy's automatic stiff/non-stiff switching integrator, output every dt (in
    flange contact the slow flow is stiff - its Jacobian has eigenvalues of hundreds of 1/s - and
    explicit RK4 needs dt << 0.01 s there).
    """
    n = int(round(t_end / dt))
    fun = lambda A: ex.terms(A, order).S.sum(axis=0)  # noqa: E731
    A0 = np.asarray(A0, dtype=complex)
    if method == "rk4":
        Y = rk4(fun, A0, dt, n, every)
        t = np.arange(Y.shape[0]) * dt * every
    elif method == "lsoda":
        from scipy.integrate import solve_ivp

        P = A0.size
        rhs = lambda t, y: (lambda d: np.concatenate([d.real, d.imag]))(fun(y[:P] + 1j * y[P:]))  # noqa: E731
        t = np.arange(0, n + 1, every) * dt
        sol = solve_ivp(rhs, (0.0, t[-1]), np.concatenate([A0.real, A0.imag]), method="LSODA", t_eval=t,
                        rtol=rtol, atol=atol)
        if not sol.success:
            raise FloatingPointError(f"modulation equations: {sol.message} "
                                     f"(t = {sol.t[-1] if sol.t.size else 0:.3f} s)")
        Y = (sol.y[:P] + 1j * sol.y[P:]).T
    else:
        raise ValueError(f"method must be 'rk4' or 'lsoda', got {method!r}")
    return t, 2 * np.abs(Y), np.angle(Y)


def integrate_reduced(sysm: ModalSystem, xi0, t_end: float, dt: float, every: int = 1):
    """(t, xi (T, P)) of the reduced system (9) for the b = +1 modal coordinates."""
    n = int(round(t_end / dt))
    Y = rk4(lambda y: sysm.reduced_rhs(y), np.asarray(xi0, dtype=complex), dt, n, every)
    return np.arange(Y.shape[0]) * dt * every, Y


def reconstruct(ex: Expansion, t: np.ndarray, a: np.ndarray, theta: np.ndarray, order: int, index: int | None = None):
    """Time series of the k-th approximation along a modulation trajectory (Eq. 36a).

    At each time the expansion is evaluated at A_n = (a_n/2) e^{i theta_n} and the
    series sum_{j<k} xi^(j)(phase) is read at the fast phase omega t (trigonometric
    interpolation). Returns the b = +1 modal coordinates (T, P), or the physical
    perturbation component ``index`` (T,) if given.
    """
    P = ex.sys.n_pairs
    out = np.empty((t.size, P), dtype=complex)
    for i in range(t.size):
        tm = ex.terms(a[i] / 2 * np.exp(1j * theta[i]), order)  # holds X[0..order-1]
        Xs = ex.harmonics_of(tm, order)
        out[i] = Xs @ np.exp(1j * ex.m * ex.sys.omega * t[i])
    if index is None:
        return out
    return 2.0 * np.real(out @ ex.sys.phi[index, ex.sys.sel])


def reconstruct_fine(ex: Expansion, t: np.ndarray, a: np.ndarray, theta: np.ndarray, order: int,
                     t_out: np.ndarray) -> np.ndarray:
    """The k-th approximation's b = +1 modal coordinates (T_out, P) at output times t_out (Eq. 36a).

    The harmonics of the reconstruction are computed at the (slow) modulation steps t and
    interpolated to t_out by cubic splines - they vary on the slow time scale - then summed with
    the fast phase omega t_out.
    """
    from scipy.interpolate import CubicSpline

    Xs = np.array([ex.harmonics_of(ex.terms(a[i] / 2 * np.exp(1j * theta[i]), order), order) for i in range(t.size)])
    Xi = CubicSpline(t, Xs, axis=0)(t_out)
    return np.einsum("tpm,tm->tp", Xi, np.exp(1j * np.outer(ex.sys.omega * t_out, ex.m)))
