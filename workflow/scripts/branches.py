"""Stage `branches`: steady states of the k-th approximation followed in speed (thin wrapper)."""
import numpy as np

from railhunt import branches, stagerun
from railhunt.io import read_json, write_json
from railhunt.multiscale import stage
from railhunt.params import P_INDEX
from railhunt.stagelog import Watch
from railhunt.tables import write_branches

sm = snakemake  # noqa: F821
case, creep, order = sm.wildcards.case, sm.wildcards.creep, int(sm.wildcards.order)
ex = dict(sm.params.expansion)
bs = branches.BranchSettings.from_config(dict(sm.params.settings), ex)
with stagerun.start(sm, "branches", settings=bs.__dict__, expansion=ex) as st:
    p = st.p
    systems, modes = stage.systems_from_table(st.model(), p, dict(np.load(sm.input.modes)), ex)
    v_cr = float(read_json(sm.input.linear)["v_cr_kmh"])
    with Watch(st.log, sm.params.budget_s, stage="branches") as watch:
        rows, summary = branches.run(systems, modes, order, bs, float(p[P_INDEX["delta"]]), v_cr, st.log,
                                     watch=watch)
    if summary["status"] != "found":
        st.log.warning("v_nl %s: %s", summary["status"], summary["reason"])
    st.log.info("%d branches, %d rows, v_nl = %s km/h, coexisting below v_cr: %s", summary["n_branches"], len(rows),
                summary["v_nl_kmh"], summary["coexisting_below_v_cr"])
    write_branches(sm.output.csv, rows, param_hash=st.hash)
    write_json(sm.output.json, {"case": case, "creep": creep, **summary,
                                "settings": bs.__dict__, "expansion_settings": ex}, param_hash=st.hash)
    st.clock.write(sm.output.cpu)
