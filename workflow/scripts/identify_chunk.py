"""Stage `identify_chunk`: the multi-start fit from one share of the start points (thin wrapper)."""
from pathlib import Path

from railhunt.identify import stage
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.params import param_hash, vector, resolve
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
cfg = sm.params.cfg
chunk = int(sm.wildcards.chunk)
ph = param_hash(vector(resolve(cfg["parameters"], cfg["cases"]["I"])), cfg["identify"], cfg["cases"], chunk)
with stage_log(sm.log[0], "identify_chunk", chunk=chunk, param_hash=ph, identify=cfg["identify"]) as log:
    models = {"linear": compiled.load("linear", Path(sm.input.manifest).parent)}
    records = stage.fit_chunk(models, cfg, chunk, log)
    log.info("%d of %d starts converged", sum(r["converged"] for r in records), len(records))
    write_json(sm.output[0], {"chunk": chunk, "records": records}, param_hash=ph)
