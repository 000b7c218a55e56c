"""Figs. 8 and 9 (thin wrapper): Case I bifurcation diagrams, linear and heuristic creep."""
from railhunt.tables import read_branches as read_csv
from railhunt.figures import save
from railhunt.figures.bifurcation import bifurcation_figure
from railhunt.io import read_json

sm = snakemake  # noqa: F821
for c, out in (("linear", sm.output.pdf8), ("heuristic", sm.output.pdf9)):
    s = read_json(sm.input[f"{c}_json"])
    fig = bifurcation_figure([(read_csv(sm.input[f"{c}_csv"]), s, f"Case I, {c} creep, order {s['order']}")])
    save(fig, out)
