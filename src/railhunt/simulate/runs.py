"""Named simulation runs from the config: speed, initial state, outputs (.npz, .rrd, .json).

A run spec (``config["simulate"]["runs"][name]``)::

    speed_kmh: 420.0            # or "hopf": the linear critical speed of the case and creep law
    offset_kmh: 0.0             # added to the speed (useful with "hopf")
    initial: {kind: perturb, y_w11: 0.001}   # equilibrium plus offsets by state name (SI)
    initial: {kind: cycle}                   # on the large cycle, reached from above (start_on_cycle);
                                             # if it is lost on the way, the run says where (cycle_lost_at_kmh)
    initial: {kind: file, path: x.npz, key: x0}   # a 62-state vector from a file (railhunt.initial_state)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import dofs
from ..initial_state import read_state_file
from ..io import write_json, write_npz
from .limitcycle import CycleResult, CycleSettings, perturbed_state, run_to_cycle, start_on_cycle


def resolve_speed(spec: dict, v_cr_kmh: float | None) -> float:
    """The run's speed (km/h): ``speed_kmh`` (a number or ``"hopf"``) plus ``offset_kmh``."""
    v = spec["speed_kmh"]
    if v == "hopf":
        if v_cr_kmh is None:
            raise ValueError("run speed 'hopf' needs the linear critical speed (the linear stage's v_cr_kmh)")
        v = v_cr_kmh
    return float(v) + float(spec.get("offset_kmh", 0.0))


def simulate_run(model, p, spec: dict, settings: CycleSettings, *, v_cr_kmh: float | None = None,
                 start_above_kmh: float = 50.0, step_down_kmh: float = 10.0, label: str = "",
                 base_dir: Path | str = ".") -> tuple[CycleResult, dict]:
    """Run one named simulation; returns the result at the run's speed and a JSON-able description of how it started."""
    c = model.coefficients(p)
    v = resolve_speed(spec, v_cr_kmh)
    init = dict(spec.get("initial", {"kind": "perturb", "y_w11": 1e-3}))
    kind = init.pop("kind")
    info = {"v_kmh": v, "initial": {"kind": kind, **init}, "v_cr_kmh": v_cr_kmh, "path": []}
    if kind == "perturb":
        x0 = perturbed_state(model, p, v, init, c)
        res = run_to_cycle(model, p, v, x0, settings, c=c, label=label)
    elif kind == "file":
        x0 = read_state_file(Path(base_dir) / init["path"], init.get("key", "x0"))
        res = run_to_cycle(model, p, v, x0, settings, c=c, label=label)
    elif kind == "cycle":
        if v_cr_kmh is None:
            raise ValueError("initial kind 'cycle' needs the linear critical speed")
        v_start = max(v, v_cr_kmh + start_above_kmh)
        res, path = start_on_cycle(model, p, v, v_start, step_down_kmh, settings, c=c, label=label,
                                   perturb_m=float(init.get("perturb_m", 0.01)), raise_on_loss=False)
        info["path"] = [r.summary() for r in path]
        # where the large cycle was lost on the way down (None: it survived to the run's speed)
        lost = [r.v_kmh for r in path + [res] if r.lost(1e-3)]  # start_on_cycle's min_amp_m
        info["cycle_lost_at_kmh"] = lost[0] if lost else None
    else:
        raise ValueError(f"initial state kind {kind!r}: expected perturb, cycle or file")
    return res, info


def outcome_reason(res: CycleResult, info: dict, settings: CycleSettings) -> str:
    """What a run's ``status`` means for this run, in words (the run's JSON carries it as ``reason``)."""
    lost = info.get("cycle_lost_at_kmh")
    how = f"; the large cycle was lost at {lost:.2f} km/h on the way down" if lost is not None else ""
    if res.status == "cycle":
        return (f"converged to a limit cycle after {res.t_end:.1f} s (amplitude and period changed by less than "
                f"{settings.tol_amp_rel:g} and {settings.tol_period_rel:g} over {settings.n_confirm} cycles){how}")
    if res.status == "equilibrium":
        return (f"settled to the equilibrium after {res.t_end:.1f} s: no cycle at this speed, so period and "
                f"frequency are undefined{how}")
    return (f"neither converged nor settled within simulate.cycle.t_max_s = {settings.t_max_s:g} s (last relative "
            f"changes: amplitude {res.amp_change_rel:.2g}, period {res.period_change_rel:.2g}){how}")


def last_cycle(res: CycleResult) -> tuple[np.ndarray, np.ndarray]:
    """(t, index mask) of the last complete cycle of y_w11 in the tail (the whole tail if none)."""
    from .cycles import upward_crossings

    t, y, dy = res.tail_t, res.tail_x[:, dofs.Y_W11], res.tail_x[:, dofs.DY_W11]
    tc = upward_crossings(t, y, dy, res.y_ref)
    if tc.size >= 2:
        return t, (t >= tc[-2]) & (t <= tc[-1])
    return t, np.ones(t.shape, dtype=bool)


def outcome(res: CycleResult) -> str:
    """One line on what a run ended in, for its recording."""
    if res.status == "cycle":
        return (f"limit cycle found at {res.v_kmh:.2f} km/h: period {res.period_s:.4f} s, y_w11 amplitude "
                f"{res.y_w11_max_m * 1e3:.3f} mm")
    if res.status in ("equilibrium", "collapsed"):
        return f"no limit cycle: the motion decays to rest at {res.v_kmh:.2f} km/h (status {res.status})"
    return (f"no limit cycle confirmed: the motion had not converged after {res.t_end:.1f} s at {res.v_kmh:.2f} km/h "
            f"(y_w11 amplitude {res.y_w11_max_m * 1e3:.3f} mm)")


def write_outputs(res: CycleResult, info: dict, *, npz, rrd, summary, meta: dict, param_hash: str,
                  rrd_every: int = 1, reason: str = "") -> None:
    """Write the .npz (arrays), the .rrd (rerun recording) and the .json summary of one run."""
    from .. import rrlog

    tr = res.traj
    arrays = {
        "t": tr.t, "v_ms": tr.v, "rec": tr.rec, "rec_names": np.array(tr.names),
        "tail_t": res.tail_t, "tail_x": res.tail_x, "x_final": res.x_final,
        "cycle_t_start": res.cycles.t_start, "cycle_period_s": res.cycles.period,
        "cycle_amp_m": res.cycles.amplitude, "y_ref_m": res.y_ref, "v_kmh": res.v_kmh,
        "state_names": np.array(dofs.STATE_NAMES), "param_hash": param_hash,
    }
    if res.spectrum is not None:
        arrays.update(spec_f_hz=res.spectrum.f_hz, spec_db=res.spectrum.db)
    write_npz(npz, compressed=True, **arrays)
    bodies = [b for b in rrlog.PHASE_BODIES if f"y_{b}" in tr.names and f"d_y_{b}" in tr.names]
    phase = {b: (tr[f"y_{b}"], tr[f"d_y_{b}"]) for b in bodies}
    cycle = None
    if res.status == "cycle":
        _, sel = last_cycle(res)
        cycle = {b: (res.tail_x[sel, dofs.STATE_NAMES.index(f"y_{b}")],
                     res.tail_x[sel, dofs.STATE_NAMES.index(f"d_y_{b}")]) for b in bodies}
    series = {b: tr[f"y_{b}"] for b in ("w11", "w12", "w21", "w22", "t1", "t2", "c") if f"y_{b}" in tr.names}
    rrlog.write_simulation_rrd(
        rrd, tr.t, phase, series, cycle=cycle, every=rrd_every,
        recording_name=f"{meta.get('case', '')}/{meta.get('creep', '')}/{meta.get('name', '')}",
        properties={k: meta[k] for k in ("case", "creep", "name") if k in meta} | {"v_kmh": res.v_kmh,
                                                                                    "status": res.status},
        outcome=outcome(res),
    )
    write_json(summary, {**meta, **res.summary(), "reason": reason, "start": info}, param_hash=param_hash)
