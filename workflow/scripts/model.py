"""Stage `model`: write and compile the generated code for one creep law (thin wrapper)."""
from pathlib import Path

from railhunt.model import compiled
from railhunt.model.codegen import model_hash
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
creep = sm.wildcards.creep
with stage_log(sm.log[0], "model", creep=creep, model_hash=model_hash(creep)) as log:
    out = Path(sm.output.code).parent
    compiled.generate(creep, out)
    compiled.load(creep, out).warm_up()  # compile now: later stages find the numba cache warm
    log.info("generated %s (%d lines), compiled", sm.output.code, len(Path(sm.output.code).read_text().splitlines()))
