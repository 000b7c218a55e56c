"""The comparison of AUTO-07p with railhunt: pure functions over the per-width job results.

* :func:`hopf_comparison`: AUTO's critical Hopf point against the linear stage (speed, frequency);
* :func:`auto_folds`, :func:`railhunt_folds`, :func:`match_folds`: the folds of cycles of each tool
  with the same smoothing width, paired by speed and period;
* :func:`compare_points`: every AUTO point against railhunt's branch at the same speed (period and
  Floquet stability), railhunt's steps interpolated by cubic Hermite curves in arclength;
* :func:`fit_limit`: the lowest fold as the width shrinks, ``v(w) = v0 + a w^q``, and its limit;
* :func:`summarize`: everything for one case and creep law, with the pass/fail checks.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq, least_squares

#: stability labels of railhunt (orbits.branch.OrbitPoint.stability)
STABLE, UNSTABLE, NEUTRAL = "stable", "unstable", "neutral"


# --------------------------------------------------------------------------- Hopf
def hopf_comparison(auto_hopf: list[dict], linear: dict, tol_kmh: float, tol_hz: float) -> dict:
    """AUTO's critical Hopf point (its first, the equilibrium stable below it) against the linear stage."""
    v_lin, f_lin = float(linear["v_cr_kmh"]), float(linear["f_hopf_hz"])
    if not auto_hopf:
        return {"linear_v_kmh": v_lin, "linear_f_hz": f_lin, "auto_v_kmh": None, "pass": False,
                "reason": "AUTO found no Hopf point"}
    h = min(auto_hopf, key=lambda x: x["v_kmh"])
    dv, df = h["v_kmh"] - v_lin, h["f_hz"] - f_lin
    return {"linear_v_kmh": v_lin, "auto_v_kmh": h["v_kmh"], "diff_kmh": dv, "linear_f_hz": f_lin,
            "auto_f_hz": h["f_hz"], "diff_hz": df,
            "auto_all": [{"v_kmh": x["v_kmh"], "f_hz": x["f_hz"]} for x in auto_hopf],
            "pass": bool(abs(dv) <= tol_kmh and abs(df) <= tol_hz)}


# --------------------------------------------------------------------------- folds
def _turn(v: np.ndarray, i: int) -> str:
    """'min' if the branch's speed rises on both sides of point i, 'max' if it falls, '' otherwise."""
    lo, hi = max(i - 1, 0), min(i + 1, v.size - 1)
    if lo == i or hi == i:
        return ""
    if v[lo] > v[i] and v[hi] > v[i]:
        return "min"
    if v[lo] < v[i] and v[hi] < v[i]:
        return "max"
    return ""


def auto_folds(rows: dict) -> list[dict]:
    """AUTO's folds (``LP``) of one branch piece: speed, period, y_max, turn, stability of the neighbours."""
    v = np.asarray(rows["v_kmh"])
    out = []
    for i, k in enumerate(rows["point_type"]):
        if k == "fold":
            out.append({"v_kmh": float(v[i]), "period_s": float(rows["period_s"][i]),
                        "y_max_m": float(rows["y_max_m"][i]), "turn": _turn(v, i), "index": i,
                        "branch": rows["branch"][i]})
    return out


def railhunt_folds(rh: dict) -> list[dict]:
    return [{"v_kmh": float(rh["v_kmh"][i]), "period_s": float(rh["period_s"][i]), "y_max_m": float(rh["y_max_m"][i]),
             "turn": rh["turn"][i], "index": i} for i, k in enumerate(rh["point_type"]) if k == "fold"]


def _neutral_near(rh: dict, v_kmh: float, y_m: float) -> bool:
    """Whether railhunt has neutral cycles (|mu| = 1, the linear-creep family inside the clearance) near (v, y)."""
    v, y = np.asarray(rh["v_kmh"]), np.asarray(rh["y_max_m"])
    near = (np.abs(v - v_kmh) < 0.01) & (np.abs(y - y_m) < 1e-3)
    return bool(any(rh["stability"][i] == NEUTRAL for i in np.nonzero(near)[0]))


def match_folds(auto: list[dict], rh: list[dict], rh_branch: dict, tol_kmh: float, tol_rel: float) -> dict:
    """Pair every railhunt fold with AUTO's nearest (speed, period) fold; AUTO's unpaired folds explained.

    An unpaired AUTO fold on railhunt's neutral family (the vertical family of the linear-creep model at
    the Hopf speed, where ``dV/ds`` vanishes identically and its sign is rounding) is marked
    ``on_neutral_family``; any other unpaired fold, or a railhunt fold AUTO lacks, fails the check.
    """
    pairs, used = [], set()
    for f in rh:
        cand = [(abs(a["v_kmh"] - f["v_kmh"]) + abs(a["period_s"] / f["period_s"] - 1) * 1e3, j)
                for j, a in enumerate(auto) if j not in used]
        if not cand:
            pairs.append({"railhunt": f, "auto": None, "pass": False})
            continue
        _, j = min(cand)
        used.add(j)
        a = auto[j]
        dv, dT = a["v_kmh"] - f["v_kmh"], a["period_s"] / f["period_s"] - 1.0
        pairs.append({"railhunt": f, "auto": a, "diff_kmh": dv, "period_rel_diff": dT,
                      "pass": bool(abs(dv) <= tol_kmh and abs(dT) <= tol_rel and a["turn"] == f["turn"])})
    extra = []
    for j, a in enumerate(auto):
        if j not in used:
            extra.append({**a, "on_neutral_family": _neutral_near(rh_branch, a["v_kmh"], a["y_max_m"])})
    ok = all(p["pass"] for p in pairs) and all(e["on_neutral_family"] for e in extra)
    return {"pairs": pairs, "auto_only": extra, "pass": bool(ok and pairs)}


# --------------------------------------------------------------------------- points
def hermite(t, y0, y1, d0, d1, h):
    """The cubic Hermite curve at ``t`` in [0, 1] between values ``y0``, ``y1`` with slopes ``d0``, ``d1`` per unit
    arclength over a step of length ``h`` (arrays allowed)."""
    t2, t3 = t * t, t * t * t
    return ((2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * d0 + (-2 * t3 + 3 * t2) * y1
            + (t3 - t2) * h * d1)


def _dhermite(t, y0, y1, d0, d1, h):
    t2 = t * t
    return ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * h * d0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * h * d1)


def periods_at_speed(rh: dict, v_kmh: float, steps=None, n_sample: int = 16) -> list[tuple]:
    """railhunt's cycles at speed ``v_kmh``: ``(period, stability or None, step, dT/dv, t)`` on every step reaching it.

    Each step ``k -> k + 1`` (of ``steps``, default all) is the cubic Hermite curve through its end points
    with the end tangents (speed and period against arclength); the stability is the step's common one
    (None where it changes within the step or a point is neutral); ``dT/dv`` the slope there (s per km/h);
    ``t`` in [0, 1] the place on the step.
    """
    v, T, s = (np.asarray(rh[k], dtype=float) for k in ("v_kmh", "period_s", "s"))
    dv, dT = np.asarray(rh["dv_ds"], dtype=float), np.asarray(rh["dT_ds"], dtype=float)
    out = []
    grid = np.linspace(0.0, 1.0, n_sample + 1)
    ks = range(v.size - 1) if steps is None else steps
    for k in ks:
        h = s[k + 1] - s[k]
        if h <= 0:
            continue
        g = hermite(grid, v[k], v[k + 1], dv[k], dv[k + 1], h) - v_kmh
        for j in np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) <= 0)[0]:
            if (g[j] == 0 and j > 0) or (g[j + 1] == 0 and j + 1 == n_sample and k < ks[-1]):
                continue  # a root on a sample (or on the next step's first point) is found once
            t = grid[j] if g[j] == 0 else (grid[j + 1] if g[j + 1] == 0 else brentq(
                lambda x, k=k, h=h: hermite(x, v[k], v[k + 1], dv[k], dv[k + 1], h) - v_kmh, grid[j], grid[j + 1],
                xtol=1e-14))
            st_a, st_b = rh["stability"][k], rh["stability"][k + 1]
            stab = st_a if (st_a == st_b and st_a != NEUTRAL) else None
            dvdt = _dhermite(t, v[k], v[k + 1], dv[k], dv[k + 1], h)
            slope = _dhermite(t, T[k], T[k + 1], dT[k], dT[k + 1], h) / dvdt if dvdt != 0 else np.inf
            out.append((float(hermite(t, T[k], T[k + 1], dT[k], dT[k + 1], h)), stab, k, float(slope), float(t)))
    return out


def _pieces(n: int, splits) -> list[tuple[int, int]]:
    """Index ranges ``[a, b]`` of a branch of ``n`` points cut at ``splits`` (the cut point belongs to both)."""
    cuts = [0] + sorted(i for i in splits if 0 < i < n - 1) + [n - 1]
    return list(zip(cuts[:-1], cuts[1:]))


def match_point(rh: dict, v_kmh: float, period_s: float, steps) -> tuple | None:
    """railhunt's cycle matching an AUTO point: the candidate of :func:`periods_at_speed` on ``steps`` nearest in
    period."""
    cands = periods_at_speed(rh, v_kmh, steps=steps)
    return min(cands, key=lambda c: abs(c[0] - period_s)) if cands else None


def piece_plan(n_rows: int, splits, rh: dict, first: int, shifts) -> list[dict]:
    """Which railhunt steps each stretch of an AUTO run meets: AUTO's rows cut at its paired folds ``splits``,
    railhunt's points at its folds; the m-th stretch meets railhunt's piece ``first + m`` (or none)."""
    rh_pieces = _pieces(len(rh["v_kmh"]), [i for i, k in enumerate(rh["point_type"]) if k == "fold"])
    plan = []
    for m, (a0, a1) in enumerate(_pieces(n_rows, splits)):
        r = first + m
        plan.append({"rows": (a0, a1), "steps": range(*rh_pieces[r]) if r < len(rh_pieces) else None,
                     "shift_kmh": shifts[r] if r < len(shifts) else 0.0})
    return plan


#: AUTO's bifurcation points: a multiplier sits on the unit circle there, so they have no stability to compare
#: (railhunt's own neutral cycles are excluded the same way)
BIFURCATION_KINDS = ("fold", "hopf", "torus", "period_doubling", "branch_point")


def compare_points(auto_rows: dict, rh: dict, tol_rel: float, plan: list[dict] | None = None, exact: dict | None = None,
                   skip_kinds=BIFURCATION_KINDS) -> dict:
    """Every AUTO point against railhunt at the same speed on the same piece of branch: period and stability.

    AUTO's bifurcation points (``skip_kinds``) are left out: at a torus point, say, AUTO's verdict is that of a
    multiplier of modulus 1 to its tolerance, and railhunt puts the same bifurcation a few thousandths of a km/h
    away, so the two verdicts there measure that offset, not the stability of the branch.

    ``plan`` (:func:`piece_plan`; default: one piece each, no folds) says which railhunt steps each AUTO
    row meets, so that the speed is monotone on the piece. railhunt's period and stability there are
    ``exact`` (cycles computed by railhunt at AUTO's speeds, :func:`railhunt.crosscheck.stage.railhunt_at`:
    ``period_s`` and ``stability`` per row, None where not computed) or else the cubic Hermite
    interpolation of its steps. ``shift_kmh`` of a piece is the larger speed difference of the folds that
    bound it: where railhunt's slope ``dT/dv`` times that shift exceeds half the period tolerance (within a
    few hundredths of a km/h of a fold, where the period at equal speed measures the fold's offset, which is
    compared on its own), the period is not compared.
    """
    n = len(auto_rows["v_kmh"])
    plan = plan or [{"rows": (0, n - 1), "steps": range(len(rh["v_kmh"]) - 1), "shift_kmh": 0.0}]
    worst, worst_at, n_T, n_st, bad_st, outside, at_change, near_fold, n_exact = 0.0, None, 0, 0, [], 0, 0, 0, 0
    for piece in plan:
        a0, a1 = piece["rows"]
        for i in range(a0, a1 + 1):
            if auto_rows["point_type"][i] in skip_kinds:
                continue
            va, Ta = float(auto_rows["v_kmh"][i]), float(auto_rows["period_s"][i])
            c = match_point(rh, va, Ta, piece["steps"]) if piece["steps"] is not None else None
            if c is None:
                outside += 1
                continue
            T, stab, k, slope, _ = c
            if exact is not None and exact["period_s"][i] is not None:
                T, stab, n_exact = exact["period_s"][i], exact["stability"][i], n_exact + 1
                stab = None if stab == NEUTRAL else stab
            d = Ta / T - 1.0
            if abs(slope) * piece["shift_kmh"] > 0.5 * tol_rel * T:
                near_fold += 1
            else:
                n_T += 1
                if abs(d) > abs(worst):
                    worst, worst_at = d, {"v_kmh": va, "period_auto_s": Ta, "period_railhunt_s": T}
            if stab is None:
                at_change += 1
                continue
            n_st += 1
            if (stab == STABLE) != bool(auto_rows["stable"][i]):
                bad_st.append({"v_kmh": va, "period_s": Ta, "auto": "stable" if auto_rows["stable"][i] else "unstable",
                               "railhunt": stab, "railhunt_step": k})
    return {"n_auto_points": n, "n_period_compared": n_T, "n_railhunt_exact": n_exact, "max_period_rel_diff": worst,
            "worst": worst_at, "n_near_fold": near_fold, "n_outside_railhunt_branch": outside,
            "n_stability_compared": n_st, "n_not_compared_neutral_or_change": at_change,
            "stability_disagreements": bad_st, "pass": bool(n_T > 0 and abs(worst) <= tol_rel and not bad_st)}


# --------------------------------------------------------------------------- convergence in the width
def fit_limit(widths, values) -> dict | None:
    """``v(w) = v0 + a w^q`` through the folds at three or more widths (least squares); None with fewer.

    The exponent is fitted too: how fast the smoothing's error vanishes depends on how the cycles
    cross the blend (transversally, the impulse error is ``O(w^2)``; a wheelset whose excursion just
    reaches the blend spends ``O(sqrt(w))`` of its period there, ``O(w^1.5)``).
    """
    w, v = np.asarray(widths, dtype=float), np.asarray(values, dtype=float)
    ok = np.isfinite(v) & (w > 0)
    w, v = w[ok], v[ok]
    if w.size < 3:
        return None
    x = np.log(w / w.max())

    def res(z):
        return z[0] + z[1] * np.exp(z[2] * x) - v

    i0 = np.argmin(w)
    z0 = [v[i0], v[np.argmax(w)] - v[i0], 1.5]
    sol = least_squares(res, z0, method="lm", xtol=1e-15, ftol=1e-15)
    v0, a, q = sol.x
    return {"limit_kmh": float(v0), "exponent": float(q), "coefficient_kmh": float(a), "w_ref_m": float(w.max()),
            "residual_max_kmh": float(np.max(np.abs(sol.fun))), "n_widths": int(w.size),
            "form": "v(w) = limit + coefficient * (w / w_ref)^exponent"}


def plans(au: dict, rh: dict, fm: dict) -> dict[str, list[dict]]:
    """:func:`piece_plan` of every AUTO run (the Hopf start and the restarts) against railhunt's branch."""
    rh_folds = [i for i, k in enumerate(rh["point_type"]) if k == "fold"]
    shift = {p["railhunt"]["index"]: abs(p["diff_kmh"]) for p in fm["pairs"] if p.get("auto")}
    bounds = [None] + rh_folds + [None]
    shifts = [max([shift.get(b, 0.0) for b in (lo, hi) if b is not None] or [0.0])
              for lo, hi in zip(bounds[:-1], bounds[1:])]
    restarts = {f"restart{k + 1}": r["from_railhunt_point"] for k, r in enumerate(au["restarts"])}
    out = {}
    for piece in au["pieces"]:
        name = piece["name"]
        splits = [p["auto"]["index"] for p in fm["pairs"] if p.get("auto") and p["auto"]["branch"] == name]
        first = sum(1 for i in rh_folds if i < restarts[name]) if name in restarts else 0
        out[name] = piece_plan(len(piece["rows"]["v_kmh"]), splits, rh, first, shifts)
    return out


def fold_match(au: dict, rh: dict, tol: dict) -> dict:
    """:func:`match_folds` of all AUTO runs of a job against railhunt's folds."""
    a_folds = [f for piece in au["pieces"] for f in auto_folds(piece["rows"])]
    return match_folds(a_folds, railhunt_folds(rh), rh, tol["fold_kmh"], tol["period_rel"])


def lowest_fold(folds: list[dict]) -> dict | None:
    low = [f for f in folds if f["turn"] == "min"]
    return min(low, key=lambda f: f["v_kmh"]) if low else None


# --------------------------------------------------------------------------- one case
def exact_hopf_fold(orbits: dict) -> tuple[float | None, dict]:
    """The reference of the limit w -> 0: the lowest fold of the exact orbits' branch from the critical Hopf
    point (branch ``hopf`` of orbits.json), which is the branch the cross-check follows; and where the exact
    v_nl lies (its speed and branch). They differ when the lowest fold of all is on another branch (one found
    from a simulation start, for example, that ends at a second Hopf point)."""
    folds = [sp for sp in orbits.get("special_points", []) if sp.get("kind") == "fold"]
    hopf = [sp["v_kmh"] for sp in folds if sp.get("branch") == "hopf"]
    low = min(folds, key=lambda sp: sp["v_kmh"]) if folds else None
    v_nl = {"v_kmh": orbits.get("v_nl_kmh"), "branch": low["branch"] if low else None}
    return (min(hopf) if hopf else None), v_nl


def summarize(case: str, creep: str, linear: dict, orbits: dict, jobs: list[dict], cfg: dict) -> dict:
    """crosscheck.json of one case and creep law from its per-width jobs (see docs/crosscheck.md)."""
    tol = cfg["tolerances"]
    jobs = sorted(jobs, key=lambda j: -j["width_m"])
    w_cmp = float(cfg["compare_width_m"])
    per_width, conv = [], []
    for j in jobs:
        rh, au = j["railhunt"], j["auto"]
        a_folds = [f for piece in au["pieces"] for f in auto_folds(piece["rows"])]
        r_folds = railhunt_folds(rh)
        fm = fold_match(au, rh, tol)
        pl = plans(au, rh, fm)
        pts = [compare_points(piece["rows"], rh, tol["period_rel"], pl[piece["name"]], piece.get("railhunt_at"))
               for piece in au["pieces"]]
        pt = {"n_auto_points": sum(p["n_auto_points"] for p in pts),
              "n_period_compared": sum(p["n_period_compared"] for p in pts),
              "max_period_rel_diff": max((p["max_period_rel_diff"] for p in pts), key=abs, default=0.0),
              "n_near_fold": sum(p["n_near_fold"] for p in pts),
              "n_railhunt_exact": sum(p["n_railhunt_exact"] for p in pts),
              "n_stability_compared": sum(p["n_stability_compared"] for p in pts),
              "n_not_compared_neutral_or_change": sum(p["n_not_compared_neutral_or_change"] for p in pts),
              "n_outside_railhunt_branch": sum(p["n_outside_railhunt_branch"] for p in pts),
              "stability_disagreements": [d for p in pts for d in p["stability_disagreements"]],
              "pass": all(p["pass"] for p in pts)}
        la, lr = lowest_fold(a_folds), lowest_fold(r_folds)
        conv.append({"width_m": j["width_m"], "auto_fold_kmh": la["v_kmh"] if la else None,
                     "railhunt_fold_kmh": lr["v_kmh"] if lr else None,
                     "diff_kmh": (la["v_kmh"] - lr["v_kmh"]) if la and lr else None,
                     "auto_period_s": la["period_s"] if la else None,
                     "railhunt_period_s": lr["period_s"] if lr else None})
        per_width.append({"width_m": j["width_m"], "folds": fm, "points": pt, "timing": j["timing"],
                          "auto_end": [p["end"] for p in au["pieces"]], "auto_restarts": au["restarts"],
                          "railhunt_end": rh["end"], "auto_settings": au["settings"],
                          "hopf": hopf_comparison(au["hopf_points"], linear, tol["hopf_kmh"], tol["hopf_hz"])})
    cmp_job = min(per_width, key=lambda x: abs(x["width_m"] - w_cmp))
    exact, v_nl = exact_hopf_fold(orbits)
    # the limit from the three smallest widths: the larger ones are not yet in the asymptotic regime
    small = sorted(conv, key=lambda c: c["width_m"])[:3]
    fit = fit_limit([c["width_m"] for c in small], [c["auto_fold_kmh"] for c in small])
    fit_rh = fit_limit([c["width_m"] for c in small], [c["railhunt_fold_kmh"] for c in small])
    convergence = {"exact_fold_kmh": exact,
                   "exact_source": "railhunt orbits stage (flange_width = 0): the lowest fold of the branch from the "
                                   "critical Hopf point, the branch both tools follow here",
                   "exact_v_nl_kmh": v_nl["v_kmh"], "exact_v_nl_branch": v_nl["branch"],
                   "rows": conv, "auto_fit": fit, "railhunt_fit": fit_rh,
                   "auto_limit_minus_exact_kmh": (fit["limit_kmh"] - exact) if (fit and exact is not None) else None}
    checks = [
        {"item": "Hopf speed, AUTO - linear stage", "value": cmp_job["hopf"].get("diff_kmh"), "unit": "km/h",
         "tolerance": tol["hopf_kmh"], "pass": all(abs(w["hopf"].get("diff_kmh") or np.inf) <= tol["hopf_kmh"]
                                                    for w in per_width)},
        {"item": "Hopf frequency, AUTO - linear stage", "value": cmp_job["hopf"].get("diff_hz"), "unit": "Hz",
         "tolerance": tol["hopf_hz"], "pass": all(abs(w["hopf"].get("diff_hz") or np.inf) <= tol["hopf_hz"]
                                                  for w in per_width)},
    ]
    for w in per_width:
        pairs = w["folds"]["pairs"]
        # the fold's speed and its period apart: at a flat-bottomed fold the period locates the fold along the
        # curve, which the speed hardly does (docs/crosscheck.md, findings)
        speeds_ok = bool(pairs) and all(
            p["auto"] is not None and abs(p["diff_kmh"]) <= tol["fold_kmh"]
            and p["auto"]["turn"] == p["railhunt"]["turn"]
            for p in pairs) and all(e["on_neutral_family"] for e in w["folds"]["auto_only"])
        checks.append({"item": f"fold speeds, same width {w['width_m']:.0e} m (AUTO - railhunt)", "unit": "km/h",
                       "value": max((p.get("diff_kmh") or 0.0 for p in pairs), key=abs, default=None),
                       "tolerance": tol["fold_kmh"], "pass": speeds_ok})
        dT = [p["period_rel_diff"] for p in pairs if p["auto"] is not None]
        checks.append({"item": f"periods at the folds, same width {w['width_m']:.0e} m (relative)", "unit": "1",
                       "value": max(dT, key=abs, default=None), "tolerance": tol["period_rel"],
                       "pass": bool(dT) and max(abs(d) for d in dT) <= tol["period_rel"]})
        checks.append({"item": f"periods at equal speed, width {w['width_m']:.0e} m (relative)", "unit": "1",
                       "value": w["points"]["max_period_rel_diff"], "tolerance": tol["period_rel"],
                       "pass": bool(w["points"]["n_period_compared"] > 0
                                    and abs(w["points"]["max_period_rel_diff"]) <= tol["period_rel"])})
        checks.append({"item": f"Floquet stability, width {w['width_m']:.0e} m (disagreeing points)", "unit": "points",
                       "value": len(w["points"]["stability_disagreements"]), "tolerance": 0,
                       "pass": bool(w["points"]["n_stability_compared"] > 0
                                    and not w["points"]["stability_disagreements"])})
    return {
        "case": case, "creep": creep, "tolerances": tol, "compare_width_m": cmp_job["width_m"],
        "hopf": cmp_job["hopf"], "widths": per_width, "convergence": convergence,
        "timing": {**cmp_job["timing"], "width_m": cmp_job["width_m"],
                   "note": "measured in one job, AUTO after railhunt on the same branch (Hopf point to the stop "
                           "speed); wall and CPU ratio AUTO / railhunt"},
        "checks": checks, "passed": bool(all(c["pass"] for c in checks)),
    }


# --------------------------------------------------------------------------- tables
#: columns of auto/branch.csv and auto/railhunt.csv (one row per point, every width)
AUTO_COLUMNS = ("width_m", "v_kmh", "period_s", "y_max_m", "stable", "max_abs_multiplier", "point_type", "branch")
RAILHUNT_COLUMNS = AUTO_COLUMNS


def auto_table(jobs: list[dict]) -> list[dict]:
    """AUTO's points of every width job as rows (branch: ``hopf``, or ``restart<k>`` after a restart)."""
    rows = []
    for j in sorted(jobs, key=lambda j: -j["width_m"]):
        for piece in j["auto"]["pieces"]:
            r = piece["rows"]
            for i in range(len(r["v_kmh"])):
                rows.append({"width_m": j["width_m"], **{k: r[k][i] for k in AUTO_COLUMNS[1:]}})
    return rows


def railhunt_table(jobs: list[dict]) -> list[dict]:
    """railhunt's points of every width job as rows (``stable`` false for neutral cycles: see point_type)."""
    rows = []
    for j in sorted(jobs, key=lambda j: -j["width_m"]):
        r = j["railhunt"]
        for i in range(len(r["v_kmh"])):
            rows.append({"width_m": j["width_m"], "v_kmh": r["v_kmh"][i], "period_s": r["period_s"][i],
                         "y_max_m": r["y_max_m"][i], "stable": r["stability"][i] == STABLE,
                         "max_abs_multiplier": r["max_abs_multiplier"][i], "point_type": r["point_type"][i],
                         "branch": "hopf"})
    return rows
