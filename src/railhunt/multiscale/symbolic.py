"""Symbolic derivation of the multiple-scales expansion, Kim & Seok (2010) Eqs. (15)-(36).

Everything the numerics evaluate is derived here with sympy by substituting the
expansions into the rescaled modal equation and collecting powers of epsilon, not
typed in per order:

* :func:`order_equations` - Eq. (12) with d/dt = sum eps^k D_k (16) and
  xi = sum eps^n xi^(n) (17), the forcing expanded in a Taylor series about
  xi^(0): the order-by-order equations (18a)-(18d) and the forcing orders
  (19a)-(19c).
* :func:`harmonic_balance` - each xi^(n) written as a Fourier series in the fast
  phase omega*T0 with the placeholders P_n(m) for the m-th Fourier coefficient of
  F^(n) (Phi = P_1, Eq. 23; zeta = P_2, Eq. 28; eta = P_3, Eq. 32). For m != b the
  order-n equation gives the harmonic X_n(m) of xi^(n) (Eqs. 26, 30); for m = b it
  gives the solvability condition (Eqs. 24, 29, 31), solved for D_n A.
* :func:`modulation_equations` - A = (a/2) e^{i theta} (21b) turns D_n A into
  D_n a and D_n theta (Eqs. 34a-34f).

The forcing is a vector function F_p(xi_1..xi_4); its Taylor coefficients are
symmetric multilinear forms D^kF[.,...,.]. The derivation uses a scalar surrogate
``dF_k`` * (product of the k arguments) / k!, which has the same combinatorics; the
numerics read every term ``dF_k * xi_(j1) * ... * xi_(jk)`` as D^kF[x_j1, ..., x_jk]
(:func:`forcing_terms`). ``tests/test_multiscale_symbolic.py`` checks the surrogate
against the genuinely multivariate expansion.

The constants C_p^(n) (the resonant harmonic of xi^(n)) are kept general in the
derivation; :class:`Plan` sets them to zero (the amplitude A is then the whole
first harmonic of xi_p, and D_k C = 0), see docs/multiscale.md.
"""

from __future__ import annotations

import functools
import hashlib
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import sympy as sp

EPS = sp.Symbol("epsilon", positive=True)
OMEGA = sp.Symbol("omega", positive=True)
B = sp.Symbol("b", integer=True, nonzero=True)  # +1 for p = 1, 3; -1 for p = 2, 4 (Eq. 21a)
M = sp.Symbol("m", integer=True)  # harmonic index
LAMP = sp.Symbol("lambda_p'")  # lambda'_p = i b omega (Eq. 13)


def time_scales(order: int) -> tuple[sp.Symbol, ...]:
    """T_0 .. T_order (Eq. 15)."""
    return sp.symbols(f"T0:{order + 1}", real=True)


def surrogate_derivatives(order: int) -> tuple[sp.Symbol, ...]:
    """Placeholders dF_k for the k-th derivative of F_p at xi^(0) (dF_0 = F_p(xi^(0)))."""
    return sp.symbols(f"dF0:{order + 1}")


@dataclass(frozen=True)
class OrderEquations:
    """Eqs. (18a)-(18d) and (19a)-(19c) up to ``order``.

    ``lhs[n]`` is D_0 xi^(n) - lambda' xi^(n); ``rhs[n]`` is F^(n) - sum_k D_k xi^(n-k)
    with ``F^(n)`` kept as the symbol ``Fn[n]``; ``forcing[n]`` expresses F^(n) with the
    surrogate derivatives (``forcing[0]`` is 0: the epsilon^0 equation is unforced).
    """

    T: tuple
    xi: tuple
    Fn: tuple
    lhs: tuple
    rhs: tuple
    forcing: tuple
    dF: tuple


@cache
def order_equations(order: int) -> OrderEquations:
    """Collect powers of epsilon in Eq. (12) with the expansions (16), (17).

    Substitutes xi = sum_n eps^n xi^(n)(T_0, ..., T_N) and d/dt = sum_k eps^k D_k into
    d xi/dt - lambda' xi - eps F(xi) = 0, expands F about xi^(0) in a Taylor series and
    returns the coefficient of each eps^n, n = 0..order.
    """
    if order < 1:
        raise ValueError(f"order must be >= 1, got {order}")
    T = time_scales(order)
    xi = tuple(sp.Function(f"xi{n}")(*T) for n in range(order + 1))
    dF = surrogate_derivatives(order)
    x = sum(EPS**n * xi[n] for n in range(order + 1))
    ddt = sum(EPS**k * sp.diff(x, T[k]) for k in range(order + 1))
    dx = x - xi[0]
    taylor = sp.expand(sum(dF[k] * dx**k / sp.factorial(k) for k in range(order + 1)))
    residual = sp.expand(ddt - LAMP * x - EPS * taylor)
    Fn = tuple(sp.Symbol(f"F^({n})") for n in range(order + 1))
    lhs, rhs, forcing = [], [], []
    for n in range(order + 1):
        coeff = residual.coeff(EPS, n)
        f_n = sp.expand(taylor.coeff(EPS, n - 1)) if n >= 1 else sp.S.Zero
        # coeff = D0 xi_n - lam' xi_n + sum_k D_k xi_(n-k) - F^(n)
        l_n = sp.diff(xi[n], T[0]) - LAMP * xi[n]
        r_n = sp.expand(-(coeff - l_n) - f_n) + (Fn[n] if n >= 1 else 0)
        lhs.append(l_n)
        rhs.append(r_n)
        forcing.append(f_n)
        if sp.simplify(coeff - (l_n - r_n + (Fn[n] if n >= 1 else 0) - f_n)) != 0:  # pragma: no cover
            raise AssertionError(f"order {n}: inconsistent split of the epsilon^{n} equation")
    return OrderEquations(T, xi, Fn, tuple(lhs), tuple(rhs), tuple(forcing), dF)


def forcing_terms(order: int) -> list[list[tuple[sp.Rational, int, tuple[int, ...]]]]:
    """F^(n) (Eqs. 19a-19c) as lists of (coefficient, derivative order k, xi orders).

    A term ``(c, k, (j1, ..., jk))`` stands for c * D^kF(xi^(0))[xi^(j1), ..., xi^(jk)].
    ``result[n]`` is F^(n+1) (so ``result[0] = [(1, 0, ())]``: F^(1) = F(xi^(0))).
    """
    oe = order_equations(order)
    out = []
    for n in range(1, order + 1):
        terms = []
        for term in sp.Add.make_args(oe.forcing[n]):
            c, factors = term.as_coeff_mul()
            k, js = None, []
            for f in factors:
                base, exp = f.as_base_exp()
                if base in oe.dF:
                    k = oe.dF.index(base)
                elif base in oe.xi:
                    js += [oe.xi.index(base)] * int(exp)
                else:  # pragma: no cover
                    raise AssertionError(f"unexpected factor {f} in F^({n})")
            if k is None or k != len(js):  # pragma: no cover
                raise AssertionError(f"malformed term {term} in F^({n})")
            terms.append((sp.Rational(c), k, tuple(sorted(js))))
        out.append(sorted(terms, key=lambda t: (t[1], t[2])))
    return out


@dataclass(frozen=True)
class HarmonicBalance:
    """Fourier-projected order equations (Eqs. 22-32).

    ``X[n]`` is the harmonic m != b of xi^(n) (``X[0] = 0``): an expression in the
    placeholders ``P[j](m, T1..)`` (Fourier coefficients of F^(j)) and their
    slow-time derivatives. ``DA[n]`` is D_n A from the solvability condition at
    order n, with general ``C[j]``; ``solvability[n]`` the condition itself (= 0).
    """

    T: tuple
    A: sp.Expr
    C: tuple
    P: tuple
    X: tuple
    DA: tuple
    solvability: tuple


def _disk_cached(fn):
    """``fn(*args)`` (sympy results, picklable) kept in the code cache (:func:`railhunt.paths.cache_dir`) under
    a key of this file's source, sympy's and Python's versions: the derivation takes seconds, loading it
    milliseconds, and every expansion, branch and validate job needs it (:func:`railhunt.io.cached_pickle`)."""

    @functools.wraps(fn)
    def wrapper(*args):
        from ..io import cached_pickle
        from ..paths import cache_dir

        key = hashlib.sha256(Path(__file__).read_bytes() + f"{sp.__version__} {sys.version}".encode()).hexdigest()
        path = cache_dir() / f"symbolic-{key[:16]}" / f"{fn.__name__}{'_'.join(map(str, ('',) + args))}.pkl"
        return cached_pickle(path, lambda: fn(*args))

    return cache(wrapper)


@_disk_cached
def harmonic_balance(order: int) -> HarmonicBalance:
    """Project the order equations onto e^{i m omega T0} and solve order by order.

    With xi^(j) = sum_m X_j(m) e^{i m omega T0} (X_0(m) = A delta_{m b}, X_j(b) = C_j)
    and F^(n) = sum_m P_n(m) e^{i m omega T0}, the order-n equation at harmonic m reads

        i omega (m - b) X_n(m) = P_n(m) - sum_{k=1}^{n} D_k X_{n-k}(m).

    For m != b this is X_n(m) (Eqs. 26, 30); for m = b the left side vanishes and the
    right side must vanish too - the secular (solvability) condition, Eqs. (24), (29),
    (31) - which is solved for D_n A.
    """
    oe = order_equations(order)
    T = oe.T
    slow = T[1:]
    A = sp.Function("A")(*slow)
    C = (sp.S.Zero,) + tuple(sp.Function(f"C{j}")(*slow) for j in range(1, order + 1))
    P = (sp.S.Zero,) + tuple(sp.Function(f"P{j}")(M, *slow) for j in range(1, order + 1))
    E = sp.exp(sp.I * M * OMEGA * T[0])
    Xsym = [sp.Function(f"X{j}")(M, *slow) for j in range(order + 1)]

    def project(n, X_of, m_value=None):
        """The order-n equation (lhs - rhs) at harmonic m, divided by E."""
        sub = {oe.xi[j]: X_of[j] * E for j in range(order + 1)}
        sub[oe.Fn[n]] = P[n] * E
        expr = (oe.lhs[n] - oe.rhs[n]).xreplace(sub).subs(LAMP, sp.I * B * OMEGA).doit()
        expr = sp.expand(sp.simplify(expr / E))
        return expr if m_value is None else expr.subs(M, m_value)

    X = [sp.S.Zero]
    DA = [sp.S.Zero]
    solv = [sp.S.Zero]
    for n in range(1, order + 1):
        # non-resonant harmonic: earlier X_j known, X_0(m) = 0 for m != b
        X_of = [sp.S.Zero] + [X[j] for j in range(1, n)] + [Xsym[n]] + [sp.S.Zero] * (order - n)
        eq = project(n, X_of)
        sol = sp.solve(eq, Xsym[n], dict=True)
        if len(sol) != 1:  # pragma: no cover
            raise AssertionError(f"order {n}: cannot solve for X_{n}(m)")
        X.append(sp.simplify(sol[0][Xsym[n]]))
        # resonant harmonic m = b: X_0(b) = A, X_j(b) = C_j; i omega (b - b) X_n = 0
        X_res = [A] + [C[j] for j in range(1, n)] + [C[n]] + [sp.S.Zero] * (order - n)
        cond = sp.expand(project(n, X_res, m_value=B))
        solv.append(cond)
        dA = sp.Derivative(A, slow[n - 1])
        s = sp.solve(cond, dA, dict=True)
        if len(s) != 1:  # pragma: no cover
            raise AssertionError(f"order {n}: solvability condition does not determine D_{n} A")
        DA.append(sp.expand(s[0][dA]))
    return HarmonicBalance(T, A, C, P, tuple(X), tuple(DA), tuple(solv))


@dataclass(frozen=True)
class Modulation:
    """D_n a and D_n theta (Eqs. 34a-34f) for a secular amplitude S_n = D_n A."""

    a: sp.Symbol
    theta: sp.Symbol
    S: sp.Symbol
    Da: sp.Expr
    Dtheta: sp.Expr


@_disk_cached
def modulation_equations() -> Modulation:
    """Solve D_n (a/2 e^{i theta}) = S for the real D_n a and D_n theta (Eq. 21b -> 34).

    Returns Da = Re[2 S e^{-i theta}] and Dtheta = Im[2 S e^{-i theta}] / a.
    """
    a = sp.Symbol("a", positive=True)
    th = sp.Symbol("theta", real=True)
    Sr, Si = sp.symbols("S_r S_i", real=True)
    Da, Dth = sp.symbols("Da Dtheta", real=True)
    # D_n A = (D_n a / 2 + i a D_n theta / 2) e^{i theta}
    lhs = (Da / 2 + sp.I * a * Dth / 2) * sp.exp(sp.I * th)
    eq = sp.expand(lhs - (Sr + sp.I * Si), complex=True)
    re, im = eq.as_real_imag()
    sol = sp.solve([re, im], [Da, Dth], dict=True)[0]
    S = sp.Symbol("S")
    back = {Sr: sp.re(S), Si: sp.im(S)}
    return Modulation(a, th, S, sp.simplify(sol[Da]).xreplace(back), sp.simplify(sol[Dth]).xreplace(back))


# --------------------------------------------------------------------------- numeric plan
@dataclass
class Plan:
    """The symbolic results turned into numpy functions, with C_p^(n) = 0.

    ``X[n](m, b, omega, P1, ..., DP)`` evaluates the harmonic X_n(m) for m != b
    (n = 1..order-1: the k-th approximation reconstructs xi^(0..k-1), Eq. 36a);
    ``needs[n]`` lists the placeholders it takes, as ("P", j) for P_j(m) or
    ("DP", j, k) for D_k P_j(m). ``S[n]`` lists the same for D_n A (evaluated at
    m = b). ``forcing[n]`` is :func:`forcing_terms` for F^(n+1).
    """

    order: int
    X: list
    X_needs: list
    S: list
    S_needs: list
    forcing: list
    Da: object
    Dtheta: object
    exprs: dict


def _placeholders(expr, hb: HarmonicBalance):
    """Replace P_j(m, T..) and their slow derivatives by plain symbols; return (expr, needs)."""
    slow = hb.T[1:]
    rep, needs = {}, []
    for d in sorted(expr.atoms(sp.Derivative), key=str):
        f = d.expr
        j = hb.P.index(f) if f in hb.P else None
        if j is None:
            raise NotImplementedError(f"slow derivative of {f} is not a Fourier placeholder")
        vs = d.variable_count
        if len(vs) != 1 or vs[0][1] != 1:
            raise NotImplementedError(f"higher slow derivative {d} (needs order > 3)")
        k = slow.index(vs[0][0]) + 1
        s = sp.Symbol(f"D{k}P{j}")
        rep[d] = s
        needs.append(("DP", j, k))
    expr = expr.xreplace(rep)
    for j in range(1, len(hb.P)):
        if expr.has(hb.P[j]):
            s = sp.Symbol(f"P{j}")
            expr = expr.xreplace({hb.P[j]: s})
            needs.append(("P", j))
    return expr, sorted(set(needs), key=str)


def _needs_symbol(nd) -> sp.Symbol:
    return sp.Symbol(f"P{nd[1]}") if nd[0] == "P" else sp.Symbol(f"D{nd[2]}P{nd[1]}")


@cache
def plan(order: int) -> Plan:
    """Numeric plan up to ``order`` (1..3), with the arbitrary constants C_p^(n) = 0."""
    if not 1 <= order <= 3:
        raise ValueError(f"order must be 1, 2 or 3, got {order}")
    hb = harmonic_balance(order)
    zero_C = {c: 0 for c in hb.C[1:]}
    Xf, Xn, Sf, Sn, exprs = [None], [()], [None], [()], {}
    for n in range(1, order + 1):
        # the k-th approximation reconstructs xi^(0..k-1) (Eq. 36a): X_n for n < order
        if n < order:
            x = hb.X[n].xreplace(zero_C).doit()
            x, needs = _placeholders(x, hb)
            args = [M, B, OMEGA] + [_needs_symbol(nd) for nd in needs]
            Xf.append(sp.lambdify(args, x, "numpy"))
            Xn.append(tuple(needs))
            exprs[f"X{n}"] = x
        # D_n A holds P_j(b): name it like P_j(m); the numerics evaluate it at m = b
        s = hb.DA[n].xreplace(zero_C).doit()
        s = s.xreplace({hb.P[j].subs(M, B): hb.P[j] for j in range(1, len(hb.P))})
        s, sneeds = _placeholders(s, hb)
        sargs = [_needs_symbol(nd) for nd in sneeds]
        Sf.append(sp.lambdify(sargs, s, "numpy"))
        Sn.append(tuple(sneeds))
        exprs[f"D{n}A"] = s
    mod = modulation_equations()
    Da = sp.lambdify([mod.a, mod.theta, mod.S], mod.Da, "numpy")
    Dth = sp.lambdify([mod.a, mod.theta, mod.S], mod.Dtheta, "numpy")
    exprs["Da"], exprs["Dtheta"] = mod.Da, mod.Dtheta
    return Plan(order, Xf, Xn, Sf, Sn, forcing_terms(order), Da, Dth, exprs)


def report(order: int = 3) -> str:
    """A plain-text listing of the derived equations (for docs and the expansion stage log)."""
    oe = order_equations(order)
    hb = harmonic_balance(order)
    mod = modulation_equations()
    lines = ["Order-by-order equations (18):"]
    for n in range(order + 1):
        lines.append(f"  eps^{n}: {sp.sstr(oe.lhs[n])} = {sp.sstr(oe.rhs[n])}")
    lines.append("Forcing orders (19), surrogate dF_k = k-th derivative of F_p at xi^(0):")
    for n in range(1, order + 1):
        lines.append(f"  F^({n}) = {sp.sstr(oe.forcing[n])}")
    lines.append("Harmonics m != b of xi^(n) (26), (30):")
    for n in range(1, order + 1):
        lines.append(f"  X_{n}(m) = {sp.sstr(hb.X[n])}")
    lines.append("Solvability conditions (24), (29), (31) solved for D_n A:")
    for n in range(1, order + 1):
        lines.append(f"  D_{n} A = {sp.sstr(hb.DA[n])}")
    lines.append(f"Modulation (34): D_n a = {sp.sstr(mod.Da)},  D_n theta = {sp.sstr(mod.Dtheta)}")
    return "\n".join(lines)
