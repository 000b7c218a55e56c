"""Cross-check job: railhunt and AUTO-07p on one case, creep law and flange smoothing width (thin wrapper)."""
import tempfile
from pathlib import Path

import numpy as np

from railhunt import stagerun
from railhunt.crosscheck.stage import run_width
from railhunt.io import write_json

sm = snakemake  # noqa: F821
case, creep, width = sm.wildcards.case, sm.wildcards.creep, float(sm.params.width)
settings, orbits = dict(sm.params.settings), dict(sm.params.orbits)
out, auto_log = Path(sm.output.json).resolve(), Path(sm.log.auto).resolve()
auto_log.unlink(missing_ok=True)
with stagerun.start(sm, "crosscheck", log_path=sm.log.stage, width_m=width, settings=settings, orbits=orbits) as st:
    log, p, model = st.log, st.p, st.model()
    modes = dict(np.load(sm.input.modes))
    with tempfile.TemporaryDirectory(prefix=f"auto-{case}-{creep}-") as work:
        res = run_width(model, p, modes, orbits, settings, width, work, auto_log, log)
    write_json(out, {"case": case, "creep": creep, **res}, param_hash=st.hash)
