"""Linear stage: equilibrium, biorthonormal eigenpairs, tracked root locus, hunting speed, calibration."""

from __future__ import annotations

import numpy as np
import pytest

from railhunt import calibrate, dofs, linear, params
from railhunt.params import kmh_to_ms

GRID = np.arange(100.0, 705.0, 10.0)


@pytest.fixture(scope="module")
def hopf_I(model_linear, p_I):
    return linear.run_linear(model_linear, p_I, GRID, {})


@pytest.mark.parametrize("v_kmh", [50.0, 250.0, 377.0, 700.0])
def test_biorthonormality_of_all_62_eigenpairs(model, p_II, v_kmh):
    A, _ = linear.jacobian(model, p_II, kmh_to_ms(v_kmh))
    e = linear.eigen(A)
    assert e.lam.size == dofs.N_STATES
    np.testing.assert_allclose(e.chi.T @ e.phi, np.eye(dofs.N_STATES), atol=1e-10)
    np.testing.assert_allclose(e.chi.T @ A @ e.phi, np.diag(e.lam), atol=1e-10 * np.abs(e.lam).max())
    # they are eigenvectors: A phi = phi Lambda
    np.testing.assert_allclose(A @ e.phi, e.phi * e.lam, atol=1e-9 * np.abs(e.lam).max())


@pytest.mark.parametrize("case", ["I", "II"])
@pytest.mark.parametrize("v_kmh", [20.0, 100.0, 200.0])
def test_all_eigenvalues_stable_at_low_speed(model, cfg, case, v_kmh):
    p = params.case_vector(cfg, case)
    A, _ = linear.jacobian(model, p, kmh_to_ms(v_kmh))
    assert np.linalg.eigvals(A).real.max() < 0


def test_shipped_config_is_calibrated_to_377_kmh(hopf_I):
    """docs/parameters.md: the one calibration target, Case I with linear creep."""
    assert hopf_I["summary"]["v_cr_kmh"] == pytest.approx(377.0, abs=0.5)


def test_hunting_speed_is_a_root_of_the_tracked_real_part(model_linear, p_I, hopf_I):
    h = hopf_I["hopf"]
    assert abs(h.lam1.real) < 1e-5 * abs(h.lam1)
    ref = h.phi[:, 0]
    for dv, sign in ((-2.0, -1), (2.0, 1)):
        A, _ = linear.jacobian(model_linear, p_I, kmh_to_ms(h.v_cr_kmh + dv))
        e = linear.eigen(A)
        k = np.argmax(linear.mac(ref[:, None], e.phi)[0])
        assert np.sign(e.lam[k].real) == sign
    # no eigenvalue at all has crossed before v_cr
    assert hopf_I["summary"]["stable_below_v_cr"]
    assert hopf_I["summary"]["max_real_below_v_cr"] < 0


def test_hunting_speed_independent_of_the_grid(model_linear, p_I, hopf_I):
    coarse = linear.run_linear(model_linear, p_I, np.arange(100.0, 720.0, 30.0), {"tol_kmh": 0.001})
    assert coarse["summary"]["v_cr_kmh"] == pytest.approx(hopf_I["summary"]["v_cr_kmh"], abs=0.01)


def test_principal_pairs(hopf_I):
    h = hopf_I["hopf"]
    s = hopf_I["summary"]
    assert s["omega_rad_s"] == pytest.approx(h.lam1.imag)
    assert s["f_hopf_hz"] == pytest.approx(h.lam1.imag / (2 * np.pi))
    # kappa = lambda_3 / lambda_1 - 1 (Eqs. 12-14)
    assert complex(*s["kappa"]) == pytest.approx(h.lam3 / h.lam1 - 1)
    # the shadow pair: stable, a lateral mode at nearly the same frequency (Eq. 10)
    assert h.lam3.real < 0
    assert abs(h.lam3.imag / h.lam1.imag - 1) < 0.1
    assert linear.lateral_fraction(h.phi[:, 2:3])[0] > 0.5
    # Eq. (6): phi_2, phi_4 are the conjugates; y_w11 components fixed to 1
    np.testing.assert_allclose(h.phi[:, 1], h.phi[:, 0].conj())
    np.testing.assert_allclose(h.phi[dofs.Y_W11, [0, 2]], 1.0)
    np.testing.assert_allclose(h.chi.T @ h.phi, np.eye(4), atol=1e-10)


def test_critical_mode_is_bogie_hunting(hopf_I):
    """Lateral, with the front bogie's leading wheelset among the largest lateral displacements."""
    phi = hopf_I["hopf"].phi[:, 0]
    assert linear.lateral_fraction(phi[:, None])[0] > 0.9
    y = {ws: abs(phi[dofs.q_index(f"y_{ws}")]) for ws in dofs.WHEELSETS}
    assert y["w11"] >= 0.5 * max(y.values())


def test_fixed_phase_normalisation_is_continuous_in_speed(model_linear, p_I, hopf_I):
    """Fixing the y_w11 entry removes the solver's arbitrary phase: the tracked vector varies smoothly."""
    h = hopf_I["hopf"]
    A, _ = linear.jacobian(model_linear, p_I, kmh_to_ms(h.v_cr_kmh + 0.5))
    e = linear.eigen(A)
    k = np.argmax(linear.mac(h.phi[:, :1], e.phi)[0])
    phi, _ = linear.fix_phase(e.phi[:, k], e.chi[:, k])
    assert np.linalg.norm(phi - h.phi[:, 0]) < 0.05 * np.linalg.norm(h.phi[:, 0])


def test_root_locus_tracks_branches_without_jumps(hopf_I):
    rl = hopf_I["root_locus"]
    j = hopf_I["hopf"].branch
    lam = rl.lam[:, j]
    ok = ~np.isnan(lam.real)
    assert ok.sum() == GRID.size  # the critical branch exists over the whole grid
    # consecutive eigenvalues of a tracked branch move by much less than the branch's frequency
    assert np.abs(np.diff(lam[ok])).max() < 0.2 * np.abs(lam).min()


def test_no_crossing_on_the_grid_raises_a_clear_error(model_linear, p_I):
    rl = linear.root_locus(model_linear, p_I, np.arange(100.0, 300.0, 20.0))
    with pytest.raises(linear.ConvergenceError,
                       match="no oscillatory eigenvalue crosses Re = 0 between 100.0 and 280.0"):
        linear.hunting_speed(model_linear, p_I, rl)


def test_equilibrium_non_convergence_is_reported(model_linear, p_I):
    with pytest.raises(linear.ConvergenceError, match=r"equilibrium at V = 360.00 km/h did not converge in 1 Newton"):
        linear.equilibrium(model_linear, p_I, 100.0, max_iter=1, tol=1e-30)


@pytest.mark.slow
def test_calibration_recovers_the_shipped_factor(model_linear, cfg):
    cal = calibrate.calibrate(model_linear, cfg, grid_kmh=np.arange(300.0, 460.0, 20.0))
    assert cal.v_cr_kmh == pytest.approx(377.0, abs=0.01)
    assert cal.k_creep == pytest.approx(cfg["parameters"]["k_creep"]["value"], rel=1e-4)
    assert 0.5 < cal.k_creep < 1.0  # docs/parameters.md: a value far outside would say the model differs


@pytest.mark.slow
def test_heuristic_creep_lowers_the_hunting_speed_through_equilibrium_saturation(model_heuristic, p_I):
    """The spin creepage at equilibrium (f_12 delta_0 / r_0 per wheel) gives beta > 0, alpha < 1."""
    h = linear.run_linear(model_heuristic, p_I, GRID, {})["summary"]
    assert h["v_cr_kmh"] < 377.0 - 1.0
    g = lambda n: p_I[params.P_INDEX[n]]  # noqa: E731
    f12 = g("k_creep") * g("f_12")
    N0 = (g("m_c") / 4 + g("m_t") / 2 + g("m_w")) * g("g") / 2
    beta = f12 * g("delta_0") / g("r_0") / (g("mu") * N0 * np.hypot(1, g("delta_0")))
    alpha = 1 - beta / 3 + beta**2 / 27
    # the linearised heuristic model equals the linear one with all creep coefficients scaled by alpha
    p = p_I.copy()
    p[params.P_INDEX["k_creep"]] *= alpha
    from railhunt.model import load

    v_lin = linear.run_linear(load("linear"), p, GRID, {})["summary"]["v_cr_kmh"]
    assert h["v_cr_kmh"] == pytest.approx(v_lin, abs=0.3)
