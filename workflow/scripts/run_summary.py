"""Stage `run_summary`: the numbers of one run that the comparison with the paper needs (thin wrapper)."""
from railhunt import runsummary
from railhunt.io import write_json
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
with stage_log(sm.log[0], "run_summary", run=sm.wildcards.run):
    files = {k: v for k, v in sm.input.items() if k != "code"}
    write_json(sm.output[0],
               {"run": sm.wildcards.run, **runsummary.summarise(files, sm.params.cases, sm.params.creeps)})
