"""orbits.csv: one row per cycle (v_kmh, period_s, y_max_m, stable, max_abs_multiplier, point_type, branch).

The file starts with ``#`` comment lines carrying the package version and the
parameter hash (``pandas.read_csv(path, comment="#")`` reads it too).
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from .. import __version__
from ..io import atomic_write_text

FLOAT_COLUMNS = ("v_kmh", "period_s", "y_max_m", "max_abs_multiplier")


def write_csv(path, rows: list[dict], columns, param_hash: str | None = None) -> None:
    """Write ``rows`` atomically; refuses a non-finite number (nothing unflagged reaches a table)."""
    buf = io.StringIO()
    buf.write(f"# railhunt_version: {__version__}\n")
    if param_hash is not None:
        buf.write(f"# param_hash: {param_hash}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for i, r in enumerate(rows):
        out = []
        for c in columns:
            v = r[c]
            if isinstance(v, (bool, np.bool_)):
                out.append("true" if v else "false")
            elif isinstance(v, (float, np.floating)):
                if not math.isfinite(v):
                    raise ValueError(f"orbits table row {i} ({r.get('branch')}, v = {r.get('v_kmh')}): {c} = {v}")
                out.append(repr(float(v)))
            else:
                out.append(str(v))
        w.writerow(out)
    atomic_write_text(path, buf.getvalue())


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
