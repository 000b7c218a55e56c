"""Cross-check of one case and creep law: branch tables and crosscheck.json from the width jobs (thin wrapper)."""
from railhunt import stagerun
from railhunt.crosscheck import compare
from railhunt.io import read_json, write_json
from railhunt.orbits.table import write_csv

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
with stagerun.start(sm, "crosscheck_case") as st:
    jobs = [read_json(f) for f in sm.input.jobs]
    settings = dict(sm.params.settings)
    write_csv(sm.output.auto_csv, compare.auto_table(jobs), compare.AUTO_COLUMNS, param_hash=st.hash)
    write_csv(sm.output.railhunt_csv, compare.railhunt_table(jobs), compare.RAILHUNT_COLUMNS, param_hash=st.hash)
    cc = compare.summarize(case, creep, read_json(sm.input.linear), read_json(sm.input.orbits), jobs, settings)
    for c in cc["checks"]:
        st.log.info("%s: %s (tolerance %s) %s", c["item"], c["value"], c["tolerance"], "ok" if c["pass"] else "OUTSIDE")
    write_json(sm.output.json, cc, param_hash=st.hash)
