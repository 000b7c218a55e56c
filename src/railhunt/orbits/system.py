"""The periodic-orbit problem of an autonomous ODE dx/dt = F(x; V): what the shooting needs to know.

:class:`OrbitSystem` bundles the compiled right-hand side and Jacobian (numba
dispatchers with the signature ``f(x, c, V, out)``), their coefficient vector, the
sparsity pattern of the Jacobian, the phase condition, the scales of the unknowns and
the amplitude/contact monitors. :func:`vehicle_system` builds it for the 62-state
vehicle model of Kim & Seok (2010), Eq. (9).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .. import dofs
from ..params import P_INDEX
from .integrator import NO_EVENTS, kernels, sparsity_pattern


@dataclass
class OrbitSystem:
    """An autonomous ODE with one parameter V, prepared for shooting.

    Attributes
    ----------
    rhs, jac : numba dispatchers ``(x, c, V, out)``
        F(x; V) and dF/dx.
    c : ndarray
        Coefficient vector passed to both.
    n : int
        State dimension.
    phase_index : int
        Phase condition ``x0[phase_index] = phase_value``: for the vehicle the lateral
        rate of the leading wheelset, so every cycle starts at a turning point of y_w11.
    phase_value : float
    phase_sign_index : int
        The start is the maximum, not the minimum: ``x0[phase_sign_index] > reference``.
    amp_index : int
        State whose largest deviation from the reference over a cycle is ``y_max``.
    contact_index : int array
        States whose largest ``|deviation|`` is compared with ``contact_gap`` (flange
        contact of any wheelset); empty for none.
    contact_gap : float
    x_scale : ndarray (n,)
        Unit of each state in the scaled unknowns (positions ~1 mm, rates ~1 mm x omega).
    T_scale, V_scale : float
        Units of the period (s) and the parameter (m/s) in the scaled unknowns.
    dt_max : float
        Largest RK4 step (physical time): a period of length T uses ``ceil(T / dt_max)`` steps.
    dV : float
        Step of the central difference dF/dV (same unit as V).
    reference : callable V -> ndarray (n,)
        The equilibrium at V (amplitudes are measured from it).
    rowptr, col : int arrays
        CSR pattern of the Jacobian.
    kern : module
        The compiled kernels bound to rhs/jac (:func:`railhunt.orbits.integrator.kernels`).
    events : (int array, float array, int array)
        Levels ``x[idx] = level`` where the right-hand side has a kink (state index,
        level, index of the state's rate or -1, active side +1/-1/0); RK4 steps are
        split there (:func:`railhunt.orbits.integrator._integrate`).
    contact_substeps : int
        Sub-steps per RK4 step while an event level is on its active side (flange contact).
    """

    rhs: object
    jac: object
    c: np.ndarray
    n: int
    phase_index: int
    phase_sign_index: int
    amp_index: int
    x_scale: np.ndarray
    T_scale: float
    V_scale: float
    dt_max: float
    dV: float
    reference: Callable[[float], np.ndarray]
    rowptr: np.ndarray
    col: np.ndarray
    phase_value: float = 0.0
    contact_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    contact_gap: float = np.inf
    contact_names: tuple = ()
    events: tuple = NO_EVENTS
    contact_substeps: int = 1
    label: str = ""
    kern: object = None

    def __post_init__(self):
        if self.kern is None:
            self.kern = kernels(self.rhs, self.jac)

    def steps(self, T: float) -> int:
        """Number of RK4 steps for a period T."""
        if not (np.isfinite(T) and T > 0):
            raise ValueError(f"{self.label}: period T = {T!r} s is not positive")
        return int(np.ceil(T / self.dt_max))

    # scaled unknowns u = (x0 / x_scale, T / T_scale, V / V_scale)
    def pack(self, x0, T, V) -> np.ndarray:
        return np.concatenate([np.asarray(x0, dtype=float) / self.x_scale, [T / self.T_scale, V / self.V_scale]])

    def unpack(self, u):
        return u[: self.n] * self.x_scale, float(u[self.n] * self.T_scale), float(u[self.n + 1] * self.V_scale)


def vehicle_system(model, p, settings: dict, omega: float, label: str = "") -> OrbitSystem:
    """The vehicle's periodic-orbit problem (Eq. 9 with the generated F and dF/dx).

    Parameters
    ----------
    model : CompiledModel
    p : ndarray
        Parameter vector (params.MODEL_PARAMS order).
    settings : dict
        The config's ``orbits`` section (``dt_max_s``, ``scales``).
    omega : float
        Hunting frequency at the Hopf point (rad/s): the unit of the rates is 1 mm x omega.
    """
    from .. import linear

    c = model.coefficients(p)
    sc = settings["scales"]
    pos = float(sc["position_m"])
    q_scale = np.full(dofs.N_DOF, pos)
    x_scale = np.concatenate([q_scale, q_scale * omega])
    V_scale = float(sc["speed_kmh"]) / 3.6
    cache: dict[float, np.ndarray] = {}
    x_last = [None]

    def reference(V: float) -> np.ndarray:
        key = round(float(V), 9)
        if key not in cache:
            cache[key] = linear.equilibrium(model, p, float(V), c, x0=x_last[0])
            x_last[0] = cache[key]
        return cache[key]

    V0 = 300.0 / 3.6
    x_eq = reference(V0)
    lat = dofs.lateral_mask()
    samp = np.where(lat, 3.0 * float(p[P_INDEX["delta"]]), 1e-4)
    samp[dofs.N_DOF:] *= omega
    rowptr, col = sparsity_pattern(model.jac, c, V0, x_eq, samp)
    contact = np.array([dofs.q_index(f"y_{w}") for w in dofs.WHEELSETS], dtype=np.int64)
    gap = float(p[P_INDEX["delta"]])
    width = float(p[P_INDEX["flange_width"]])
    # the flange dead band (A.15) of each wheelset: kinks at y = y_eq +- delta (y_eq = 0 on tangent track);
    # smoothed (flange_width > 0), the ends of the blend at +-(delta -+ width), where the force's third
    # derivative jumps
    edges = (gap,) if width == 0.0 else (gap - width, gap + width)
    ev_idx = np.repeat(contact, 2 * len(edges))
    ev_lvl = np.array([x_eq[i] + s * e for i in contact for e in edges for s in (1.0, -1.0)])
    ev_rate = ev_idx + dofs.N_DOF
    ev_act = np.tile([1.0, -1.0], contact.size * len(edges))  # on the flange: above +delta, below -delta
    return OrbitSystem(
        rhs=model.rhs, jac=model.jac, c=c, n=dofs.N_STATES,
        phase_index=dofs.DY_W11, phase_sign_index=dofs.Y_W11, amp_index=dofs.Y_W11,
        x_scale=x_scale, T_scale=float(sc["period_s"]), V_scale=V_scale,
        dt_max=float(settings["dt_max_s"]), dV=1e-4 * V_scale, reference=reference,
        rowptr=rowptr, col=col, contact_index=contact, contact_gap=gap, contact_names=dofs.WHEELSETS,
        events=(ev_idx, ev_lvl, ev_rate.astype(np.int64), ev_act),
        contact_substeps=int(settings.get("contact_substeps", 1)),
        label=label,
    )
