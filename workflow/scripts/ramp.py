"""Stage `ramp`: nonlinear critical speed by speed ramps and bisection -> ramp.json (thin wrapper)."""
from pathlib import Path

from railhunt import params
from railhunt.io import read_json, write_json
from railhunt.model import compiled
from railhunt.simulate import CycleSettings
from railhunt.simulate.ramp import RampSettings, run_ramp
from railhunt.stagelog import StageClock, Watch, stage_log

sm = snakemake  # noqa: F821
clock = StageClock()
case, creep = sm.wildcards.case, sm.wildcards.creep
p = params.vector(sm.params.parameters)
settings_cfg, ramp_cfg = dict(sm.params.settings), dict(sm.params.ramp)
ph = params.param_hash(p, creep, settings_cfg, ramp_cfg)
with stage_log(sm.log[0], "ramp", case=case, creep=creep, param_hash=ph, settings=settings_cfg, ramp=ramp_cfg) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    v_cr = read_json(sm.input.linear)["v_cr_kmh"]
    with Watch(log, sm.params.budget_s, stage="ramp") as watch:
        out = run_ramp(model, p, v_cr, CycleSettings.from_config(settings_cfg), RampSettings.from_config(ramp_cfg),
                       label=f"case {case}, {creep} creep", log=log.info, watch=watch, clock=clock)
    if out["status"] == "found":
        log.info("v_nl = %.3f km/h at %g km/h/s (%.3f at half rate, difference %.3f); bisection %.3f km/h",
                 out["v_nl_kmh"], out["rate_kmh_per_s"], out["v_nl_half_rate_kmh"], out["rate_halving_diff_kmh"],
                 out["v_nl_bisect_kmh"])
    else:
        log.warning("v_nl %s: %s", out["status"], out["reason"])
    write_json(sm.output[0], {"case": case, "creep": creep, **out.to_json(), "settings": settings_cfg,
                              "ramp": ramp_cfg}, param_hash=ph)
    clock.write(sm.output.cpu)
