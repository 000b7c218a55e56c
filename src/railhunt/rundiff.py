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

    python -m railhunt.rundiff RESULTS_A RESULTS_B --outcomes [--kmh 1e-6] [--pct 1e-6]

compares only what a stage found, the facts a reader of the report sees: the critical and nonlinear critical
speeds, the Hopf frequency, each stage's status, the number of branches, the labels A-D, the Hopf points'
criticality, the coexisting steady states and the identified vehicles (``OUTCOMES``); Table 1's rows (which
cycles the integration and each approximation find, and the approximations' errors), the identification's
predictions and frozen vehicles, and the sensitivity tables' speeds (:func:`outcome_facts`). Speeds (km/h) and
frequencies (Hz) are compared within ``--kmh``, Table 1's errors (%) within ``--pct``, the rest exactly.
One line per fact that changed. This is the comparison for a change that moves the last bits (another CPU,
another order of floating-point operations): those move every number, and the question is which results they move.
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


def _pair_files(root_a: Path, root_b: Path, keep) -> tuple[list[Path], int]:
    """The relative paths of the files ``keep(path)`` selects that both trees have (sorted), and how many only one
    has (each printed as ``only in A/B: path``)."""
    files_a = {p.relative_to(root_a) for p in root_a.rglob("*") if keep(p)}
    files_b = {p.relative_to(root_b) for p in root_b.rglob("*") if keep(p)}
    for rel in sorted(files_a ^ files_b):
        print(f"only in {'A' if rel in files_a else 'B'}: {rel}")
    return sorted(files_a & files_b), len(files_a ^ files_b)


def compare(root_a: Path, root_b: Path, rtol: float = 0.0, atol: float = 0.0, ignore=(),
            missing_equal: bool = False) -> int:
    ignore = set(ignore)
    both, bad = _pair_files(root_a, root_b, lambda p: p.suffix in (".json", ".csv"))
    for rel in both:
        d = diff(_load(root_a / rel), _load(root_b / rel), rtol, atol, ignore, missing_equal=missing_equal,
                 strings_are_numbers=rel.suffix == ".csv")
        if d:
            size, where, what = max(d, key=lambda t: t[0])
            print(f"{rel}: {len(d)} differences; largest (relative {size:.3g}) at {where}: {what}")
            bad += 1
    print(f"{len(both)} files compared, {bad} differ or are unpaired (rtol {rtol:g}, atol {atol:g})")
    return 1 if bad else 0


# the facts of a stage's JSON result that the report states: top-level keys, speeds in km/h and frequencies in Hz
# compared within the tolerance, the rest exactly; ``labels`` compares each label's speed, ``hopf_points`` each
# Hopf point's criticality, ``coexisting_below_v_cr`` its counts
OUTCOMES = ("status", "v_cr_kmh", "f_hopf_hz", "v_nl_kmh", "v_nl_bisect_kmh", "n_branches", "labels", "hopf_points",
            "coexisting_below_v_cr", "n_distinct_verified")

#: Table 1's columns that are outcomes: whether the integration ends on a cycle, which approximation has none there
#: (its note), and each approximation's error against the integration
TABLE1_FACTS = ("sim_status", "note_first", "note_second", "err_first_pct", "err_second_pct")


def _cell(x):
    """A Table 1 value as the same fact from the CSV file and from a JSON copy: numbers as floats, no value
    (:func:`_missing`) as None."""
    if _missing(x):
        return None
    v = _num(x)
    return x if v is None else v


def _table1_facts(rows: list[dict]) -> dict:
    """Per row of Table 1 (keyed by its speed and cycle), the :data:`TABLE1_FACTS`; and the number of rows."""
    out: dict = {"table1 rows": len(rows)}
    for r in rows:
        cycle = _cell(r.get("cycle"))
        key = f"table1 {r.get('speed')} cycle {int(cycle) if isinstance(cycle, float) else cycle}"
        out.update({f"{key} {k}": _cell(r.get(k)) for k in TABLE1_FACTS})
    return out


def _csv_rows(doc: list) -> list[dict]:
    """The rows of a parsed CSV table (header first) as dicts."""
    return [dict(zip(doc[0], row)) for row in doc[1:]] if doc else []


def outcome_facts(doc, name: str = "") -> dict:
    """{fact: value} of one parsed result (``name``: its file name; absent keys are not facts).

    The stages' JSON results give their :data:`OUTCOMES`. Besides those: Table 1 (``table1.csv`` and a run
    summary's copy ``table1``), the identification's ``predictions`` (count, median and range of each predicted
    speed) and ``frozen`` vehicles (whether each reproduces the targets), and the sensitivity tables (the speeds of
    every ``rows`` entry of a v_nl sensitivity and its ``baseline``; the linear study's ``base`` and ``swapped``).
    """
    if name == "table1.csv" and isinstance(doc, list):
        return _table1_facts(_csv_rows(doc))
    if not isinstance(doc, dict):
        return {}
    out = {}
    for key in OUTCOMES:
        if key not in doc:
            continue
        v = doc[key]
        if key == "labels" and isinstance(v, dict):
            out.update({f"label {lab}": (d or {}).get("v_kmh") for lab, d in v.items()})
        elif key == "hopf_points" and isinstance(v, list):
            out.update({f"hopf {h.get('kind')} {i}": h.get("criticality") for i, h in enumerate(v)})
        elif key == "coexisting_below_v_cr" and isinstance(v, dict):
            out.update({f"coexisting {k}": v.get(k) for k in ("total", "stable")})
        else:
            out[key] = v
    if isinstance(doc.get("table1"), list):
        out.update(_table1_facts(doc["table1"]))
    for target, p in (doc.get("predictions") or {}).items():
        out[f"prediction {target} n"] = p.get("n")
        out.update({f"prediction {target} {k}_kmh": p.get(k) for k in ("median", "min", "max")})
    for run, f in (doc.get("frozen") or {}).items():
        out[f"frozen {run} reproduces_targets"] = f.get("reproduces_targets")
    if isinstance(doc.get("baseline"), dict):  # a v_nl sensitivity
        out.update({f"baseline {k}": v for k, v in doc["baseline"].items()})
    for r in doc.get("rows") or []:
        if isinstance(r, dict) and "parameter" in r:
            out.update({f"{r['parameter']} {k}": r.get(k) for k in ("status", "v_cr_kmh", "v_nl_kmh")})
    if isinstance(doc.get("base"), dict):  # the linear sensitivity study
        out.update({f"base {case} v_cr_kmh": v for case, v in doc["base"].items()})
    for r in doc.get("swapped") or []:
        out.update({f"swap {r.get('case')} {r.get('key')} {k}": r.get(k) for k in ("v_cr_kmh", "error")})
    return out


def _changed(name: str, a, b, kmh: float, pct: float = 1e-6) -> bool:
    x, y = _num(a), _num(b)
    if x is not None and y is not None:
        if name.endswith(("_kmh", "_hz")) or name.startswith("label"):
            return not (x == y or abs(x - y) <= kmh)
        if name.endswith("_pct"):
            return not (x == y or abs(x - y) <= pct)
    return a != b


def compare_outcomes(root_a: Path, root_b: Path, kmh: float = 1e-6, pct: float = 1e-6) -> int:
    """Print every outcome fact (:func:`outcome_facts`) that differs between the results of two trees; 1 if any."""
    both, changed = _pair_files(root_a, root_b, lambda p: p.suffix == ".json" or p.name == "table1.csv")
    n_facts = 0
    for rel in both:
        fa, fb = outcome_facts(_load(root_a / rel), rel.name), outcome_facts(_load(root_b / rel), rel.name)
        n_facts += len(fa.keys() | fb.keys())
        for name in sorted(fa.keys() | fb.keys()):
            a, b = fa.get(name), fb.get(name)
            if _changed(name, a, b, kmh, pct):
                x, y = _num(a), _num(b)
                by = f" ({y - x:+.3g})" if x is not None and y is not None else ""
                print(f"{rel}: {name} {a!r} -> {b!r}{by}")
                changed += 1
    print(f"{n_facts} outcome facts in {len(both)} files compared, {changed} changed or unpaired "
          f"(speeds within {kmh:g} km/h, errors within {pct:g} %)")
    return 1 if changed else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])  # no docstring under -OO
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--rtol", type=float, default=0.0)
    ap.add_argument("--atol", type=float, default=0.0)
    ap.add_argument("--ignore", nargs="*", default=[], help="keys not compared (e.g. param_hash)")
    ap.add_argument("--missing-equal", action="store_true", help="NaN, empty cell and null are the same")
    ap.add_argument("--outcomes", action="store_true", help="compare only what the stages found (OUTCOMES)")
    ap.add_argument("--kmh", type=float, default=1e-6,
                    help="with --outcomes: speeds (km/h) and frequencies (Hz) equal within this")
    ap.add_argument("--pct", type=float, default=1e-6,
                    help="with --outcomes: Table 1's errors (percentage points) equal within this")
    args = ap.parse_args(argv)
    for root in (args.a, args.b):
        if not root.is_dir():
            ap.error(f"{root}: no such results directory")
    for opt in ("kmh", "pct"):
        value = getattr(args, opt)
        if value < 0 or not math.isfinite(value):
            ap.error(f"--{opt} = {value}: must be a finite number >= 0")
    if args.outcomes:
        return compare_outcomes(args.a, args.b, args.kmh, args.pct)
    return compare(args.a, args.b, args.rtol, args.atol, args.ignore, args.missing_equal)


if __name__ == "__main__":
    sys.exit(main())
