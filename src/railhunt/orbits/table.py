"""orbits.csv: one row per cycle (v_kmh, period_s, y_max_m, stable, max_abs_multiplier, point_type, branch).

The file starts with ``#`` comment lines carrying the package version and the
parameter hash (``pandas.read_csv(path, comment="#")`` reads it too).
"""

from __future__ import annotations

import numpy as np

from ..tables import boolean
from ..tables import read_csv as read_rows
from ..tables import write_csv  # noqa: F401  (orbits.csv is written in the project's one CSV dialect)

FLOAT_COLUMNS = ("v_kmh", "period_s", "y_max_m", "max_abs_multiplier")


def read_csv(path) -> dict:
    """orbits.csv as a dict of numpy arrays (floats, ``stable`` as bool, strings) plus ``meta``."""
    table = read_rows(path)
    out: dict = {"meta": table.meta}
    for h in table.columns:
        vals = [r[h] for r in table.rows]
        if h in FLOAT_COLUMNS:
            out[h] = np.array([float(v) for v in vals])
        elif h == "stable":
            out[h] = np.array([boolean(v) for v in vals])
        else:
            out[h] = np.array(vals)
    return out
