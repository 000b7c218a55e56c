"""Model variants (config section ``model``): hashes, invariants of each switch, generated code of each variant."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from railhunt import dofs, linear, params
from railhunt.model import codegen, symbolic as S
from railhunt.model.options import ModelOptions
from railhunt.params import ConfigError

from .test_model import random_states

pytestmark = pytest.mark.slow  # excluded from `make test-fast`

ROLL = ModelOptions(roll_shift=True)
PRELOAD = ModelOptions(preload_stiffness=True)
PRINTED = ModelOptions(lateral_arms="printed")
ALL = ModelOptions(roll_shift=True, preload_stiffness=True, lateral_arms="printed")


def _num(expr_matrix, values: dict) -> np.ndarray:
    return np.array(expr_matrix.xreplace({S.P[k]: v for k, v in values.items() if k in S.P}), dtype=float)


@pytest.fixture(scope="module")
def vals(cfg):
    return params.resolve(cfg["parameters"], cfg["cases"]["I"])


# --------------------------------------------------------------------------- options, hash
def test_every_switch_changes_the_model_hash_and_its_key():
    variants = [ModelOptions(), ROLL, PRELOAD, PRINTED, ALL]
    for creep in S.CREEP_LAWS:
        hashes = {codegen.model_hash(creep, o) for o in variants}
        assert len(hashes) == len(variants)
    assert [o.key() for o in variants] == [
        "default", "roll_shift", "preload_stiffness", "lateral_arms=printed",
        "roll_shift+preload_stiffness+lateral_arms=printed"]
    # the config section and the object give the same hash; missing keys are the defaults
    assert codegen.model_hash("linear", {"roll_shift": True}) == codegen.model_hash("linear", ROLL)
    assert codegen.model_hash("linear", {}) == codegen.model_hash("linear") == codegen.model_hash("linear", None)


@pytest.mark.parametrize("section, msg", [
    ({"roll_shift": 1}, "model.roll_shift = 1: must be true or false"),
    ({"lateral_arms": "paper"}, "model.lateral_arms = 'paper': must be one of ['consistent', 'printed']"),
    ({"rollshift": True}, "model: unknown key 'rollshift'"),
])
def test_bad_options_are_one_line_errors(section, msg):
    with pytest.raises(ConfigError, match=msg.replace("[", r"\[").replace("]", r"\]")):
        ModelOptions.from_config(section)


def test_default_options_generate_the_documented_model():
    """The defaults leave the derivation as it was: the switches add terms only when set."""
    assert S.suspension_forces() == S.suspension_forces(ModelOptions())
    for creep in S.CREEP_LAWS:
        assert S.wheelset_forces(creep).forces == S.wheelset_forces(creep, ModelOptions()).forces
    # and each switch does change what it claims to change, nothing else
    assert S.suspension_forces(ROLL) == S.suspension_forces()
    assert S.wheelset_forces("linear", PRELOAD).forces == S.wheelset_forces("linear").forces
    assert S.wheelset_forces("linear", PRINTED).forces == S.wheelset_forces("linear").forces
    assert S.wheelset_forces("linear", ROLL).forces != S.wheelset_forces("linear").forces
    assert S.suspension_forces(PRELOAD) != S.suspension_forces()


# --------------------------------------------------------------------------- roll shift
def _contact_stiffness(options, vals, loaded: bool) -> np.ndarray:
    """Stiffness -dG/d(y, z, psi, phi) of the wheel-rail normal forces of one wheelset (creep removed).

    Unloaded (all states zero) it is the elastic part, proportional to K_rz; loaded (z at the static wheel
    load N_0) it adds the geometric terms proportional to N_0.
    """
    wf = S.wheelset_forces("linear", options)
    J = sp.Matrix([g.xreplace({S.F_T: 0}) for g in wf.forces]).jacobian(sp.Matrix(S.W_STATES[:4]))
    at = {s: 0 for s in S.W_STATES}
    at[S.V] = 50.0
    if loaded:
        at[S.WZ] = -vals["N_0"] / vals["K_rz"]
    return -_num(J.xreplace(at), dict(vals, k_creep=0.0))


@pytest.mark.parametrize("conicity", [0.025, 0.1, 0.6])
def test_roll_shift_makes_the_elastic_contact_stiffness_symmetric(vals, conicity):
    """A penalty contact is conservative: its elastic stiffness must be symmetric. With the contact-point
    shift it is (exactly when the contact angle is the small-angle one, delta_0 = lambda); as printed
    (A.34) K_y,phi / K_phi,y = a / (a - lambda r_0)."""
    v = dict(vals, conicity=conicity, delta_0=conicity)
    K = _contact_stiffness(ROLL, v, loaded=False)
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-12 * np.abs(K).max())
    K0 = _contact_stiffness(ModelOptions(), v, loaded=False)
    a, r0 = v["a"], v["r_0"]
    assert K0[0, 3] / K0[3, 0] == pytest.approx(a / (a - conicity * r0), rel=1e-12)
    # with the true contact angle arctan(lambda) the remaining asymmetry is O(lambda^2)
    v = dict(vals, conicity=conicity, delta_0=np.arctan(conicity))
    K = _contact_stiffness(ROLL, v, loaded=False)
    assert abs(K[0, 3] / K[3, 0] - 1) < conicity**2 / 2


def test_printed_contact_stiffness_matches_the_review_numbers(vals):
    """Loaded stiffness at conicity 0.025 as printed: K_y,phi = -4.094e7, K_phi,y = -4.043e7 N/rad."""
    K = _contact_stiffness(ModelOptions(), vals, loaded=True)
    assert K[0, 3] == pytest.approx(-4.094e7, rel=1e-3)
    assert K[3, 0] == pytest.approx(-4.043e7, rel=1e-3)
    # with the shift the elastic asymmetry is gone; the rest is the tilt of the normal force,
    # -N_z phi in (A.35), whose moment counterpart the printed contact position (A.36-A.41) lacks
    K = _contact_stiffness(ROLL, vals, loaded=True)
    lam, d0, N0, Krz, a = (vals[k] for k in ("conicity", "delta_0", "N_0", "K_rz", "a"))
    assert K[0, 3] - K[3, 0] == pytest.approx(2 * N0 * (1 - lam * d0) + 2 * Krz * a * (lam - d0), rel=1e-9)


# --------------------------------------------------------------------------- preload stiffness
def test_preload_stiffness_is_the_inverted_pendulum(vals):
    """A body carried on preloaded springs a height H below its mass centre has roll and pitch stiffness
    -W H (W the load): the carbody -m_c g (h - h_G - h_0); each bogie frame -(m_c/2) g h_0 (the
    carbody load on springs h_0 above its mass centre) - (m_c/2 + m_t) g h_G (carried h_G below)."""
    K0, _ = S.suspension_matrices()
    K1, _ = S.suspension_matrices(PRELOAD)
    D = _num(K1 - K0, vals)
    g, mc, mt, h, h0, hG = (vals[k] for k in ("g", "m_c", "m_t", "h", "h_0", "h_G"))
    want = np.zeros_like(D)
    for c in ("phi", "gamma"):
        want[dofs.q_index(f"{c}_c"), dofs.q_index(f"{c}_c")] = -mc * g * (h - hG - h0)
        for t in dofs.BOGIES:
            want[dofs.q_index(f"{c}_{t}"), dofs.q_index(f"{c}_{t}")] = -(mc / 2) * g * h0 - (mc / 2 + mt) * g * hG
    np.testing.assert_allclose(D, want, rtol=1e-12, atol=1e-9)
    assert want[dofs.q_index("phi_c"), dofs.q_index("phi_c")] == pytest.approx(-3.37e5, rel=1e-3)
    assert want[dofs.q_index("phi_t1"), dofs.q_index("phi_t1")] == pytest.approx(-7.75e4, rel=1e-3)
    # damping is untouched
    assert S.suspension_matrices(PRELOAD)[1] == S.suspension_matrices()[1]


def test_preload_is_the_static_spring_force_of_the_model(model_linear, p_I):
    """Each element's preload equals coef * deflection at the static equilibrium of the model itself."""
    x = linear.equilibrium(model_linear, p_I, 100.0)
    sub = dict(zip(S.param_symbols(), p_I)) | dict(zip(S.state_symbols(), x))
    loaded = [el for el in S.suspension_elements() if el.preload != 0]
    assert {el.name.split("/")[0] for el in loaded} == {"K_sz", "K_pz"}
    for el in loaded:
        static = float((el.coef * el.deflection()).xreplace(sub))
        assert static == pytest.approx(float(el.preload.xreplace(sub)), rel=2e-3), el.name


# --------------------------------------------------------------------------- lateral arms
def test_lateral_arm_readings_agree_when_the_arms_coincide(vals):
    """Printed and consistent arms are one model at L_w = 0, L_t2 = L_t1, and two models otherwise."""
    for Lw, Lt2, same in ((0.0, vals["L_t1"], True), (0.1, vals["L_t1"], False), (0.0, 1.0, False)):
        v = dict(vals, L_w=Lw, L_t2=Lt2, C_py=2.0e4)
        Kc, Cc = (_num(M, v) for M in S.suspension_matrices())
        Kp, Cp = (_num(M, v) for M in S.suspension_matrices(PRINTED))
        equal = np.allclose(Kc, Kp, rtol=0, atol=1e-9) and np.allclose(Cc, Cp, rtol=0, atol=1e-9)
        assert equal == same, (Lw, Lt2)


def test_printed_arms_are_the_printed_bogie_force(vals):
    """(A.6): the lateral spring pulls the bogie with arm L_t1 on its yaw and arm L_w on the wheelset yaw."""
    el = next(e for e in S.suspension_elements(PRINTED) if e.name == "K_py/w11")
    tangent = {S.P["curv"]: 0}
    d = el.deflection().xreplace(tangent)
    q = S.Q
    assert sp.expand(d - (q["y_w11"] + S.P["L_w"] * q["psi_w11"] - q["y_t1"] - S.P["L_t1"] * q["psi_t1"]
                          - S.P["h_G"] * q["phi_t1"])) == 0
    el = next(e for e in S.suspension_elements() if e.name == "K_py/w11")
    assert sp.expand(el.deflection().xreplace(tangent) - d + S.P["L_w"] * q["psi_t1"]) == 0  # bogie arm L_t1 + L_w


@pytest.mark.parametrize("options", [ROLL, PRELOAD, PRINTED, ALL], ids=lambda o: o.key())
def test_every_variant_keeps_the_suspension_reciprocal_and_mirror_symmetric(vals, options):
    v = dict(vals, L_w=0.1, L_t2=1.0, C_py=2.0e4)
    K, C = (_num(M, v) for M in S.suspension_matrices(options))
    P = dofs.front_rear_permutation()[: dofs.N_DOF, : dofs.N_DOF]
    for M in (K, C):
        np.testing.assert_allclose(M, M.T, atol=1e-9 * np.abs(M).max())
        np.testing.assert_allclose(P @ M @ P.T, M, atol=1e-9 * np.abs(M).max())


# --------------------------------------------------------------------------- generated code of each variant
def _python_module(src: str) -> dict:
    """Execute generated source without numba (the decorator becomes the identity): tests the code text."""
    src = src.replace("from numba import njit", "njit = lambda *a, **k: (lambda f: f)")
    ns: dict = {}
    exec(compile(src, "<generated>", "exec"), ns)
    return ns


@pytest.mark.parametrize("creep, options", [("linear", ROLL), ("linear", PRELOAD), ("linear", PRINTED),
                                            ("heuristic", ALL)], ids=lambda o: getattr(o, "key", lambda: o)())
def test_generated_code_equals_symbolic_model_for_every_variant(vals, creep, options):
    """Each switch with linear creep, all of them with heuristic creep (the default: tests/test_model.py)."""
    v = dict(vals, L_w=0.1, L_t2=1.0, C_py=2.0e4)  # arms that tell the two readings apart
    p = params.vector(v)
    mod = _python_module(codegen.generate_source(creep, options))
    ref = sp.lambdify([S.state_symbols(), S.param_symbols(), S.V], S.full_rhs(creep, options), "numpy")
    c = mod["prepare"](p)
    for kind in ("plain", "flange"):
        for x in random_states(2, flange=kind == "flange"):
            for V in (30.0, 104.7):
                want = np.array(ref(x, p, V), dtype=float)
                got = np.empty(dofs.N_STATES)
                mod["rhs"](x, c, V, got)
                np.testing.assert_allclose(got, want, rtol=1e-11, atol=1e-11 * np.abs(want).max())
    # the Jacobian against central differences of the generated right-hand side
    x = random_states(1)[0]
    J = np.empty((dofs.N_STATES, dofs.N_STATES))
    mod["jac"](x, c, 104.7, J)
    f = lambda y: (lambda o: (mod["rhs"](y, c, 104.7, o), o)[1])(np.empty(dofs.N_STATES))  # noqa: E731
    for j in (dofs.q_index("y_w11"), dofs.q_index("phi_w11"), dofs.q_index("phi_c"), dofs.v_index("psi_t1")):
        e = np.zeros(dofs.N_STATES)
        e[j] = 1e-7
        np.testing.assert_allclose(J[:, j], (f(x + e) - f(x - e)) / 2e-7, rtol=1e-5, atol=1e-6 * np.abs(J).max())


def test_a_variant_model_records_its_switches_and_is_loaded_as_built(tmp_path):
    """The model stage's manifest carries the switches; a stage loads that variant, and refuses another."""
    import json

    from railhunt.model import compiled

    compiled.generate("linear", tmp_path, ROLL)
    manifest = json.loads((tmp_path / compiled.MANIFEST_FILE).read_text())
    assert manifest["model_options"] == ROLL.as_dict()
    m = compiled.load("linear", tmp_path)  # imports only: numba compiles on the first call
    assert m.options == ROLL and m.model_hash == m.module.MODEL_HASH == codegen.model_hash("linear", ROLL)
    with pytest.raises(RuntimeError, match="is variant roll_shift, not default"):
        compiled.load("linear", tmp_path, options=ModelOptions())


def test_roll_shift_removes_the_high_conicity_contact_instability(vals):
    """At conicity 0.6 and 50 km/h the printed contact has an unstable ~190 Hz contact mode (Re +4.3 1/s);
    with the contact-point shift it is stable. (Compiles the roll-shift variant once, as the CLI test does.)"""
    from railhunt import variants
    from railhunt.model import load

    printed, = variants.high_conicity(load("linear"), vals, [0.6], [50.0], min_frequency_hz=50.0)
    shifted, = variants.high_conicity(load("linear", options=ROLL), vals, [0.6], [50.0], min_frequency_hz=50.0)
    assert printed["max_re_per_s"] == pytest.approx(4.30, abs=0.05) and 150 < printed["freq_hz"] < 250
    assert shifted["max_re_per_s"] < 0 and 150 < shifted["freq_hz"] < 250


@pytest.mark.parametrize("creep,options", [("heuristic", ModelOptions()), ("linear", ALL)],
                         ids=["heuristic-default", "linear-all-switches"])
def test_only_the_wheelset_rows_are_nonlinear(creep, options):
    """The expansion evaluates f_s = F(x_eq + x) - A x by the wheelset forces alone (multiscale._model_kernels):
    every other row of F is affine in the states, the wheelset rows are not."""
    f = S.full_rhs(creep, options)
    states = S.state_symbols()
    rows = {dofs.v_index(f"{k}_{ws}") for ws in dofs.WHEELSETS for k in dofs.WHEELSET_COORDS}
    assert len(rows) == 16

    def degree(i):
        return sp.Poly(sp.expand(f[i]), *states).total_degree()

    assert [i for i in range(dofs.N_STATES) if i not in rows and degree(i) > 1] == []
    assert all(f[i].has(sp.Piecewise) or degree(i) > 1 for i in rows)
