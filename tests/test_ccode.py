"""The smoothed flange dead band, and the C code of the model (built with the system compiler) against numba."""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import numpy as np
import pytest
import sympy as sp

from railhunt import dofs
from railhunt.model import ccode, symbolic as S
from railhunt.params import P_INDEX

from .test_model import random_states

pytestmark = pytest.mark.slow  # excluded from `make test-fast`

CC = shutil.which("gcc") or shutil.which("cc")
IFW = P_INDEX["flange_width"]
WIDTH = 1e-4


def _with_width(p, w):
    q = np.array(p, dtype=float)
    q[IFW] = w
    return q


def test_flange_blend_is_c2_and_exact_outside_its_interval(p_I):
    """F_t of the blend: the dead band outside [delta - w, delta + w], value, slope and curvature continuous at
    both ends, odd in y; with w = 0 the exact dead band (A.15)."""
    y, w = S.WY, S.P["flange_width"]
    K, d = float(p_I[P_INDEX["K_ry"]]), float(p_I[P_INDEX["delta"]])
    sub = {S.P["K_ry"]: K, S.P["delta"]: d}
    F = S.flange_piecewise(y).xreplace(sub)
    blend = S.flange_blend(y).xreplace(sub).xreplace({w: WIDTH})
    for edge, outside in ((d - WIDTH, sp.S.Zero), (d + WIDTH, K * (y - d))):
        for k in range(3):
            a = float(sp.diff(blend, y, k).subs(y, edge))
            b = float(sp.diff(outside, y, k).subs(y, edge))
            assert a == pytest.approx(b, abs=1e-9 * K * WIDTH ** (1 - k)), (edge, k)
    f = sp.lambdify([y, w], F)
    ys = np.linspace(-2 * d, 2 * d, 4001)
    exact = np.where(ys > d, K * (ys - d), np.where(ys < -d, K * (ys + d), 0.0))
    np.testing.assert_allclose([f(v, 0.0) for v in ys], exact, rtol=1e-12, atol=0)
    sm = np.array([f(v, WIDTH) for v in ys])
    out = np.abs(np.abs(ys) - d) >= WIDTH
    np.testing.assert_allclose(sm[out], exact[out], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(sm, -np.array([f(-v, WIDTH) for v in ys]), rtol=1e-12, atol=1e-9)
    assert np.all(np.diff(sm) >= 0)  # monotone
    band = ~out
    assert np.all(np.abs(sm[band]) >= np.abs(exact[band]) - 1e-9)  # the blend pushes a little before the corner


def test_numba_smoothed_flange_equals_the_symbolic_blend(model, p_I):
    """The generated numba code with flange_width > 0 against the symbolic blend, wheelset by wheelset."""
    wf = S.wheelset_forces(model.creep)
    ft = sp.lambdify([S.W_STATES, S.param_symbols(), S.V], S.flange_piecewise(S.WY))
    p = _with_width(p_I, WIDTH)
    d = float(p[P_INDEX["delta"]])
    rng = np.random.default_rng(7)
    for x in random_states(6):
        for ws, yv in zip(dofs.WHEELSETS, d + WIDTH * rng.uniform(-1.5, 1.5, 4) * rng.choice([-1, 1], 4)):
            x[dofs.q_index(f"y_{ws}")] = yv
        f_on = model.f(x, p, 100.0)
        f_off = model.f(x, _with_width(p, 0.0), 100.0)
        for ws in dofs.WHEELSETS:
            i = dofs.N_DOF + dofs.q_index(f"y_{ws}")
            loc = [x[dofs.q_index(f"{c}_{ws}")] for c in S.W_LOCAL] + [x[dofs.v_index(f"{c}_{ws}")] for c in S.W_LOCAL]
            dF = -(ft(loc, p, 100.0) - ft(loc, _with_width(p, 0.0), 100.0)) / float(p[P_INDEX["m_w"]])
            assert f_on[i] - f_off[i] == pytest.approx(dF, rel=1e-9, abs=1e-9 * abs(f_on[i]))
        assert wf is not None


@pytest.fixture(scope="module")
def clib(tmp_path_factory):
    """The generated C of both creep laws as shared libraries (ctypes)."""
    if CC is None:
        pytest.skip("no C compiler (gcc) on this machine")
    d = tmp_path_factory.mktemp("ccode")
    D = ctypes.POINTER(ctypes.c_double)
    libs = {}
    for creep in S.CREEP_LAWS:
        src = d / f"{creep}.c"
        src.write_text(ccode.generate_c_source(creep))
        so = d / f"{creep}.so"
        subprocess.run([CC, "-std=c99", "-O2", "-Wall", "-Werror", "-fPIC", "-shared", "-o", str(so), str(src), "-lm"],
                       check=True, capture_output=True)
        lib = ctypes.CDLL(str(so))
        lib.railhunt_prepare.argtypes = [D, D]
        lib.railhunt_rhs.argtypes = [D, D, ctypes.c_double, D]
        lib.railhunt_jac.argtypes = [D, D, ctypes.c_double, D]
        lib.railhunt_dfdp.argtypes = [D, D, ctypes.c_double, D, D]
        for f in ("railhunt_prepare", "railhunt_rhs", "railhunt_jac", "railhunt_dfdp"):
            getattr(lib, f).restype = None
        lib.railhunt_model_hash.restype = ctypes.c_char_p
        libs[creep] = lib
    return libs


def _ptr(a):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


class _C:
    """F, dF/dx, dF/dV, dF/dw of the C library for one parameter vector."""

    def __init__(self, lib, p):
        self.lib = lib
        self.c = np.empty(lib.railhunt_n_coef())
        lib.railhunt_prepare(_ptr(np.ascontiguousarray(p, dtype=float)), _ptr(self.c))

    def f(self, x, V):
        out = np.empty(dofs.N_STATES)
        self.lib.railhunt_rhs(_ptr(np.ascontiguousarray(x)), _ptr(self.c), float(V), _ptr(out))
        return out

    def J(self, x, V):
        out = np.empty(dofs.N_STATES**2)
        self.lib.railhunt_jac(_ptr(np.ascontiguousarray(x)), _ptr(self.c), float(V), _ptr(out))
        return out.reshape(dofs.N_STATES, dofs.N_STATES)

    def dfdp(self, x, V):
        dV, dw = np.empty(dofs.N_STATES), np.empty(dofs.N_STATES)
        self.lib.railhunt_dfdp(_ptr(np.ascontiguousarray(x)), _ptr(self.c), float(V), _ptr(dV), _ptr(dw))
        return dV, dw


def _states(p, n, rng):
    """Random states with wheelsets on the flange, in the blend's interval and inside the clearance."""
    d = float(p[P_INDEX["delta"]])
    X = random_states(n, saturate=False)
    for k, x in enumerate(X):
        for j, ws in enumerate(dofs.WHEELSETS):
            x[dofs.q_index(f"y_{ws}")] = (-1) ** (j + k) * (d + WIDTH * rng.uniform(-2.0, 2.0))
    return np.vstack([X, random_states(2, flange=True), random_states(2, saturate=True)])


@pytest.mark.parametrize("width", [0.0, WIDTH])
def test_c_code_equals_numba_model(clib, model, p_I, width):
    lib = clib[model.creep]
    assert lib.railhunt_model_hash().decode() == model.model_hash
    p = _with_width(p_I, width)
    cm = _C(lib, p)
    np.testing.assert_array_equal(cm.c, model.coefficients(p))
    rng = np.random.default_rng(2010)
    for x in _states(p, 8, rng):
        for V in (30.0, 104.7):
            f = model.f(x, p, V)
            np.testing.assert_allclose(cm.f(x, V), f, rtol=1e-14, atol=1e-14 * np.abs(f).max())
            J = model.J(x, p, V)
            np.testing.assert_allclose(cm.J(x, V), J, rtol=1e-13, atol=1e-14 * np.abs(J).max())


@pytest.mark.parametrize("width", [0.0, WIDTH])
def test_c_parameter_derivatives_equal_finite_differences(clib, model, p_I, width):
    """dF/dV and dF/d(flange_width) of the C code (AUTO's JAC=1) against central differences of the numba model."""
    p = _with_width(p_I, width)
    cm = _C(clib[model.creep], p)
    rng = np.random.default_rng(324)
    in_blend = 0
    for x in _states(p, 4, rng):
        V = 104.7
        dV, dw = cm.dfdp(x, V)
        h = 1e-4
        fd = (model.f(x, p, V + h) - model.f(x, p, V - h)) / (2 * h)
        np.testing.assert_allclose(dV, fd, rtol=1e-6, atol=1e-7 * np.abs(fd).max())
        if width > 0:
            hw = 1e-9
            fdw = (model.f(x, _with_width(p, width + hw), V) - model.f(x, _with_width(p, width - hw), V)) / (2 * hw)
            in_blend += bool(np.any(fdw))
            np.testing.assert_allclose(dw, fdw, rtol=1e-5, atol=1e-6 * max(np.abs(fdw).max(), 1.0))
        else:
            assert not np.any(dw)
    assert in_blend >= 3 or width == 0.0  # wheelsets in the blend's interval were tested
