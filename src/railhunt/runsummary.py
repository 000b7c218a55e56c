"""The numbers of one run that the comparison with the paper needs, and which of ours matches each published one.

:func:`summarise` reads a run's stage results (linear, branch analyses of orders 1 and 2, exact orbits, ramp and
bisection, Table 1) into one plain dict; :func:`ours` answers, for a key of :mod:`railhunt.published`, the
like-for-like number of that summary (the paper's nonlinear critical speed is the fold of its *second*
approximation, so ours is too; the exact one sits beside it). The report uses both for the baseline and for every
identified vehicle, so the two columns are computed the same way.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

from . import published, tables
from .io import read_json


def _json(path):
    return None if path is None else read_json(path)


def _get(d, *keys):
    for k in keys:
        if not isinstance(d, Mapping) or d.get(k) is None:
            return None
        d = d[k]
    return d


def case_summary(linear=None, bif1=None, bif2=None, orbits=None, ramp=None, validation=None) -> dict:
    """The compared numbers of one case and creep law from its parsed stage results (any may be missing)."""
    hopf_a = _get(bif2, "labels", "A", "criticality")
    crit = next((h for h in (_get(bif2, "hopf_points") or []) if h.get("kind") == "critical"), {})
    return {
        "v_cr_kmh": _get(linear, "v_cr_kmh"),
        "f_hopf_hz": _get(linear, "f_hopf_hz"),
        "v_nl_order1_kmh": _get(bif1, "v_nl_kmh"),
        "v_nl_order2_kmh": _get(bif2, "v_nl_kmh"),
        "v_nl_order2_kind": _get(bif2, "v_nl_kind"),  # fold, or hopf: the stable cycles begin at a torus bifurcation
        "v_nl_orbits_kmh": _get(orbits, "v_nl_kmh"),
        "v_nl_bisect_kmh": _get(ramp, "v_nl_bisect_kmh"),
        "v_nl_ramp_kmh": _get(ramp, "v_nl_kmh"),
        "hopf_criticality": hopf_a,
        "hopf_bends": crit.get("bends"),
        "fold_B_kmh": _get(bif2, "labels", "B", "v_kmh"),
        "flange_clearance_m": _get(bif2, "flange_clearance_m"),
        "order2_over_order1_in_contact": _get(bif2, "series", "order2_over_order1", "median_in_flange_contact"),
        "n_branches": _get(bif2, "n_branches"),
        "coexisting_total": _get(bif2, "coexisting_below_v_cr", "total"),
        "coexisting_stable": _get(bif2, "coexisting_below_v_cr", "stable"),
        "fundamental_db": _get(validation, "fundamental_above_harmonics_db"),
    }


def summarise(files: Mapping[str, str | Path], cases, creeps) -> dict:
    """One run's summary from its result files.

    ``files`` maps ``linear_<case>_<creep>``, ``bif1_...``, ``bif2_...``, ``orbits_...``, ``ramp_...``,
    ``validation_...`` (each optional) and ``table1`` to paths; the names are those of the rules' inputs.
    """
    parsed = {(c, k): {n: _json(files.get(f"{n}_{c}_{k}")) for n in ("linear", "bif1", "bif2", "orbits", "ramp",
                                                                      "validation")}
              for c in cases for k in creeps}
    return from_parsed(parsed, tables.read_csv(files["table1"]).rows if files.get("table1") else None)


def from_parsed(per_case: Mapping, table1: list[dict] | None) -> dict:
    """The summary from already parsed results: ``per_case[(case, creep)]`` maps ``linear``, ``bif1``, ``bif2``,
    ``orbits``, ``ramp``, ``validation`` to their JSON (or None); ``table1`` is the rows of table1.csv."""
    out: dict = {"per_case": {f"{c}/{k}": case_summary(**d) for (c, k), d in per_case.items()}, "table1": None}
    if table1 is not None:
        out["table1"] = [{k: _number(v) for k, v in r.items()} for r in table1]
    return out


def _number(v):
    """A CSV cell as a number; None for an empty cell and for nan/inf (no number: JSON cannot hold them)."""
    if v in (None, ""):
        return None
    try:
        x = float(v)
    except ValueError:
        return v
    return x if math.isfinite(x) else None


# --------------------------------------------------------------------------- Table 1
def table1_cycles(rows: list[dict] | None, speed: float) -> list[dict]:
    """Our stable cycles at a Table 1 speed (rows with a direct integration), smallest amplitude first."""
    rows = [r for r in rows or [] if r.get("v_kmh") is not None and abs(r["v_kmh"] - speed) < 1e-6
            and isinstance(r.get("y_max_sim_m"), float) and r["y_max_sim_m"] > 0]
    return sorted(rows, key=lambda r: r["y_max_sim_m"])


def table1_match(rows: list[dict] | None, speed: float) -> dict[str, dict | None]:
    """The paper's cycles I (small) and II (large) at ``speed`` matched to ours: each paper cycle to the unused
    cycle of ours nearest in log-amplitude to the paper's direct-integration amplitude."""
    ours = table1_cycles(rows, speed)
    out: dict[str, dict | None] = {}
    used: set[int] = set()
    for cyc in published.TABLE1_CYCLES:
        ref = published.value(f"table1/{speed:g}/{cyc}/direct")
        cand = [(abs(math.log(r["y_max_sim_m"] / ref)), i) for i, r in enumerate(ours) if i not in used]
        if not cand:
            out[cyc] = None
            continue
        d, i = min(cand)
        # a cycle more than a factor 2 away is another cycle, not this one
        out[cyc] = ours[i] if d < math.log(2.0) else None
        if out[cyc] is not None:
            used.add(i)
    return out


_T1_COL = {"direct": "y_max_sim_m", "first": "y_max_first_m", "second": "y_max_second_m",
           "first_err": "err_first_pct", "second_err": "err_second_pct"}


def ours(summary: Mapping, key: str):
    """Our like-for-like value of a published key (None where the run has not got it)."""
    parts = key.split("/")
    if parts[0] == "table1":
        rows = summary.get("table1")
        if rows is None:
            return None
        if parts[1] in ("err1_max", "err2_max"):
            col = "err_first_pct" if parts[1] == "err1_max" else "err_second_pct"
            vals = [abs(r[col]) for v in published.TABLE1_SPEEDS for r in table1_cycles(rows, v)
                    if isinstance(r.get(col), float)]
            return max(vals) if vals else "no cycle found"
        speed, cyc, what = float(parts[1]), parts[2], parts[3]
        r = table1_match(rows, speed)[cyc]
        if r is None:
            return "no such cycle"
        v = r.get(_T1_COL[what])
        if v is None:
            return "not found"
        return v
    if parts[0] == "fundamental_db":
        vals = [e["fundamental_db"] for ck, e in summary["per_case"].items()
                if ck.startswith(parts[1] + "/") and e["fundamental_db"] is not None]
        return min(vals) if vals else None
    e = summary["per_case"].get(f"{parts[1]}/{parts[2]}", {})
    field = {"v_cr": "v_cr_kmh", "v_nl": "v_nl_order2_kmh", "hopf": "hopf_criticality", "branches": "n_branches",
             "coexist": "coexisting_total", "coexist_stable": "coexisting_stable"}[parts[0]]
    return e.get(field)
