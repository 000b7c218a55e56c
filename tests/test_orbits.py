"""Periodic orbits of the full 62-state vehicle model (Case I, linear creep): shooting, multipliers, folds."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from railhunt import linear
from railhunt.orbits import branch, shooting, start
from railhunt.orbits.integrator import flow
from railhunt.orbits.run import multiplier_check
from railhunt.orbits.system import vehicle_system


@pytest.fixture(scope="module")
def hopf(model_linear, p_I):
    rl = linear.root_locus(model_linear, p_I, np.arange(350.0, 401.0, 10.0))
    return linear.hunting_speed(model_linear, p_I, rl)


@pytest.fixture(scope="module")
def vsys(cfg, model_linear, p_I, hopf):
    return vehicle_system(model_linear, p_I, cfg["orbits"], hopf.omega, label="Case I/linear")


def _amplitude_start(vsys, hopf, A):
    return start.hopf_start(vsys, hopf.v_cr_kmh / 3.6, hopf.omega, hopf.phi[:, 0], hopf.x_eq, A)


@pytest.fixture(scope="module")
def through_fold(vsys, hopf):
    """From an unstable flange-contact cycle near the fold, through the fold, up the stable branch."""
    pt = _amplitude_start(vsys, hopf, 9.34e-3)
    st = branch.OrbitSettings(ds=0.05, ds_max=1.0, v_min_kmh=250.0, v_max_kmh=hopf.v_cr_kmh + 25.0, max_points=120)
    return branch.follow(vsys, pt, st, "test")


def test_inside_the_clearance_the_linear_creep_cycles_form_a_neutral_vertical_family(vsys, hopf):
    for A in (0.5e-3, 5e-3):
        pt = _amplitude_start(vsys, hopf, A)
        assert pt.v_kmh == pytest.approx(hopf.v_cr_kmh, abs=0.01)
        assert pt.cycle.T == pytest.approx(2 * np.pi / hopf.omega, rel=1e-5)
        assert pt.y_max == pytest.approx(A, rel=1e-6)
        assert abs(pt.floquet.trivial - 1.0) < 1e-6
        assert pt.floquet.invariance < 1e-6
        assert abs(pt.floquet.max_abs - 1.0) < 1e-6  # the amplitude direction of the family
        assert pt.contact < vsys.contact_gap


@pytest.mark.slow
def test_the_trivial_multiplier_is_present_to_1e_6_in_flange_contact(through_fold):
    pts = [q for q in through_fold.points if q.kind in ("regular", "start", "end")]
    assert len(pts) > 20
    assert min(q.contact for q in pts) > 9.1e-3  # every cycle here is on the flange
    for q in pts:
        assert abs(q.floquet.trivial - 1.0) < 1e-6, q.v_kmh
        assert q.floquet.invariance < 1e-6, q.v_kmh
        assert q.cycle.residual <= 1e-9


@pytest.mark.slow
def test_continuation_passes_the_fold_of_cycles_with_the_exchange_of_stability(through_fold, hopf):
    folds = [q for q in through_fold.points if q.kind == "fold"]
    assert len(folds) == 1
    f = folds[0]
    assert f.info["located"] and f.info["turn"] == "min"
    assert (f.info["stable_before"], f.info["stable_after"]) == ("unstable", "stable")
    assert 290.0 < f.v_kmh < hopf.v_cr_kmh - 20.0  # the nonlinear critical speed lies well below v_cr
    assert abs(f.floquet.mu[0] - 1.0) < 1e-4  # a real multiplier passes +1 at the fold
    v = np.array([q.v_kmh for q in through_fold.points])
    assert v.min() == pytest.approx(f.v_kmh, abs=1e-6)
    assert v[-1] > hopf.v_cr_kmh + 20.0  # and on up the stable branch
    assert through_fold.points[-2].stability(1e-6) == "stable"


@pytest.mark.slow
def test_a_stable_cycle_found_by_shooting_is_the_one_the_simulation_settles_to(vsys, hopf, through_fold):
    q = min((q for q in through_fold.points if q.kind == "regular"), key=lambda q: abs(q.v_kmh - hopf.v_cr_kmh - 20))
    assert q.stability(1e-6) == "stable" and q.v_kmh > hopf.v_cr_kmh  # the equilibrium is unstable there
    V = q.cycle.V
    x_start = vsys.reference(V) + 1e-3 * np.real(hopf.phi[:, 0])  # a small perturbation of the equilibrium
    sim = start.simulate_cycle(vsys, x_start, V, tol_rel=1e-5, t_max=150.0)
    assert sim.amplitude == pytest.approx(q.y_max, rel=2e-5)
    assert sim.T == pytest.approx(q.cycle.T, rel=2e-5)
    # shooting from where the simulation ended gives the same cycle as the continuation
    again = start.shoot_at_speed(vsys, sim.x0, sim.T, V)
    assert np.max(np.abs(again.u - q.u)) < 1e-6


@pytest.mark.slow
def test_a_shooting_cycle_integrates_to_itself_over_one_period(vsys, hopf, model_linear, p_I, through_fold):
    from scipy.integrate import solve_ivp

    # inside the clearance: an independent plain RK4 (no event splitting) with the same steps closes the orbit
    pt = _amplitude_start(vsys, hopf, 5e-3)
    cyc = pt.cycle
    rec = np.empty((cyc.N + 1, vsys.n))
    xT = flow(model_linear.rhs, cyc.x0, vsys.c, cyc.V, cyc.T / cyc.N, cyc.N, cyc.N, rec)
    assert shooting.relative_periodicity(vsys, cyc.x0, xT, cyc.V) < 1e-8
    # on the flange: shooting with a fine step, checked with an adaptive DOP853 run at tolerance 1e-13
    q = min((q for q in through_fold.points if q.kind == "regular"), key=lambda q: abs(q.v_kmh - hopf.v_cr_kmh - 20))
    fine = replace(vsys, dt_max=5e-4, contact_substeps=8)
    r = np.zeros(vsys.n + 2)
    r[-1] = 1.0
    c = shooting.correct(fine, q.u, r, float(q.u[-1]), tol=1e-10)

    def f(t, x):
        return model_linear.f(x, p_I, c.V, vsys.c)

    sol = solve_ivp(f, (0.0, c.T), c.x0, method="DOP853", rtol=1e-13, atol=1e-16)
    assert sol.success
    assert shooting.relative_periodicity(vsys, c.x0, sol.y[:, -1], c.V) < 1e-8
    # the pipeline's step (1e-3 s, no sub-steps on the flange) is accurate to ~3e-5 in the states and far
    # better in period and amplitude
    sol2 = solve_ivp(f, (0.0, q.cycle.T), q.cycle.x0, method="DOP853", rtol=1e-13, atol=1e-16)
    assert shooting.relative_periodicity(vsys, q.cycle.x0, sol2.y[:, -1], q.cycle.V) < 1e-4
    assert c.T == pytest.approx(q.cycle.T, rel=1e-7)
    assert shooting.amplitude(fine, c) == pytest.approx(q.y_max, abs=1e-9)


@pytest.mark.slow
def test_floquet_multipliers_agree_with_direct_simulation(vsys, hopf, through_fold):
    stable = min((q for q in through_fold.points if q.kind == "regular"),
                 key=lambda q: abs(q.v_kmh - hopf.v_cr_kmh - 20))
    unstable = _amplitude_start(vsys, hopf, 9.2e-3)  # on the flange, between grazing and the fold
    assert unstable.stability(1e-6) == "unstable" and stable.stability(1e-6) == "stable"
    for q, periods in ((stable, 20), (unstable, 10)):
        chk = multiplier_check(vsys, q, periods, 1e-6)
        assert chk["measured_rate"] == pytest.approx(q.floquet.max_abs, rel=0.05)
    chk = multiplier_check(vsys, unstable, 10, 1e-6)
    assert chk["distance_scaled"][-1] > 100 * 1e-6  # the unstable cycle is left
    chk = multiplier_check(vsys, stable, 20, 1e-6)
    assert chk["distance_scaled"][-1] < 1e-2 * 1e-6  # the stable one attracts


@pytest.mark.slow
def test_newton_converges_through_flange_contact_onset(vsys, hopf):
    pt = _amplitude_start(vsys, hopf, 8.9e-3)
    st = branch.OrbitSettings(ds=0.05, ds_max=0.5, v_min_kmh=300.0, v_max_kmh=400.0, max_points=25)
    br = branch.follow(vsys, pt, st, "grazing")
    graz = [q for q in br.points if q.kind == "grazing"]
    assert graz and graz[0].info["located"] and graz[0].info["contact"] == "w11"
    g = graz[0]
    assert g.contacts[0] == pytest.approx(vsys.contact_gap, abs=1e-10)
    assert g.v_kmh == pytest.approx(hopf.v_cr_kmh, abs=1e-3)  # the vertical family ends at contact onset
    after = [q for q in br.points if q.contact > vsys.contact_gap]
    assert len(after) > 5 and after[-1].v_kmh < g.v_kmh - 0.01  # the branch bends back to lower speeds
    for q in br.points:
        assert q.cycle.residual <= 1e-9 and q.cycle.iterations <= 12
        assert abs(q.floquet.trivial - 1.0) < 1e-6


def test_a_stalled_corrector_stops():
    """Newton at grazing contact sits at ~2e-6 (histories measured on config/soft.yaml): with stall_iter = 4 it
    stops after 4 iterations without halving the best residual, not after 3 x max_iter."""
    assert not shooting.stalled([1e-3, 1e-5, 1e-7], 4)
    assert not shooting.stalled([2.5e-5, 1.2e-6, 2.0e-8, 6.0e-8, 1.7e-08, 3.8e-09, 2.1e-09], 4)  # slow, progressing
    assert shooting.stalled([2.4e-5, 4.8e-6, 2.2e-6, 2.2e-6, 2.2e-6, 2.2e-6, 2.2e-6], 4)
    assert shooting.stalled([2.2e-6, 1.3e-8, 9.9e-9, 9.6e-9, 2.2e-6, 2.2e-6, 1.3e-8, 9.9e-9], 4)  # a cycle
    assert not shooting.stalled([2.2e-6] * 4, 4)
    assert not shooting.stalled([2.4e-5, 4.8e-6] + [2.2e-6] * 30, 0)  # off


def test_a_spent_budget_ends_the_branch_and_states_the_outcome(vsys, hopf, model_linear, p_I, cfg):
    from railhunt.orbits.run import run_orbits
    from railhunt.stagelog import Watch

    pt = _amplitude_start(vsys, hopf, 9.34e-3)
    st = branch.OrbitSettings(ds=0.05, ds_max=1.0, v_min_kmh=250.0, v_max_kmh=hopf.v_cr_kmh + 25.0, max_points=120)
    with Watch(None, budget_s=1e-9, stage="orbits") as w:
        br = branch.follow(vsys, pt, st, "test", watch=w)
    assert br.end_reason == "budget" and len(br.points) == 1
    modes = {"v_cr_kmh": hopf.v_cr_kmh, "lam": np.array([1j * hopf.omega]), "phi": hopf.phi, "x_eq": hopf.x_eq}
    import logging

    with Watch(None, budget_s=1e-9, stage="orbits") as w:
        res = run_orbits(model_linear, p_I, modes, cfg["orbits"], logging.getLogger("test"), watch=w)
    s = res["summary"]
    assert s["status"] == "budget_exhausted" and s["v_nl_kmh"] is None
    assert "(budget_s.orbits) reached" in s["reason"] and "branch hopf ended by budget" in s["reason"]
    assert s["simulation_start"]["skipped"].startswith("wall-clock budget")
    assert len(res["rows"]) == 2  # the Hopf point and the one cycle found
