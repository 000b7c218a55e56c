"""The multiple-scales expansion applied to the 31-DOF vehicle (Case I, single speeds, small grids)."""

from pathlib import Path

import numpy as np
import pytest

from railhunt import dofs, linear
from railhunt.params import P_INDEX
from railhunt.multiscale import integrate, stage, steady, vehicle
from railhunt.multiscale.expansion import Expansion


@pytest.fixture(scope="module")
def case_I_heuristic(model_heuristic, p_I):
    rl = linear.root_locus(model_heuristic, p_I, np.arange(340.0, 400.1, 10.0))
    h = linear.hunting_speed(model_heuristic, p_I, rl)
    table = stage.modes_table(model_heuristic, p_I, h.v_cr_kmh, h.phi, np.arange(330.0, 431.0, 5.0), 5.0)
    systems, modes = stage.systems_from_table(model_heuristic, p_I, table, {"flange_width_m": 1e-4})
    return dict(model=model_heuristic, p=p_I, hopf=h, table=table, systems=systems, modes=modes)


def test_modes_tracked_and_normalised(case_I_heuristic):
    c = case_I_heuristic
    h, sysm = c["hopf"], c["systems"](c["hopf"].v_cr_kmh)
    # at the Hopf speed the interpolated modes are the linear stage's
    assert abs(sysm.lam[0] - h.lam1) < 1e-6 and abs(sysm.lam[2] - h.lam3) < 1e-6
    np.testing.assert_allclose(sysm.phi[dofs.Y_W11], 1.0, atol=1e-12)  # y_w11 entry fixed to 1
    # lambda^kappa at the Hopf point: (0, 0, i omega kappa, -i omega kappa*) (Eq. 14)
    kappa = h.lam3 / h.lam1 - 1
    ref = np.array([0, 0, 1j * h.omega * kappa, -1j * h.omega * np.conj(kappa)])
    np.testing.assert_allclose(sysm.lam_kappa, ref, atol=1e-5)
    chk = c["modes"].check([347.5, 402.5])
    assert chk["max_abs_dlam"] < 1e-6 and chk["max_rel_dphi"] < 1e-5


def test_flange_enters_linearly_on_each_wheelset(case_I_heuristic):
    c = case_I_heuristic
    sysm = c["systems"](380.0)
    assert len(sysm.deadbands) == 4
    m_w = c["p"][P_INDEX["m_w"]]
    for db, ws in zip(sysm.deadbands, dofs.WHEELSETS):
        nz = np.flatnonzero(db.b)
        assert nz.tolist() == [dofs.v_index(f"y_{ws}")]  # the lateral acceleration of that wheelset only
        assert abs(db.b[nz[0]] + 1.0 / m_w) < 1e-12  # -F_t / m_w (Eq. 2a)
        assert db.delta == c["p"][P_INDEX["delta"]] and db.K == c["p"][P_INDEX["K_ry"]]


@pytest.mark.slow
def test_first_order_growth_rate_is_re_lambda1(case_I_heuristic):
    c = case_I_heuristic
    for v in (c["hopf"].v_cr_kmh - 15.0, c["hopf"].v_cr_kmh + 15.0):
        g = stage.growth_rate_check(c["systems"], v, a=1e-5)
        assert abs(g["difference"]) < 1e-4 * max(1.0, abs(g["re_lambda1"])), g
        assert np.sign(g["rate"]) == np.sign(v - c["hopf"].v_cr_kmh)


@pytest.mark.slow
def test_fd_jacobian_products_match_compiled_jacobian(case_I_heuristic):
    c = case_I_heuristic
    exact = vehicle.VehicleSystems(c["model"], c["p"], c["modes"], exact_jacobian=True, flange_width=1e-4)
    A = stage.contact_state(c["systems"](390.0), 1.2)
    S_fd = Expansion(c["systems"](390.0), 3, 64).terms(A).S
    S_ex = Expansion(exact(390.0), 3, 64).terms(A).S
    np.testing.assert_allclose(S_fd, S_ex, rtol=0, atol=1e-7 * np.abs(S_ex).max())


def test_expansion_converged_in_the_phase_grid(case_I_heuristic):
    """Phase grid and finite-difference steps: converged (the flange width is studied by the stage)."""
    c = case_I_heuristic
    cs = stage.convergence_study(c["model"], c["p"], c["modes"], 390.0,
                                 {"n_phase": [32, 64, 128], "widths_m": [2e-4, 1e-4], "jvp_steps": [1e-3, 1e-4],
                                  "fd_steps": [1e-2, 1e-3], "depths": [1.2]}, {"flange_width_m": 1e-4})
    st = cs["states"][0]
    assert max(st["n_phase"][64]) < 5e-3 < max(st["n_phase"][32]) * 10  # N = 64 within 0.5 % of N = 128
    assert max(st["n_phase"][64]) < max(st["n_phase"][32])
    assert max(st["jvp_step"][1e-3]) < 1e-5 and max(st["fd_step"][1e-2]) < 1e-4


@pytest.mark.slow
def test_modulation_equations_match_reduced_system_below_flange_contact(case_I_heuristic):
    """Heuristic creep just above v_cr, amplitudes inside the flange clearance (the weakly nonlinear regime)."""
    c = case_I_heuristic
    sysm = c["systems"](c["hopf"].v_cr_kmh + 10.0)
    a0, th0, T = np.array([0.004, 0.001]), np.array([0.5, 0.0]), 10.0
    errs, ymax = [], None
    for order in (1, 2):
        ex = Expansion(sysm, order, 32)
        t, a, th = integrate.integrate_modulation(ex, a0, th0, T, 0.1, order)
        xi_app = integrate.reconstruct_fine(ex, t, a, th, order, np.arange(0, T + 1e-9, 0.05))
        _, xi = integrate.integrate_reduced(sysm, xi_app[0], T, 0.005, every=10)
        y_ref = 2 * np.real(xi @ sysm.phi[dofs.Y_W11, sysm.sel])
        y_app = 2 * np.real(xi_app @ sysm.phi[dofs.Y_W11, sysm.sel])
        ymax = np.abs(y_ref).max()
        errs.append(np.abs(y_app - y_ref[: y_app.size]).max())
    assert ymax < c["p"][P_INDEX["delta"]]  # no flange contact in this window
    assert errs[0] < 0.1 * ymax and errs[1] < 0.05 * ymax


@pytest.mark.parametrize("width", [1e-4, 0.0])
def test_first_order_evaluation_leaves_out_the_derivative_terms(case_I_heuristic, width):
    """The first order's forcing is F^(1) alone, so its evaluation builds no derivative terms of the dead bands
    (the smoothed flange's fine-grid transforms, the exact one's product matrices); S_1 is the same to the last
    bit as in an evaluation to the third order, which has them."""
    c = case_I_heuristic
    systems = vehicle.VehicleSystems(c["model"], c["p"], c["modes"], flange_width=width)
    ex = Expansion(systems(380.0), 3, 64, 2048)
    A = np.array([0.006 + 0.0j, 0.002 * np.exp(0.4j)])  # y_w11 amplitude 12 mm: every flange in contact
    t1, t3 = ex.terms(A, 1), ex.terms(A, 3)
    assert all(d.active for d in t1.contacts) and not any(d.active_d for d in t1.contacts)
    assert all(d.active_d for d in t3.contacts)
    assert t1.S[0].tobytes() == t3.S[0].tobytes()
    # and the batched first order is the first order one by one
    Ab = np.array([A, 1.1 * A, 0.5 * A])
    S = ex.secular(Ab, 1)
    for b in range(3):
        assert S[b].tobytes() == ex.secular(Ab[b:b + 1], 1)[0].tobytes()


def test_chart_and_polar_forms_agree_on_the_vehicle(case_I_heuristic):
    c = case_I_heuristic
    # the two forms differ by a common phase shift (theta_1 = 0 vs theta_2 = 0), under which the
    # modulation equations are invariant up to the phase grid's aliasing error
    ex = Expansion(c["systems"](360.0), 1, 128)
    y = np.array([0.006, 0.001, 0.7])
    u = steady.polar_to_chart(*y, 0)
    r = steady.chart_rates(ex, u, 0)
    p = steady.polar_rates(ex, y)
    assert abs(r[0] - p[0]) < 1e-4 * abs(p[0])
    # |dZ/dt| = |da2/dt - i a2 dtheta-hat/dt|
    assert abs(np.hypot(r[1], r[2]) - np.hypot(p[1], y[1] * p[2])) < 1e-4 * np.hypot(p[1], y[1] * p[2])


def test_modal_batch_loops_are_the_model_and_are_cached_on_disk(case_I_heuristic):
    """f_smooth row by row is F(x_eq + X_j) - A X_j of the compiled model (flange spring off), F(x_eq) itself on
    the rows without a wheelset force; its loops are a module bound to the model in the cache, and numba has
    cached them there (so the next process loads them)."""
    from railhunt import paths

    c = case_I_heuristic
    systems, model = c["systems"], c["model"]
    sysm = systems(380.0)
    x_eq = sysm.info["x_eq"]
    A = systems.modes(380.0).A
    X = np.random.default_rng(3).standard_normal((5, dofs.N_STATES)) * 2e-3
    got = sysm.f_smooth(X)
    F_eq = np.empty(dofs.N_STATES)
    model.rhs(x_eq, systems.c0, 380.0 / 3.6, F_eq)
    affine = np.ones(dofs.N_STATES, dtype=bool)
    affine[[dofs.v_index(f"{k}_{ws}") for ws in dofs.WHEELSETS for k in dofs.WHEELSET_COORDS]] = False
    for j in range(X.shape[0]):
        F = np.empty(dofs.N_STATES)
        model.rhs(x_eq + X[j], systems.c0, 380.0 / 3.6, F)
        np.testing.assert_allclose(got[j], F - A @ X[j], rtol=0, atol=1e-12 * np.abs(F).max())
        assert np.array_equal(got[j, affine], F_eq[affine])
    kern = systems.kernels()
    assert kern is vehicle.model_kernels(model)  # one module per model and process
    path = Path(kern.__file__)
    assert path.parent.parent == paths.cache_dir() / "modal-kernels"
    assert f"_src.{model.rhs.__name__}" in path.read_text() and "# RHS-PLACEHOLDER" not in path.read_text()
    assert any((path.parent / "__pycache__").glob("kernels.batch_smooth-*.nbi"))
    assert "wheelset_forces = _src.wheelset_forces" in path.read_text()


def test_differences_of_the_smooth_part_are_those_of_f_smooth(case_I_heuristic):
    """The compiled first and second differences of f_s (on the wheelset rows) give the Jacobian-vector products
    and second derivatives that differencing f_smooth itself gives, to rounding."""
    from railhunt.multiscale.system import ModalSystem

    sysm = case_I_heuristic["systems"](380.0)
    plain = ModalSystem(sysm.lam, sysm.phi, sysm.chi, sysm.omega, sysm.f_smooth, deadbands=sysm.deadbands,
                        fd_step=sysm.fd_step, jvp_step=sysm.jvp_step)
    rng = np.random.default_rng(4)
    X = rng.standard_normal((64, dofs.N_STATES)) * 3e-3
    Y = rng.standard_normal((64, dofs.N_STATES)) * 1e-3
    for fast, slow in ((sysm.jvp(X, Y), plain.jvp(X, Y)),
                       (sysm.second_difference(X, Y), plain.second_difference(X, Y))):
        assert np.abs(slow).max() > 1e-3
        np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-10 * np.abs(slow).max())
