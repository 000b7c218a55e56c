"""Stage `orbits`: periodic-orbit continuation of the full model for one case and creep law (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import params
from railhunt.io import write_json, write_npz
from railhunt.model import compiled
from railhunt.orbits.run import COLUMNS, run_orbits
from railhunt.orbits.table import write_csv
from railhunt.stagelog import StageClock, Watch, stage_log

sm = snakemake  # noqa: F821
clock = StageClock()
case, creep = sm.wildcards.case, sm.wildcards.creep
p = params.vector(sm.params.parameters)
settings = dict(sm.params.settings)
ph = params.param_hash(p, creep, settings)
with stage_log(sm.log[0], "orbits", case=case, creep=creep, param_hash=ph, settings=settings) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    modes = dict(np.load(sm.input.modes))
    with Watch(log, sm.params.budget_s, stage="orbits") as watch:
        res = run_orbits(model, p, modes, settings, log, label=f"Case {case}/{creep}", watch=watch)
    if res["summary"]["status"] != "found":
        log.warning("v_nl %s: %s", res["summary"]["status"], res["summary"]["reason"])
    write_csv(sm.output.csv, res["rows"], COLUMNS, param_hash=ph)
    write_npz(sm.output.npz, **res["arrays"], param_hash=ph)
    write_json(sm.output.json, {"case": case, "creep": creep, **res["summary"]}, param_hash=ph)
    clock.write(sm.output.cpu)
