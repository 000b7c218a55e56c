"""Stage `compare`: exact cycles against the approximations and the ramp (thin wrapper)."""
from railhunt import compare
from railhunt.figures import save
from railhunt.figures.compare import exact_vs_approximations
from railhunt.io import read_json, write_json
from railhunt.orbits.table import read_csv as read_orbits
from railhunt.stagelog import stage_log
from railhunt.tables import read_branches, write_csv

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
with stage_log(sm.log[0], "compare", case=case, creep=creep):
    orb = read_orbits(sm.input.orbits)
    orb.pop("meta", None)
    orb_rows = [dict(zip(orb, vals)) for vals in zip(*orb.values())]
    br = {k: read_branches(f) for k, f in zip(sm.params.orders, sm.input.branches)}
    errs = compare.approximation_errors(orb_rows, br, min_y_m=1e-4)
    write_csv(sm.output.csv, errs, compare.COLUMNS)
    write_json(sm.output.json, {"case": case, "creep": creep, "summary": compare.summary(errs)})
    ramp = read_json(sm.input.ramp)
    fig = exact_vs_approximations(orb_rows, br, ramp.get("trace"), errs, title=f"Case {case}, {creep} creep",
                                  v_range=sm.params.v_range)
    save(fig, sm.output.pdf)
