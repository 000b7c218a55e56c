"""Run the full model at constant speed until it settles: a converged limit cycle, or equilibrium.

:func:`run_to_cycle` integrates in chunks (:func:`railhunt.simulate.integrate.rk4`)
and after each chunk looks at the cycles of ``y_w11`` (:mod:`.cycles`):

* **cycle**: the relative changes of amplitude and period between successive
  cycles stayed below ``tol_amp_rel`` and ``tol_period_rel`` for ``n_confirm``
  cycles in a row. The run then continues for ``n_out_cycles`` more cycles,
  recording every state: period, frequency, amplitudes of every wheelset, flange
  contact share and the spectrum are taken from that tail.
* **equilibrium** (or **collapsed**, with a larger ``settle_amp``): the largest
  lateral wheelset displacement from equilibrium over the last ``window_s``
  stayed below ``settle_amp`` and did not grow.
* **not_converged**: neither within ``t_max_s``; the last changes are reported.

A diverging run raises :class:`~railhunt.simulate.integrate.SimulationError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .. import dofs, linear
from ..params import P_INDEX, kmh_to_ms
from ..settings import from_section
from . import cycles as cy
from .section import STAGE_KEYS
from .integrate import RECORD_INDEX, RECORD_NAMES, Trajectory, rk4, y_limit_m
from .spectrum import Spectrum, spectrum_db

#: wheelsets and bogies whose lateral displacement is reported
LATERAL_BODIES = dofs.WHEELSETS + dofs.BOGIES + ("c",)
_ALL = np.arange(dofs.N_STATES, dtype=np.int64)




@dataclass(frozen=True)
class CycleSettings:
    """Integration and convergence settings (config section ``simulate``; units in the names).

    ``dt`` RK4 step (s); ``save_every`` record stride (steps); ``y_limit_delta``
    physical limit of ``|y_w|`` in flange clearances; ``tol_amp_rel`` and
    ``tol_period_rel`` convergence tolerances per cycle (1); ``n_confirm`` cycles
    that must meet them in a row; ``eq_amp_m`` equilibrium threshold (m);
    ``t_max_s`` time budget of one run (s); ``chunk_s`` analysis interval (s);
    ``hyst_frac`` crossing hysteresis (fraction of the local amplitude);
    ``window_s`` window of the local amplitude and of the equilibrium test (s);
    ``n_out_cycles`` cycles recorded in full after convergence (and spectrum window).
    """

    dt: float = 1.0e-3
    save_every: int = 2
    y_limit_delta: float = 3.0
    tol_amp_rel: float = 1.0e-4
    tol_period_rel: float = 1.0e-4
    n_confirm: int = 3
    eq_amp_m: float = 1.0e-6
    t_max_s: float = 300.0
    chunk_s: float = 10.0
    hyst_frac: float = 0.1
    window_s: float = 2.0
    n_out_cycles: int = 16

    @classmethod
    def from_config(cls, section: dict) -> CycleSettings:
        """CycleSettings from the integration part of the config's ``simulate`` section (:func:`integration_section`:
        keys ``dt_s``, ``save_every``, ``y_limit_delta`` and the ``cycle`` subsection)."""
        top = from_section(cls, {k: v for k, v in section.items() if k != "cycle"}, "simulate",
                           rename={"dt_s": "dt"}, skip=STAGE_KEYS)
        cycle = from_section(cls, section.get("cycle", {}), "simulate.cycle")
        return replace(cycle, dt=top.dt, save_every=top.save_every, y_limit_delta=top.y_limit_delta)

    @property
    def record_dt(self) -> float:
        return self.dt * self.save_every


@dataclass
class CycleResult:
    """Outcome of a constant-speed run (:func:`run_to_cycle`).

    ``status`` is ``"cycle"``, ``"equilibrium"``/``"collapsed"`` or ``"not_converged"``.
    ``amp_m`` maps each body of :data:`LATERAL_BODIES` to its largest ``|y - y_eq|``
    over the tail (for ``"cycle"``: the converged cycles). ``amp_change_rel`` and
    ``period_change_rel`` are the largest successive-cycle changes over the last
    ``n_confirm`` cycles before the tail (the reported convergence), and
    ``tail_amp_change_rel``/``tail_period_change_rel`` the same over the tail.
    """

    status: str
    v_kmh: float
    t_end: float
    y_ref: float
    period_s: float
    freq_hz: float
    amp_m: dict
    amp_change_rel: float
    period_change_rel: float
    tail_amp_change_rel: float
    tail_period_change_rel: float
    growth_rate_per_s: float
    n_cycles: int
    flange_share: dict
    traj: Trajectory = field(repr=False)
    cycles: cy.Cycles = field(repr=False)
    tail_t: np.ndarray = field(repr=False)
    tail_x: np.ndarray = field(repr=False)
    spectrum: Spectrum | None = field(repr=False, default=None)

    @property
    def x_final(self) -> np.ndarray:
        return self.tail_x[-1]

    @property
    def y_w11_max_m(self) -> float:
        """The paper's "maximum lateral displacement": max |y_w11 - y_eq| over the converged cycles (m)."""
        return self.amp_m["w11"]

    def lost(self, min_amp_m: float) -> bool:
        """The motion settled, or its y_w11 amplitude is below ``min_amp_m``: no (large) cycle here."""
        return self.status == "equilibrium" or self.amp_m["w11"] < min_amp_m

    def summary(self) -> dict:
        """JSON-able summary (units in the keys; undefined values, e.g. the period of a settled run, are None)."""
        return {
            "status": self.status,
            "v_kmh": self.v_kmh,
            "t_end_s": self.t_end,
            "period_s": _nan_json(self.period_s),
            "freq_hz": _nan_json(self.freq_hz),
            "y_w11_max_m": self.y_w11_max_m,
            "amp_m": self.amp_m,
            "amp_change_rel": self.amp_change_rel,
            "period_change_rel": self.period_change_rel,
            "tail_amp_change_rel": self.tail_amp_change_rel,
            "tail_period_change_rel": self.tail_period_change_rel,
            "growth_rate_per_s": self.growth_rate_per_s,
            "n_cycles": self.n_cycles,
            "flange_share": self.flange_share,
            "f_peak_hz": self.spectrum.f_peak_hz if self.spectrum is not None else None,
            "y_ref_m": self.y_ref,
        }


def _concat(parts: list[Trajectory]) -> Trajectory:
    t = np.concatenate([parts[0].t] + [p.t[1:] for p in parts[1:]])
    v = np.concatenate([parts[0].v] + [p.v[1:] for p in parts[1:]])
    rec = np.concatenate([parts[0].rec] + [p.rec[1:] for p in parts[1:]])
    return Trajectory(t=t, v=v, rec=rec, names=parts[0].names, x_final=parts[-1].x_final)


def _nan_json(x: float) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def run_to_cycle(model, p, v_kmh: float, x0, settings: CycleSettings = CycleSettings(), *, c=None, x_eq=None,
                 settle_amp: float | None = None, settle_status: str = "equilibrium", label: str = "",
                 t_max_s: float | None = None) -> CycleResult:
    """Integrate at constant speed ``v_kmh`` from ``x0`` until a limit cycle converges or the motion settles.

    Parameters
    ----------
    model, p :
        Compiled model and parameter vector.
    x0 : ndarray (62)
        Initial state.
    settle_amp : float, optional
        Threshold (m) below which the motion counts as settled (default
        ``settings.eq_amp_m``); :func:`~railhunt.simulate.ramp.hold` passes the
        collapse threshold and ``settle_status="collapsed"``.
    """
    c = model.coefficients(p) if c is None else c
    V = float(kmh_to_ms(v_kmh))
    if x_eq is None:
        x_eq = linear.equilibrium(model, p, V, c)
    s = settings
    settle_amp = s.eq_amp_m if settle_amp is None else settle_amp
    t_max_s = s.t_max_s if t_max_s is None else t_max_s
    y_ref = float(x_eq[dofs.Y_W11])
    y_refs = np.array([x_eq[dofs.STATE_NAMES.index(n)] for n in RECORD_NAMES])
    ylim = y_limit_m(p, s.y_limit_delta)
    n_chunk = max(s.save_every, int(round(s.chunk_s / s.dt / s.save_every)) * s.save_every)
    win = max(3, int(round(s.window_s / s.record_dt)))
    wy = [RECORD_NAMES.index(f"y_{w}") for w in dofs.WHEELSETS]
    parts: list[Trajectory] = []
    x, t = np.asarray(x0, dtype=float), 0.0
    status = "not_converged"
    da = dT = np.inf
    cyc = cy.Cycles(np.empty(0), np.empty(0), np.empty(0))
    while True:
        tr = rk4(model, c, x, V, s.dt, n_chunk, save_every=s.save_every, t0=t, y_limit=ylim, label=label)
        parts.append(tr)
        x, t = tr.x_final, tr.t[-1]
        traj = _concat(parts)
        cyc = cy.find_cycles(traj.t, traj["y_w11"], traj["d_y_w11"], y_ref, s.hyst_frac, win)
        da, dT = cyc.rel_changes(s.n_confirm)
        # settled: the wheelsets' largest excursion over the last window is small and not growing
        lat = np.abs(traj.rec[-win:, wy] - y_refs[wy]).max(axis=1)
        half = lat.size // 2
        if lat.max() < settle_amp and lat[half:].max() <= lat[:half].max():
            status = settle_status
            break
        if cyc.n >= s.n_confirm + 1 and da < s.tol_amp_rel and dT < s.tol_period_rel \
                and cyc.amplitude[-1] >= settle_amp:
            status = "cycle"
            break
        if t >= t_max_s - 1e-9:
            break
    # the tail: every state over n_out_cycles cycles (or window_s when there is no cycle)
    T_est = float(np.median(cyc.period[-s.n_confirm:])) if cyc.n else s.window_s / s.n_out_cycles
    n_tail = int(np.ceil(s.n_out_cycles * T_est / s.record_dt)) * s.save_every
    tail = rk4(model, c, x, V, s.dt, n_tail, save_every=s.save_every, t0=t, y_limit=ylim, label=label, record=_ALL)
    traj = _concat(parts + [Trajectory(tail.t, tail.v, tail.rec[:, RECORD_INDEX], RECORD_NAMES, tail.x_final)])
    yi, dyi = dofs.Y_W11, dofs.DY_W11
    tcyc = cy.find_cycles(tail.t, tail.rec[:, yi], tail.rec[:, dyi], y_ref, s.hyst_frac, win)
    amp, share = {}, {}
    delta = float(p[P_INDEX["delta"]])
    for b in LATERAL_BODIES:
        i = dofs.q_index(f"y_{b}")
        yb = tail.rec[:, i]
        amp[b] = float(np.max(np.abs(yb - x_eq[i])))
        if b in dofs.WHEELSETS:
            share[b] = float(np.mean(np.abs(yb) > delta))
    amp["w11"] = max(amp["w11"], float(np.nanmax(tcyc.amplitude))) if tcyc.n else amp["w11"]
    if tcyc.n:
        period = float(np.mean(tcyc.period))
        tda, tdT = tcyc.rel_changes(tcyc.n - 1)
    else:
        period, tda, tdT = np.nan, np.nan, np.nan
    spec = None
    if status != settle_status and tail.t.size >= 8:
        spec = spectrum_db(tail.t, tail.rec[:, yi])
    all_cyc = cy.find_cycles(traj.t, traj["y_w11"], traj["d_y_w11"], y_ref, s.hyst_frac, win)
    return CycleResult(
        status=status, v_kmh=float(v_kmh), t_end=float(tail.t[-1]), y_ref=y_ref,
        period_s=period, freq_hz=1.0 / period if np.isfinite(period) else np.nan,
        amp_m=amp, amp_change_rel=_nan_json(da), period_change_rel=_nan_json(dT),
        tail_amp_change_rel=_nan_json(tda), tail_period_change_rel=_nan_json(tdT),
        growth_rate_per_s=_nan_json(all_cyc.growth_rate(min(s.n_confirm, max(all_cyc.n - 1, 0))))
        if all_cyc.n > 1 else None,
        n_cycles=all_cyc.n, flange_share=share, traj=traj, cycles=all_cyc, tail_t=tail.t, tail_x=tail.rec,
        spectrum=spec,
    )


def perturbed_state(model, p, v_kmh: float, offsets: dict, c=None) -> np.ndarray:
    """Equilibrium at ``v_kmh`` plus offsets by state name, e.g. ``{"y_w11": 0.01}`` (SI units)."""
    x = linear.equilibrium(model, p, float(kmh_to_ms(v_kmh)), c).copy()
    for name, d in offsets.items():
        try:
            i = dofs.STATE_NAMES.index(name)
        except ValueError:
            raise KeyError(f"initial state offset {name!r}: not a state name (e.g. y_w11, d_y_w11)") from None
        x[i] += float(d)
    return x


class CycleLost(RuntimeError):
    """The large cycle collapsed while stepping the speed down to the target."""


def start_on_cycle(model, p, v_target_kmh: float, v_start_kmh: float, step_kmh: float, settings: CycleSettings,
                   x0=None, *, c=None, label: str = "", perturb_m: float = 0.01,
                   min_amp_m: float = 1e-3, raise_on_loss: bool = True) -> tuple[CycleResult, list]:
    """Reach the large hunting cycle at ``v_target_kmh`` from above.

    Runs at ``v_start_kmh`` (above the linear critical speed, where the equilibrium
    is unstable) from ``x0`` or the equilibrium with ``y_w11 += perturb_m``; then
    lowers the speed in steps of at most ``step_kmh``, each run starting from the
    previous final state, so the motion stays on the cycle (DESIGN.md: with linear
    creep a small start below v_cr decays even where a stable cycle exists).
    Each intermediate run goes to convergence (or ``t_max_s``). Returns the result at
    the target (its ``status`` says whether it converged) and the intermediate ones.

    Raises
    ------
    CycleLost
        On the way the motion settled, or its ``y_w11`` amplitude fell below ``min_amp_m``
        (with ``raise_on_loss=False`` the stepping continues instead, and the result at
        the target says where the motion ended up).
    """
    c = model.coefficients(p) if c is None else c
    if x0 is None:
        x0 = perturbed_state(model, p, v_start_kmh, {"y_w11": perturb_m}, c)
    if v_target_kmh < v_start_kmh:
        n = int(np.ceil((v_start_kmh - v_target_kmh) / step_kmh - 1e-9))
        speeds = [v_start_kmh] + list(np.linspace(v_start_kmh, v_target_kmh, n + 1)[1:])
    else:
        speeds = [v_target_kmh]
    path = []
    x = x0
    for v in speeds:
        r = run_to_cycle(model, p, float(v), x, settings, c=c, label=label)
        path.append(r)
        if raise_on_loss and r.lost(min_amp_m):
            raise CycleLost(f"{label + ': ' if label else ''}the cycle was lost at {v:.2f} km/h "
                            f"(status {r.status}, amplitude y_w11 {r.amp_m['w11']:.3g} m) while stepping "
                            f"down from {v_start_kmh:.2f} km/h to {v_target_kmh:.2f} km/h")
        x = r.x_final
    return path[-1], path[:-1]
