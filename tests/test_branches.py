"""Steady states of the modulation equations followed by continuation (railhunt.branches)."""

import json
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from railhunt import branches, tables
from railhunt import continuation as ct
from railhunt.multiscale import steady
from railhunt.multiscale.system import ModalSystem


def bautin(mu):
    """dr/dt = r (mu + r^2 - r^4), dtheta/dt = 1 as an oscillator (x = r cos, y = r sin)."""
    def f(X):
        r2 = X[:, 0] ** 2 + X[:, 1] ** 2
        return (r2 - r2**2)[:, None] * X

    phi, chi = np.array([1.0, -1j]), np.array([0.5, 0.5j])  # chi^T phi = 1, phi[x] = 1
    return ModalSystem(np.array([mu + 1j, mu - 1j]), np.c_[phi, phi.conj()], np.c_[chi, chi.conj()], 1.0, f)


SETTINGS = branches.BranchSettings(
    v_range_kmh=(-0.5, 0.3), n_phase=16, a_min_m=1e-3, a_scale_m=0.1, lam_scale_kmh=0.1, hopf_seed_m=0.02,
    seed_speeds_kmh=(-0.1,), seed_a1_m=(1.0, 0.3), ds=0.05, ds_min=1e-7, ds_max=0.3, max_steps=400, tol=1e-9,
    xtol=1e-6, dedup_tol=1e-4, fold_tol_kmh=1e-6, diagnostics_order=2,
)


def bautin_modes(mu):
    return SimpleNamespace(lam=np.array([mu + 1j, mu - 1j]))


def run_bautin(settings=SETTINGS, flange=0.5, **kw):
    """branches.run on the Bautin oscillator at order 1 (v_cr 0, the monitored state x)."""
    return branches.run(bautin, bautin_modes, 1, settings, flange=flange, v_cr=0.0, monitor_index=0, **kw)


@pytest.fixture(scope="module")
def bautin_run():
    return run_bautin()


@pytest.mark.slow
def test_bautin_hopf_and_fold(bautin_run):
    rows, s = bautin_run
    assert s["n_branches"] == 1
    assert s["hopf_points"][0]["criticality"] == "subcritical"
    assert abs(s["labels"]["A"]["v_kmh"]) < 1e-9
    B = s["labels"]["B"]
    assert abs(B["v_kmh"] + 0.25) < 1e-7  # fold at mu = -1/4
    assert abs(B["y_max_m"] ** 2 - 0.5) < 1e-6  # r^2 = 1/2 there
    assert abs(s["v_nl_kmh"] + 0.25) < 1e-7
    # below the Hopf point: one stable and one unstable cycle for -1/4 < mu < 0
    assert s["coexisting_below_v_cr"]["total"] == 2
    assert s["coexisting_below_v_cr"]["stable"] == 1 and s["coexisting_below_v_cr"]["unstable"] == 1
    seeds = s["seeds"]["counts"]
    assert seeds.get("new") == 1 and sum(seeds.values()) == 3  # Hopf seed + 2 grid seeds, none lost


def test_a_fold_turns_the_speed_only_as_an_extreme_of_its_neighbours():
    lam, ok = np.array([3.0, 1.0, 2.0, 1.5, 1.8]), np.ones(5, bool)
    assert branches.turns_there(lam, ok, 1, "min", 1e-4) is True
    assert branches.turns_there(lam, ok, 2, "max", 1e-4) is True
    assert branches.turns_there(lam, ok, 3, "min", 1e-4) is True
    # a sign change of dlam/ds at a corner: the row lies between its neighbours in speed
    corner = np.array([523.33, 520.0155, 520.2250, 520.9694])
    assert branches.turns_there(corner, np.ones(4, bool), 2, "min", 1e-4) is False
    assert branches.turns_there(corner, np.ones(4, bool), 2, "min", 0.3) is True  # within the tolerance
    assert branches.turns_there(lam, ok, 0, "min", 1e-4) is None  # no neighbour before
    ok[2] = False
    assert branches.turns_there(lam, ok, 1, "min", 1e-4) is None  # a failed neighbour


def test_fold_prominence_separates_turning_points_from_rounding_on_a_vertical_segment():
    """A linear-creep branch leaves its Hopf point vertically (speed constant to rounding), bends in flange
    contact, turns at a fold and comes back: the sign changes of dlam/ds on the vertical part and at its bend
    have the prominence of the rounding whichever way the last bits fall; the fold has its full turn."""
    rng = np.random.default_rng(1)
    v = 354.1715764 + 1e-7 * rng.standard_normal(12)  # the vertical segment: 12 rows at the Hopf speed
    lam = np.concatenate([v, [354.0, 352.5, 351.0, 350.861, 351.2, 353.0, 356.0]])
    ok = np.ones(lam.size, bool)
    tol = 1e-4
    fold = int(np.argmin(lam))
    assert branches.fold_prominence(lam, ok, fold, "min", tol) == pytest.approx(354.1715764 - 350.861, abs=1e-6)
    wiggles = [i for i in range(1, 11) if (lam[i] - lam[i - 1]) * (lam[i + 1] - lam[i]) < 0]
    assert wiggles  # the rounding makes sign changes of dlam/ds ...
    for i in wiggles:  # ... of no prominence, max or min
        turn = "max" if lam[i] > lam[i - 1] else "min"
        assert branches.fold_prominence(lam, ok, i, turn, tol) < 1e-6
    # the bend: the last vertical row read as a "max" where the branch turns to lower speeds
    assert branches.fold_prominence(lam, ok, 11, "max", tol) < 1e-6
    # a corner between its neighbours (dlam/ds changes sign without the speed turning) has none
    corner = np.array([523.33, 520.0155, 520.2250, 520.9694])
    assert branches.fold_prominence(corner, np.ones(4, bool), 2, "min", tol) == 0.0
    # failed rows are stepped over; a failed row itself has no prominence
    ok2 = ok.copy()
    ok2[fold - 1] = False
    assert branches.fold_prominence(lam, ok2, fold, "min", tol) == pytest.approx(354.1715764 - 350.861, abs=1e-6)
    assert branches.fold_prominence(lam, ok2, fold - 1, "min", tol) == 0.0


@pytest.mark.slow
def test_a_fold_smaller_than_fold_tol_gives_v_nl_and_one_below_rounding_does_not(monkeypatch):
    """The Bautin fold turns the speed by 0.25: with fold_tol above that it is a minor fold, still v_nl and B
    (a vertical linear-creep branch that bends 0.002 km/h below v_cr has v_nl there), not a fold of branch II;
    below FOLD_NOISE_KMH it is rounding and gives no v_nl."""
    _, s = run_bautin(replace(SETTINGS, fold_tol_kmh=0.3))
    (fold,) = [d for d in s["special_points"] if d["kind"] == "fold"]
    assert fold["minor"] and not fold.get("degenerate") and fold["label"] == "B"
    assert abs(s["v_nl_kmh"] + 0.25) < 1e-6 and "C" not in s["labels"]
    monkeypatch.setattr(branches, "FOLD_NOISE_KMH", 0.3)
    _, s = run_bautin()
    (fold,) = [d for d in s["special_points"] if d["kind"] == "fold"]
    assert fold["degenerate"] and s["v_nl_kmh"] is None and "B" not in s["labels"]


@pytest.mark.slow
def test_seed_max_step_reaches_the_seeds_newton():
    """branches.seed_max_step_m caps the grid seeds' Newton steps (0: full steps): the Bautin problem's grid
    seeds lie 0.2-0.7 from their roots (a_scale 0.1), which full steps reach in seed_max_iter = 30 iterations and
    steps of 1e-3 do not (the run stalls or ends)."""
    grid = lambda s: [e for e in s["seeds"]["not_followed"] if e["label"].startswith("grid")]  # noqa: E731
    _, s = run_bautin()
    assert not any(e["status"] == "newton_failed" for e in grid(s))
    _, s = run_bautin(replace(SETTINGS, seed_max_step_m=1e-3))
    failed = grid(s)
    assert len(failed) == 2 and all(e["status"] == "newton_failed" for e in failed)


@pytest.mark.slow
def test_chord_corrector_reaches_the_continuation_and_finds_the_same_fold():
    """branches.chord_corrector switches the continuation's corrector (FollowSettings.chord): on the Bautin
    branch the same fold, v_nl and labels as with Newton, the branch sampled at other points. With tol 1e-8:
    SETTINGS' 1e-9 is below this residual's rounding floor near the fold (max|G| stalls at 4e-9 there), which
    the Newton run's points happen to miss and the chord run's bracket does not (the fold is then unlocated)."""
    assert SETTINGS.follow_settings().chord is False
    newton = replace(SETTINGS, tol=1e-8)
    chord = replace(newton, chord_corrector=True)
    assert chord.follow_settings().chord is True
    rows_n, s_n = run_bautin(newton)
    rows_c, s_c = run_bautin(chord)
    assert s_c["v_nl_kmh"] == pytest.approx(s_n["v_nl_kmh"], abs=1e-9) and abs(s_c["v_nl_kmh"] + 0.25) < 1e-6
    assert sorted(s_c["labels"]) == sorted(s_n["labels"])
    assert [r["v_kmh"] for r in rows_c] != [r["v_kmh"] for r in rows_n]


@pytest.mark.slow
def test_a_fold_on_two_overlapping_pieces_of_one_branch_counts_once(monkeypatch):
    """Two pieces of one branch that cover the same stretch list its fold twice, the second marked as the first's
    duplicate; v_nl has one candidate there (the labels of branch II count each fold once)."""
    real = branches.trace

    def twice(*a, **k):
        traced = real(*a, **k)
        p = traced.pieces[0]
        traced.pieces.append(branches.Piece(p.branch, p.pivot, p.id))
        return traced

    monkeypatch.setattr(branches, "trace", twice)
    _, s = run_bautin()
    folds = [d for d in s["special_points"] if d["kind"] == "fold"]
    assert len(folds) == 2 and folds[1]["duplicate_of"] == s["special_points"].index(folds[0])
    # the full turn of the fold at -1/4, to the branch's end at a_min near the Hopf point
    assert "duplicate_of" not in folds[0] and folds[0]["prominence_kmh"] == pytest.approx(0.25, abs=1e-5)
    assert len(s["v_nl_candidates"]) == 1 and abs(s["v_nl_kmh"] + 0.25) < 1e-7


def test_bautin_fold_turns_and_is_labelled(bautin_run):
    _, s = bautin_run
    (fold,) = [d for d in s["special_points"] if d["kind"] == "fold"]
    assert fold["turning"] is True and fold["label"] == "B"


@pytest.mark.slow
def test_bautin_stability_by_lyapunov(bautin_run):
    rows, _ = bautin_run
    checked = 0
    for r in rows:
        if r["point_type"] != "regular":
            continue
        a2 = r["a1"] ** 2
        # on the branch mu = -a^2 + a^4; d(da/dt)/da = 2 a^2 (1 - 2 a^2) < 0 iff a^2 > 1/2
        assert abs(r["v_kmh"] - (-a2 + a2**2)) < 1e-9
        if abs(a2 - 0.5) > 1e-3:
            assert r["stable"] == (a2 > 0.5)
            checked += 1
    assert checked > 10


@pytest.mark.slow
def test_branch_table_roundtrip(bautin_run, tmp_path):
    rows, s = bautin_run
    path = tmp_path / "branches_order1.csv"
    tables.write_branches(path, rows, param_hash="abc")
    back = tables.read_branches(path)
    assert list(back[0])[:8] == ["v_kmh", "a1", "a2", "theta", "y_max_m", "stable", "branch", "point_type"]
    assert len(back) == len(rows)
    for a, b in zip(rows, back):
        assert a["point_type"] == b["point_type"] and a["stable"] == b["stable"]
        assert a["v_kmh"] == pytest.approx(b["v_kmh"], abs=0, rel=1e-15)
    types = {r["point_type"] for r in back}
    assert "fold" in types and "hopf_eq" in types
    json.dumps(s, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))  # serialisable


@pytest.mark.slow
def test_continuation_passes_fold_and_returns_when_reversed():
    sp = steady.SteadyProblem(bautin, 1, 16, 0, a_scale=0.1, a_min=1e-3, monitor_index=0, lam_scale=0.1)
    pr = sp.problem(1)
    mu0 = -0.1
    u0 = np.array([np.sqrt((1 + np.sqrt(1 + 4 * mu0)) / 2)])  # upper (stable) branch
    kw = dict(ds=0.05, ds_min=1e-7, ds_max=0.2, tol=1e-9, xtol=1e-6, detect=("fold",))
    fwd = ct.follow(pr, u0, mu0, (-0.5, -0.05), direction=-1, **kw)
    folds = fwd.specials("fold")
    assert len(folds) == 1 and abs(folds[0].lam + 0.25) < 1e-7
    assert fwd.stable[0] and not fwd.stable[-2]
    a_end = fwd.u[-1, 0]
    assert abs(fwd.lam[-1] + 0.05) < 1e-9 and abs(a_end**2 - (1 - np.sqrt(1 - 0.2)) / 2) < 1e-7  # lower branch
    back = ct.follow(pr, fwd.u[-1], float(fwd.lam[-1]), (-0.5, -0.05), tangent0=-fwd.tangent[-1], **kw)
    bf = back.specials("fold")
    assert len(bf) == 1 and abs(bf[0].lam - folds[0].lam) < 1e-8
    assert abs(back.lam[-1] - mu0) < 1e-12 or abs(back.lam[-1] + 0.05) < 1e-9
    # every point of the reversed branch lies on the forward branch
    for u, lam in zip(back.u, back.lam):
        if lam <= mu0:
            assert ct.on_branch(pr, fwd, u, lam, tol=1e-6, newton_tol=1e-9, xtol=1e-6)
    assert back.u[-1, 0] ** 2 > 0.5  # back on the upper, stable branch


def _case_I_linear_systems(model_linear, p_I):
    """Case I, linear creep: the modal systems over 265-305 km/h (the large cycle's fold near 281 km/h)."""
    from railhunt import linear
    from railhunt.multiscale import stage

    rl = linear.root_locus(model_linear, p_I, np.arange(360.0, 390.1, 10.0))
    h = linear.hunting_speed(model_linear, p_I, rl)
    table = stage.modes_table(model_linear, p_I, h.v_cr_kmh, h.phi, np.arange(265.0, 306.0, 5.0), 5.0)
    return stage.systems_from_table(model_linear, p_I, table, {"flange_width_m": 1e-4})[0]


@pytest.mark.slow
def test_vehicle_fold_passed_and_reversed(model_linear, p_I):
    """Case I, linear creep, first order: the fold of the large cycle near 281 km/h (flange contact)."""
    from railhunt.params import P_INDEX

    systems = _case_I_linear_systems(model_linear, p_I)
    sp = steady.SteadyProblem(systems, 1, 32, 0, a_scale=1e-3, a_min=1e-4, monitor_index=0, lam_scale=100.0)
    pr = sp.problem(3)
    kw = dict(ds=0.05, ds_min=1e-6, ds_max=0.5, tol=1e-7, xtol=1e-6, detect=("fold",), max_steps=200)
    u0 = steady.polar_to_chart(15.92e-3, 8.24e-3, -2.6426, 0)
    fwd = ct.follow(pr, u0, 291.8, (270.0, 300.0), direction=-1, **kw)
    folds = fwd.specials("fold")
    assert len(folds) == 1 and abs(folds[0].lam - 281.5) < 1.0, [f.lam for f in folds]
    i = folds[0].index
    assert fwd.stable[: i - 1].all() and not fwd.stable[i + 1 :].any()  # the fold exchanges stability
    a1, a2, _ = steady.chart_to_polar(fwd.u[i], 0)
    assert a1 > p_I[P_INDEX["delta"]]  # in flange contact
    back = ct.follow(pr, fwd.u[-1], float(fwd.lam[-1]), (270.0, 300.0), tangent0=-fwd.tangent[-1], **kw)
    bf = back.specials("fold")
    assert len(bf) == 1 and abs(bf[0].lam - folds[0].lam) < 1e-3
    for u, lam in zip(back.u[::3], back.lam[::3]):
        if lam < 291.0:
            assert ct.on_branch(pr, fwd, u, lam, tol=1e-3, newton_tol=1e-7, xtol=1e-6)
    assert back.stable[-1]


@pytest.mark.slow
def test_vehicle_jacobian_is_exact_at_the_onset_of_flange_contact(model_linear, p_I):
    """Linear creep, first order: inside the clearance the chart rates are homogeneous of degree 1 in u, so the
    Jacobian at u equals the one at u / 2. At 1e-6 of a clearance below contact the default stencil spans the
    onset, where the exact flange force of F^(1) starts as the depth to the power 3/2, and errs by 10 %; the
    problem's seams cut the steps there, and the Jacobian is that of u / 2."""
    systems = _case_I_linear_systems(model_linear, p_I)
    sp = steady.SteadyProblem(systems, 1, 32, 0, a_scale=1e-3, a_min=1e-4, monitor_index=0, lam_scale=100.0)
    u0, v = steady.polar_to_chart(15.92e-3, 8.24e-3, -2.6426, 0), 291.8
    u = u0 * (1.0 - 1e-6) / sp.flange_excursion(u0, v)  # s0 = 0 here: the excursion is homogeneous too
    assert sp.flange_excursion(u, v) == pytest.approx(1.0 - 1e-6, rel=1e-12, abs=0)
    assert sp.seams(u, v).max() == pytest.approx(-1e-6, rel=1e-6)
    ref = sp.jacobian(0.5 * u, v)
    scale = np.abs(ref).max()
    plain = ct.Problem(residual=sp.residual, u_scale=sp.a_scale).G_u(u, v)
    assert np.abs(plain - ref).max() > 0.05 * scale
    assert np.abs(sp.jacobian(u, v) - ref).max() < 1e-4 * scale
    assert np.abs(sp.problem(3).G_u(u, v) - ref).max() < 1e-4 * scale


@pytest.mark.slow
def test_vehicle_branch_ends_at_the_physical_limit(model_linear, p_I):
    """The flange excursion is the order-0 motion's largest |y| of any wheelset in clearances (checked on a fine
    phase grid of the physical motion itself), and a branch followed towards larger cycles ends where it reaches
    ``y_limit_delta``, with the reason "limit" and every point inside."""
    systems = _case_I_linear_systems(model_linear, p_I)
    u0, v0 = steady.polar_to_chart(15.92e-3, 8.24e-3, -2.6426, 0), 291.8
    free = steady.SteadyProblem(systems, 1, 32, 0, a_scale=1e-3, a_min=1e-4, monitor_index=0, lam_scale=100.0)
    sysm = systems(v0)
    theta = np.linspace(0.0, 2 * np.pi, 8192, endpoint=False)
    xi = free.amplitudes(u0)[:, None] * np.exp(1j * theta)[None, :]
    X = sysm.physical(xi)  # (N, n): the order-0 perturbation
    s = np.array([X @ np.asarray(db.c) + db.s0 for db in sysm.deadbands])
    direct = np.max(np.abs(s), axis=1) / np.array([db.delta for db in sysm.deadbands])
    e0 = free.flange_excursion(u0, v0)
    assert 1.0 < e0 < 3.0 and abs(e0 - direct.max()) < 1e-6 * e0
    assert free.problem(3).limit is None  # no limit unless asked for
    # the stable large cycle: its excursion grows (slowly: the flange holds it) as the speed falls to the fold
    kw = dict(ds=0.05, ds_min=1e-6, ds_max=0.5, tol=1e-7, xtol=1e-6, detect=("fold",), max_steps=200)
    up = ct.follow(free.problem(3), u0, v0, (270.0, 300.0), direction=+1, **kw)
    assert up.info["stop"] == "lam_range"
    u1, v1 = up.u[-1], float(up.lam[-1])
    e1 = free.flange_excursion(u1, v1)
    assert e1 < e0
    limit = 0.5 * (e0 + e1)
    sp = steady.SteadyProblem(systems, 1, 32, 0, a_scale=1e-3, a_min=1e-4, monitor_index=0, lam_scale=100.0,
                              y_limit_delta=limit)
    br = ct.follow(sp.problem(3), u1, v1, (270.0, 300.0), direction=-1, **kw)
    assert br.info["stop"] == "limit", br.info["stop"]
    assert v0 < br.lam[-1] < v1
    exc = np.array([sp.flange_excursion(u, lam) for u, lam in zip(br.u, br.lam)])
    assert np.all(exc <= limit) and abs(exc[-1] - limit) < 1e-6 * limit


@pytest.mark.slow
def test_outcome_of_v_nl_is_stated(bautin_run):
    """v_nl is a number with status found, or null with status not_found and the reason (never a bare null)."""
    _, s = bautin_run
    assert s["v_nl_kmh"] is not None and s["status"] == "found" and "branch" in s["reason"]
    # the large cycles (r ~ 1) are below a 2-unit 'flange': no fold qualifies
    _, s2 = run_bautin(flange=2.0)
    assert s2["v_nl_kmh"] is None and s2["status"] == "not_found"
    assert s2["reason"] == ("no lower end of a stable segment of flange-contact cycles (y_max > 2000.0 mm; a fold "
                            "turning to higher speeds or a Hopf point of the modulation equations) in -0.5-0.3 km/h: "
                            "1 branch, 1 fold in all")
    assert s["v_nl_kind"] == "fold" and s["v_nl_candidates"][0]["kind"] == "fold"


def mirrored_bautin(mu):
    """The Bautin oscillator with the speed reversed, dr/dt = r (-mu + r^2 - r^4): its large stable cycles lie at
    speeds *below* the fold at mu = +1/4, down to the end of the range."""
    return bautin(-mu)


@pytest.mark.slow
def test_a_fold_turning_down_is_the_upper_end_of_stable_cycles_not_v_nl():
    # the fold at +1/4 has a stable side (the large cycles, r^2 > 1/2, for every mu below it): the upper end of a
    # stable segment whose lower end lies below the range, so no v_nl (the earlier rule, any fold with a stable
    # side, gave +1/4: a speed above which, not below which, the stable cycles exist)
    settings = replace(SETTINGS, v_range_kmh=(-0.3, 0.5), seed_speeds_kmh=(0.1,))
    _, s = branches.run(mirrored_bautin, lambda mu: bautin_modes(-mu), 1, settings, flange=0.5, v_cr=0.0,
                        monitor_index=0)
    (fold,) = [d for d in s["special_points"] if d["kind"] == "fold"]
    assert fold["turn"] == "max" and abs(fold["v_kmh"] - 0.25) < 1e-7 and not fold["begins_stable_segment"]
    assert fold["stable_before"] or fold["stable_after"]
    assert s["v_nl_kmh"] is None and s["status"] == "not_found" and "B" not in s["labels"]
    assert [d["v_kmh"] for d in s["stable_segment_upper_ends"]] == [fold["v_kmh"]]
    assert s["reason"].endswith("stable flange-contact cycles end at a fold turning down at 0.25 km/h, their lower "
                                "end not reached")


@pytest.mark.parametrize("kind, info, lam, expected", [
    ("fold", {"turn": "min", "stable_after": True}, [2.0, 1.0, 2.0], True),
    ("fold", {"turn": "min", "stable_before": False, "stable_after": False}, [2.0, 1.0, 2.0], False),
    ("fold", {"turn": "max", "stable_before": True}, [1.0, 2.0, 1.0], False),   # the upper end of its segment
    ("hopf", {"stable_after": True}, [1.0, 2.0, 3.0], True),                    # stable toward higher speeds
    ("hopf", {"stable_after": True}, [3.0, 2.0, 1.0], False),                   # stable toward lower speeds
    ("hopf", {"stable_before": True}, [3.0, 2.0, 1.0], True),
    ("hopf", {"stable_before": False, "stable_after": False}, [1.0, 2.0, 3.0], False),
    ("branch_point", {"stable_after": True}, [1.0, 2.0, 3.0], False),
])
def test_which_special_points_begin_a_stable_segment(kind, info, lam, expected):
    assert branches.begins_stable_segment(kind, info, np.array(lam), np.ones(3, bool), 1) is expected


def test_a_hopf_point_looks_past_failed_rows_for_its_stable_side():
    lam, ok = np.array([0.0, 2.0, 9.0, 3.0]), np.array([True, True, False, True])
    assert branches.begins_stable_segment("hopf", {"stable_after": True}, lam, ok, 1)
    lam[3] = 1.0  # the next solution row after the failed one is at a lower speed
    assert not branches.begins_stable_segment("hopf", {"stable_after": True}, lam, ok, 1)
    assert not branches.begins_stable_segment("hopf", {"stable_after": True}, lam[:2], ok[:2], 1)  # no row after


def test_a_spent_budget_stops_the_stage_with_what_it_found():
    from railhunt.stagelog import Watch

    with Watch(None, budget_s=1e-9, stage="branches") as w:
        rows, s = run_bautin(watch=w)
    assert s["status"] == "budget_exhausted" and s["v_nl_kmh"] is None
    assert "(budget_s.branches) reached" in s["reason"]
    assert "0 branches traced, lower ends of stable flange-contact segments: none so far" in s["reason"]
    assert {e["status"] for e in s["seeds"]["not_followed"]} == {"budget"}


def _piece(failed, pivot, bid):
    """A stand-in for branches.Piece: only the failed records, the chart and the number are read."""
    return branches.Piece(SimpleNamespace(failed=failed), pivot, bid)


def test_pieces_that_stop_at_one_failed_point_are_one_branch():
    """Two pieces that stop at the same failed point from either side (here recorded in different charts, 5e-5
    apart in scaled units) get the lower number; a third piece failing 2 km/h away keeps its own."""
    s = branches.BranchSettings()
    u0 = np.array([7.757543e-3, -8.201544e-3, -9.404416e-3])  # chart 0: (a1, Re Z, Im Z)
    near = u0 + np.array([-9e-9, 4.7e-8, 6e-9])
    u1 = branches.convert(near, 0, 1)  # the same state in chart 1
    pieces = [_piece([dict(lam=345.30755, u=u0)], 0, 0),
              _piece([dict(lam=350.0, u=u0)], 0, 1),
              _piece([dict(lam=345.30775, u=u1)], 1, 2),
              _piece([dict(lam=347.3, u=u0)], 0, 3)]
    links = branches.link_failed_ends(pieces, s)
    assert [p.id for p in pieces] == [0, 1, 0, 3]
    assert len(links) == 1 and links[0]["branch"] == 1 and links[0]["merged"] == 3
    assert links[0]["distance"] == pytest.approx(np.hypot(2e-6, np.linalg.norm(near - u0) / 1e-3), rel=1e-6)
    assert links[0]["distance"] < s.dedup_tol


def test_failed_points_farther_apart_than_dedup_tol_stay_separate():
    s = branches.BranchSettings()
    u = np.array([0.01, 0.002, -0.003])
    pieces = [_piece([dict(lam=400.0, u=u)], 0, 0),
              _piece([dict(lam=400.0, u=u + np.array([2e-6, 0.0, 0.0]))], 0, 1)]  # 2 um: 2e-3 scaled
    assert branches.link_failed_ends(pieces, s) == [] and [p.id for p in pieces] == [0, 1]


@pytest.mark.slow
def test_a_vertical_branch_that_ends_at_the_contact_onset_starts_in_the_other_chart(model_linear, monkeypatch):
    """The first identified vehicle, Case II, linear creep, second order: the critical pair's branch rises
    vertically at the Hopf speed up to the flange clearance, and past the onset there is no solution at larger
    a1 (the branch keeps the monitored wheelset at the flange: a1 falls a little while a2 grows from zero). The
    start is found in the pivot-a2 chart at a2 = hopf_seed_m / 4, just above a_min, with a1 a little below the
    clearance and the speed within 0.1 km/h of the Hopf speed; without that step there is no start at all."""
    from railhunt import config, linear, params, paths
    from railhunt.multiscale import stage

    cfg = config.load(overlays=[paths.CONFIG_DIR / "identified" / "id1.yaml"])
    p = params.case_vector(cfg, "II")
    delta = float(p[params.P_INDEX["delta"]])
    rl = linear.root_locus(model_linear, p, np.arange(630.0, 660.1, 10.0))
    h = linear.hunting_speed(model_linear, p, rl)
    assert h.v_cr_kmh == pytest.approx(644.0, abs=0.5)
    table = stage.modes_table(model_linear, p, h.v_cr_kmh, h.phi, np.arange(636.0, 652.1, 2.0), 2.0)
    systems = stage.systems_from_table(model_linear, p, table, cfg["expansion"])[0]
    s = replace(branches.BranchSettings.from_config(cfg["branches"], cfg["expansion"]), v_range_kmh=(636.0, 652.0))
    problems = branches.steady_problems(systems, 2, s)
    chart, u, v, log = branches.hopf_start(problems, 0, h.v_cr_kmh, s, delta)
    assert chart == 1 and log[-1]["status"] == "ok_onset"
    assert [e["status"] for e in log if e["status"] == "amplitude_seed_failed"] == ["amplitude_seed_failed"]
    a1, a2, _ = steady.chart_to_polar(u, 1)
    # the start is the fixed-speed Newton's polish of the solve at a2 = hopf_seed_m / 4: a2 moves within xtol
    assert a2 == pytest.approx(0.25 * s.hopf_seed_m, rel=s.xtol) and a2 > s.a_min_m
    assert 0.95 * delta < a1 < delta
    assert abs(v - h.v_cr_kmh) < 0.1
    assert np.abs(problems[1].residual(u, v)).max() < s.tol
    monkeypatch.setattr(branches, "_onset_start", lambda *a, **k: None)
    with pytest.raises(ct.ContinuationError, match="amplitude_seed_failed"):
        branches.hopf_start(problems, 0, h.v_cr_kmh, s, delta)


def _synthetic_traced(lam, a, stable, specials):
    """One branch of one pair (u = (a1,)) with the given rows and special points (kind, row, info), and its rows
    as :func:`branches.analyse` reads them (y_max = a1)."""
    from railhunt.continuation.branch import Branch, SpecialPoint

    lam, a, stable = np.asarray(lam, float), np.asarray(a, float), np.asarray(stable, bool)
    pt = np.array(["regular"] * len(lam), dtype=object)
    special = []
    for kind, i, info in specials:
        pt[i] = kind
        special.append(SpecialPoint(kind, i, float(lam[i]), np.array([a[i]]), dict(info)))
    br = Branch(lam=lam, u=a[:, None], stable=stable, eigenvalues=np.zeros((len(lam), 0)), monitor=a,
                point_type=pt, special=special)
    piece = branches.Piece(br, 0, 0)
    rows = [dict(_piece=piece, _index=i, branch=1, v_kmh=float(lam[i]), a1=float(a[i]), a2=0.0, theta=0.0,
                 y_max_m=float(a[i]), stable=bool(stable[i]), point_type=str(pt[i]), label="")
            for i in range(len(lam))]
    return branches.Traced(pieces=[piece]), rows


def test_stable_cycles_that_begin_at_a_torus_bifurcation_give_v_nl():
    # from A (v = 0, a = 0) down to a fold at -0.5 with no stable side, up through a Hopf point at -0.2 in flange
    # contact (a > 1) where the cycles become stable, to a fold at +0.3 where the speed turns down (a stable side:
    # the segment's upper end). v_nl: the torus bifurcation at -0.2, no B (no fold begins a stable segment)
    lam = [0.0, -0.2, -0.4, -0.5, -0.4, -0.2, 0.0, 0.3, 0.2]
    a = [0.0, 0.4, 0.8, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5]
    stable = [False, False, False, False, False, False, True, False, False]
    specials = [("fold", 3, dict(turn="min", stable_before=False, stable_after=False)),
                ("hopf", 5, dict(stable_before=False, stable_after=True)),
                ("fold", 7, dict(turn="max", stable_before=True, stable_after=False))]
    traced, rows = _synthetic_traced(lam, a, stable, specials)
    an = branches.analyse(traced, rows, v_cr=0.0, v_shadow=[], flange=1.0, a_min=1e-3)
    assert an["v_nl_kmh"] == -0.2 and an["v_nl_kind"] == "hopf" and an["v_nl_branch"] == 1
    assert [c["kind"] for c in an["v_nl_candidates"]] == ["hopf"]
    assert "B" not in an["labels"] and an["labels"]["A"]["v_kmh"] == 0.0
    assert [d["v_kmh"] for d in an["stable_segment_upper_ends"]] == [0.3]
    # the same Hopf point inside the flange clearance (flange 1.25): not an onset of flange-contact cycles
    an = branches.analyse(traced, rows, v_cr=0.0, v_shadow=[], flange=1.25, a_min=1e-3)
    assert an["v_nl_kmh"] is None
