"""results/<run>/crosscheck.md and crosscheck.tex from the crosscheck.json files (thin wrapper)."""
from pathlib import Path

from railhunt.crosscheck import report
from railhunt.io import atomic_write_text
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
run_dir = Path(sm.output.md).parent
with stage_log(sm.log[0], "crosscheck_summary", run=run_dir.name):
    res = report.collect(run_dir, [tuple(c) for c in sm.params.combos])
    failed = [f"Case {c}, {k}: {ch['item']} = {ch['value']!r} (tolerance {ch['tolerance']})"
              for (c, k), cc in res.items() for ch in cc["checks"] if not ch["pass"]]
    if sm.params.strict and failed:
        # CI: the numbers part; nothing is written, the message lists every check outside its tolerance
        raise SystemExit("crosscheck: outside tolerance: " + "; ".join(failed))
    atomic_write_text(sm.output.md, report.summary_markdown(res, run_dir.name))
    atomic_write_text(sm.output.tex, report.tex_table(res))
