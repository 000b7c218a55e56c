"""Figure of the cycle branches of one case and creep law (thin wrapper)."""
from railhunt.figures import new_figure, save
from railhunt.figures.orbits import orbit_branches
from railhunt.io import read_json
from railhunt.orbits.table import read_csv

sm = snakemake  # noqa: F821
t = read_csv(sm.input.csv)
s = read_json(sm.input.json)
fig, (ax, bx) = new_figure(1, 2, figsize=(10.0, 4.0), layout="constrained")
title = f"Case {sm.wildcards.case}, {sm.wildcards.creep} creep"
orbit_branches(t, title=title, v_nl_kmh=s["v_nl_kmh"], v_cr_kmh=s["v_cr_kmh"], ax=ax)
orbit_branches(t, quantity="period_s", v_nl_kmh=s["v_nl_kmh"], v_cr_kmh=s["v_cr_kmh"], ax=bx)
bx.get_legend().remove()
save(fig, sm.output.pdf)
