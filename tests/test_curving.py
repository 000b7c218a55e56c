"""Steady curving: the suspension's curvature inputs, cant deficiency, quasi-static curving of the wheelsets."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from railhunt import dofs, linear, params
from railhunt.model import symbolic as S
from railhunt.model.options import ModelOptions

from .test_model import random_states


@pytest.fixture(scope="module")
def vals(cfg):
    return params.resolve(cfg["parameters"], cfg["cases"]["I"])


def _arc(s: float, R: float):
    """Point and unit tangent/normal of a track centreline at arc length s, turning towards -y (curv > 0)."""
    th = s / R  # heading turned clockwise by th
    pos = np.array([R * np.sin(th), -R + R * np.cos(th)])
    return pos, np.array([np.cos(th), -np.sin(th)]), np.array([np.sin(th), np.cos(th)])


@pytest.mark.parametrize("options", [ModelOptions(), ModelOptions(lateral_arms="printed")], ids=lambda o: o.key())
def test_curvature_inputs_are_the_arc_geometry(vals, options):
    """Every body at rest on its own track frame of an exact circle: each element's deflection, measured in the
    track frame at its attachment point, equals the model's constant (curvature-input) deflection; what remains
    is of second order in curv (bounded by (|xi|^3 + |eta| xi^2) curv^2 for the largest arm xi)."""
    R = 1.0e4
    v = dict(vals, curv=1 / R, L_w=0.1, L_t2=1.0)
    num = lambda e: float(sp.sympify(e).xreplace({S.P[k]: x for k, x in v.items() if k in S.P}))  # noqa: E731
    zero = {s: 0 for s in S.state_symbols()}
    for el in S.suspension_elements(options):
        if el.kind != "spring" or el.axis == 2:
            continue
        model_d = num(el.deflection().xreplace(zero))
        ends, bound = [], 1e-12
        for body, point in zip((el.body_a, el.body_b), el.points):
            xb = num(S.body_position(body)[0])
            xi, eta = num(point[0]) - xb, num(point[1])
            c, t, n = _arc(xb, R)  # body centre and heading on the arc
            g = c + xi * t + eta * n  # the point, globally
            cp, tp, npn = _arc(xb + xi, R)  # track frame at the point's arc position
            ends.append(np.array([(g - cp) @ tp, (g - cp) @ npn]))
            bound += (abs(xi) ** 3 + abs(eta) * xi**2) / R**2
        exact = ends[1][el.axis] - ends[0][el.axis]
        assert abs(model_d - exact) < bound, el.name
    # the inputs are not trivially zero: the secondary lateral spring sees L_c^2 curv / 2
    el = next(e for e in S.suspension_elements(options) if e.name == "K_sy/t1")
    assert num(el.deflection().xreplace(zero)) == pytest.approx(-v["L_c"] ** 2 / (2 * R), rel=1e-12)


@pytest.mark.parametrize("R", [3000.0, 6000.0])
def test_quasi_static_curving_reaches_the_pure_rolling_offset(model_linear, vals, R):
    """With a soft primary yaw and the cant balancing the centrifugal force, every wheelset steers radially and
    shifts outward to the pure-rolling offset y = r_0 a / (lambda R), where the longitudinal creepage vanishes."""
    V = 30.0
    v = dict(vals, curv=1 / R, phi_se=V**2 / (R * vals["g"]), K_px=1.0e3)
    x = linear.equilibrium(model_linear, params.vector(v), V)
    y0 = v["r_0"] * v["a"] / (v["conicity"] * R)
    for ws in dofs.WHEELSETS:
        assert x[dofs.q_index(f"y_{ws}")] == pytest.approx(y0, rel=2e-3), ws
        # nearly radial: a wheelset parallel to its bogie would have an angle of attack of L_t1 / R
        assert abs(x[dofs.q_index(f"psi_{ws}")]) < 0.15 * v["L_t1"] / R


def test_cant_deficiency_is_carried_by_the_rails(model_linear, vals):
    """At the steady-curving equilibrium the lateral wheel-rail forces add up to the total mass times the
    unbalanced lateral acceleration V^2/R - g phi_se: the curvature inputs are internal forces."""
    R, V, phi_se = 8000.0, 40.0, 0.01
    v = dict(vals, curv=1 / R, phi_se=phi_se)
    p = params.vector(v)
    x = linear.equilibrium(model_linear, p, V)
    c = model_linear.coefficients(p)
    total = 0.0
    out = np.empty(4)
    for ws in dofs.WHEELSETS:
        s = np.array([x[dofs.q_index(f"{k}_{ws}")] for k in S.W_LOCAL]
                     + [x[dofs.v_index(f"{k}_{ws}")] for k in S.W_LOCAL])
        model_linear.module.wheelset_forces(s, c, V, out)
        total += out[0]
    mass = v["m_c"] + 2 * v["m_t"] + 4 * v["m_w"]
    unbalanced = V**2 / R - v["g"] * phi_se
    assert abs(unbalanced) > 0.1
    assert total == pytest.approx(-mass * unbalanced, rel=1e-9)


@pytest.mark.slow
def test_generated_code_equals_symbolic_model_on_a_curve(model_linear, vals):
    v = dict(vals, curv=1 / 2500.0, phi_se=0.06)
    p = params.vector(v)
    f = sp.lambdify([S.state_symbols(), S.param_symbols(), S.V], S.full_rhs("linear"), "numpy")
    for x in random_states(3):
        ref = np.array(f(x, p, 50.0), dtype=float)
        np.testing.assert_allclose(model_linear.f(x, p, 50.0), ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())
