"""Stage `simulate`: the named runs of the full nonlinear model of one case and creep law -> .npz, .rrd, .json
per run (thin wrapper)."""
from railhunt import stagerun
from railhunt.io import read_json
from railhunt.simulate import CycleSettings
from railhunt.simulate.runs import outcome_reason, simulate_run, write_outputs
from railhunt.simulate.section import needs_linear

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
settings_cfg, runs = dict(sm.params.settings), dict(sm.params.runs)
with stagerun.start(sm, "simulate", runs=list(runs), settings=settings_cfg) as st:
    log = st.log
    v_cr = read_json(sm.input.linear[0])["v_cr_kmh"] if len(sm.input.linear) else None
    settings = CycleSettings.from_config(settings_cfg)
    model, p = st.model(), st.p
    # the outputs are expanded over the runs in config order
    for name, npz, rrd, summary in zip(runs, sm.output.npz, sm.output.rrd, sm.output.summary, strict=True):
        spec = dict(runs[name])
        log.info("run %s: %s", name, spec)
        res, info = simulate_run(model, p, spec, settings, v_cr_kmh=v_cr if needs_linear(spec) else None,
                                 start_above_kmh=settings_cfg["start_above_kmh"],
                                 step_down_kmh=settings_cfg["step_down_kmh"],
                                 label=f"case {case}, {creep} creep, run {name}")
        for step in info["path"]:
            log.info("on the way down: %.2f km/h %s, y_w11 max %.5g m", step["v_kmh"], step["status"],
                     step["y_w11_max_m"])
        if info.get("cycle_lost_at_kmh") is not None:
            log.warning("the large cycle was lost at %.2f km/h on the way down", info["cycle_lost_at_kmh"])
        log.info("%.2f km/h: %s after %.1f s, period %.5f s, y_w11 max %.5g m, changes amp %.2g period %.2g",
                 res.v_kmh, res.status, res.t_end, res.period_s, res.y_w11_max_m, res.amp_change_rel or float("nan"),
                 res.period_change_rel or float("nan"))
        write_outputs(res, info, npz=npz, rrd=rrd, summary=summary,
                      meta={"case": case, "creep": creep, "name": name, "spec": spec, "settings": settings_cfg},
                      param_hash=st.hash, rrd_every=settings_cfg["rrd_every"],
                      reason=outcome_reason(res, info, settings))
