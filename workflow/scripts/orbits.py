"""Stage `orbits`: periodic-orbit continuation of the full model for one case and creep law (thin wrapper)."""
import numpy as np

from railhunt import stagerun
from railhunt.io import write_json, write_npz
from railhunt.orbits.run import COLUMNS, run_orbits
from railhunt.orbits.table import write_csv
from railhunt.stagelog import Watch

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
settings = dict(sm.params.settings)
with stagerun.start(sm, "orbits", settings=settings) as st:
    modes = dict(np.load(sm.input.modes))
    with Watch(st.log, sm.params.budget_s, stage="orbits") as watch:
        res = run_orbits(st.model(), st.p, modes, settings, st.log, label=f"Case {case}/{creep}", watch=watch)
    if res["summary"]["status"] != "found":
        st.log.warning("v_nl %s: %s", res["summary"]["status"], res["summary"]["reason"])
    write_csv(sm.output.csv, res["rows"], COLUMNS, param_hash=st.hash)
    write_npz(sm.output.npz, **res["arrays"], param_hash=st.hash)
    write_json(sm.output.json, {"case": case, "creep": creep, **res["summary"]}, param_hash=st.hash)
    st.clock.write(sm.output.cpu)
