"""orbits.csv: one row per cycle (v_kmh, period_s, y_max_m, stable, max_abs_multiplier, point_type, branch).

The file starts with ``#`` comment lines carrying the package version and the
parameter hash (``pandas.read_csv(path, comment="#")`` reads it too).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..tables import write_csv  # noqa: F401  (orbits.csv is written in the project's one CSV dialect)

FLOAT_COLUMNS = ("v_kmh", "period_s", "y_max_m", "max_abs_multiplier")


def read_csv(path) -> dict:
    """orbits.csv as a dict of numpy arrays (floats, ``stable`` as bool, strings) plus ``meta``."""
    text = Path(path).read_text()
    meta = {}
    lines = []
    for line in text.splitlines():
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            meta[k.strip()] = v.strip()
        elif line.strip():
            lines.append(line)
    rd = list(csv.reader(lines))
    header, body = rd[0], rd[1:]
    cols = {h: [row[i] for row in body] for i, h in enumerate(header)}
    out: dict = {"meta": meta}
    for h, vals in cols.items():
        if h in FLOAT_COLUMNS:
            out[h] = np.array([float(v) for v in vals])
        elif h == "stable":
            out[h] = np.array([v == "true" for v in vals])
        else:
            out[h] = np.array(vals)
    return out
