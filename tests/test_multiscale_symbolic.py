"""The sympy derivation of the multiple-scales expansion against the paper's printed equations."""

import numpy as np
import pytest
import sympy as sp

from railhunt.multiscale import symbolic as S


def test_order_equations_are_18a_to_18d():
    oe = S.order_equations(3)
    T, xi = oe.T, oe.xi
    D = lambda f, k: sp.diff(f, T[k])  # noqa: E731
    expected = [
        0,
        oe.Fn[1] - D(xi[0], 1),
        oe.Fn[2] - D(xi[1], 1) - D(xi[0], 2),
        oe.Fn[3] - D(xi[2], 1) - D(xi[1], 2) - D(xi[0], 3),
    ]
    for n in range(4):
        assert sp.simplify(oe.lhs[n] - (D(xi[n], 0) - S.LAMP * xi[n])) == 0
        assert sp.simplify(oe.rhs[n] - expected[n]) == 0, n


def test_forcing_orders_are_19a_to_19c():
    oe = S.order_equations(3)
    dF, xi = oe.dF, oe.xi
    assert oe.forcing[1] == dF[0]
    assert sp.simplify(oe.forcing[2] - dF[1] * xi[1]) == 0
    assert sp.simplify(oe.forcing[3] - (dF[1] * xi[2] + dF[2] * xi[1] ** 2 / 2)) == 0
    terms = S.forcing_terms(3)
    assert terms[0] == [(1, 0, ())]
    assert terms[1] == [(1, 1, (1,))]
    assert terms[2] == [(1, 1, (2,)), (sp.Rational(1, 2), 2, (1, 1))]


def test_scalar_surrogate_matches_multivariate_taylor_expansion():
    """The surrogate dF_k * product / k! is the symmetric multilinear form of the vector Taylor series."""
    eps = sp.Symbol("e")
    x = sp.symbols("x0:2")
    y = sp.symbols("y0:2")
    z = sp.symbols("z0:2")
    F = x[0] ** 3 * x[1] + sp.sin(x[1]) * x[0]  # a generic smooth function of two variables
    arg = {x[i]: x[i] + eps * y[i] + eps**2 * z[i] for i in range(2)}
    series = sp.series(F.xreplace(arg), eps, 0, 3).removeO()
    # multilinear reading of the surrogate: F^(2) = DF[y], F^(3) = DF[z] + 1/2 D^2F[y, y]
    grad = [sp.diff(F, v) for v in x]
    hess = [[sp.diff(F, a, b) for b in x] for a in x]
    F2 = sum(grad[i] * y[i] for i in range(2))
    F3 = sum(grad[i] * z[i] for i in range(2)) + sp.Rational(1, 2) * sum(
        hess[i][j] * y[i] * y[j] for i in range(2) for j in range(2))
    assert sp.simplify(series.coeff(eps, 1) - F2) == 0
    assert sp.simplify(series.coeff(eps, 2) - F3) == 0


@pytest.mark.slow
def test_harmonics_are_26_and_30_and_solvability_24_29_31():
    hb = S.harmonic_balance(3)
    m, b, w = S.M, S.B, S.OMEGA
    P1, P2 = hb.P[1], hb.P[2]
    T1 = hb.T[1]
    X1_paper = P1 / (sp.I * w * (m - b))  # Eq. (26) without the resonant C term
    X2_paper = P2 / (sp.I * w * (m - b)) - sp.Derivative(P1, T1) / (sp.I * w * (m - b)) ** 2  # Eq. (30)
    assert sp.simplify(hb.X[1] - X1_paper) == 0
    assert sp.simplify(hb.X[2] - X2_paper) == 0
    C1, C2 = hb.C[1], hb.C[2]
    slow = hb.T[1:]
    Pb = [p.subs(m, b) for p in hb.P]
    assert sp.simplify(hb.DA[1] - Pb[1]) == 0  # Eq. (24)
    assert sp.simplify(hb.DA[2] - (Pb[2] - sp.diff(C1, slow[0]))) == 0  # Eq. (29)
    assert sp.simplify(hb.DA[3] - (Pb[3] - sp.diff(C2, slow[0]) - sp.diff(C1, slow[1]))) == 0  # Eq. (31)


def test_modulation_equations_are_34():
    mod = S.modulation_equations()
    a, th = mod.a, mod.theta
    Sv = 0.3 - 0.7j
    for av, tv in ((1.3, 0.4), (0.2, -2.0)):
        Da = complex(mod.Da.subs({mod.S: Sv, a: av, th: tv}).evalf())
        Dth = complex(mod.Dtheta.subs({mod.S: Sv, a: av, th: tv}).evalf())
        ref = 2 * Sv * np.exp(-1j * tv)
        assert abs(Da - ref.real) < 1e-12  # Eq. (34a)
        assert abs(Dth - ref.imag / av) < 1e-12  # Eq. (34d)


@pytest.mark.slow
def test_plan_with_zero_constants():
    p = S.plan(3)
    assert p.X_needs[1] == (("P", 1),)
    assert set(p.X_needs[2]) == {("P", 2), ("DP", 1, 1)}
    assert [n[0][1] for n in p.S_needs[1:]] == [1, 2, 3]
    m = np.array([-2, 0, 3])
    P1 = np.array([1.0 + 2j, -0.5j, 0.25])
    np.testing.assert_allclose(p.X[1](m, 1, 2.0, P1), P1 / (1j * 2.0 * (m - 1)))
    report = S.report(2)
    assert "D_2 A" in report and "eps^2" in report


def test_the_disk_cache_gives_the_derivation_itself(tmp_path):
    """The harmonic balance read back from the code cache in another process is the derivation, term for term
    (srepr identical); an unreadable entry is derived again and rewritten."""
    import os
    import subprocess
    import sys

    import sympy as sp

    from railhunt.multiscale import symbolic as S

    derived = S.harmonic_balance.__wrapped__.__wrapped__(2)
    code = ("import sympy as sp; from railhunt.multiscale import symbolic as S; hb = S.harmonic_balance(2); "
            "print(sp.srepr((hb.X, hb.DA, hb.solvability)))")
    env = {**os.environ, "RAILHUNT_CACHE": str(tmp_path)}

    def run():
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                              check=True).stdout.strip()

    want = sp.srepr((derived.X, derived.DA, derived.solvability))
    assert run() == want  # derived, written
    (entry,) = tmp_path.glob("symbolic-*/harmonic_balance_2.pkl")
    assert run() == want  # read back
    entry.write_bytes(b"not a pickle")
    assert run() == want and entry.read_bytes() != b"not a pickle"
