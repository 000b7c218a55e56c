"""Fig. 10 (thin wrapper): Case II bifurcation diagrams, both creep laws."""
from railhunt.tables import read_branches as read_csv
from railhunt.figures import save
from railhunt.figures.bifurcation import bifurcation_figure
from railhunt.io import read_json

sm = snakemake  # noqa: F821
panels = []
for c in ("linear", "heuristic"):
    s = read_json(sm.input[f"{c}_json"])
    panels.append((read_csv(sm.input[f"{c}_csv"]), s, f"Case II, {c} creep, order {s['order']}"))
save(bifurcation_figure(panels, zoom=True), sm.output.pdf)
