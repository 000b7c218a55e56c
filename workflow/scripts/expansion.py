"""Stage `expansion`: tracked principal modes, checks of the expansion, Fig. 3 series (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import params
from railhunt.io import read_json, write_json, write_npz
from railhunt.model import compiled
from railhunt.multiscale import stage
from railhunt.stagelog import StageClock, Watch, stage_log

sm = snakemake  # noqa: F821
clock = StageClock()
case, creep = sm.wildcards.case, sm.wildcards.creep
p = params.vector(sm.params.parameters)
ph = params.param_hash(p, creep)
st = dict(sm.params.settings)
grid = params.speed_grid(st["modes_kmh"])  # covers branches.v_range_kmh (railhunt.config checks it)
lo, hi = sm.params.v_range_kmh
with stage_log(sm.log[0], "expansion", case=case, creep=creep, param_hash=ph, settings=st) as log, \
        Watch(log, sm.params.budget_s, stage="expansion") as watch:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    lin = np.load(sm.input.linear_modes)
    v_cr = float(lin["v_cr_kmh"])
    watch.note("deriving the equations of the expansion (sympy)")
    log.info("derived equations:\n%s", stage.symbolic_report(3))
    watch.note(f"tracking the principal pairs from {v_cr:.2f} km/h over {grid.size} speeds "
               f"({grid[0]:g}-{grid[-1]:g} km/h)")
    with clock.phase("modes"):  # what the branches need; the checks below are not (cost module)
        table = stage.modes_table(model, p, v_cr, lin["phi"], grid, st["track_step_kmh"])
    log.info("tracked principal pairs on %d speeds, smallest MAC between steps %.4f", grid.size, table["mac"].min())
    write_npz(sm.output.modes, **table, param_hash=ph)
    systems, modes = stage.systems_from_table(model, p, table, st)
    mid = 0.5 * (grid[1:] + grid[:-1])
    interp = modes.check(mid[:: max(1, mid.size // 12)])
    log.info("mode interpolation check: %s", interp)
    skipped = []
    if not sm.params.diagnostics:
        # an identified vehicle's run needs only the tracked modes (its branches); the diagnostics and the
        # Fig. 3 series belong to the configured run (for some identified vehicles the series alone takes > 20 min)
        write_npz(sm.output.approx, status=np.array("skipped"), param_hash=ph)
        write_json(sm.output.summary, {
            "case": case, "creep": creep, "v_cr_kmh": v_cr, "n_speeds": int(grid.size), "status": "tracking_only",
            "reason": "identified vehicle's run: the principal modes are tracked for its branches; the convergence "
                      "study, the growth-rate check and the Fig. 3 series are the configured run's only",
            "v_range_kmh": [float(grid[0]), float(grid[-1])], "mac_min": float(table["mac"].min()),
            "interpolation_check": interp, "linear_v_cr_kmh": read_json(sm.input.linear)["v_cr_kmh"]},
            param_hash=ph)
        clock.write(sm.output.cpu)
    else:
        if watch.over():  # the checks are diagnostics: skipped (and said so) once the budget is spent
            conv = growth = None
            skipped += ["convergence", "growth_rate_check"]
        else:
            watch.note(f"convergence study of the expansion at {v_cr:.2f} km/h (phase grids, flange widths, steps)")
            conv = stage.convergence_study(model, p, modes, v_cr, st.get("convergence", {}), st)
            log.info("convergence study done (%d states)", len(conv["states"]))
            growth = [stage.growth_rate_check(systems, v) for v in (v_cr, min(v_cr + 20.0, hi), max(v_cr - 20.0, lo))]
        f3 = st["fig3"]
        watch.note(f"Fig. 3 series: modulation equations of orders 1-3 over {f3['t_end_s']:g} s at {v_cr:.2f} km/h")
        watch.check()  # Fig. 3 needs the series: beyond the budget the stage stops here, naming it
        ser = stage.approximation_series(systems, v_cr, f3["a1_m"], f3["t_end_s"], f3["dt_s"], f3["n_phase"],
                                         dt_slow=f3["dt_slow_s"])
        write_npz(sm.output.approx, **{k: np.asarray(v) for k, v in ser.items()}, param_hash=ph)
        summary = {"case": case, "creep": creep, "v_cr_kmh": v_cr, "n_speeds": int(grid.size),
                   "status": "budget_exhausted" if skipped else "complete",
                   "reason": f"{watch.reason()}: skipped {', '.join(skipped)}" if skipped else "every check done",
                   "v_range_kmh": [float(grid[0]), float(grid[-1])], "mac_min": float(table["mac"].min()),
                   "interpolation_check": interp, "growth_rate_check": growth, "convergence": conv,
                   "fig3": {"v_kmh": v_cr, "a1_m": f3["a1_m"], "max_abs_y_m": {
                       f"order{k}": float(np.abs(ser[f"y_order{k}"]).max()) for k in (1, 2, 3)}},
                   "linear_v_cr_kmh": read_json(sm.input.linear)["v_cr_kmh"]}
        write_json(sm.output.summary, summary, param_hash=ph)
        clock.write(sm.output.cpu)
