"""Fig. 7 (thin wrapper): steady modal amplitudes and phase difference over speed, Case I."""
from railhunt.tables import read_branches as read_csv
from railhunt.figures import save
from railhunt.figures.bifurcation import steady_figure
from railhunt.io import read_json

sm = snakemake  # noqa: F821
panels = [(read_csv(sm.input[f"{c}_csv"]), read_json(sm.input[f"{c}_json"]), f"Case I, {c} creep") for c in
          ("linear", "heuristic")]
save(steady_figure(panels), sm.output.pdf)
