"""Stage `ramp`: nonlinear critical speed by speed ramps and bisection -> ramp.json (thin wrapper)."""
from railhunt import stagerun
from railhunt.io import read_json, write_json
from railhunt.simulate import CycleSettings
from railhunt.simulate.ramp import RampSettings, run_ramp
from railhunt.stagelog import Watch

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
settings_cfg, ramp_cfg = dict(sm.params.settings), dict(sm.params.ramp)
with stagerun.start(sm, "ramp", settings=settings_cfg, ramp=ramp_cfg) as st:
    log = st.log
    v_cr = read_json(sm.input.linear)["v_cr_kmh"]
    with Watch(log, sm.params.budget_s, stage="ramp") as watch:
        out = run_ramp(st.model(), st.p, v_cr, CycleSettings.from_config(settings_cfg),
                       RampSettings.from_config(ramp_cfg), label=f"case {case}, {creep} creep", log=log.info,
                       watch=watch, clock=st.clock)
    if out["status"] == "found":
        log.info("v_nl = %.3f km/h at %g km/h/s (%.3f at half rate, difference %.3f); bisection %.3f km/h",
                 out["v_nl_kmh"], out["rate_kmh_per_s"], out["v_nl_half_rate_kmh"], out["rate_halving_diff_kmh"],
                 out["v_nl_bisect_kmh"])
    else:
        log.warning("v_nl %s: %s", out["status"], out["reason"])
    write_json(sm.output[0], {"case": case, "creep": creep, **out.to_json(), "settings": settings_cfg,
                              "ramp": ramp_cfg}, param_hash=st.hash)
    st.clock.write(sm.output.cpu)
