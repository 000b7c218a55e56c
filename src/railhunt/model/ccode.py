"""C code of the vehicle model, printed from the same sympy derivation as the numba code.

:func:`generate_c_source` returns one C99 translation unit (no includes beyond
``math.h``; no global state) with the functions

* ``int railhunt_n_coef(void)``: length of the coefficient vector; ``railhunt_model_hash()`` the
  :func:`.codegen.model_hash` it was generated for;
* ``void railhunt_prepare(const double *p, double *c)``: ``c = prepare(p)`` of the numba module
  (``p`` in :data:`railhunt.params.MODEL_PARAMS` order);
* ``void railhunt_rhs(const double *x, const double *c, double V, double *f)``: F(x; p, V);
* ``void railhunt_jac(const double *x, const double *c, double V, double *J)``: dF/dx, row-major 62 x 62;
* ``void railhunt_dfdp(const double *x, const double *c, double V, double *dV, double *dw)``: dF/dV
  and dF/d(flange_width), the parameter derivatives AUTO-07p asks for with ``JAC=1``.

The linear part (sparse ``-M^-1 K``, ``-M^-1 C``, body forces) and the common-subexpression
elimination are those of :mod:`.codegen`; the flange dead band, exact or smoothed by
``flange_width``, is :func:`.codegen.flange_pieces`; the saturation factor (A.32) is the same
branch. The Jacobian uses the same chain rule through ``alpha`` and ``F_t``, so C and numba agree
to rounding (tests/test_ccode.py). The speed derivative of the wheelset forces is analytic too:
``dG/dV + dG/dalpha alpha' dbeta/dV``.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.c import C99CodePrinter

from .. import dofs
from ..params import MODEL_PARAMS
from . import codegen
from . import symbolic as S
from .options import ModelOptions, as_options

PREFIX = "railhunt_"


class _Printer(C99CodePrinter):
    """C99 printer: plain doubles, small integer powers as products (as numba computes them)."""

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Integer(self, expr):
        return f"{int(expr)}.0"

    def _print_Rational(self, expr):
        return f"({float(expr.p)!r}/{float(expr.q)!r})"

    def _print_Pow(self, expr):
        b, e = expr.base, expr.exp
        if e.is_Integer and e != 0:
            k = abs(int(e))
            base = self.parenthesize(b, 1000)  # atom or parenthesised
            core = "*".join([base] * k) if k <= 4 else f"pow({self._print(b)}, {k}.0)"
            return f"({core})" if e > 0 else f"(1.0/({core}))"
        return super()._print_Pow(expr)


_PR = _Printer()


def _c(expr) -> str:
    return _PR.doprint(expr)


def _cse_lines(exprs, indent: str, prefix: str):
    reps, reduced = codegen.cse(exprs, prefix)
    return [f"{indent}const double {s} = {_c(e)};" for s, e in reps], reduced


def _free(exprs) -> set[str]:
    return {sym.name for e in exprs for sym in sp.sympify(e).free_symbols}


def _unpack(indent: str, exprs, flange: bool = True, source: str = "c") -> list[str]:
    """Parameters the expressions (and, with ``flange``, the flange branch) use, from ``c`` (or ``p``)."""
    used = _free(exprs) | ({"K_ry", "delta", "flange_width"} if flange else set())
    return [f"{indent}const double {n} = {source}[{i}];" for i, n in enumerate(MODEL_PARAMS) if n in used]


def _flange_lines(ind: str, derivatives: bool) -> list[str]:
    """The flange force of :func:`.codegen.flange_pieces` (w > 0) or the exact dead band (w = 0)."""
    d = derivatives
    L = [f"{ind}double F_t{', dF_t, dF_tw' if d else ''};", f"{ind}if (flange_width > 0.0) {{"]
    for k, (cond, F, dF, dFw) in enumerate(codegen.flange_pieces()):
        head = "else" if cond is None else f"{'if' if k == 0 else 'else if'} ({_c(cond)})"
        L += [f"{ind}    {head} {{", f"{ind}        F_t = {_c(F)};"]
        L += [f"{ind}        dF_t = {_c(dF)};", f"{ind}        dF_tw = {_c(dFw)};"] if d else []
        L += [f"{ind}    }}"]
    L += [f"{ind}}} else {{",
          f"{ind}    if (y > delta) {{ F_t = K_ry * (y - delta);{' dF_t = K_ry;' if d else ''} }}",
          f"{ind}    else if (y < -delta) {{ F_t = K_ry * (y + delta);{' dF_t = K_ry;' if d else ''} }}",
          f"{ind}    else {{ F_t = 0.0;{' dF_t = 0.0;' if d else ''} }}"]
    L += [f"{ind}    dF_tw = 0.0;"] if d else []
    return L + [f"{ind}}}"]


def _alpha_lines(ind: str) -> list[str]:
    """Eq. (A.32), the same arithmetic as the numba branch."""
    return [f"{ind}double alpha, dalpha;",
            f"{ind}if (beta <= 3.0) {{ alpha = 1.0 - beta / 3.0 + beta * beta / 27.0; "
            "dalpha = -1.0 / 3.0 + 2.0 * beta / 27.0; }",
            f"{ind}else {{ alpha = 1.0 / beta; dalpha = -1.0 / (beta * beta); }}"]


def _local_states(ind: str, exprs) -> list[str]:
    used = _free(exprs) | {S.WY.name}
    return [f"{ind}const double {s.name} = s[{k}];" for k, s in enumerate(S.W_STATES) if s.name in used]


def _wheelset_functions(creep: str, options: ModelOptions) -> list[str]:
    wf = S.wheelset_forces(creep, options)
    G = list(wf.forces)
    st = list(S.W_STATES)
    heur = creep == "heuristic"
    L: list[str] = []
    # ---- forces
    L += ["/* Local forces of one wheelset: lateral, vertical, yaw, roll (Eqs. 2a-2d). */",
          "static void wheelset_forces(const double *s, const double *c, double V, double *out)", "{"]
    L += _local_states("    ", G + [wf.beta])
    L += _unpack("    ", G + [wf.beta] if heur else G)
    L += _flange_lines("    ", derivatives=False)
    if heur:
        bl, (beta,) = _cse_lines([wf.beta], "    ", "b")
        L += bl + [f"    const double beta = {_c(beta)};"] + _alpha_lines("    ") + ["    (void)dalpha;"]
    fl, Gr = _cse_lines(G, "    ", "x")
    L += fl + [f"    out[{k}] = {_c(g)};" for k, g in enumerate(Gr)] + ["}", ""]

    # ---- derivatives: 4 x 8 in the local states, 4 in V, 4 in flange_width
    V = S.V
    exprs = [sp.diff(g, sv) for g in G for sv in st] + [sp.diff(g, V) for g in G]
    if heur:
        exprs += [sp.diff(g, S.ALPHA) for g in G] + [sp.diff(wf.beta, sv) for sv in st] + [sp.diff(wf.beta, V)]
    exprs += [sp.diff(g, S.F_T) for g in G]
    L += ["/* d(wheelset_forces)/d(local states) (4 x 8, row-major), d/dV (4) and d/d(flange_width) (4). */",
          "static void wheelset_derivatives(const double *s, const double *c, double V, double *g, double *gV,",
          "                                 double *gw)", "{"]
    L += _local_states("    ", exprs + [wf.beta])
    L += _unpack("    ", exprs + ([wf.beta] if heur else []))
    L += _flange_lines("    ", derivatives=True) + ["    (void)F_t;"]
    if heur:
        bl, (beta,) = _cse_lines([wf.beta], "    ", "b")
        L += bl + [f"    const double beta = {_c(beta)};"] + _alpha_lines("    ")
    jl, R = _cse_lines(exprs, "    ", "x")
    L += jl
    nV = 32
    na = nV + 4  # dG/dalpha (4), dbeta/ds (8), dbeta/dV (1)
    nf = na + (13 if heur else 0)  # dG/dF_t (4)
    for k in range(4):
        for col in range(8):
            term = _c(R[8 * k + col])
            if heur:
                term += f" + ({_c(R[na + k])}) * dalpha * ({_c(R[na + 4 + col])})"
            if col == 0:
                term += f" + ({_c(R[nf + k])}) * dF_t"
            L.append(f"    g[{8 * k + col}] = {term};")
        term = _c(R[nV + k])
        if heur:
            term += f" + ({_c(R[na + k])}) * dalpha * ({_c(R[na + 12])})"
        L.append(f"    gV[{k}] = {term};")
        L.append(f"    gw[{k}] = ({_c(R[nf + k])}) * dF_tw;")
    L += ["}", ""]
    return L


def _gather(ind: str, ws: str) -> list[str]:
    idx = [dofs.q_index(f"{c}_{ws}") for c in S.W_LOCAL]
    L = []
    for k, i in enumerate(idx):
        L += [f"{ind}s[{k}] = x[{i}];", f"{ind}s[{4 + k}] = x[{dofs.N_DOF + i}];"]
    return L


_MASS = {"y": "m_w", "z": "m_w", "psi": "I_wz", "phi": "I_wx"}


def generate_c_source(creep: str, options: ModelOptions | dict | None = None) -> str:
    """The C translation unit of the model for one creep law (see the module docstring)."""
    if creep not in S.CREEP_LAWS:
        raise ValueError(f"creep law {creep!r}: expected one of {S.CREEP_LAWS}")
    options = as_options(options)
    mh = codegen.model_hash(creep, options)
    coefs, kterms, cterms, b0, b2 = codegen._linear_part(options)
    NP = len(MODEL_PARAMS)
    nq, n = dofs.N_DOF, dofs.N_STATES
    mass = lambda c: f"c[{MODEL_PARAMS.index(_MASS[c])}]"  # noqa: E731
    L = [f"/* Generated by railhunt.model.ccode for creep law '{creep}'; model hash {mh}. Do not edit. */",
         "#include <math.h>", "",
         f"#define {PREFIX.upper()}N_PARAMS {NP}", f"#define {PREFIX.upper()}N_COEF {NP + len(coefs)}",
         f"#define {PREFIX.upper()}N_STATES {n}", f'const char *{PREFIX}model_hash(void) {{ return "{mh}"; }}', "",
         f"int {PREFIX}n_coef(void) {{ return {NP + len(coefs)}; }}", "",
         "/* Coefficient vector: p, then -K/m, -C/m, b0/m, b2/m entries. */",
         f"void {PREFIX}prepare(const double *p, double *c)", "{",
         f"    for (int i = 0; i < {NP}; ++i) c[i] = p[i];"]
    L += _unpack("    ", coefs, flange=False, source="p")
    cl, cr = _cse_lines(coefs, "    ", "k")
    L += cl + [f"    c[{NP + i}] = {_c(e)};" for i, e in enumerate(cr)] + ["}", ""]
    L += _wheelset_functions(creep, options)

    # ---- rhs
    L += ["/* dx/dt = F(x; p, V) with c from prepare(p); writes f (62). */",
          f"void {PREFIX}rhs(const double *x, const double *c, double V, double *f)", "{",
          f"    const double *q = x, *qd = x + {nq};", "    double s[8], g[4];", "    const double V2 = V * V;"]
    for i in range(nq):
        terms = [f"c[{NP + k}] * q[{j}]" for j, k in kterms[i]]
        terms += [f"c[{NP + k}] * qd[{j}]" for j, k in cterms[i]]
        terms += [f"c[{NP + b0[i]}]", f"c[{NP + b2[i]}] * V2"]
        L += [f"    f[{nq + i}] = " + " + ".join(terms) + ";", f"    f[{i}] = qd[{i}];"]
    for ws in dofs.WHEELSETS:
        L += _gather("    ", ws) + ["    wheelset_forces(s, c, V, g);"]
        for k, cname in enumerate(S.W_LOCAL):
            L.append(f"    f[{nq + dofs.q_index(f'{cname}_{ws}')}] += g[{k}] / {mass(cname)};")
    L += ["}", ""]

    # ---- Jacobian and parameter derivatives share the wheelset derivatives
    L += ["/* dF/dx (62 x 62, row-major) with c from prepare(p). */",
          f"void {PREFIX}jac(const double *x, const double *c, double V, double *J)", "{",
          "    double s[8], g[32], gV[4], gw[4];", f"    for (int i = 0; i < {n * n}; ++i) J[i] = 0.0;"]
    for i in range(nq):
        L.append(f"    J[{i * n + nq + i}] = 1.0;")
        L += [f"    J[{(nq + i) * n + j}] = c[{NP + k}];" for j, k in kterms[i]]
        L += [f"    J[{(nq + i) * n + nq + j}] = c[{NP + k}];" for j, k in cterms[i]]
    for ws in dofs.WHEELSETS:
        idx = [dofs.q_index(f"{cn}_{ws}") for cn in S.W_LOCAL]
        L += _gather("    ", ws) + ["    wheelset_derivatives(s, c, V, g, gV, gw);"]
        for k, cname in enumerate(S.W_LOCAL):
            row = (nq + idx[k]) * n
            for col, jdx in enumerate(idx):
                L.append(f"    J[{row + jdx}] += g[{8 * k + col}] / {mass(cname)};")
                L.append(f"    J[{row + nq + jdx}] += g[{8 * k + 4 + col}] / {mass(cname)};")
    L += ["}", ""]
    L += ["/* dF/dV and dF/d(flange_width) (62 each) with c from prepare(p). */",
          f"void {PREFIX}dfdp(const double *x, const double *c, double V, double *dV, double *dw)", "{",
          "    double s[8], g[32], gV[4], gw[4];",
          f"    for (int i = 0; i < {n}; ++i) {{ dV[i] = 0.0; dw[i] = 0.0; }}"]
    for i in range(nq):
        L.append(f"    dV[{nq + i}] = 2.0 * V * c[{NP + b2[i]}];")
    for ws in dofs.WHEELSETS:
        L += _gather("    ", ws) + ["    wheelset_derivatives(s, c, V, g, gV, gw);"]
        for k, cname in enumerate(S.W_LOCAL):
            i = nq + dofs.q_index(f"{cname}_{ws}")
            L += [f"    dV[{i}] += gV[{k}] / {mass(cname)};", f"    dw[{i}] += gw[{k}] / {mass(cname)};"]
    L += ["}", ""]
    return "\n".join(L) + "\n"
