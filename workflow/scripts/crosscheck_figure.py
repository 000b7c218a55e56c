"""Figure of the cross-check of one case (thin wrapper)."""
from railhunt.figures import save
from railhunt.figures.crosscheck import crosscheck_figure
from railhunt.io import read_json
from railhunt.orbits.table import read_csv

sm = snakemake  # noqa: F821
entries = [(k, read_json(j), read_csv(a), read_csv(r))
           for k, j, a, r in zip(sm.params.creeps, sm.input.json, sm.input.auto_csv, sm.input.railhunt_csv)]
save(crosscheck_figure(sm.wildcards.case, entries), sm.output.pdf)
