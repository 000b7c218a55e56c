"""Stage `expansion`: tracked principal modes and checks of the expansion (thin wrapper)."""
import numpy as np

from railhunt import stagerun
from railhunt.io import read_json, write_json, write_npz
from railhunt.multiscale import stage
from railhunt.stagelog import Watch

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
settings = dict(sm.params.settings)
with stagerun.start(sm, "expansion", settings=settings) as st, \
        Watch(st.log, sm.params.budget_s, stage="expansion") as watch:
    res = stage.run(st.model(), st.p, dict(np.load(sm.input.linear_modes)), read_json(sm.input.linear)["v_cr_kmh"],
                    settings, sm.params.v_range_kmh, bool(sm.params.diagnostics), watch, st.log, st.clock)
    write_npz(sm.output.modes, **res.modes, param_hash=st.hash)
    write_json(sm.output.summary, {"case": case, "creep": creep, **res.to_json()}, param_hash=st.hash)
    st.clock.write(sm.output.cpu)
