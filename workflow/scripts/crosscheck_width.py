"""Cross-check job: railhunt and AUTO-07p on one case, creep law and flange smoothing width (thin wrapper)."""
import tempfile
from pathlib import Path

import numpy as np

from railhunt import params
from railhunt.crosscheck.stage import run_width
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
case, creep, width = sm.wildcards.case, sm.wildcards.creep, float(sm.params.width)
p = params.vector(sm.params.parameters)
settings, orbits = dict(sm.params.settings), dict(sm.params.orbits)
ph = params.param_hash(p, creep, width, settings, orbits)
out, auto_log = Path(sm.output.json).resolve(), Path(sm.log.auto).resolve()
auto_log.unlink(missing_ok=True)
with stage_log(sm.log.stage, "crosscheck", case=case, creep=creep, width_m=width, param_hash=ph, settings=settings,
               orbits=orbits) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    modes = dict(np.load(sm.input.modes))
    with tempfile.TemporaryDirectory(prefix=f"auto-{case}-{creep}-") as work:
        res = run_width(model, p, modes, orbits, settings, width, work, auto_log, log)
    write_json(out, {"case": case, "creep": creep, **res}, param_hash=ph)
