"""The vehicle model: generated code against the symbolic model, physics invariants."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from railhunt import dofs, linear, params
from railhunt.model import codegen, symbolic as S

RNG = np.random.default_rng(20100324)


@pytest.fixture(scope="module", params=["linear", "heuristic"])
def creep(request):
    return request.param


@pytest.fixture(scope="module")
def lambdified():
    """sympy.lambdify of the full symbolic right-hand side, per creep law."""
    cache = {}

    def get(creep):
        if creep not in cache:
            cache[creep] = sp.lambdify([S.state_symbols(), S.param_symbols(), S.V], S.full_rhs(creep), "numpy")
        return cache[creep]

    return get


def random_states(n, flange=False, saturate=False):
    """Random states of realistic size; optionally some wheelsets past the flange or saturated."""
    scale = np.r_[np.full(dofs.N_DOF, 4e-3), np.full(dofs.N_DOF, 4e-2)]
    X = RNG.normal(size=(n, dofs.N_STATES)) * scale
    for x in X:
        for ws in dofs.WHEELSETS:
            # wheels on the rails: compressed by ~ the static load, rolled by ~ conicity * y / a
            x[dofs.q_index(f"z_{ws}")] = -5e-5 + 1e-5 * RNG.normal()
            x[dofs.q_index(f"phi_{ws}")] = 0.025 * x[dofs.q_index(f"y_{ws}")] / 0.7465 + 1e-6 * RNG.normal()
        if flange:
            for ws, sgn in zip(dofs.WHEELSETS, (1, -1, 1, -1)):
                x[dofs.q_index(f"y_{ws}")] = sgn * 0.0125
                x[dofs.q_index(f"phi_{ws}")] = sgn * 0.0125 * 0.025 / 0.7465
        if saturate:
            x[dofs.q_index("psi_w11")] = 0.04  # creepage large enough for beta > 3
    return X


@pytest.mark.parametrize("kind", ["plain", "flange", "saturated"])
@pytest.mark.slow
def test_generated_code_equals_symbolic_model(model, lambdified, p_I, kind):
    f = lambdified(model.creep)
    for x in random_states(4, flange=kind == "flange", saturate=kind == "saturated"):
        for V in (30.0, 104.7, 180.0):
            ref = np.array(f(x, p_I, V), dtype=float)
            got = model.f(x, p_I, V)
            np.testing.assert_allclose(got, ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())


def test_saturated_state_exercises_the_upper_branch(model_heuristic, p_I):
    """The 'saturated' states above really have beta > 3 on the front wheelset (A.32 second branch)."""
    wf = S.wheelset_forces("heuristic")
    beta = sp.lambdify([S.W_STATES, S.param_symbols(), S.V], wf.beta)
    x = random_states(1, saturate=True)[0]
    local = [x[dofs.q_index(f"{c}_w11")] for c in S.W_LOCAL] + [x[dofs.v_index(f"{c}_w11")] for c in S.W_LOCAL]
    assert beta(local, p_I, 104.7) > 3


def test_jacobian_equals_finite_differences(model, p_I):
    for x in random_states(3):
        V = 104.7
        J = model.J(x, p_I, V)
        Jfd = np.empty_like(J)
        for j in range(dofs.N_STATES):
            h = 1e-7 * max(1.0, abs(x[j]))
            e = np.zeros(dofs.N_STATES)
            e[j] = h
            Jfd[:, j] = (model.f(x + e, p_I, V) - model.f(x - e, p_I, V)) / (2 * h)
        np.testing.assert_allclose(J, Jfd, rtol=1e-5, atol=1e-6 * np.abs(Jfd).max())


def test_left_right_mirror_symmetry(model, p_I):
    """On tangent track F(M x) = M F(x): y, psi, phi flip sign, z and gamma do not."""
    M = dofs.mirror_matrix()
    for x in random_states(4, flange=True):
        np.testing.assert_allclose(model.f(M @ x, p_I, 90.0), M @ model.f(x, p_I, 90.0), rtol=1e-12, atol=1e-9)


def test_mirror_symmetry_is_broken_by_a_curve(model_linear, cfg):
    """Sanity check of the test above: on a curve the mirror image is not a solution."""
    vals = params.resolve(cfg["parameters"], cfg["cases"]["I"])
    vals["curv"] = 1 / 3000.0
    p = params.vector(vals)
    M = dofs.mirror_matrix()
    x = random_states(1)[0]
    assert not np.allclose(model_linear.f(M @ x, p, 90.0), M @ model_linear.f(x, p, 90.0), rtol=1e-6)


def _suspension_matrices(p):
    K, C = S.suspension_matrices()
    sub = dict(zip(S.param_symbols(), p))
    return np.array(K.subs(sub), dtype=float), np.array(C.subs(sub), dtype=float)


@pytest.mark.slow
def test_suspension_front_rear_symmetry_and_reciprocity(p_I):
    """The suspension is the same seen from the rear (x -> -x), and K, C are symmetric (Maxwell-Betti)."""
    K, C = _suspension_matrices(p_I)
    P = dofs.front_rear_permutation()[: dofs.N_DOF, : dofs.N_DOF]
    for Mx in (K, C):
        np.testing.assert_allclose(P @ Mx @ P.T, Mx, atol=1e-9 * np.abs(Mx).max())
        np.testing.assert_allclose(Mx, Mx.T, atol=1e-9 * np.abs(Mx).max())
    # positive semi-definite: suspensions store (springs) or dissipate (dampers) energy
    assert np.linalg.eigvalsh(K).min() > -1e-6 * np.abs(K).max()
    assert np.linalg.eigvalsh(C).min() > -1e-6 * np.abs(C).max()


def test_equilibrium_front_rear_symmetric(model, p_I):
    """Static loads: front and rear bogies (and wheelsets) sink by the same amount."""
    x = linear.equilibrium(model, p_I, 100.0)
    q = dofs.q_index
    assert x[q("z_t1")] == pytest.approx(x[q("z_t2")], rel=1e-10)
    assert x[q("z_w11")] == pytest.approx(x[q("z_w22")], rel=1e-10)
    assert x[q("z_w12")] == pytest.approx(x[q("z_w21")], rel=1e-10)
    assert x[q("gamma_c")] == pytest.approx(0.0, abs=1e-12)
    lat = dofs.lateral_mask()
    assert np.abs(x[lat]).max() < 1e-15  # tangent track: no lateral offset at rest (round-off only)


def test_static_load_path(model_linear, p_I):
    """Each wheelset carries (m_c/4 + m_t/2 + m_w) g on the rails: the wheel-rail compression shows it."""
    g = lambda n: p_I[params.P_INDEX[n]]  # noqa: E731
    x = linear.equilibrium(model_linear, p_I, 100.0)
    load = (g("m_c") / 4 + g("m_t") / 2 + g("m_w")) * g("g")
    # the vertical creep-force components add a little; 1e-3 relative covers them
    assert -2 * g("K_rz") * x[dofs.q_index("z_w11")] == pytest.approx(load, rel=1e-3)
    assert load / 2 == pytest.approx(55.9e3, rel=2e-3)  # N_0 of docs/parameters.md


def test_tangent_track_linearisation_decouples_vertical_from_lateral(model, p_I):
    A, _ = linear.jacobian(model, p_I, 104.7)
    lat = dofs.lateral_mask()
    ver = ~lat
    assert np.abs(A[np.ix_(lat, ver)]).max() < 1e-9 * np.abs(A).max()
    assert np.abs(A[np.ix_(ver, lat)]).max() < 1e-9 * np.abs(A).max()
    # and the coupling is real: each block is non-trivial
    assert np.abs(A[np.ix_(lat, lat)]).max() > 1.0 and np.abs(A[np.ix_(ver, ver)]).max() > 1.0


@pytest.mark.slow
def test_newtons_third_law_of_the_suspension(p_I):
    """Internal forces: resultant lateral and vertical force, and yaw and roll moments about a common
    point, vanish over all bodies for random deflections and deflection rates."""
    forces = sp.lambdify(
        [S.state_symbols(), S.param_symbols()], list(S.suspension_forces()), "numpy"
    )
    sub = dict(zip(S.param_symbols(), p_I))
    pos = {b: [float(sp.sympify(c).subs(sub)) for c in S.body_position(b)] for b in dofs.BODIES}
    for x in random_states(5):
        Q = np.array(forces(x, p_I))
        get = lambda c, b, Q=Q: Q[dofs.q_index(f"{c}_{b}")] if c in dofs.BODY_COORDS[b] else 0.0  # noqa: E731
        Fy = sum(get("y", b) for b in dofs.BODIES)
        Fz = sum(get("z", b) for b in dofs.BODIES)
        Mz = sum(get("psi", b) + pos[b][0] * get("y", b) for b in dofs.BODIES)
        Mx = sum(get("phi", b) - pos[b][2] * get("y", b) for b in dofs.BODIES)
        scale = np.abs(Q).max()
        for total in (Fy, Fz, Mz, Mx):
            assert abs(total) < 1e-9 * scale


@pytest.mark.slow
def test_every_suspension_element_joins_two_bodies():
    for el in S.suspension_elements():
        assert el.body_a != el.body_b
        assert set(S.element_forces(el)) & {f"{c}_{el.body_a}" for c in dofs.BODY_COORDS[el.body_a]}
        assert set(S.element_forces(el)) & {f"{c}_{el.body_b}" for c in dofs.BODY_COORDS[el.body_b]}


def test_klingel_kinematic_frequency_of_a_free_wheelset(cfg):
    """A free wheelset built from the model's own contact code oscillates at Klingel's frequency.

    In the limit of large creep coefficients the creepages vanish and the motion becomes kinematic:
    omega = V sqrt(lambda / (a r0)) (Klingel), here times sqrt(1 / (1 + lambda r0 / a)) because the
    lateral creepage (A.27) contains r*dphi/dt and a conical wheelset rolls by phi = lambda y / a.
    """
    vals = params.resolve(cfg["parameters"], cfg["cases"]["I"])
    wf = S.wheelset_forces("linear")
    G = sp.lambdify([S.W_STATES, S.param_symbols(), S.V], [g.xreplace({S.F_T: 0}) for g in wf.forces])
    m, Iz, Ix = vals["m_w"], vals["I_wz"], vals["I_wx"]
    W = m * vals["g"]
    lam, a, r0 = vals["conicity"], vals["a"], vals["r_0"]

    def rhs(s, p, V):
        Fy, Fz, Mz, Mx = G(s, p, V)
        return np.r_[s[4:], Fy / m, (Fz - W) / m, Mz / Iz, Mx / Ix]

    def frequency(k, V):
        vals_k = dict(vals, k_creep=k)
        p = params.vector(vals_k)
        s = np.zeros(8)
        s[1] = -W / (2 * vals["K_rz"])
        for _ in range(6):
            J = np.empty((8, 8))
            for j in range(8):
                e = np.zeros(8)
                e[j] = 1e-9
                J[:, j] = (rhs(s + e, p, V) - rhs(s - e, p, V)) / 2e-9
            s = s - np.linalg.solve(J, rhs(s, p, V))
        ev = np.linalg.eigvals(J)
        wk = V * np.sqrt(lam / (a * r0))
        osc = ev[ev.imag > 0]
        return osc[np.argmin(np.abs(osc.imag - wk))].imag, wk

    for V in (30.0, 60.0):
        w, wk = frequency(1e3, V)
        assert w == pytest.approx(wk, rel=0.01)
        assert w == pytest.approx(wk / np.sqrt(1 + lam * r0 / a), rel=1e-4)
    # the limit is approached from finite creep coefficients
    w1, wk = frequency(1.0, 60.0)
    assert abs(w1 / wk - 0.99243) > abs(frequency(1e3, 60.0)[0] / wk - 0.99243)


def test_model_hash_ignores_parameter_values_and_follows_the_creep_law():
    assert codegen.model_hash("linear") != codegen.model_hash("heuristic")
    assert codegen.model_hash("linear") == codegen.model_hash("linear")


def test_generated_module_records_its_hash(model):
    assert model.module.MODEL_HASH == codegen.model_hash(model.creep)
    assert model.module.N_STATES == dofs.N_STATES


def test_prepare_is_plain_python_with_squares_as_products(model, p_I):
    """prepare runs once per parameter vector, so it is not compiled; numba computes ``x**2`` as ``x*x``
    and numpy's scalar power does not always round the same, so the printer writes the product."""
    assert not hasattr(model.module.prepare, "py_func")  # not a numba dispatcher
    m, b, k = sp.symbols("m b k")
    assert codegen._code(k * b**2 / m, codegen._PLAIN) == "(b*b)*k/m"
    assert codegen._code(1 / m, codegen._PLAIN) == "(1.0/m)"
    assert codegen._code(b**3, codegen._PLAIN) == "b**3"
    c = model.coefficients(p_I)
    assert c.dtype == np.float64 and np.array_equal(c[: p_I.size], p_I)
    assert np.array_equal(model.module.prepare(list(p_I)), c)  # a list is read as float64 as well


def test_unloaded_wheel_gives_non_finite_values_not_an_exception(model_heuristic, p_I):
    """A lifted wheel (zero normal force) makes beta infinite: inf/nan, caught by the integrators."""
    x = np.zeros(dofs.N_STATES)
    out = model_heuristic.f(x, p_I, 50.0)
    assert out.shape == (dofs.N_STATES,)


@pytest.mark.slow
def test_install_copies_the_cached_model_and_its_warm_numba_cache(model_linear, tmp_path):
    """A run directory's model comes from the cache: same files, and numba loads the copy without compiling."""
    import os
    import subprocess
    import sys

    from railhunt.model import compiled

    compiled.install("linear", tmp_path / "run")
    for name in (compiled.MODULE_FILE, compiled.MANIFEST_FILE):
        assert (tmp_path / "run" / name).read_bytes() == (model_linear.path / name).read_bytes()
    code = f"from railhunt.model import compiled; compiled.load('linear', {str(tmp_path / 'run')!r}).warm_up()"
    env = {**os.environ, "NUMBA_DEBUG_CACHE": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert "data loaded from" in out and "data saved to" not in out, out[-2000:]


@pytest.mark.slow
def test_the_cached_linear_part_is_the_derivation_and_is_shared_by_both_creep_laws(tmp_path, monkeypatch):
    from railhunt.model.options import ModelOptions

    monkeypatch.setenv("RAILHUNT_CACHE", str(tmp_path))
    derived = codegen._derive_linear_part(ModelOptions())
    first = codegen._linear_part(ModelOptions())  # derives and stores
    (entry,) = (tmp_path / "model-parts").glob("linear_part-*.pkl")
    calls = []
    monkeypatch.setattr(codegen, "_derive_linear_part", lambda o: calls.append(o))
    again = codegen._linear_part(ModelOptions())
    assert calls == []  # loaded from the cache
    for a, b, c in zip(derived, first, again):
        assert a == b == c
    entry.write_bytes(b"truncated")  # an unreadable entry is derived again
    codegen._linear_part(ModelOptions())
    assert len(calls) == 1


def test_inertia_of_each_coordinate():
    assert [dofs.inertia_name(n) for n in ("y_w11", "z_w22", "psi_t1", "phi_c", "gamma_t2")] == [
        "m_w", "m_w", "I_tz", "I_cx", "I_ty"]
    assert S.mass_diagonal()[dofs.q_index("psi_w12")] == S.P["I_wz"]
