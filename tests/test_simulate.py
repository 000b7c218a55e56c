"""Direct integration of the full model: RK4 order, adaptive agreement, stability near v_cr, limit cycles, errors."""

import numpy as np
import pytest

from railhunt import dofs, linear
from railhunt.params import P_INDEX, kmh_to_ms
from railhunt.simulate import (
    CycleLost, CycleSettings, SimulationError, adaptive, perturbed_state, rk4, run_to_cycle, start_on_cycle,
)
from railhunt.simulate.integrate import RECORD_NAMES

ALL = np.arange(dofs.N_STATES)


def _hunting_mode_start(model, p, v_kmh, y0):
    """Equilibrium plus the real part of the least-damped lateral mode, scaled to y_w11 = y0.

    Starting on the slow modes keeps the lightly damped wheel-rail contact modes
    (~1300 rad/s) quiet, so the step-size study measures the method's order.
    """
    A, x_eq = linear.jacobian(model, p, kmh_to_ms(v_kmh))
    e = linear.eigen(A)
    k = int(np.argmax(np.where(e.lam.imag > 1.0, e.lam.real, -np.inf)))
    phi = e.phi[:, k] / e.phi[dofs.Y_W11, k]
    return x_eq + y0 * phi.real


@pytest.fixture(scope="module")
def rk4_study(model, p_I):
    """RK4 at three steps and DOP853 at tight tolerance from the same smooth start (no flange contact)."""
    V, T = kmh_to_ms(400.0), 1.0
    x0 = _hunting_mode_start(model, p_I, 400.0, 2e-3)
    c = model.coefficients(p_I)
    ends = {}
    for dt in (2e-3, 1e-3, 5e-4):
        n = int(round(T / dt))
        ends[dt] = rk4(model, c, x0, V, dt, n, save_every=n, record=ALL).x_final
    ref = adaptive(model, p_I, x0, V, T, method="DOP853", rtol=1e-13, atol=1e-16).y[:, -1]
    return ends, ref, x0


def test_rk4_is_fourth_order(rk4_study):
    ends, ref, _ = rk4_study
    err = [np.linalg.norm(ends[dt][: dofs.N_DOF] - ref[: dofs.N_DOF]) for dt in (2e-3, 1e-3, 5e-4)]
    ratios = [err[0] / err[1], err[1] / err[2]]
    assert all(12.0 < r < 20.0 for r in ratios), f"error ratios on halving the step: {ratios}"


def test_rk4_agrees_with_adaptive_solver(rk4_study):
    ends, ref, x0 = rk4_study
    # y_w11 moved by millimetres over the second; RK4 at the pipeline's step matches to nanometres
    assert abs(ref[dofs.Y_W11] - x0[dofs.Y_W11]) > 1e-4
    assert np.max(np.abs(ends[1e-3][: dofs.N_DOF] - ref[: dofs.N_DOF])) < 1e-9


@pytest.mark.slow
def test_rk4_agrees_with_radau_in_flange_contact(model_linear, p_I):
    """Through flange impacts (a kink in the force) RK4 at dt = 1e-3 still matches an implicit solver."""
    V, T = kmh_to_ms(400.0), 0.5
    x0 = perturbed_state(model_linear, p_I, 400.0, {"y_w11": 0.012})  # 2.9 mm into the flange
    tr = rk4(model_linear, model_linear.coefficients(p_I), x0, V, 1e-3, 500, save_every=500, record=ALL)
    ref = adaptive(model_linear, p_I, x0, V, T, method="Radau", rtol=1e-9, atol=1e-12).y[:, -1]
    assert abs(ref[dofs.Y_W11] - x0[dofs.Y_W11]) > 1e-3
    assert abs(tr.x_final[dofs.Y_W11] - ref[dofs.Y_W11]) < 1e-6


@pytest.fixture(scope="module")
def hopf(model, p_I):
    with np.errstate(invalid="ignore"):  # mode tracking divides by zero-length absent modes
        rl = linear.root_locus(model, p_I, np.arange(300.0, 451.0, 10.0))
        return linear.hunting_speed(model, p_I, rl)


@pytest.mark.parametrize("side", [-1, 1])
def test_small_perturbation_decays_below_and_grows_above_v_cr(model, p_I, hopf, side):
    """At v_cr -/+ 2 km/h a 0.1 mm start decays/grows at the rate of the linear critical eigenvalue."""
    step = 2.0
    v = hopf.v_cr_kmh + side * step
    x0 = perturbed_state(model, p_I, v, {"y_w11": 1e-4})
    r = run_to_cycle(model, p_I, v, x0, CycleSettings(t_max_s=60.0, chunk_s=60.0))
    assert r.status == "not_converged"  # neither settled nor converged: a slow linear decay/growth
    cyc = r.cycles
    late = cyc.t_start > 15.0  # after the shadow pair (Re = -0.75/s) and the other modes have died out
    tm = cyc.t_start[late] + 0.5 * cyc.period[late]
    sigma = np.polyfit(tm, np.log(cyc.amplitude[late]), 1)[0]
    A, _ = linear.jacobian(model, p_I, kmh_to_ms(v))
    lam = np.linalg.eigvals(A)
    lam1 = lam[np.argmin(np.abs(lam - hopf.lam1))]
    assert np.sign(sigma) == side
    assert sigma == pytest.approx(lam1.real, rel=0.2)
    assert 2 * np.pi / np.mean(cyc.period[late]) == pytest.approx(lam1.imag, rel=2e-3)


@pytest.fixture(scope="module")
def cycle_400(model, p_I):
    x0 = perturbed_state(model, p_I, 400.0, {"y_w11": 0.01})
    return run_to_cycle(model, p_I, 400.0, x0, CycleSettings())


def test_limit_cycle_is_periodic_to_tolerance(model, p_I, cycle_400):
    r, s = cycle_400, CycleSettings()
    assert r.status == "cycle"
    assert r.amp_change_rel < s.tol_amp_rel and r.period_change_rel < s.tol_period_rel
    assert r.tail_amp_change_rel < s.tol_amp_rel and r.tail_period_change_rel < s.tol_period_rel
    # integrate exactly one period from the final state: the state returns to itself
    T = r.period_s
    n = int(round(T / 1e-3))
    x1 = rk4(model, model.coefficients(p_I), r.x_final, kmh_to_ms(400.0), T / n, n, save_every=n, record=ALL).x_final
    span = r.tail_x.max(axis=0) - r.tail_x.min(axis=0)
    lat = dofs.lateral_mask() & (span > 0)
    assert np.max(np.abs(x1 - r.x_final)[lat] / span[lat]) < 1e-4


def test_limit_cycle_period_matches_fft_peak(cycle_400):
    r = cycle_400
    assert r.spectrum.f_peak_hz == pytest.approx(1.0 / r.period_s, rel=1e-4)
    assert r.freq_hz == pytest.approx(1.0 / r.period_s)
    # the hunting cycle at 400 km/h runs in flange contact (|y| > delta = 9.1 mm) on every wheelset
    assert 9.1e-3 < r.y_w11_max_m < 3 * 9.1e-3
    assert all(0.0 < f < 0.5 for f in r.flange_share.values())
    assert set(r.amp_m) == {"w11", "w12", "w21", "w22", "t1", "t2", "c"}


@pytest.mark.slow
def test_small_start_settles_where_the_large_cycle_coexists(model_linear, p_I):
    """Case I, linear creep, 340 km/h (between the fold near 312 km/h and v_cr = 377 km/h): bistable."""
    v = 340.0
    small = run_to_cycle(model_linear, p_I, v, perturbed_state(model_linear, p_I, v, {"y_w11": 1e-5}),
                         CycleSettings(t_max_s=600.0, chunk_s=20.0))
    assert small.status == "equilibrium"
    assert small.period_s != small.period_s or small.amp_m["w11"] < 1e-6  # no cycle left
    big, path = start_on_cycle(model_linear, p_I, v, 427.0, 10.0, CycleSettings())
    assert [round(r.v_kmh, 6) for r in path] == [427.0, 417.333333, 407.666667, 398.0, 388.333333, 378.666667,
                                                  369.0, 359.333333, 349.666667]
    assert big.status == "cycle" and big.y_w11_max_m > 9.1e-3
    # the basin of the large cycle is narrow at 340 km/h: one 87 km/h step from 427 km/h misses it
    with pytest.raises(CycleLost):
        start_on_cycle(model_linear, p_I, v, 427.0, 100.0, CycleSettings())


def test_diverging_run_raises_with_speed_and_time(model_linear, p_I):
    """Without the flange (K_ry = 0) nothing limits the hunting motion above v_cr with linear creep."""
    q = p_I.copy()
    q[P_INDEX["K_ry"]] = 0.0
    x0 = perturbed_state(model_linear, q, 450.0, {"y_w11": 1e-3})
    with pytest.raises(SimulationError, match=r"case I, linear creep: .*left the physical range at V = 450\.00 km/h, "
                                              r"t = \d+\.\d+ s: \|y_w\d\d\| = .* exceeds the limit 0\.0273 m") as e:
        run_to_cycle(model_linear, q, 450.0, x0, CycleSettings(), label="case I, linear creep")
    assert e.value.reason == "y-limit" and e.value.v_kmh == pytest.approx(450.0) and 1.0 < e.value.t < 300.0


def test_unstable_step_gives_non_finite_error(model_linear, p_I):
    """dt = 4 ms is beyond RK4's stability limit for the contact modes: the states overflow."""
    x0 = perturbed_state(model_linear, p_I, 300.0, {"y_w11": 1e-3})
    with pytest.raises(SimulationError, match=r"non-finite states at V = 300\.00 km/h, t = ") as e:
        rk4(model_linear, model_linear.coefficients(p_I), x0, kmh_to_ms(300.0), 4e-3, 100000)
    assert e.value.reason == "non-finite"


def test_speed_schedule_inside_the_loop(model_linear, p_I):
    """A linear speed schedule: the recorded speeds follow V0 + a t and the state matches piecewise stepping."""
    c = model_linear.coefficients(p_I)
    x0 = perturbed_state(model_linear, p_I, 400.0, {"y_w11": 5e-3})
    V0, a = kmh_to_ms(400.0), -kmh_to_ms(1.0)
    tr = rk4(model_linear, c, x0, V0, 1e-3, 2000, save_every=10, dVdt=a)
    assert np.allclose(tr.v, V0 + a * tr.t)
    assert tr.names == RECORD_NAMES
    # the same two seconds as two consecutive one-second schedules
    t1 = rk4(model_linear, c, x0, V0, 1e-3, 1000, save_every=10, dVdt=a)
    t2 = rk4(model_linear, c, t1.x_final, V0 + a * 1.0, 1e-3, 1000, save_every=10, dVdt=a, t0=1.0)
    assert np.allclose(t2.x_final, tr.x_final, rtol=0, atol=1e-12)


@pytest.mark.slow
def test_start_on_cycle_reports_a_lost_cycle(model_linear, p_I):
    """Stepping down by 9.77 km/h from 427 km/h: the first speed below the fold (~312 km/h) loses the cycle."""
    with pytest.raises(CycleLost, match=r"cycle was lost at 309\.77 km/h .* from 427\.00 km/h to 300\.00 km/h"):
        start_on_cycle(model_linear, p_I, 300.0, 427.0, 10.0, CycleSettings())


def test_settings_from_config(cfg):
    from railhunt.params import ConfigError
    from railhunt.simulate.section import integration_section

    s = CycleSettings.from_config(integration_section(cfg["simulate"]))
    assert (s.dt, s.save_every, s.y_limit_delta) == (cfg["simulate"]["dt_s"], cfg["simulate"]["save_every"],
                                                      cfg["simulate"]["y_limit_delta"])
    assert s.tol_amp_rel == cfg["simulate"]["cycle"]["tol_amp_rel"]
    with pytest.raises(ConfigError, match="simulate.cycle.tol_amp = 0.001: unknown setting"):
        CycleSettings.from_config({"cycle": {"tol_amp": 1e-3}})
    with pytest.raises(ConfigError, match="simulate.runs = {}: unknown setting"):  # the runs are not settings
        CycleSettings.from_config({"runs": {}})


def test_initial_state_from_file(model_linear, p_I, tmp_path):
    from railhunt.simulate.runs import simulate_run

    x0 = perturbed_state(model_linear, p_I, 400.0, {"y_w11": 3e-3, "d_psi_w22": 0.01})
    np.savez(tmp_path / "start.npz", x0=x0)
    spec = {"speed_kmh": 400.0, "initial": {"kind": "file", "path": "start.npz", "key": "x0"}}
    res, info = simulate_run(model_linear, p_I, spec, CycleSettings(t_max_s=1.0, chunk_s=1.0, n_out_cycles=1),
                             base_dir=tmp_path)
    assert info["initial"]["kind"] == "file" and res.traj.t[0] == 0.0
    assert res.traj["y_w11"][0] == x0[dofs.Y_W11] and res.traj["d_y_w11"][0] == x0[dofs.DY_W11]
    np.savez(tmp_path / "short.npz", x0=x0[:10])
    with pytest.raises(ValueError, match=r"array 'x0' has shape \(10,\); a state is 62 values"):
        simulate_run(model_linear, p_I, {**spec, "initial": {"kind": "file", "path": "short.npz"}}, CycleSettings(),
                     base_dir=tmp_path)
