"""Stage `linear`: equilibrium, root locus, hunting speed, principal eigenpairs (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import linear, params
from railhunt.io import write_json, write_npz
from railhunt.model import compiled
from railhunt.stagelog import StageClock, stage_log

sm = snakemake  # noqa: F821
clock = StageClock()
case, creep = sm.wildcards.case, sm.wildcards.creep
p = params.vector(sm.params.parameters)
ph = params.param_hash(p, creep)
settings = dict(sm.params.settings)
grid = np.asarray(sm.params.grid_kmh, dtype=float)
with stage_log(sm.log[0], "linear", case=case, creep=creep, param_hash=ph, settings=settings,
               grid_kmh=[grid[0], grid[-1], grid.size]) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    result = linear.run_linear(model, p, grid, settings)
    log.info("v_cr = %.3f km/h, f_hopf = %.4f Hz, kappa = %s", result["summary"]["v_cr_kmh"],
             result["summary"]["f_hopf_hz"], result["summary"]["kappa"])
    write_npz(sm.output.rootlocus, **result["rootlocus"], param_hash=ph)
    write_npz(sm.output.modes, **result["modes"], param_hash=ph)
    write_json(sm.output.summary, {"case": case, "creep": creep, **result["summary"]}, param_hash=ph)
    clock.write(sm.output.cpu)
