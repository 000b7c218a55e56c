"""The validation stage's pure pieces: branch crossings, modal amplitudes, criteria, Table 1 speeds, comparison."""

import math

import numpy as np
import pytest

from railhunt import compare, params, validate


def row(v, a1, theta=0.0, stable=True, branch=0, piece=0, point_type="regular", y=None):
    return {"v_kmh": v, "a1": a1, "a2": 0.5 * a1, "theta": theta, "y_max_m": a1 if y is None else y,
            "stable": stable, "branch": branch, "piece": piece, "chart": 0, "point_type": point_type}


def test_crossings_interpolate_within_a_piece_and_skip_stability_changes():
    rows = [row(300, 0.004), row(320, 0.006), row(340, 0.010, stable=False),  # stability changes in 320-340
            row(310, 0.008, branch=1), row(330, 0.012, branch=1)]  # branch 0 -> 1 is no segment
    out = validate.crossings(rows, 310.0)
    assert [(q["branch"], round(q["a1"], 12)) for q in out] == [(0, 0.005), (1, 0.008)]
    assert out[0]["a2"] == pytest.approx(0.0025) and out[0]["y_max_m"] == pytest.approx(0.005)
    assert [q["branch"] for q in validate.crossings(rows, 330.0)] == [1]  # an end of branch 1's segment
    assert validate.crossings(rows, 335.0) == []  # only the skipped segment brackets it
    assert validate.crossings(rows, 310.0, stable=False) == []


def test_crossings_take_theta_on_the_shorter_arc():
    rows = [row(300, 0.004, theta=math.pi - 0.1), row(320, 0.004, theta=-math.pi + 0.1)]
    (q,) = validate.crossings(rows, 310.0)
    assert math.remainder(q["theta"] - math.pi, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_crossings_skip_failed_rows():
    rows = [row(300, 0.004), row(320, 0.006, point_type="failed")]
    assert validate.crossings(rows, 310.0) == []

@pytest.mark.parametrize("kind", ["hopf", "fold", "fold_degenerate", "hopf_eq", "branch_point"])
def test_crossings_give_a_segment_ending_at_a_bifurcation_the_stability_of_its_other_end(kind):
    # the bifurcation row's own flag is the rounding of a zero eigenvalue: either value must give the same segment
    for flag in (True, False):
        rows = [row(300, 0.004, stable=True), row(320, 0.006, stable=flag, point_type=kind),
                row(340, 0.010, stable=False)]
        assert [(q["stable"], round(q["a1"], 12)) for q in validate.crossings(rows, 310.0)] == [(True, 0.005)]
        assert [(q["stable"], round(q["a1"], 12)) for q in validate.crossings(rows, 330.0)] == [(False, 0.008)]
        assert validate.crossings(rows, 310.0, stable=False) == []
    # two bifurcation rows with different flags: nothing is known of the segment between them
    rows = [row(300, 0.004, stable=True, point_type="fold"), row(320, 0.006, stable=False, point_type=kind)]
    assert validate.crossings(rows, 310.0) == []
    rows[1]["stable"] = True
    assert [q["stable"] for q in validate.crossings(rows, 310.0)] == [True]



def test_phase_distance_is_invariant_under_a_common_phase():
    rng = np.random.default_rng(1)
    A = rng.normal(size=2) + 1j * rng.normal(size=2)
    assert validate.phase_distance(A, A * np.exp(0.7j)) == pytest.approx(0.0, abs=1e-12)
    B = A * np.exp(0.3j) + np.array([1e-3, 0.0])
    c = np.linspace(0, 2 * np.pi, 200001)
    brute = np.min(np.linalg.norm(A[:, None] * np.exp(1j * c)[None, :] - B[:, None], axis=0))
    d = validate.phase_distance(A, B)
    assert d <= brute < 1e-3 and d == pytest.approx(brute, rel=1e-4)  # the exact minimum, below the grid's
    assert validate.phase_distance(A, np.zeros(2)) == pytest.approx(np.linalg.norm(A))


class _Sys:
    def __init__(self, n):
        self.chi_sel_T = np.eye(2, n)


def test_modal_amplitudes_recover_the_first_harmonic():
    """x(t) = x_eq + 2 Re(A e^{i w t}) + a second harmonic: the mean over whole periods returns A."""
    period, A = 0.5, np.array([0.003 * np.exp(0.4j), 0.001])
    t = np.arange(0.0, 10 * period, period / 200)
    x_eq = np.array([0.01, -0.02, 0.3])
    w = 2 * np.pi / period
    xi = 2 * np.real(A[:, None] * np.exp(1j * w * t)[None, :]) + 1e-4 * np.cos(2 * w * t)[None, :]
    x = x_eq[None, :] + np.vstack([xi, np.zeros_like(t)]).T
    got = validate.modal_amplitudes(_Sys(3), x_eq, t, x, period)
    assert np.allclose(got, A, atol=1e-6)


def test_amplitudes_of_a_table_point_follow_eq_21b():
    A = validate.amplitudes_of({"a1": 0.004, "a2": 0.002, "theta": 0.5})
    assert A[0] == pytest.approx(0.002 * np.exp(0.5j)) and A[1] == pytest.approx(0.001)


def test_table1_pairs_cycles_by_their_complex_amplitudes_one_to_one():
    """An identified vehicle at 525.5 km/h (Case II, heuristic creep; branch tables at 525.5 km/h, amplitudes in m):
    in phase and in antiphase, the two modes' amplitudes are alike, y_max is not (11.7 against 0.2 mm). Paired by
    a1 and a2 alone, both second-order cycles went to the in-phase first-order one (a 6138 % "error")."""
    def cyc(a1, a2, theta, y):
        return {"a1": a1 * 1e-3, "a2": a2 * 1e-3, "theta": theta, "y_max_m": y * 1e-3}

    first = [cyc(5.847, 5.835, 0.007, 11.681), cyc(6.096, 5.941, -3.122, 0.196), cyc(11.832, 0.120, 2.745, 11.723)]
    second = [cyc(5.272, 5.293, 0.005, 10.769), cyc(5.500, 5.394, -3.124, 0.140)]
    pairs = validate.pair_cycles(second, first)
    assert [(q1, q2) for q1, q2 in pairs] == [(first[0], second[0]), (first[1], second[1]), (first[2], None)]
    # one to one: a first-order cycle nearest to two second-order ones is paired with the nearer only
    twin = [second[0], cyc(5.30, 5.30, 0.005, 10.8)]
    pairs = validate.pair_cycles(twin, first[:1])
    assert [q1 is not None for q1, _ in pairs] == [False, True] and len(pairs) == 2
    # beyond the tolerance no pair: each is listed alone
    pairs = validate.pair_cycles([cyc(8.0, 8.0, 0.0, 15.0)], first[:1])
    assert pairs == [(None, pairs[0][1]), (first[0], None)]
    assert validate.pair_cycles([], []) == []


def test_a_cycle_on_two_overlapping_pieces_is_one_cycle():
    q = {"a1": 0.0339, "a2": 0.0335, "theta": -3.088, "y_max_m": 0.0018}
    shifted = dict(q, theta=q["theta"] + 1e-9)  # the same root from the other piece
    other = dict(q, theta=2.856)
    assert validate.distinct_cycles([q, shifted, other]) == [q, other]
    assert validate.distinct_cycles([]) == []


def test_relative_speeds_keep_the_place_between_v_nl_and_v_cr():
    rel = validate.relative_speeds([480.0, 560.5, 641.0], 480.0, 641.0, 330.0, 350.0)
    assert rel == pytest.approx([330.0, 340.0, 350.0])


def test_sample_speeds_start_on_the_step_grid():
    assert params.sample_speeds((260.0, 360.0), 25.0).tolist() == [275.0, 300.0, 325.0, 350.0]


def test_spectrum_margin():
    f = np.linspace(0.0, 20.0, 2001)
    db = np.full_like(f, -100.0)
    for k, level in ((1, 0.0), (2, -45.0), (3, -31.0)):
        db[np.argmin(abs(f - 2.0 * k))] = level
    assert validate.spectrum_margin_db(f, db, 2.0) == pytest.approx(31.0)


def test_pick_examples_spread_over_branches_and_exclude_diverged():
    pts = [{"stable": i % 2 == 0, "v_kmh": 300.0 + i, "y_max_m": 0.001 * i, "branch": i % 3, "held": True,
            "status": "diverged" if i == 4 else "cycle"} for i in range(12)]
    ex = validate.pick_examples(pts, 2)
    assert len(ex["stable"]) == len(ex["unstable"]) == 2
    assert 4 not in ex["stable"]
    assert all(pts[i]["stable"] for i in ex["stable"]) and not any(pts[i]["stable"] for i in ex["unstable"])
    assert len({pts[i]["branch"] for i in ex["stable"]}) == 2


def test_settings_from_config_ignores_unknown_keys_and_keeps_types():
    vs = validate.ValidateSettings.from_config({"order": 1, "check_s": 12.5, "examples": 3})
    assert vs.order == 1 and vs.check_s == 12.5


def test_approximation_errors_pair_each_exact_cycle_with_the_nearest_stable_state():
    orbits = [{"v_kmh": 310.0, "y_max_m": 0.0052, "stable": True},
              {"v_kmh": 310.0, "y_max_m": 0.0030, "stable": False},  # unstable exact cycles are not compared
              {"v_kmh": 400.0, "y_max_m": 0.0090, "stable": True}]
    branches = {1: [row(300, 0.004), row(320, 0.006), row(300, 0.009, branch=1), row(320, 0.011, branch=1)],
                2: [row(300, 0.010), row(320, 0.012)]}
    errs = compare.approximation_errors(orbits, branches)
    e1 = [e for e in errs if e["order"] == 1]
    assert [e["v_kmh"] for e in e1] == [310.0, 400.0]
    assert e1[0]["y_max_approx_m"] == pytest.approx(0.005) and e1[0]["rel_error"] == pytest.approx(-0.2 / 5.2)
    assert e1[1]["rel_error"] is None and e1[1]["note"]  # no counterpart at 400 km/h: recorded, not dropped
    s = compare.summary(errs)
    assert s["order1"]["n"] == 2 and s["order1"]["not_found"] == 1
    assert s["order2"]["median_abs_rel_error"] == pytest.approx(0.011 / 0.0052 - 1)
    # the two compared exact cycles are not consecutive rows (an unstable one lies between): two segments
    assert [e["segment"] for e in e1] == [1, 2]
