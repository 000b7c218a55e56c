"""Tables of results: the project's CSV dialect, and the columns of the branch tables.

A CSV starts with ``#`` comment lines carrying the package version and the parameter hash
(``pandas.read_csv(path, comment="#")`` reads it too); booleans are ``true``/``false``, floats are written with
``repr`` (round-trip exact), an empty cell is a value not computed, and a non-finite float is refused, so
nothing unflagged reaches a table. This module imports numpy only: figure and gather jobs read tables
without loading the numerical stages.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import __version__
from .io import atomic_write_text


def write_csv(path, rows: list[dict], columns, param_hash: str | None = None,
              meta: Mapping[str, str] | None = None) -> None:
    """Write ``rows`` (dicts) with the given ``columns`` atomically; ``meta``: further ``# key: value`` lines.

    ``None`` is written as an empty cell; a non-finite float is refused (nothing unflagged reaches a table).
    """
    buf = io.StringIO()
    buf.write(f"# railhunt_version: {__version__}\n")
    if param_hash is not None:
        buf.write(f"# param_hash: {param_hash}\n")
    for k, v in (meta or {}).items():
        if "\n" in f"{k}{v}" or ":" in k:
            raise ValueError(f"{path}: meta {k!r}: a key without ':' and one-line values only")
        buf.write(f"# {k}: {v}\n")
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


@dataclass
class Table:
    """A table read back: ``rows`` (dicts), ``columns`` (the header, also of a table without rows), ``meta``
    (the ``# key: value`` lines)."""

    rows: list[dict]
    columns: list[str]
    meta: dict


def read_csv(path, types: Mapping[str, Callable] | None = None) -> Table:
    """A table of this dialect; cells are strings, but a column of ``types`` is converted by its function (on
    non-empty cells; an empty cell becomes None)."""
    meta, lines = {}, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            meta[k.strip()] = v.strip()
        elif line.strip():
            lines.append(line)
    reader = csv.DictReader(lines)
    rows = list(reader)
    for r in rows:
        for k, f in (types or {}).items():
            if k in r:
                r[k] = f(r[k]) if r[k] != "" else None
    return Table(rows, list(reader.fieldnames or []), meta)


def boolean(cell: str) -> bool:
    """A ``true``/``false`` cell."""
    if cell not in ("true", "false"):
        raise ValueError(f"not a boolean cell: {cell!r}")
    return cell == "true"


# --------------------------------------------------------------------------- branch tables
#: branches_order<k>.csv: one row per point of the steady states of the k-th approximation (railhunt.branches)
BRANCH_COLUMNS = ("v_kmh", "a1", "a2", "theta", "y_max_m", "stable", "branch", "point_type",
                  "label", "piece", "chart", "f_hz", "lead_re", "rate1", "rate2", "rate3", "recon1", "recon2")
_BRANCH_STRINGS = ("point_type", "label")
_BRANCH_INTS = ("branch", "chart", "piece")


def write_branches(path, rows: list[dict], param_hash: str | None = None) -> None:
    """A branch table; a value a row does not have, or a NaN (not computed), is an empty cell."""
    def cell(r, k):
        v = r.get(k)
        return None if isinstance(v, (float, np.floating)) and math.isnan(v) else v

    write_csv(path, [{k: cell(r, k) for k in BRANCH_COLUMNS} for r in rows], BRANCH_COLUMNS, param_hash)


def read_branches(path) -> list[dict]:
    """A branch table back: numbers as floats (an empty cell as NaN), ``stable`` as bool, the numbering as ints."""
    rows = read_csv(path).rows
    for r in rows:
        for k, v in r.items():
            if k in _BRANCH_STRINGS:
                continue
            if k == "stable":
                r[k] = boolean(v)
            elif k in _BRANCH_INTS:
                r[k] = int(v)
            else:
                r[k] = float(v) if v != "" else math.nan
    return rows
