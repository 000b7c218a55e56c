"""Compare every number of two result directories: are two runs (before and after a change) the same?

    python -m railhunt.rundiff RESULTS_A RESULTS_B [--rtol 0] [--atol 0] [--ignore KEY ...] [--missing-equal]

Walks both trees, pairs the JSON and CSV files by relative path and compares them value by value: numbers within
``atol + rtol |a|`` (a CSV cell is read as a number when it is one; a JSON string is text, e.g. a hash that reads
as a float), everything else exactly; identical values are always equal. Prints one line per file that differs
(the largest difference and where), the files only one side has, and a summary; exits 1 if anything differs.
``param_hash`` and ``railhunt_version`` are compared too unless ``--ignore``d (a refactor that changes what a
hash covers is then visible as such). ``--missing-equal``: NaN, an empty CSV cell and JSON null are the same
missing value (for a change of how a table writes a value that was not computed, which is then not reported as
a difference).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path


def _load(path: Path):
    if path.suffix == ".json":
        return json.loads(path.read_text())
    with open(path, newline="") as fh:
        return [row for row in csv.reader(fh) if not (row and row[0].startswith("#"))]


def _num(x):
    if isinstance(x, bool):
        return None
    if isinstance(x, (int, float)):
        return float(x)
    if isinstance(x, str):
        try:
            return float(x)
        except ValueError:
            return None
    return None


def _missing(x) -> bool:
    """NaN, an empty cell, null: no value."""
    if x is None or x == "":
        return True
    v = _num(x)
    return v is not None and math.isnan(v)


def diff(a, b, rtol: float, atol: float, ignore: set[str], where: str = "",
         missing_equal: bool = False, strings_are_numbers: bool = True) -> list[tuple[float, str, str]]:
    """(size, location, description) of every difference between two parsed documents.

    ``strings_are_numbers``: a string that reads as a number is compared as one (the cells of a CSV file); False
    for JSON, whose strings are text (a hash such as "6e54103473015571" reads as an infinite float).
    """
    out: list[tuple[float, str, str]] = []
    if missing_equal and _missing(a) and _missing(b):
        return out
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in ignore:
                continue
            if k not in a or k not in b:
                out.append((math.inf, f"{where}/{k}", "only in " + ("B" if k not in a else "A")))
            else:
                out += diff(a[k], b[k], rtol, atol, ignore, f"{where}/{k}", missing_equal, strings_are_numbers)
        return out
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append((math.inf, where, f"length {len(a)} != {len(b)}"))
        for i, (x, y) in enumerate(zip(a, b)):
            out += diff(x, y, rtol, atol, ignore, f"{where}[{i}]", missing_equal, strings_are_numbers)
        return out
    as_number = strings_are_numbers or not (isinstance(a, str) or isinstance(b, str))
    x, y = (_num(a), _num(b)) if as_number else (None, None)
    if x is not None and y is not None:
        if (math.isnan(x) and math.isnan(y)) or x == y:  # x == y: equal infinities too (their difference is NaN)
            return out
        d = abs(x - y)
        if not d <= atol + rtol * abs(x):
            out.append((d / max(abs(x), 1e-300), where, f"{a!r} != {b!r}"))
        return out
    if a != b:
        out.append((math.inf, where, f"{a!r} != {b!r}"))
    return out


def compare(root_a: Path, root_b: Path, rtol: float = 0.0, atol: float = 0.0, ignore=(),
            missing_equal: bool = False) -> int:
    ignore = set(ignore)
    files_a = {p.relative_to(root_a) for p in root_a.rglob("*") if p.suffix in (".json", ".csv")}
    files_b = {p.relative_to(root_b) for p in root_b.rglob("*") if p.suffix in (".json", ".csv")}
    bad = 0
    for rel in sorted(files_a ^ files_b):
        print(f"only in {'A' if rel in files_a else 'B'}: {rel}")
        bad += 1
    for rel in sorted(files_a & files_b):
        d = diff(_load(root_a / rel), _load(root_b / rel), rtol, atol, ignore, missing_equal=missing_equal,
                 strings_are_numbers=rel.suffix == ".csv")
        if d:
            size, where, what = max(d, key=lambda t: t[0])
            print(f"{rel}: {len(d)} differences; largest (relative {size:.3g}) at {where}: {what}")
            bad += 1
    n = len(files_a & files_b)
    print(f"{n} files compared, {bad} differ or are unpaired (rtol {rtol:g}, atol {atol:g})")
    return 1 if bad else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])  # no docstring under -OO
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--rtol", type=float, default=0.0)
    ap.add_argument("--atol", type=float, default=0.0)
    ap.add_argument("--ignore", nargs="*", default=[], help="keys not compared (e.g. param_hash)")
    ap.add_argument("--missing-equal", action="store_true", help="NaN, empty cell and null are the same")
    args = ap.parse_args(argv)
    return compare(args.a, args.b, args.rtol, args.atol, args.ignore, args.missing_equal)


if __name__ == "__main__":
    sys.exit(main())
