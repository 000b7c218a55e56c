"""The exact cycles (periodic orbits of the full model) against the asymptotic branches of each order.

For every stable exact cycle, the stable steady state of the k-th approximation at the same speed with the
nearest y_max is its counterpart; the relative error of y_max versus speed measures where the approximation
holds. A speed where the approximation has no stable cycle is recorded as "not found" (never dropped).
"""

from __future__ import annotations


from .validate import crossings

COLUMNS = ("v_kmh", "order", "branch", "segment", "y_max_exact_m", "y_max_approx_m", "rel_error", "note")


def approximation_errors(orbit_rows: list[dict], branch_rows: dict, min_y_m: float = 0.0) -> list[dict]:
    """Rows (v_kmh, order, exact branch and segment, y_max exact and approximate, relative error, note) over
    the stable exact cycles.

    ``orbit_rows``: orbits.csv rows (``v_kmh``, ``y_max_m``, ``stable``, optional ``branch``), in continuation
    order; ``branch_rows``: {order: rows of branches_order<k>.csv}; exact cycles with ``y_max_m <= min_y_m``
    (e.g. the Hopf start) are skipped. ``segment`` numbers the runs of consecutive compared cycles of one
    exact branch (from 1): the points of a segment follow the branch in speed, so a curve of the errors
    joins consecutive points of one segment only.
    """
    out, seg, prev = [], 0, None
    for i, r in enumerate(orbit_rows):
        if not r["stable"] or not r["y_max_m"] > min_y_m:
            continue
        branch = str(r.get("branch", ""))
        if prev is None or prev != (i - 1, branch):
            seg += 1
        prev = (i, branch)
        v, y = float(r["v_kmh"]), float(r["y_max_m"])
        for k, rows in sorted(branch_rows.items()):
            base = {"v_kmh": v, "order": k, "branch": branch, "segment": seg, "y_max_exact_m": y}
            cands = crossings(rows, v, stable=True)
            if not cands:
                out.append({**base, "y_max_approx_m": None, "rel_error": None,
                            "note": "no stable cycle of this approximation"})
                continue
            q = min(cands, key=lambda c: abs(c["y_max_m"] - y))
            out.append({**base, "y_max_approx_m": q["y_max_m"], "rel_error": (q["y_max_m"] - y) / y, "note": ""})
    return out


def summary(errors: list[dict]) -> dict:
    """Per order: points compared, points without a counterpart, median and largest |relative error|."""
    out = {}
    for k in sorted({e["order"] for e in errors}):
        es = [e for e in errors if e["order"] == k]
        vals = sorted(abs(e["rel_error"]) for e in es if e["rel_error"] is not None)
        out[f"order{k}"] = {
            "n": len(es), "not_found": sum(e["rel_error"] is None for e in es),
            "median_abs_rel_error": vals[len(vals) // 2] if vals else None,
            "max_abs_rel_error": vals[-1] if vals else None,
        }
    return out
