"""Identification of the paper's vehicle: the fit on problems with known answers, the fast critical speed
against the linear stage, the frozen vehicles against their two targets, the comparison's pairing."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from railhunt import comparison, linear, params, published, runsummary
from railhunt import config as rh_config
from railhunt.identify import fit as F
from railhunt.identify import space as S
from railhunt.identify import frozen, stage, vehicle
from railhunt.identify.speeds import NoCrossing, SpeedWindow, critical_speed
from railhunt.params import ConfigError

REPO = Path(__file__).resolve().parents[1]
IDENTIFIED = REPO / "config" / "identified"


# --------------------------------------------------------------------------- the fit on known problems
def test_solve_reaches_a_known_solution_family():
    """Two equations, four unknowns: every converged point satisfies both (the family is a 2-D plane)."""
    def r(u):
        return np.array([u[0] + u[1] - 0.8, u[2] - 2 * u[3] + 0.1])

    sols = [F.solve(r, u0, tol=1e-9, max_nfev=50, start=i) for i, u0 in enumerate(F.starts(4, 8, seed=1))]
    ok = [s for s in sols if s.converged]
    assert len(ok) == 8
    for s in ok:
        np.testing.assert_allclose(r(s.u), 0.0, atol=1e-9)
        assert np.all((s.u >= 0) & (s.u <= 1))
    # the solutions sample the family: u0 alone is not identified, u0 + u1 is
    idf = {d["parameter"]: d for d in F.identifiability(ok, ("a", "b", "c", "d"))}
    assert idf["a"]["span"] > 0.2
    assert np.ptp([s.u[0] + s.u[1] for s in ok]) < 1e-8


def test_fit_recovers_known_parameters_of_a_determined_problem():
    """As many targets as unknowns: the targets made from known parameters give back those parameters."""
    u_true = np.array([0.3, 0.7])

    def g(u):  # two smooth, monotone "speeds" of two parameters
        return np.array([300.0 + 150.0 * u[0] ** 2 + 40.0 * u[1], 500.0 + 80.0 * np.exp(u[1]) - 60.0 * u[0]])

    target = g(u_true)
    sols = [F.solve(lambda u: g(u) - target, u0, tol=1e-8, max_nfev=60, start=i)
            for i, u0 in enumerate(F.starts(2, 6, seed=3))]
    assert all(s.converged for s in sols)
    for s in sols:
        np.testing.assert_allclose(s.u, u_true, atol=1e-7)


def test_solve_uses_the_given_jacobian_and_is_exact_on_a_linear_problem():
    calls = []
    A = np.array([[1.0, 2.0, 0.0], [0.0, 1.0, -1.0]])

    def jac(u):
        calls.append(1)
        return A

    s = F.solve(lambda u: A @ u - np.array([1.0, 0.2]), np.full(3, 0.5), tol=1e-12, max_nfev=20, jacobian=jac)
    assert s.converged and calls
    np.testing.assert_allclose(A @ s.u, [1.0, 0.2], atol=1e-12)


def test_a_start_outside_the_solution_set_is_not_converged():
    """No point of the cube solves u0 = 2: the fit says so instead of returning a wrong 'solution'."""
    s = F.solve(lambda u: np.array([u[0] - 2.0]), np.array([0.5, 0.5]), tol=1e-6, max_nfev=30)
    assert not s.converged and s.u[0] == pytest.approx(1.0)


def test_distinct_and_spread_order():
    mk = lambda u: F.Solution(0, np.zeros(2), np.array(u), np.zeros(1), 1, True, "")  # noqa: E731
    sols = [mk([0.1, 0.1]), mk([0.1001, 0.1]), mk([0.9, 0.9]), mk([0.5, 0.1])]
    d = F.distinct(sols, 0.05)
    assert len(d) == 3
    order = F.spread_order(d, first=0)
    assert [tuple(d[i].u) for i in order][:2] == [(0.1, 0.1), (0.9, 0.9)]


# --------------------------------------------------------------------------- the space
def test_space_maps_the_unit_cube_onto_the_ranges(cfg):
    sp = S.FitSpace.from_config(cfg["identify"]["free"], cfg["parameters"])
    lo, hi = sp.values(np.zeros(sp.dim)), sp.values(np.ones(sp.dim))
    for g in sp.groups:
        for k in g.keys:
            assert lo[k] == pytest.approx(g.lo) and hi[k] == pytest.approx(g.hi)
    u = sp.unit_of(cfg["parameters"])
    v = sp.values(u)
    for g in sp.groups:
        assert v[g.keys[0]] == pytest.approx(float(cfg["parameters"][g.keys[0]]["value"]))
    # a log group: the middle of the cube is the geometric mean
    g = next(g for g in sp.groups if g.log)
    assert g.value(0.5) == pytest.approx(math.sqrt(g.lo * g.hi))


@pytest.mark.parametrize("free, match", [
    ({"nope": {"range": [1.0, 2.0]}}, "'nope' is not a parameter"),
    ({"K_py": {"range": [2.0, 1.0]}}, "need lo < hi"),
    ({"h_G": {"range": [0.0, 0.3], "scale": "log"}}, "log scale needs lo > 0"),
    ({"N_0": {"range": [1.0, 2.0]}}, "derived"),
    ({"a": {"keys": ["L_t1"], "range": [1.0, 2.0]}, "b": {"keys": ["L_t1"], "range": [1.0, 2.0]}}, "already free"),
])
def test_space_refuses_bad_groups(cfg, free, match):
    with pytest.raises(ConfigError, match=match):
        S.FitSpace.from_config(free, cfg["parameters"])


def test_settings_refuse_an_unpublished_target(cfg):
    bad = dict(cfg["identify"], targets=["v_cr/III/linear"])
    with pytest.raises(ConfigError, match="not a published linear critical speed"):
        stage.IdentifySettings.from_config(bad)
    with pytest.raises(ConfigError, match="also a fit target"):
        stage.IdentifySettings.from_config(dict(cfg["identify"], predictions=["v_cr/I/linear"]))


# --------------------------------------------------------------------------- the vehicle
@pytest.mark.parametrize("case", ["I", "II"])
@pytest.mark.slow
def test_fast_critical_speed_equals_the_linear_stage(model, cfg, case):
    p = params.case_vector(cfg, case)
    ref = linear.run_linear(model, p, params.speed_grid(cfg["linear"]["rootlocus_kmh"]), cfg["linear"])
    v = critical_speed(model, p, SpeedWindow(tol_kmh=1e-4))
    assert v == pytest.approx(ref["summary"]["v_cr_kmh"], abs=0.01)
    # warm-started from a nearby guess: the same root
    assert critical_speed(model, p, SpeedWindow(tol_kmh=1e-4), guess_kmh=v + 30) == pytest.approx(v, abs=1e-3)


def test_fast_critical_speed_says_when_there_is_no_crossing(model_linear, p_I):
    with pytest.raises(NoCrossing, match="no oscillatory lateral eigenvalue crosses"):
        critical_speed(model_linear, p_I, SpeedWindow(60.0, 300.0, 20.0))


def test_speed_gradient_matches_differences(model_linear, cfg):
    """d v_cr / d u by eigenvalue perturbation against central differences of the root itself."""
    st = stage.IdentifySettings.from_config(cfg["identify"])
    sp = stage.space_of(st, cfg["parameters"])
    res = vehicle.SpeedTargets({"linear": model_linear}, cfg["parameters"], cfg["cases"], sp,
                               stage.targets(st), SpeedWindow(tol_kmh=1e-8))
    u = sp.unit_of(cfg["parameters"])
    J = res.jacobian(u)
    for i in (sp.names.index("K_py"), sp.names.index("conicity"), sp.names.index("k_creep")):
        h = 1e-4
        up, um = u.copy(), u.copy()
        up[i] += h
        um[i] -= h
        fd = (res.speeds(up) - res.speeds(um)) / (2 * h)
        np.testing.assert_allclose(J[:, i], fd, rtol=2e-3, atol=0.05)


@pytest.mark.parametrize("name", ["id1", "id2", "id3", "id4"])
@pytest.mark.slow
def test_frozen_identified_vehicles_reproduce_the_two_fitted_speeds(model_linear, cfg, name):
    """config/identified/<name>.yaml: the fit's solutions, frozen; the linear stage gives 377 and 644 km/h."""
    overlay = rh_config.read_yaml(IDENTIFIED / f"{name}.yaml")
    veh = frozen.identified_vehicles(cfg, IDENTIFIED)[name]
    fitted = stage.space_of(stage.IdentifySettings.from_config(cfg["identify"]), cfg["parameters"]).keys
    assert {veh["parameters"][k]["source"] for k in fitted} == {"ident"}
    assert set(overlay["parameters"]) == set(cfg["parameters"]) - set(frozen.SHARED)
    grid = params.speed_grid(cfg["linear"]["rootlocus_kmh"])
    for key in cfg["identify"]["targets"]:
        _, case, creep = key.split("/")
        r = linear.run_linear(model_linear, params.vector(params.resolve(veh["parameters"], veh["cases"][case])),
                              grid, cfg["linear"])
        assert r["summary"]["v_cr_kmh"] == pytest.approx(published.value(key), abs=0.05)
        assert r["summary"]["stable_below_v_cr"]


@pytest.mark.slow
def test_no_linear_critical_speed_depends_on_the_shared_parameters(model, cfg):
    """The flange's parameters, which the identified vehicles take from the config: every linear critical speed
    (either creep law, either case) is the same to the last bit when each is moved across its physical range;
    the creep saturation mu, which the vehicles keep, moves the heuristic ones."""
    grid = params.speed_grid(cfg["linear"]["rootlocus_kmh"])

    def v_cr(c, case):
        return linear.run_linear(model, params.case_vector(c, case), grid, cfg["linear"])["summary"]["v_cr_kmh"]

    moved = {"K_ry": 50.0e6, "delta": 5.0e-3, "flange_width": 1.0e-3, "mu": 0.15}
    assert set(moved) - {"mu"} == set(frozen.SHARED)
    for case in ("I", "II"):
        base = v_cr(cfg, case)
        for k, v in moved.items():
            c = copy.deepcopy(cfg)
            c["parameters"][k]["value"] = v
            if k in frozen.SHARED:
                assert v_cr(c, case) == base, (k, case)
            elif model.creep == "heuristic":
                assert abs(v_cr(c, case) - base) > 1.0, (k, case)


def _edited(cfg, **values):
    """``cfg`` with ``parameters.<k>`` or ``cases.<c>.<k>`` (given as ``c__k``) set to ``values``."""
    c = copy.deepcopy(cfg)
    for key, v in values.items():
        case, _, k = key.rpartition("__")
        (c["cases"][case] if case else c["parameters"])[k]["value"] = v
    return c


def test_a_config_edit_leaves_the_identified_vehicles_as_fitted(cfg):
    """A Case II damping or a printed mass edited in the config: every identified vehicle keeps the value it
    was fitted with, and says so; the flange's values are the config's in every run."""
    before = frozen.identified_vehicles(cfg, IDENTIFIED)
    edit = _edited(cfg, II__C_sx=12.0e3, m_c=36.0e3, delta=8.0e-3)
    after = frozen.identified_vehicles(edit, IDENTIFIED)
    fitted = stage.space_of(stage.IdentifySettings.from_config(cfg["identify"]), cfg["parameters"]).keys
    for name, veh in after.items():
        assert veh["cases"]["II"]["C_sx"]["value"] == before[name]["cases"]["II"]["C_sx"]["value"] == 10.0e3
        assert veh["parameters"]["m_c"]["value"] == 34.0e3
        assert veh["parameters"]["delta"]["value"] == 8.0e-3 != before[name]["parameters"]["delta"]["value"]
        assert params.resolve(veh["parameters"], veh["cases"]["I"]) == {
            **params.resolve(before[name]["parameters"], before[name]["cases"]["I"]), "delta": 8.0e-3}
        assert frozen.differences(veh, edit, fitted) == [
            {"key": "parameters.m_c", "frozen": 34.0e3, "config": 36.0e3},
            {"key": "cases.II.C_sx", "frozen": 10.0e3, "config": 12.0e3}]
        assert frozen.differences(before[name], cfg, fitted) == []


def test_the_report_says_which_frozen_values_the_config_has_otherwise():
    from railhunt.identify import render

    d = [{"key": "cases.II.C_sx", "frozen": 10.0e3, "config": 12.0e3}]
    fr = {"id1": {"differs_from_config": d}, "id2": {"differs_from_config": d}, "id3": {"differs_from_config": []}}
    assert render.frozen_edits(fr) == (
        "The identified vehicles keep the values they were fitted with, which the config now has otherwise: "
        "cases.II.C_sx = 10000 in id1, id2 (the config: 12000). The fit above is the config's; to run its "
        "solutions, freeze them again (`docs/parameters.md`).")
    assert render.frozen_edits({"id1": {"differs_from_config": []}}) == ""


def _write_overlay(tmp_path, cfg, drop=(), add=None):
    """id1's frozen overlay with ``drop`` (``parameters.k`` or ``cases.c.k``) removed and ``add`` merged in."""
    o = rh_config.read_yaml(IDENTIFIED / "id1.yaml")
    for d in drop:
        *where, k = d.split(".")
        node = o
        for w in where:
            node = node[w]
        del node[k]
    o = rh_config.deep_merge(o, add or {})
    (tmp_path / "id1.yaml").write_text(yaml.safe_dump(o))
    return {**cfg, "identify": {**cfg["identify"], "runs": ["id1"]}}


@pytest.mark.parametrize("drop, add, match", [
    (["parameters.m_c"], None, r"id1.yaml: parameters: no m_c: an identified vehicle holds every parameter but "
                               r"K_ry, delta, flange_width"),
    (["cases.II.C_sx"], None, r"id1.yaml: cases.II: no C_sx: an identified vehicle holds the dampings"),
    (["cases"], None, r"id1.yaml: cases.I: no C_pz, C_sx, C_sy, C_sz"),
    ([], {"parameters": {"delta": {"value": 8.0e-3, "source": "std"}}},
     r"id1.yaml: parameters.delta: no linear critical speed depends on it"),
    ([], {"analysis": {"cases": ["I"]}}, r"id1.yaml: an identified overlay holds `run: id1`, `parameters` and "
                                         r"`cases` only, got keys \['analysis', 'cases', 'parameters', 'run'\]"),
    ([], {"parameters": {"m_c": {"value": -1.0}}}, r"identify.runs: id1: .*parameters.m_c.value = -1.0"),
])
def test_an_incomplete_or_wrong_frozen_overlay_is_refused(tmp_path, cfg, drop, add, match):
    c = _write_overlay(tmp_path, cfg, drop, add)
    with pytest.raises(ConfigError, match=match):
        frozen.identified_vehicles(c, tmp_path)


def test_the_fit_refuses_a_parameter_no_critical_speed_depends_on(cfg):
    st = stage.IdentifySettings.from_config({**cfg["identify"], "free": {"K_ry": {"range": [5.0e6, 50.0e6]}}})
    with pytest.raises(ConfigError, match=r"identify.free: 'K_ry': no linear critical speed depends on it"):
        stage.space_of(st, cfg["parameters"])


def test_an_overlay_written_by_the_fit_reads_back_as_the_same_vehicle(tmp_path, cfg):
    """``overlay_text`` writes the fitted values to six digits and every other value exactly (1e+07, .inf)."""
    st = stage.IdentifySettings.from_config(cfg["identify"])
    space = stage.space_of(st, cfg["parameters"])
    u = np.linspace(0.1, 0.9, space.dim)
    u[space.names.index("K_px")] = space.groups[space.names.index("K_px")].unit(1.0e7)
    sol = {"rank": 0, "start": 3, "values": space.values(u), "speeds_kmh": {"v_cr/I/linear": 377.0}}
    (tmp_path / "id1.yaml").write_text(stage.overlay_text("id1", sol, space, cfg["parameters"], cfg["cases"]))
    veh = frozen.identified_vehicles({**cfg, "identify": {**cfg["identify"], "runs": ["id1"]}}, tmp_path)["id1"]
    for k, e in cfg["parameters"].items():
        if k in space.keys:
            assert veh["parameters"][k]["value"] == pytest.approx(sol["values"][k], rel=5e-6)
            assert veh["parameters"][k]["source"] == "ident"
        else:
            assert veh["parameters"][k] == e, k
    assert veh["parameters"]["K_px"]["value"] == 1.0e7
    assert veh["parameters"]["R_y"]["value"] == math.inf
    assert veh["cases"] == cfg["cases"]


@pytest.mark.parametrize("v, digits, text", [
    (1.0e7, 6, "1.0e+07"), (6446620.3, 6, "6.44662e+06"), (34000.0, None, "34000.0"), (1.0e-5, None, "1.0e-05"),
    (math.inf, None, ".inf"), (0.0091, None, "0.0091"), (34000, None, "34000"), ("derived", None, "derived")])
def test_yaml_numbers_read_back_as_numbers(v, digits, text):
    assert frozen.yaml_number(v, digits) == text
    assert yaml.safe_load(text) == (v if digits is None else float(f"{v:.6g}"))


# --------------------------------------------------------------------------- the comparison
def _summary(v_cr=None, table1=None, **case):
    pc = {f"{c}/{k}": runsummary.case_summary() for c in ("I", "II") for k in ("linear", "heuristic")}
    for ck, v in (v_cr or {}).items():
        pc[ck]["v_cr_kmh"] = v
    for ck, d in case.items():
        pc[ck.replace("_", "/")].update(d)
    return {"per_case": pc, "table1": table1}


def test_ours_picks_the_like_for_like_numbers():
    s = _summary({"I/linear": 377.0}, I_linear={"v_nl_order2_kmh": 300.0, "v_nl_orbits_kmh": 312.0,
                                                  "hopf_criticality": "degenerate", "n_branches": 4})
    assert runsummary.ours(s, "v_cr/I/linear") == 377.0
    assert runsummary.ours(s, "v_nl/I/linear") == 300.0  # the second approximation's fold, as in the paper
    assert runsummary.ours(s, "hopf/I/linear") == "degenerate"
    assert runsummary.ours(s, "branches/I/linear") == 4
    assert runsummary.ours(s, "v_cr/II/linear") is None


def test_table1_cycles_are_matched_by_amplitude():
    rows = [{"speed": "paper 525.5", "v_kmh": 525.5, "cycle": 1.0, "y_max_sim_m": 0.0108, "y_max_first_m": None,
             "err_first_pct": None, "y_max_second_m": 0.0125, "err_second_pct": 15.7},
            {"speed": "paper 550", "v_kmh": 550.0, "cycle": 1.0, "y_max_sim_m": 0.0021, "y_max_first_m": 0.0030,
             "err_first_pct": 42.0, "y_max_second_m": 0.00215, "err_second_pct": 2.4}]
    s = _summary(table1=rows)
    assert runsummary.ours(s, "table1/525.5/II/direct") == 0.0108
    assert runsummary.ours(s, "table1/525.5/I/direct") == "no such cycle"  # 10.8 mm is not the 1.7 mm cycle
    assert runsummary.ours(s, "table1/525.5/II/first") == "not found"
    assert runsummary.ours(s, "table1/550/I/second_err") == 2.4
    assert runsummary.ours(s, "table1/err1_max") == 42.0
    assert runsummary.ours(s, "table1/err2_max") == 15.7


def test_every_published_number_gets_a_row_with_a_cause():
    base = _summary({"I/linear": 377.0, "I/heuristic": 368.18, "II/linear": 352.57, "II/heuristic": 349.91},
                    I_linear={"v_nl_order2_kmh": 298.9, "v_nl_orbits_kmh": 312.16,
                              "order2_over_order1_in_contact": 0.6})
    ids = {"id1": _summary({"I/linear": 377.0, "I/heuristic": 374.0, "II/linear": 644.0, "II/heuristic": 642.0}),
           "id2": _summary({"I/linear": 377.0, "I/heuristic": 360.0, "II/linear": 644.0, "II/heuristic": 630.0})}
    sens = {"swapped": [{"case": "II", "key": "C_sx", "value": 200e3, "from_case": "I", "v_cr_kmh": 552.2,
                         "change_kmh": 199.6}],
            "saturation_at_rest": {"I": {"alpha": 0.9874, "v_cr_linear_scaled_kmh": 369.0},
                                   "II": {"alpha": 0.99, "v_cr_linear_scaled_kmh": 350.5}}}
    ev = comparison.Evidence(sensitivity=sens, k_creep=0.83158)
    rs = {r.key: r for r in comparison.rows(base, ids, ev, targets=["v_cr/I/linear", "v_cr/II/linear"])}
    assert set(rs) == set(published.BY_KEY)
    assert rs["v_cr/I/heuristic"].difference == pytest.approx(-7.82)
    c = rs["v_cr/I/heuristic"].cause
    assert "alpha = 0.9874" in c and "369.00" in c and "explains 8.00 of the 8.82" in c
    assert "stay below it (360.00 to 374.00, nearest 2.00 away)" in c
    assert rs["v_cr/II/linear"].identified["median"] == 644.0
    assert "Fitted by the identification" in rs["v_cr/II/linear"].cause
    assert "C_sx" in rs["v_cr/II/linear"].cause and "552.20" in rs["v_cr/II/linear"].cause
    v = rs["v_nl/I/linear"].cause
    assert "312.16" in v and "-13.3 km/h from the expansion" in v and "-54.8 km/h" in v
    assert v.startswith("Like for like: the fold of our second approximation")
    # a v_nl at a torus bifurcation is not called a fold; a missing one says what was looked for
    base["per_case"]["I/linear"]["v_nl_order2_kind"] = "hopf"
    base["per_case"]["I/heuristic"].update(v_nl_order2_kmh=None, v_nl_orbits_kmh=None)
    rs = {r.key: r for r in comparison.rows(base, ids, ev, targets=["v_cr/I/linear", "v_cr/II/linear"])}
    assert rs["v_nl/I/linear"].cause.startswith("Our second approximation's stable flange-contact cycles begin at a "
                                                "torus bifurcation")
    assert "no stable segment of flange-contact cycles beginning in the branch window" in \
        rs["v_nl/I/heuristic"].cause
    md = "\n".join(comparison.markdown(list(rs.values()), with_identified=True))
    assert "| linear critical (hunting) speed, Case I, linear creep (km/h) |" in md
    assert "identified vehicles: median [range]" in md
    assert "withheld" not in md


def test_no_tracked_file_refers_outside_the_repository():
    """A user's clone has nothing beside it: no tracked file may point at the shared inputs next to the
    development clone or at an absolute work path."""
    import subprocess

    out = subprocess.run(["git", "grep", "-n", "-I", "-E", r"\.\./shared|/work/(shared|main|wt)", "--", "."],
                         cwd=REPO, capture_output=True, text=True)
    if out.returncode == 128:
        pytest.skip("not a git checkout")
    assert out.stdout == "", f"tracked files refer outside the repository:\n{out.stdout}"



def test_one_solution_claims_nothing_about_identifiability():
    from railhunt.identify import render

    ident = {"n_distinct_verified": 1, "free": [{"name": "K_py"}, {"name": "conicity"}],
             "targets": {"v_cr/I/linear": 377.0, "v_cr/II/linear": 644.0}, "tol_kmh": 0.01,
             "identifiability": [{"parameter": "K_py", "span": 0.0}, {"parameter": "conicity", "span": 0.0}],
             "predictions": {}}
    first = render.findings(ident, {})[0]
    assert "one solution says nothing about identifiability" in first and "do not identify" not in first
    ident.update(n_distinct_verified=3, identifiability=[{"parameter": "K_py", "span": 0.9},
                                                         {"parameter": "conicity", "span": 0.2}])
    first = render.findings(ident, {})[0]
    assert "1 of the 2 free parameters span more than half their range over them (K_py)" in first
    assert first.endswith("two critical speeds do not identify the vehicle.")


def test_run_summary_of_a_table_with_nan_cells_is_valid_json(tmp_path):
    """table1.csv writes nan where a cycle has no amplitude; the run summary holds no number there (None)."""
    import json

    from railhunt import runsummary

    rows = [{"speed": "paper 525.5", "v_kmh": "525.5", "cycle": "1", "y_max_sim_m": "nan", "err_first_pct": ""}]
    out = runsummary.from_parsed({}, rows)
    assert out["table1"][0]["y_max_sim_m"] is None and out["table1"][0]["v_kmh"] == 525.5
    json.dumps(out, allow_nan=False)


def _two_predictions(n: int) -> dict:
    free = [{"name": k, "keys": [k], "baseline": b, "range": r, "scale": "log"}
            for k, b, r in (("K_py", 5e6, (5e5, 1e7)), ("conicity", 0.025, (0.01, 0.3)))]
    return {"n_distinct_verified": n, "free": free,
            "targets": {"v_cr/I/linear": 377.0, "v_cr/II/linear": 644.0}, "tol_kmh": 0.01,
            "identifiability": [{"parameter": "K_py", "span": 0.9}, {"parameter": "conicity", "span": 0.2}],
            "predictions": {"v_cr/I/heuristic": {"n": n, "median": 366.94, "min": 336.2, "max": 376.04,
                                                 "paper": 376},
                            "v_cr/II/heuristic": {"n": n, "median": 642.57, "min": 591.4, "max": 703.46,
                                                  "paper": 641}}}


def test_the_report_findings_sum_up_the_identification_in_one_statement():
    """The findings hold one statement of the identification; its section lists the statements one by one (the
    report said each of them twice, twenty lines apart)."""
    from railhunt.identify import render

    assert render.summary(_two_predictions(20)) == (
        "The identification (next section): 20 distinct vehicles reproduce both fitted speeds: two critical speeds "
        "do not identify the vehicle; not fitted, they predict v_cr/I/heuristic = 366.9 km/h (median; 336.2 to 376.0 "
        "over the 20 vehicles; paper 376) and v_cr/II/heuristic = 642.6 km/h (median; 591.4 to 703.5 over the 20 "
        "vehicles; paper 641).")
    one = render.summary(_two_predictions(1))
    assert one.startswith("The identification (next section): 1 vehicle reproduces both fitted speeds (one "
                          "solution says nothing about identifiability); not fitted, it predicts ")
    assert "v_cr/I/heuristic = 366.9 km/h (paper 376)" in one
    none = {**_two_predictions(0), "predictions": {}}
    assert render.summary(none) == ("The identification (next section) found no vehicle inside the physical ranges "
                                    "that reproduces both fitted speeds.")
    section = "\n".join(render.markdown({**_two_predictions(20), "n_starts": 32, "n_converged": 20, "status": "ok",
                                         "solutions": []}, {}, []))
    for finding in render.findings(_two_predictions(20), {}):
        assert section.count(finding) == 1


def test_a_prediction_from_one_vehicle_has_no_median():
    from railhunt.identify import render

    found = render.findings(_two_predictions(1), {})
    assert "Predicted, not fitted: v_cr/I/heuristic = 366.9 km/h (one vehicle) against the paper's 376." in found
    assert not any("over the 1 vehicles" in f for f in found)


def test_the_fit_sentence_counts_one_solution_in_the_singular():
    from railhunt.identify import render

    def fit_line(n):
        ident = {**_two_predictions(n), "n_starts": 2, "n_converged": n, "status": "ok", "solutions": []}
        return render.markdown(ident, {}, [])[2]

    assert "1 converged, 1 distinct solution confirmed by the linear stage itself" in fit_line(1)
    assert "20 converged, 20 distinct solutions confirmed by the linear stage itself" in fit_line(20)
