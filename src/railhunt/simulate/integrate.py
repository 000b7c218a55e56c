"""Time integration of the full 62-state model dx/dt = F(x; p, V) (Kim & Seok 2010, Eq. 9).

Two integrators take the generated right-hand side of :mod:`railhunt.model`:

* :func:`rk4`: fixed-step classical fourth-order Runge-Kutta (the paper's method,
  Sec. 6.1), compiled end to end with numba (:func:`_rk4_kernel`; no Python call
  per step; the right-hand side is a first-class function argument). The speed may
  vary linearly in time, ``V(t) = V0 + a (t - t0)``, for speed ramps; the stage
  speeds follow the stage times. Non-finite states and
  lateral wheelset displacements beyond a physical limit stop the loop inside the
  compiled code; Python then raises :class:`SimulationError`.
* :func:`adaptive`: ``scipy.integrate.solve_ivp`` (DOP853 or Radau with the
  model's Jacobian) for cross-checks.

Physical limit. The flange is a dead-band spring (A.15): past the clearance
``delta`` the lateral rail stiffness ``K_ry`` pushes back. At ``|y| = 3 delta``
the flange force is ``2 K_ry delta`` (266 kN with the shipped values, 4.8 times the
static wheel load of 55.9 kN): far past any derailment quotient, so a state there
is outside the range where the model means anything. The default limit is
therefore ``3 delta`` (config ``simulate.y_limit_delta``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from numba import njit, types

from .. import dofs
from ..params import P_INDEX, ms_to_kmh

#: kernel status codes
OK, NON_FINITE, Y_LIMIT = 0, 1, 2

#: state indices of the lateral displacements of the four wheelsets (limit check)
WHEELSET_Y = np.array([dofs.q_index(f"y_{w}") for w in dofs.WHEELSETS], dtype=np.int64)

#: states recorded along a run by default: y_w11 and its rate, then the lateral
#: displacements of the other wheelsets, the bogies and the carbody
RECORD_NAMES: tuple[str, ...] = (
    "y_w11", "d_y_w11", "y_w12", "y_w21", "y_w22", "y_t1", "y_t2", "y_c",
    "d_y_w12", "d_y_w21", "d_y_w22", "d_y_t1", "d_y_t2",  # the other phase planes of a recording
)
RECORD_INDEX = np.array([dofs.STATE_NAMES.index(n) for n in RECORD_NAMES], dtype=np.int64)


class SimulationError(RuntimeError):
    """A run that left the physical range or produced non-finite states.

    Attributes ``v_kmh`` and ``t`` give the speed and time of the first bad step,
    ``reason`` is ``"non-finite"`` or ``"y-limit"``.
    """

    def __init__(self, message: str, *, v_kmh: float, t: float, reason: str):
        super().__init__(message)
        self.v_kmh, self.t, self.reason = v_kmh, t, reason


def _rk4_kernel(rhs, x0, c, V0, dVdt, dt, n_steps, save_every, rec_idx, y_idx, y_limit, rec):
    """Classical RK4 with ``n_steps`` steps of ``dt`` from ``x0`` (time measured from the start).

    Writes the states ``rec_idx`` every ``save_every`` steps into ``rec`` (row 0 is
    the start). Returns ``(x_final, status, bad_step)``; on failure ``x_final`` is the
    last good state and ``bad_step`` the 1-based step that failed.
    """
    n = x0.size
    x = x0.copy()
    xn = np.empty(n)
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    nr = rec_idx.size
    for j in range(nr):
        rec[0, j] = x[rec_idx[j]]
    h2 = 0.5 * dt
    h6 = dt / 6.0
    for i in range(n_steps):
        V = V0 + dVdt * (i * dt)
        Vh = V + dVdt * h2
        rhs(x, c, V, k1)
        for j in range(n):
            tmp[j] = x[j] + h2 * k1[j]
        rhs(tmp, c, Vh, k2)
        for j in range(n):
            tmp[j] = x[j] + h2 * k2[j]
        rhs(tmp, c, Vh, k3)
        for j in range(n):
            tmp[j] = x[j] + dt * k3[j]
        rhs(tmp, c, V + dVdt * dt, k4)
        finite = True
        for j in range(n):
            xn[j] = x[j] + h6 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j])
            if not np.isfinite(xn[j]):
                finite = False
        if not finite:
            return x, NON_FINITE, i + 1
        for j in range(y_idx.size):
            if abs(xn[y_idx[j]]) > y_limit:
                return xn, Y_LIMIT, i + 1
        x[:] = xn
        if (i + 1) % save_every == 0:
            r = (i + 1) // save_every
            for j in range(nr):
                rec[r, j] = x[rec_idx[j]]
    return x, OK, 0


_ARR = types.float64[::1]
#: signature of the generated ``rhs(x, c, V, out)``
RHS_SIGNATURE = types.void(_ARR, _ARR, types.float64, _ARR)


@cache
def _compiled_kernel():
    """:func:`_rk4_kernel` compiled for a first-class function argument of :data:`RHS_SIGNATURE`.

    Typing ``rhs`` as a function type (not as the dispatcher of one particular generated
    module) makes the compiled loop independent of the model, so numba caches it on
    disk once for every model and process.
    """
    i64 = types.int64
    sig = types.Tuple((_ARR, i64, i64))(
        types.FunctionType(RHS_SIGNATURE), _ARR, _ARR, types.float64, types.float64, types.float64, i64, i64,
        i64[::1], i64[::1], types.float64, types.float64[:, ::1])
    return njit(sig, cache=True)(_rk4_kernel)


@dataclass
class Trajectory:
    """States recorded along a run.

    ``t`` (s), ``v`` (m/s, the speed at each record time), ``rec`` (n x k: the
    states ``names``), ``x_final`` (62, the state at ``t[-1]``).
    """

    t: np.ndarray
    v: np.ndarray
    rec: np.ndarray
    names: tuple[str, ...]
    x_final: np.ndarray

    def __getitem__(self, name: str) -> np.ndarray:
        return self.rec[:, self.names.index(name)]


def y_limit_m(p, factor: float) -> float:
    """Physical limit of the lateral wheelset displacement: ``factor * delta`` (m)."""
    return float(factor * p[P_INDEX["delta"]])


def rk4(model, c, x0, V, dt: float, n_steps: int, *, save_every: int = 1, dVdt: float = 0.0, t0: float = 0.0,
        y_limit: float = np.inf, record=RECORD_INDEX, label: str = "") -> Trajectory:
    """Integrate with fixed-step RK4 (compiled loop).

    Parameters
    ----------
    model : CompiledModel
        Its ``rhs`` dispatcher is passed to the compiled loop.
    c : ndarray
        Coefficient vector ``model.coefficients(p)``.
    x0 : ndarray (62)
        Initial state at time ``t0``.
    V : float
        Speed at ``t0`` (m/s); ``V(t) = V + dVdt (t - t0)``.
    dt, n_steps, save_every :
        Step (s), number of steps, record stride (steps).
    y_limit : float
        Largest admissible ``|y|`` of any wheelset (m); see the module notes.
    record : int array
        State indices to record (default :data:`RECORD_INDEX`).
    label : str
        Names the run (case/creep) in error messages.

    Raises
    ------
    SimulationError
        Non-finite state or ``|y_w| > y_limit``; the message names the speed and time.
    """
    if not (dt > 0 and n_steps >= 0 and save_every >= 1):
        raise ValueError(f"rk4: need dt > 0, n_steps >= 0, save_every >= 1 (got {dt}, {n_steps}, {save_every})")
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    if x0.shape != (dofs.N_STATES,) or not np.all(np.isfinite(x0)):
        raise ValueError(f"rk4: initial state must be 62 finite numbers (shape {x0.shape})")
    record = np.ascontiguousarray(record, dtype=np.int64)
    n_rec = n_steps // save_every + 1
    rec = np.empty((n_rec, record.size))
    model.rhs.compile(RHS_SIGNATURE)  # a no-op once the model's cache holds this overload
    x, status, bad = _compiled_kernel()(model.rhs, x0, np.ascontiguousarray(c, dtype=np.float64), float(V),
                                        float(dVdt), float(dt), int(n_steps), int(save_every), record, WHEELSET_Y,
                                        float(y_limit), rec)
    if status != OK:
        t_bad = t0 + bad * dt
        v_bad = ms_to_kmh(V + dVdt * bad * dt)
        where = f"{label}: " if label else ""
        if status == NON_FINITE:
            msg = f"{where}simulation produced non-finite states at V = {v_bad:.2f} km/h, t = {t_bad:.4f} s"
            reason = "non-finite"
        else:
            ys = {w: float(x[i]) for w, i in zip(dofs.WHEELSETS, WHEELSET_Y)}
            w = max(ys, key=lambda k: abs(ys[k]))
            msg = (f"{where}simulation left the physical range at V = {v_bad:.2f} km/h, t = {t_bad:.4f} s: "
                   f"|y_{w}| = {abs(ys[w]):.4g} m exceeds the limit {y_limit:.4g} m")
            reason = "y-limit"
        raise SimulationError(msg, v_kmh=v_bad, t=t_bad, reason=reason)
    t = t0 + dt * save_every * np.arange(n_rec)
    names = tuple(dofs.STATE_NAMES[i] for i in record)
    return Trajectory(t=t, v=V + dVdt * (t - t0), rec=rec, names=names, x_final=x)


def adaptive(model, p, x0, V: float, t_end: float, *, method: str = "DOP853", rtol: float = 1e-10,
             atol: float = 1e-12, t_eval=None):
    """Integrate with ``scipy.integrate.solve_ivp`` at constant speed ``V`` (m/s), for cross-checks.

    ``method`` is any solve_ivp method; the implicit ones (Radau, BDF, LSODA) get the
    model's analytic Jacobian. Returns the solve_ivp result; raises
    :class:`SimulationError` if the solver fails.
    """
    from scipy.integrate import solve_ivp

    c = model.coefficients(p)
    out = np.empty(dofs.N_STATES)
    jout = np.empty((dofs.N_STATES, dofs.N_STATES))

    def f(t, x):
        model.rhs(np.ascontiguousarray(x), c, V, out)
        return out.copy()

    def jac(t, x):
        model.jac(np.ascontiguousarray(x), c, V, jout)
        return jout.copy()

    kw = {"jac": jac} if method in ("Radau", "BDF", "LSODA") else {}
    sol = solve_ivp(f, (0.0, t_end), np.asarray(x0, dtype=float), method=method, rtol=rtol, atol=atol,
                    t_eval=t_eval, **kw)
    if not sol.success:
        raise SimulationError(f"adaptive ({method}) failed at V = {ms_to_kmh(V):.2f} km/h: {sol.message}",
                              v_kmh=ms_to_kmh(V), t=float(sol.t[-1]), reason="solver")
    return sol
