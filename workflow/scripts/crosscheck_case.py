"""Cross-check of one case and creep law: branch tables and crosscheck.json from the width jobs (thin wrapper)."""
from railhunt.crosscheck import compare
from railhunt.io import read_json, write_json
from railhunt.orbits.table import write_csv
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
with stage_log(sm.log[0], "crosscheck_case", case=case, creep=creep) as log:
    jobs = [read_json(f) for f in sm.input.jobs]
    settings = dict(sm.params.settings)
    write_csv(sm.output.auto_csv, compare.auto_table(jobs), compare.AUTO_COLUMNS, param_hash=jobs[0]["param_hash"])
    write_csv(sm.output.railhunt_csv, compare.railhunt_table(jobs), compare.RAILHUNT_COLUMNS,
              param_hash=jobs[0]["param_hash"])
    cc = compare.summarize(case, creep, read_json(sm.input.linear), read_json(sm.input.orbits), jobs, settings)
    for c in cc["checks"]:
        log.info("%s: %s (tolerance %s) %s", c["item"], c["value"], c["tolerance"], "ok" if c["pass"] else "OUTSIDE")
    write_json(sm.output.json, cc)
