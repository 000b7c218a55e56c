"""Stage `identify_chunk`: the multi-start fit from one share of the start points (thin wrapper)."""
from railhunt import stagerun
from railhunt.identify import stage
from railhunt.io import write_json

sm = snakemake  # noqa: F821
cfg = sm.params.cfg
chunk = int(sm.wildcards.chunk)
with stagerun.start(sm, "identify_chunk", identify=cfg["identify"]) as st:
    records = stage.fit_chunk({"linear": st.model("linear")}, cfg, chunk, st.log)
    st.log.info("%d of %d starts converged", sum(r["converged"] for r in records), len(records))
    write_json(sm.output[0], {"chunk": chunk, "records": records}, param_hash=st.hash)
