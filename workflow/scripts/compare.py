"""Issue 7 comparison (thin wrapper): exact cycles against the approximations and the ramp."""
import csv
import io

from railhunt import compare
from railhunt.figures import save
from railhunt.figures.compare import exact_vs_approximations
from railhunt.io import atomic_write_text, read_json, write_json
from railhunt.orbits.table import read_csv as read_orbits
from railhunt.stagelog import stage_log
from railhunt.tables import read_branches

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
with stage_log(sm.log[0], "compare", case=case, creep=creep):
    orb = read_orbits(sm.input.orbits)
    orb.pop("meta", None)
    orb_rows = [dict(zip(orb, vals)) for vals in zip(*orb.values())]
    br = {k: read_branches(f) for k, f in zip(sm.params.orders, sm.input.branches)}
    errs = compare.approximation_errors(orb_rows, br, min_y_m=1e-4)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(compare.COLUMNS), lineterminator="\n")
    w.writeheader()
    w.writerows(errs)
    atomic_write_text(sm.output.csv, buf.getvalue())
    write_json(sm.output.json, {"case": case, "creep": creep, "summary": compare.summary(errs)})
    ramp = read_json(sm.input.ramp)
    fig = exact_vs_approximations(orb_rows, br, ramp.get("trace"), errs, title=f"Case {case}, {creep} creep",
                                  v_range=sm.params.v_range)
    save(fig, sm.output.pdf)
