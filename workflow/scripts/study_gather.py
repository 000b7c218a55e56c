"""Gather the parameter study into study.csv and the map figure (thin wrapper)."""
import re

from railhunt import study
from railhunt.figures import save
from railhunt.figures.study import study_map
from railhunt.io import read_json
from railhunt.tables import write_csv

sm = snakemake  # noqa: F821
st = sm.params.study
points = {}
for f in sm.input.points:
    i, j = map(int, re.search(r"point_(\d+)_(\d+)\.json$", f).groups())
    points[(i, j)] = read_json(f)
rows = study.gather(st, points)
write_csv(sm.output.table, rows, list(rows[0]))
variant = "" if sm.params.variant == "default" else f", model variant {sm.params.variant}"
fig = study_map(rows, st["x"]["key"], st["y"]["key"], title=f"Case {st['case']}, {st['creep']} creep{variant}")
save(fig, sm.output.pdf)
