"""Cost beside accuracy: stage CPU files, the exact-orbit reference, one row per method."""

from __future__ import annotations

import time

import pytest

from railhunt import cost
from railhunt.stagelog import StageClock


def _orbit_rows():
    # one branch: unstable from the Hopf point at 380 down to a fold at 300 km/h, then stable back up
    rows = [{"v_kmh": v, "y_max_m": y, "stable": False, "branch": "hopf"}
            for v, y in ((380.0, 0.0), (340.0, 0.004), (300.0, 0.008))]
    rows += [{"v_kmh": v, "y_max_m": y, "stable": True, "branch": "hopf"}
             for v, y in ((300.0, 0.008), (340.0, 0.0095), (420.0, 0.0105))]
    return rows


def test_stage_clock_measures_process_cpu_and_phases(tmp_path):
    clock = StageClock()
    with clock.phase("busy"):
        t0 = time.process_time()
        while time.process_time() - t0 < 0.05:
            pass
    f = tmp_path / "cpu" / "ramp.tsv"
    clock.write(f)
    got = cost.read_cpu(f)
    assert set(got) == {"process", "busy"}
    assert got["busy"] >= 0.05 and got["process"] >= got["busy"]
    assert cost.read_cpu(tmp_path / "missing.tsv") is None


def test_exact_stable_y_interpolates_on_stable_segments_only():
    rows = _orbit_rows()
    assert cost.exact_stable_y(rows, 320.0) == [pytest.approx(0.00875)]
    assert cost.exact_stable_y(rows, 500.0) == []
    # the unstable segment at 320 km/h is not a reference
    assert cost.exact_stable_y(rows[:3], 320.0) == []


def test_method_rows_against_the_exact_orbits():
    rows = _orbit_rows()
    cpu = {"expansion": {"process": 30.0, "modes": 4.0}, "branches_order2": {"process": 50.0},
           "ramp": {"process": 20.0, "bisection": 15.0}, "orbits": {"process": 12.0}, "linear": {"process": 3.0}}
    results = {
        "orbits": {"v_nl_kmh": 300.0},
        "bifurcation_order2": {"v_nl_kmh": 290.0},
        "approx_errors": {"summary": {"order2": {"n": 7, "not_found": 0, "median_abs_rel_error": 0.02,
                                                "max_abs_rel_error": 0.05}}},
        "ramp": {"v_nl_kmh": 296.0, "v_nl_bisect_kmh": 300.5,
                 "trace": {"v_kmh": [420.0, 340.0, 296.5, 295.0], "y_w11_amp_m": [0.0105, 0.0095 * 1.1, 0.005, 0.0]},
                 "bisect_tests": [{"v_kmh": 340.0, "survives": True, "unresolved": False, "y_w11_amp_m": 0.0095},
                                  {"v_kmh": 299.0, "survives": False, "unresolved": False, "y_w11_amp_m": 0.0}]},
    }
    got = {r["method"]: r for r in cost.method_rows("I", "linear", cpu, results, rows, [1, 2])}
    assert list(got) == ["order 1", "order 2", "ramp", "bisection", "exact orbits"]  # no AUTO without a cross-check
    o2 = got["order 2"]
    assert o2["cpu_s"] == 54.0 and o2["dv_nl_kmh"] == -10.0
    assert (o2["y_err_median"], o2["y_err_max"], o2["y_err_n"]) == (0.02, 0.05, 7)
    assert got["order 1"]["cpu_s"] is None and got["order 1"]["v_nl_kmh"] is None  # order 1 not run
    r = got["ramp"]
    assert r["cpu_s"] == 5.0 and r["dv_nl_kmh"] == -4.0
    # ramp cycles above its collapse with a stable exact cycle at their speed: 420 (exact), 340 (+10 %),
    # 296.5 is below the exact fold (no reference)
    assert r["y_err_n"] == 2 and r["y_err_max"] == pytest.approx(0.1)
    b = got["bisection"]
    assert b["cpu_s"] == 20.0 and b["dv_nl_kmh"] == pytest.approx(0.5) and b["y_err_n"] == 1
    ex = got["exact orbits"]
    assert ex["reference"] and ex["cpu_s"] == 12.0 and ex["dv_nl_kmh"] == 0.0
    # the AUTO row appears when the run includes the cross-check: one width gives the fold at that width ...
    conv = [{"width_m": 1e-4, "auto_fold_kmh": 300.6}]
    results["crosscheck"] = {"compare_width_m": 1e-4, "timing": {"auto_cpu_s": 7.0},
                             "convergence": {"rows": conv, "auto_fit": None}}
    results["auto_rows"] = [{"width_m": 1e-4, "v_kmh": 340.0, "y_max_m": 0.0095 * 1.02, "stable": True,
                             "max_abs_multiplier": 0.9},
                            {"width_m": 1e-4, "v_kmh": 320.0, "y_max_m": 0.006, "stable": False,
                             "max_abs_multiplier": 1.2},
                            {"width_m": 1e-4, "v_kmh": 340.0, "y_max_m": 1e-5, "stable": True,  # at the Hopf point:
                             "max_abs_multiplier": 1.0},                                            # no verdict
                            {"width_m": 3e-5, "v_kmh": 340.0, "y_max_m": 0.02, "stable": True,
                             "max_abs_multiplier": 0.9}]
    auto = cost.method_rows("I", "linear", cpu, results, rows, [2])[-1]
    assert auto["method"] == "AUTO-07p (w = 1e-04 m)" and auto["cpu_s"] == 7.0
    assert auto["dv_nl_kmh"] == pytest.approx(0.6)
    assert auto["y_err_n"] == 1 and auto["y_err_max"] == pytest.approx(0.02)  # stable points at that width only
    # ... the limit of the widths when there is one
    results["crosscheck"]["convergence"]["auto_fit"] = {"limit_kmh": 300.05}
    auto = cost.method_rows("I", "linear", cpu, results, rows, [2])[-1]
    assert auto["method"] == "AUTO-07p (w -> 0)" and auto["dv_nl_kmh"] == pytest.approx(0.05)


def test_table_and_finding_state_the_numbers():
    rows = []
    for case, o2cpu, excpu, dv in (("I", 54.0, 12.0, -10.0), ("II", 80.0, 30.0, 3.0)):
        rows += [{"case": case, "creep": "linear", "method": "order 2", "cpu_s": o2cpu, "v_nl_kmh": 300 + dv,
                  "dv_nl_kmh": dv, "y_err_median": 0.01, "y_err_max": 0.2, "y_err_n": 5},
                 {"case": case, "creep": "linear", "method": "exact orbits", "cpu_s": excpu, "v_nl_kmh": 300.0,
                  "dv_nl_kmh": 0.0, "y_err_median": None, "y_err_max": None, "y_err_n": None, "reference": True}]
    md = "\n".join(cost.render_markdown(rows, {("I", "linear"): 3.0}))
    assert "| I | linear | order 2 | 54.0 | 290.00 | -10.00 | 1.0% | 20.0% | 5 |" in md
    assert "| II | linear | exact orbits | 30.0 | 300.00 | reference | reference |" in md
    tex = cost.render_tex(rows)
    assert "\\label{tab:cost}" in tex and "\\multicolumn{3}{c}{reference}" in tex and tex.count("\\addlinespace") == 1
    f = cost.finding(rows)
    assert "12-30 s" in f and "54-80 s" in f and "up to 10.0 km/h" in f and "20 %" in f
    assert "the exact answer is also the cheaper one" in f
    assert cost.finding(rows[:1]) is None  # no exact orbits: nothing to say


def test_the_auto_row_is_explained_under_the_table():
    row = {"case": "I", "creep": "linear", "method": "AUTO-07p (w -> 0)", "cpu_s": 7.0, "v_nl_kmh": 300.1,
           "dv_nl_kmh": 0.1, "y_err_median": 0.01, "y_err_max": 0.02, "y_err_n": 3}
    md = "\n".join(cost.render_markdown([row], {}))
    assert "| I | linear | AUTO-07p (w -> 0) | 7.0 | 300.10 | +0.10 | 1.0% | 2.0% | 3 |" in md and cost.AUTO_NOTE in md
    tex = cost.render_tex([row])
    assert "AUTO-07p ($w \\to 0$)" in tex and "not the same branch as the orbits" in tex
    assert "v_nl" not in tex.replace("$v_{nl}$", "")  # no bare underscore in TeX text
    assert cost.AUTO_NOTE not in "\n".join(cost.render_markdown([{**row, "method": "order 2"}], {}))


def test_collect_reads_the_declared_inputs_only(tmp_path):
    """The table comes from the report's input mapping: a stale file at the conventional place (an order-3
    result of an earlier run, another orbits table) is never read."""
    import json

    from railhunt.stagelog import StageClock
    from railhunt.tables import write_csv

    declared, stale = tmp_path / "declared", tmp_path / "results" / "I" / "linear"
    declared.mkdir()
    stale.mkdir(parents=True)
    files = {}
    for st in cost.stages([2]):
        files[f"cpu_{st}_I_linear"] = declared / f"{st}.tsv"
        StageClock().write(files[f"cpu_{st}_I_linear"])
    for name, data in (("ramp", {"v_nl_kmh": 296.0}), ("orbits", {"v_nl_kmh": 300.0}),
                       ("approx_errors", {"summary": {}}), ("bif2", {"v_nl_kmh": 290.0})):
        files[f"{name}_I_linear"] = declared / f"{name}.json"
        files[f"{name}_I_linear"].write_text(json.dumps(data))
    files["orbits_csv_I_linear"] = declared / "orbits.csv"
    write_csv(files["orbits_csv_I_linear"], _orbit_rows(), ("v_kmh", "y_max_m", "stable", "branch"))
    (stale / "bifurcation_order3.json").write_text(json.dumps({"v_nl_kmh": 1.0}))
    (stale / "orbits.json").write_text(json.dumps({"v_nl_kmh": 1.0}))
    rows, shared = cost.collect(files, ["I"], ["linear"], [2])
    got = {r["method"]: r for r in rows}
    assert list(got) == ["order 2", "ramp", "bisection", "exact orbits"]
    assert got["exact orbits"]["v_nl_kmh"] == 300.0 and got["order 2"]["dv_nl_kmh"] == -10.0
    assert shared[("I", "linear")] is not None
    with pytest.raises(KeyError):  # a missing declaration is an error, not a silent gap
        cost.collect({k: v for k, v in files.items() if k != "bif2_I_linear"}, ["I"], ["linear"], [2])
