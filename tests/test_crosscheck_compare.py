"""The comparison and its report on synthetic branches with known answers (no AUTO needed)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from railhunt.crosscheck import compare, report

TOL = {"hopf_kmh": 0.01, "hopf_hz": 1e-4, "fold_kmh": 0.05, "period_rel": 1e-4}
V_FOLD, T0 = 300.0, 0.7


def curve(sig):
    """A branch with a fold (turn = min) at sig = 1: speed quadratic, period and amplitude linear in sig."""
    sig = np.asarray(sig, dtype=float)
    return V_FOLD + 40.0 * (sig - 1) ** 2, T0 - 0.05 * (sig - 1), 9e-3 + 1e-4 * sig


def railhunt_branch(n=21, neutral_start=False):
    sig = np.linspace(0.0, 2.0, n)
    v, T, y = curve(sig)
    stab = ["unstable" if s < 1 else "stable" for s in sig]
    kind = ["fold" if abs(s - 1) < 1e-12 else "regular" for s in sig]
    if neutral_start:
        stab[0] = stab[1] = "neutral"
    return {"v_kmh": v.tolist(), "period_s": T.tolist(), "y_max_m": y.tolist(), "stability": stab,
            "max_abs_multiplier": [1.0] * n, "point_type": kind,
            "turn": ["min" if k == "fold" else "" for k in kind], "s": sig.tolist(),
            "dv_ds": (80.0 * (sig - 1)).tolist(), "dT_ds": [-0.05] * n}


def auto_rows(sig, fold_at=None):
    v, T, y = curve(sig)
    kind = ["regular"] * len(sig)
    if fold_at is not None:
        kind[fold_at] = "fold"
    return {"branch": ["hopf"] * len(sig), "v_kmh": v.tolist(), "period_s": T.tolist(), "y_max_m": y.tolist(),
            "contact_max_m": [y.tolist()] * 4, "stable": [bool(s > 1) for s in sig],
            "max_abs_multiplier": [1.0] * len(sig), "point_type": kind}


SIG = np.r_[np.linspace(0.013, 0.97, 17), 1.0, np.linspace(1.031, 1.99, 17)]


def test_periods_at_equal_speed_on_the_hermite_curve():
    rh = railhunt_branch()
    res = compare.compare_points(auto_rows(SIG, fold_at=17), rh, TOL["period_rel"])
    assert res["pass"] and abs(res["max_period_rel_diff"]) < 1e-12
    assert res["n_period_compared"] == 34 and res["n_stability_compared"] >= 30
    # both branch pieces reach the speed of a point: the one with the nearest period is taken
    cands = compare.periods_at_speed(rh, float(curve(0.5)[0]))
    assert sorted(round(c[0], 12) for c in cands) == sorted(round(float(curve(s)[1]), 12) for s in (0.5, 1.5))


def test_a_period_error_or_a_stability_flip_is_caught():
    rh = railhunt_branch()
    rows = auto_rows(SIG, fold_at=17)
    bad = copy.deepcopy(rows)
    bad["period_s"][3] *= 1 + 3e-4
    res = compare.compare_points(bad, rh, TOL["period_rel"])
    assert not res["pass"] and res["max_period_rel_diff"] == pytest.approx(3e-4, rel=1e-6)
    flip = copy.deepcopy(rows)
    flip["stable"][25] = not flip["stable"][25]
    res = compare.compare_points(flip, rh, TOL["period_rel"])
    assert not res["pass"] and len(res["stability_disagreements"]) == 1
    assert res["stability_disagreements"][0]["v_kmh"] == pytest.approx(flip["v_kmh"][25])
    # ... but not at one of AUTO's bifurcation points, where a multiplier is on the unit circle
    flip["point_type"][25] = "torus"
    res = compare.compare_points(flip, rh, TOL["period_rel"])
    assert res["pass"] and not res["stability_disagreements"]


def test_folds_are_paired_and_an_extra_fold_is_explained_or_fails():
    rh = railhunt_branch(neutral_start=True)
    rf = compare.railhunt_folds(rh)
    assert [f["turn"] for f in rf] == ["min"]
    near = auto_rows(np.array([0.95, 1.0, 1.05]), fold_at=1)
    near["v_kmh"][1] += 0.01
    af = compare.auto_folds(near)
    assert af[0]["turn"] == "min"
    m = compare.match_folds(af, rf, rh, TOL["fold_kmh"], TOL["period_rel"])
    assert m["pass"] and m["pairs"][0]["diff_kmh"] == pytest.approx(0.01)
    far = copy.deepcopy(near)
    far["v_kmh"][1] += 0.1
    assert not compare.match_folds(compare.auto_folds(far), rf, rh, TOL["fold_kmh"], TOL["period_rel"])["pass"]
    # an AUTO fold where railhunt's cycles are neutral (the vertical family) is explained, elsewhere it fails
    on_family = {"v_kmh": rh["v_kmh"][0], "period_s": rh["period_s"][0], "y_max_m": rh["y_max_m"][0], "turn": "max",
                 "index": 0, "branch": "hopf"}
    m = compare.match_folds(af + [on_family], rf, rh, TOL["fold_kmh"], TOL["period_rel"])
    assert m["pass"] and m["auto_only"][0]["on_neutral_family"]
    elsewhere = dict(on_family, v_kmh=320.0, y_max_m=9.15e-3)
    assert not compare.match_folds(af + [elsewhere], rf, rh, TOL["fold_kmh"], TOL["period_rel"])["pass"]


def test_fit_limit_recovers_the_limit_and_the_exponent():
    w = np.array([1e-4, 3e-5, 1e-5, 3e-6])
    fit = compare.fit_limit(w, 312.16 + 4e6 * w**1.5)
    assert fit["limit_kmh"] == pytest.approx(312.16, abs=1e-8)
    assert fit["exponent"] == pytest.approx(1.5, abs=1e-6)
    assert compare.fit_limit(w[:2], [1.0, 2.0]) is None


def _job(width, shift_kmh):
    rh = railhunt_branch()
    rh["v_kmh"] = (np.asarray(rh["v_kmh"]) + shift_kmh).tolist()
    a = auto_rows(SIG, fold_at=17)
    a["v_kmh"] = (np.asarray(a["v_kmh"]) + shift_kmh).tolist()
    return {"width_m": width, "v_cr_kmh": 350.0, "v_stop_kmh": 360.0, "railhunt": {**rh, "end": "speed_range"},
            "auto": {"pieces": [{"name": "hopf", "end": "EP", "n_points": len(SIG), "rows": a}], "restarts": [],
                     "hopf_points": [{"v_kmh": 350.0 + 1e-5, "period_s": 1 / 2.0, "f_hz": 2.0 - 1e-7}],
                     "settings": {"ntst": 100, "ncol": 4}},
            "timing": {"auto_wall_s": 20.0, "auto_cpu_s": 10.0, "railhunt_wall_s": 2.0, "railhunt_cpu_s": 1.0,
                       "auto_points": 35, "railhunt_points": 21, "wall_ratio": 10.0, "cpu_ratio": 10.0}}


def test_summary_and_report_of_a_synthetic_case():
    widths = [1e-4, 3e-5, 1e-5]
    jobs = [_job(w, 5e5 * w**1.5) for w in widths]
    linear = {"v_cr_kmh": 350.0, "f_hopf_hz": 2.0}
    # the exact orbits: the fold of the Hopf branch, and a lower one (v_nl) on a branch from a simulation start
    orbits = {"v_nl_kmh": V_FOLD - 3.0,
              "special_points": [{"kind": "fold", "branch": "hopf", "v_kmh": V_FOLD},
                                 {"kind": "torus", "branch": "hopf", "v_kmh": V_FOLD - 10.0},
                                 {"kind": "fold", "branch": "simulation", "v_kmh": V_FOLD - 3.0}]}
    cc = compare.summarize("II", "linear", linear, orbits, jobs, {"compare_width_m": 1e-4, "tolerances": TOL})
    assert cc["passed"], [c for c in cc["checks"] if not c["pass"]]
    assert cc["hopf"]["diff_kmh"] == pytest.approx(1e-5)
    assert cc["convergence"]["auto_fit"]["limit_kmh"] == pytest.approx(V_FOLD, abs=1e-6)
    # the limit is compared with the exact fold of the branch it continues, v_nl is reported beside it
    assert cc["convergence"]["exact_fold_kmh"] == V_FOLD
    assert cc["convergence"]["auto_limit_minus_exact_kmh"] == pytest.approx(0.0, abs=1e-6)
    assert (cc["convergence"]["exact_v_nl_kmh"], cc["convergence"]["exact_v_nl_branch"]) == (V_FOLD - 3.0, "simulation")
    assert [r["width_m"] for r in cc["convergence"]["rows"]] == widths
    md = report.markdown_section({("II", "linear"): cc})
    text = "\n".join(md)
    assert "## Cross-check against AUTO-07p" in text and "All checks within tolerance." in text
    assert "| II | linear | 350.00001 | 350.00000 | +1.0e-05 |" in text
    assert f"| {V_FOLD:.3f} (1.50) |" in text  # the limit and the exponent
    assert f"| {V_FOLD - 3.0:.2f} (simulation branch) |" in text
    tex = report.tex_table({("II", "linear"): cc})
    assert tex.startswith(r"\begin{tabular}") and tex.count(r"\\") == 3  # two header rows, one case
    doc = report.summary_markdown({("II", "linear"): cc}, "smoke")
    assert doc.startswith("# railhunt against AUTO-07p (run `smoke`)") and "### Hopf point" not in doc
    assert "## Hopf point" in doc
    bad = compare.summarize("II", "linear", dict(linear, v_cr_kmh=350.1), orbits, jobs,
                            {"compare_width_m": 1e-4, "tolerances": TOL})
    assert not bad["passed"]
    assert "Checks outside tolerance" in "\n".join(report.markdown_section({("II", "linear"): bad}))
    rows = compare.auto_table(jobs)
    assert len(rows) == 3 * len(SIG) and set(rows[0]) == set(compare.AUTO_COLUMNS)


def test_pieces_between_folds_and_exact_railhunt_cycles():
    """AUTO's rows cut at its fold meet railhunt's piece on the same side of its fold; railhunt's cycles computed at
    AUTO's speeds replace the interpolation, and points next to a shifted fold are left to the fold check."""
    rh = railhunt_branch()
    rows = auto_rows(SIG, fold_at=17)
    plan = compare.piece_plan(len(SIG), [17], rh, 0, [0.0, 0.0])
    assert [p["rows"] for p in plan] == [(0, 17), (17, len(SIG) - 1)]
    assert [(p["steps"].start, p["steps"].stop) for p in plan] == [(0, 10), (10, 20)]
    res = compare.compare_points(rows, rh, TOL["period_rel"], plan)
    assert res["pass"] and abs(res["max_period_rel_diff"]) < 1e-12
    # railhunt's own cycles at AUTO's speeds: their periods and stability are used where given
    exact = {"period_s": [None] * len(SIG), "stability": [None] * len(SIG)}
    exact["period_s"][5], exact["stability"][5] = rows["period_s"][5] * (1 - 2e-4), "unstable"
    exact["period_s"][30], exact["stability"][30] = rows["period_s"][30], "unstable"  # AUTO says stable here
    res = compare.compare_points(rows, rh, TOL["period_rel"], plan, exact)
    assert res["n_railhunt_exact"] == 2 and res["max_period_rel_diff"] == pytest.approx(2e-4, rel=1e-3)
    assert [d["v_kmh"] for d in res["stability_disagreements"]] == [pytest.approx(rows["v_kmh"][30])]
    # a fold 0.01 km/h apart: the points where dT/dv times that shift exceeds half the tolerance are not compared
    shifted = compare.piece_plan(len(SIG), [17], rh, 0, [0.01, 0.01])
    near = compare.compare_points(rows, rh, TOL["period_rel"], shifted)
    assert near["n_near_fold"] > 0 and near["n_period_compared"] + near["n_near_fold"] == res["n_period_compared"]
