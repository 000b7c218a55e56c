"""Stage `sensitivity`: which case damping drives the difference in hunting speed (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import sensitivity
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
cfg = sm.params.cfg  # the sections of the validated workflow config that this stage uses
with stage_log(sm.log[0], "sensitivity") as log:
    model = compiled.load("linear", Path(sm.input.manifest).parent)
    out = sensitivity.one_at_a_time(model, cfg, np.asarray(sm.params.grid_kmh), cfg["linear"])
    for s in out["swapped"]:
        log.info("case %s with %s = %g (case %s): v_cr = %s km/h", s["case"], s["key"], s["value"], s["from_case"],
                 s["v_cr_kmh"])
    write_json(sm.output[0], {"creep": "linear", **out})
