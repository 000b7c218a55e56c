"""Tables of results: the project's CSV dialect.

A CSV starts with ``#`` comment lines carrying the package version and the parameter hash
(``pandas.read_csv(path, comment="#")`` reads it too); booleans are ``true``/``false``, floats are written with
``repr`` (round-trip exact), and a non-finite float is refused, so nothing unflagged reaches a table.
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np

from . import __version__
from .io import atomic_write_text


def write_csv(path, rows: list[dict], columns, param_hash: str | None = None) -> None:
    """Write ``rows`` (dicts) with the given ``columns`` atomically.

    ``None`` is written as an empty cell; a non-finite float is refused (nothing unflagged reaches a table).
    """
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
            if v is None:
                out.append("")  # not computed, or not found: the stage's JSON says why
            elif isinstance(v, (bool, np.bool_)):
                out.append("true" if v else "false")
            elif isinstance(v, (float, np.floating)):
                if not math.isfinite(v):
                    raise ValueError(f"{path}: row {i}: {c} = {v} is not finite")
                out.append(repr(float(v)))
            else:
                out.append(str(v))
        w.writerow(out)
    atomic_write_text(path, buf.getvalue())
