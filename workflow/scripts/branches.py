"""Stage `branches`: steady states of the k-th approximation followed in speed (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import branches, params
from railhunt.io import read_json, write_json
from railhunt.model import compiled
from railhunt.multiscale import stage
from railhunt.params import P_INDEX
from railhunt.stagelog import StageClock, Watch, stage_log
from railhunt.tables import write_branches

sm = snakemake  # noqa: F821
clock = StageClock()
case, creep, order = sm.wildcards.case, sm.wildcards.creep, int(sm.wildcards.order)
p = params.vector(sm.params.parameters)
ex = dict(sm.params.expansion)
st = branches.BranchSettings.from_config(dict(sm.params.settings), ex)
ph = params.param_hash(p, creep, order)
with stage_log(sm.log[0], "branches", case=case, creep=creep, order=order, param_hash=ph,
               settings=st.__dict__, expansion=ex) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    table = dict(np.load(sm.input.modes))
    systems, modes = stage.systems_from_table(model, p, table, ex)
    v_cr = float(read_json(sm.input.linear)["v_cr_kmh"])
    with Watch(log, sm.params.budget_s, stage="branches") as watch:
        rows, summary = branches.run(systems, modes, order, st, float(p[P_INDEX["delta"]]), v_cr, log, watch=watch)
    if summary["status"] != "found":
        log.warning("v_nl %s: %s", summary["status"], summary["reason"])
    log.info("%d branches, %d rows, v_nl = %s km/h, coexisting below v_cr: %s", summary["n_branches"], len(rows),
             summary["v_nl_kmh"], summary["coexisting_below_v_cr"])
    write_branches(sm.output.csv, rows, param_hash=ph)
    write_json(sm.output.json, {"case": case, "creep": creep, **summary,
                                "settings": st.__dict__, "expansion_settings": ex}, param_hash=ph)
    clock.write(sm.output.cpu)
