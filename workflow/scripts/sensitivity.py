"""Stage `sensitivity`: which case damping drives the difference in hunting speed, and how much of the heuristic
law's lower hunting speed the creep saturation at rest explains (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import linear, params, sensitivity
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.params import kmh_to_ms
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
cfg = sm.params.cfg  # the sections of the validated workflow config that this stage uses
grid = np.asarray(sm.params.grid_kmh)
with stage_log(sm.log[0], "sensitivity") as log:
    model = compiled.load("linear", Path(sm.input.manifest).parent)
    heur = compiled.load("heuristic", Path(sm.input.heuristic).parent)
    out = sensitivity.one_at_a_time(model, cfg, grid, cfg["linear"])
    for s in out["swapped"]:
        log.info("case %s with %s = %g (case %s): v_cr = %s km/h", s["case"], s["key"], s["value"], s["from_case"],
                 s["v_cr_kmh"])
    sat = {}
    for c in cfg["analysis"]["cases"]:
        p = params.case_vector(cfg, c)
        V = kmh_to_ms(out["base"][c])
        ws = sensitivity.saturation_at_rest(p, linear.equilibrium(heur, p, V), V)
        alpha = float(np.mean([w["alpha"] for w in ws.values()]))
        sat[c] = {"wheelsets": ws, "alpha": alpha,
                  "v_cr_linear_scaled_kmh": sensitivity.creep_equivalent(model, cfg, c, alpha, grid, cfg["linear"])}
        log.info("case %s: alpha at rest %.5f; linear creep with k_creep * alpha: v_cr = %.3f km/h", c, alpha,
                 sat[c]["v_cr_linear_scaled_kmh"])
    write_json(sm.output[0], {"creep": "linear", **out, "saturation_at_rest": sat})
