"""Stage `model`: the generated and compiled code for one creep law and model variant (thin wrapper).

The code comes from the machine's model cache when it holds the model hash (compiled.install), so the
derivation runs once per hash, not once per run directory.
"""
import time
from pathlib import Path

from railhunt.model import compiled
from railhunt.model.codegen import model_hash
from railhunt.model.options import ModelOptions
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
creep = sm.wildcards.creep
options = ModelOptions.from_config(sm.params.options)
with stage_log(sm.log[0], "model", creep=creep, model_options=options.key(),
               model_hash=model_hash(creep, options)) as log:
    out = Path(sm.output.code).parent
    compiled.install(creep, out, options, say=log.info)
    t0 = time.perf_counter()
    compiled.load(creep, out).warm_up()  # compiles here only if the copied numba cache did not match
    log.info("installed %s (%d lines); loaded and called in %.1f s", sm.output.code,
             len(Path(sm.output.code).read_text().splitlines()), time.perf_counter() - t0)
