"""Generate compiled (numba) code for the right-hand side F(x; p, V) and its Jacobian.

The generated module exposes

* ``prepare(p) -> c``: the coefficient vector: a copy of ``p`` followed by the
  nonzero entries of ``-M^-1 K``, ``-M^-1 C`` and the body-force terms, computed
  once per parameter set so the right-hand side does no parameter algebra (plain
  Python: compiling it would cost more than all its calls);
* ``rhs(x, c, V, out)`` and ``jac(x, c, V, out)``;
* ``wheelset_forces`` and ``wheelset_jacobian``: the local forces of one wheelset.

Suspension terms are unrolled over the sparsity pattern of K and C; the wheelset
forces go through ``sympy.cse``. The saturation factor (A.32) and the flange dead
band (A.15) are explicit branches, with their derivatives used in the Jacobian by
the chain rule (d/ds G(s, alpha(beta(s)), F_t(y)) = dG/ds + dG/dalpha alpha'
dbeta/ds + dG/dF_t F_t' dy/ds), so Jacobian and right-hand side agree exactly,
one-sided at the kinks.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .. import dofs
from ..params import MODEL_PARAMS
from . import symbolic as S
from .options import DEFAULT, ModelOptions, as_options

#: bump when the layout of the generated module changes
GENERATOR_VERSION = "3"


def _source_hash(options: ModelOptions) -> hashlib._Hash:
    """The hash of the model source, the generator and the model options (the creep law not yet added)."""
    h = hashlib.sha256()
    here = Path(__file__).parent
    for name in ("symbolic.py", "codegen.py", "options.py"):
        h.update((here / name).read_bytes())
    h.update((here.parent / "dofs.py").read_bytes())
    h.update(" ".join(MODEL_PARAMS).encode())
    h.update(GENERATOR_VERSION.encode())
    return h


def model_hash(creep: str, options: ModelOptions | dict | None = None) -> str:
    """Hash of everything the generated code depends on: model source, generator, creep law, model options.

    Parameter values do not enter: editing the config never regenerates the model.
    """
    options = as_options(options)
    h = _source_hash(options)
    h.update(creep.encode())
    h.update(options.key().encode())
    return h.hexdigest()[:16]


class _Printer(PythonCodePrinter):
    """Python printer for numba: ``math`` functions, plain floats."""

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return f"({float(expr.p)!r}/{float(expr.q)!r})"

    def _print_Pow(self, expr, rational=False):
        # x**(-k) as 1/x**k: numba raises for 0.0**negative even under error_model="numpy",
        # while a division by zero gives inf (a lifted wheel: zero normal force)
        if expr.exp.is_number and expr.exp.is_negative:
            return f"(1.0/{self._print(sp.Pow(expr.base, -expr.exp, evaluate=False))})"
        return super()._print_Pow(expr, rational=rational)


class _PlainPrinter(_Printer):
    """Printer for ``prepare``, which runs as plain Python: squares as products, so that its coefficients are
    bit for bit the ones numba computed (numba multiplies for ``x**2``; numpy's scalar power rounds
    differently in about one case in a thousand)."""

    def _print_Pow(self, expr, rational=False):
        if expr.exp == 1:
            return self._print(expr.base)
        if expr.exp == 2:
            b = self.parenthesize(expr.base, sp.printing.precedence.PRECEDENCE["Mul"])
            return f"({b}*{b})"
        return super()._print_Pow(expr, rational=rational)


_PR = _Printer({"fully_qualified_modules": True, "standard": "python3"})
_PLAIN = _PlainPrinter({"fully_qualified_modules": True, "standard": "python3"})


def _code(expr, printer=_PR) -> str:
    return printer.doprint(expr)


def cse(exprs, prefix: str):
    """Common subexpressions ``[(symbol, expr)]`` and the reduced expressions (shared by the printers)."""
    return sp.cse(list(exprs), symbols=sp.numbered_symbols(prefix), optimizations="basic")


def _cse_block(exprs, indent: str, prefix: str, printer=_PR):
    """Lines assigning common subexpressions, and the reduced expressions."""
    reps, reduced = cse(exprs, prefix)
    lines = [f"{indent}{s} = {_code(e, printer)}" for s, e in reps]
    return lines, reduced


def _unpack_params(indent: str, names) -> list[str]:
    return [f"{indent}{n} = c[{MODEL_PARAMS.index(n)}]" for n in names]


def _used_params(exprs) -> list[str]:
    free = {"K_ry", "delta", "flange_width"}  # the flange branch uses them outside the expressions
    for e in exprs:
        free |= {s.name for s in sp.sympify(e).free_symbols}
    return [n for n in MODEL_PARAMS if n in free]


def _wheelset_functions(creep: str, options: ModelOptions) -> list[str]:
    wf = S.wheelset_forces(creep, options)
    G = list(wf.forces)
    st = list(S.W_STATES)
    heur = creep == "heuristic"
    L: list[str] = []
    names = ", ".join(s.name for s in st)

    # ---- forces
    L += ['@njit(cache=True, error_model="numpy")', "def wheelset_forces(s, c, V, out):",
          '    """Local forces of one wheelset: lateral, vertical, yaw, roll (Eqs. 2a-2d)."""']
    L += [f"    {names} = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]"]
    used = _used_params(G + [wf.beta])
    L += _unpack_params("    ", used)
    L += _flange_lines("    ", want_derivative=False)
    if heur:
        bl, (beta,) = _cse_block([wf.beta], "    ", "b")
        L += bl + [f"    beta = {_code(beta)}"] + _alpha_lines("    ", want_derivative=False)
    fl, Gr = _cse_block(G, "    ", "x")
    L += fl
    for k, g in enumerate(Gr):
        L.append(f"    out[{k}] = {_code(g)}")
    L += ["", ""]

    # ---- Jacobian, 4 x 8
    dG = [[sp.diff(g, sv) for sv in st] for g in G]
    exprs = [e for row in dG for e in row]
    if heur:
        dGa = [sp.diff(g, S.ALPHA) for g in G]
        dbeta = [sp.diff(wf.beta, sv) for sv in st]
        exprs += dGa + dbeta
    dGf = [sp.diff(g, S.F_T) for g in G]
    exprs += dGf
    L += ['@njit(cache=True, error_model="numpy")', "def wheelset_jacobian(s, c, V, out):",
          '    """d(wheelset_forces)/d(local states), 4 x 8, by the chain rule through alpha and F_t."""']
    L += [f"    {names} = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]"]
    L += _unpack_params("    ", _used_params(exprs))
    L += _flange_lines("    ", want_derivative=True)
    if heur:
        bl, (beta,) = _cse_block([wf.beta], "    ", "b")
        L += bl + [f"    beta = {_code(beta)}"] + _alpha_lines("    ", want_derivative=True)
    jl, R = _cse_block(exprs, "    ", "x")
    L += jl
    n = 32
    for k in range(4):
        for col in range(8):
            term = f"{_code(R[8 * k + col])}"
            if heur:
                term += f" + ({_code(R[n + k])}) * dalpha * ({_code(R[n + 4 + col])})"
            if col == 0:
                off = n + (4 + 8 if heur else 0) + k
                term += f" + ({_code(R[off])}) * dF_t"
            L.append(f"    out[{k}, {col}] = {term}")
    L += ["", ""]
    return L


def _flange_lines(ind: str, want_derivative: bool) -> list[str]:
    """Eq. (A.15): dead-band spring; derivative one-sided (the right limit) at the kinks.

    With ``flange_width > 0`` the band's edges are blended (:func:`symbolic.flange_blend`);
    ``flange_width = 0`` runs the exact dead band, the code of the unsmoothed model.
    """
    L = [f"{ind}if flange_width > 0.0:"]
    for k, (cond, F, dF, _) in enumerate(flange_pieces()):
        head = "else" if cond is None else f"{'if' if k == 0 else 'elif'} {_code(cond)}"
        L += [f"{ind}    {head}:", f"{ind}        F_t = {_code(F)}"]
        L += [f"{ind}        dF_t = {_code(dF)}"] if want_derivative else []
    L += [f"{ind}else:"]
    ind = ind + "    "
    L += [f"{ind}if y > delta:", f"{ind}    F_t = K_ry * (y - delta)"]
    L += [f"{ind}    dF_t = K_ry"] if want_derivative else []
    L += [f"{ind}elif y < -delta:", f"{ind}    F_t = K_ry * (y + delta)"]
    L += [f"{ind}    dF_t = K_ry"] if want_derivative else []
    L += [f"{ind}else:", f"{ind}    F_t = 0.0"]
    L += [f"{ind}    dF_t = 0.0"] if want_derivative else []
    return L


def flange_pieces() -> list[tuple]:
    """The smoothed flange force (``flange_width > 0``) as ``(condition, F_t, dF_t/dy, dF_t/dw)`` pieces.

    In order, in the local lateral displacement ``y``; the first true condition applies, ``None`` is
    the last (inside the clearance). The same pieces as :func:`symbolic.flange_piecewise`.
    """
    y, K, d, w = S.WY, S.P["K_ry"], S.P["delta"], S.P["flange_width"]
    up, down = S.flange_blend(y), -S.flange_blend(-y)
    zero = sp.Float(0.0)
    return [(y >= d + w, K * (y - d), K, zero), (y <= -d - w, K * (y + d), K, zero),
            (y > d - w, up, sp.diff(up, y), sp.diff(up, w)),
            (y < w - d, down, sp.diff(down, y), sp.diff(down, w)), (None, zero, zero, zero)]


def _alpha_lines(ind: str, want_derivative: bool) -> list[str]:
    """Eq. (A.32): heuristic saturation factor and its derivative in beta."""
    L = [f"{ind}if beta <= 3.0:", f"{ind}    alpha = 1.0 - beta / 3.0 + beta * beta / 27.0"]
    L += [f"{ind}    dalpha = -1.0 / 3.0 + 2.0 * beta / 27.0"] if want_derivative else []
    L += [f"{ind}else:", f"{ind}    alpha = 1.0 / beta"]
    L += [f"{ind}    dalpha = -1.0 / (beta * beta)"] if want_derivative else []
    return L


def _linear_part(options: ModelOptions):
    """:func:`_derive_linear_part`, kept in the code cache (:func:`railhunt.paths.cache_dir`).

    It is most of a model's generation (15 of 19 s) and the same for both creep laws, which are generated in
    two processes (the pipeline's two model jobs): the first derives and stores it under a key of the model
    source, the options and sympy's version, the second waits for it and loads it (:func:`railhunt.io.cached_pickle`).
    """
    from ..io import cached_pickle
    from ..paths import cache_dir

    h = _source_hash(options)
    h.update(f"linear part {options.key()} sympy {sp.__version__}".encode())
    path = cache_dir() / "model-parts" / f"linear_part-{h.hexdigest()[:16]}.pkl"
    return cached_pickle(path, lambda: _derive_linear_part(options))


def _derive_linear_part(options: ModelOptions):
    """Sparse -M^-1 K, -M^-1 C and body forces b0 + V^2 b2 (per unit mass; b0 has the curvature inputs)."""
    K, C = S.suspension_matrices(options)
    m = S.mass_diagonal()
    # constant part of the suspension forces (curvature inputs) joins the body forces
    zero = {s: 0 for s in S.state_symbols()}
    f0 = [sp.expand(f.xreplace(zero)) for f in S.suspension_forces(options)]
    b = [bf + f for bf, f in zip(S.body_forces(), f0)]
    coefs: list[sp.Expr] = []
    kterms: list[list[tuple[int, int]]] = [[] for _ in range(dofs.N_DOF)]
    cterms: list[list[tuple[int, int]]] = [[] for _ in range(dofs.N_DOF)]
    for i in range(dofs.N_DOF):
        for j in range(dofs.N_DOF):
            for M_, terms in ((K, kterms), (C, cterms)):
                e = sp.simplify(-M_[i, j] / m[i])
                if e != 0:
                    terms[i].append((j, len(coefs)))
                    coefs.append(e)
    b0, b2 = [], []
    for i in range(dofs.N_DOF):
        e = sp.expand(b[i] / m[i])
        e2 = e.coeff(S.V, 2)
        e0 = sp.simplify(e - e2 * S.V**2)
        b0.append(len(coefs))
        coefs.append(e0)
        b2.append(len(coefs))
        coefs.append(sp.simplify(e2))
    return coefs, kterms, cterms, b0, b2


def generate_source(creep: str, options: ModelOptions | dict | None = None) -> str:
    """Source text of the generated module for one creep law and model variant."""
    if creep not in S.CREEP_LAWS:
        raise ValueError(f"creep law {creep!r}: expected one of {S.CREEP_LAWS}")
    options = as_options(options)
    mh = model_hash(creep, options)
    coefs, kterms, cterms, b0, b2 = _linear_part(options)
    NP = len(MODEL_PARAMS)
    variant = "" if options == DEFAULT else f", model variant {options.key()}"
    L = [
        f'"""Generated by railhunt.model.codegen for creep law {creep!r}{variant}; model hash {mh}. Do not edit."""',
        "import math",
        "import numpy as np",
        "from numba import njit",
        "",
        f"MODEL_HASH = {mh!r}",
        f"CREEP = {creep!r}",
        f"N_PARAMS = {NP}",
        f"N_COEF = {NP + len(coefs)}",
        f"N_STATES = {dofs.N_STATES}",
        "",
        "",
        # plain Python: it runs once per parameter vector (~50 us), and numba took ~6 s to compile it
        "def prepare(p):",
        '    """Coefficient vector: p, then -K/m, -C/m, b0/m, b2/m entries (float64 arithmetic, as compiled)."""',
        "    p = np.asarray(p, dtype=np.float64)",
        "    c = np.empty(N_COEF)",
        f"    c[:{NP}] = p",
    ]
    L += [f"    {n} = p[{i}]" for i, n in enumerate(MODEL_PARAMS) if n in _used_params(coefs)]
    cl, cr = _cse_block(coefs, "    ", "k", _PLAIN)
    L += cl
    L += [f"    c[{NP + i}] = {_code(e, _PLAIN)}" for i, e in enumerate(cr)]
    L += ["    return c", "", ""]
    L += _wheelset_functions(creep, options)

    nq = dofs.N_DOF
    # ---- rhs
    L += ['@njit(cache=True, error_model="numpy")', "def rhs(x, c, V, out):",
          '    """dx/dt = F(x; p, V) with c = prepare(p); writes into out (62)."""',
          f"    q = x[:{nq}]", f"    qd = x[{nq}:]",
          "    s = np.empty(8)", "    f = np.empty(4)", "    V2 = V * V"]
    for i in range(nq):
        terms = [f"c[{NP + k}] * q[{j}]" for j, k in kterms[i]]
        terms += [f"c[{NP + k}] * qd[{j}]" for j, k in cterms[i]]
        terms += [f"c[{NP + b0[i]}]", f"c[{NP + b2[i]}] * V2"]
        L.append(f"    out[{nq + i}] = " + " + ".join(terms))
        L.append(f"    out[{i}] = qd[{i}]")
    L += _wheelset_calls("    ", "rhs")
    L += ["", ""]
    # ---- jacobian
    L += ['@njit(cache=True, error_model="numpy")', "def jac(x, c, V, out):",
          '    """Jacobian dF/dx (62 x 62) with c = prepare(p); writes into out."""',
          f"    q = x[:{nq}]", f"    qd = x[{nq}:]",
          "    s = np.empty(8)", "    g = np.empty((4, 8))", "    out[:, :] = 0.0"]
    for i in range(nq):
        L.append(f"    out[{i}, {nq + i}] = 1.0")
        for j, k in kterms[i]:
            L.append(f"    out[{nq + i}, {j}] = c[{NP + k}]")
        for j, k in cterms[i]:
            L.append(f"    out[{nq + i}, {nq + j}] = c[{NP + k}]")
    L += _wheelset_calls("    ", "jac")
    L += [""]
    return "\n".join(L) + "\n"


def _wheelset_calls(ind: str, kind: str) -> list[str]:
    """Gather local states of each wheelset, call its force (or Jacobian) function, scatter."""
    L = []
    nq = dofs.N_DOF
    for ws in dofs.WHEELSETS:
        idx = [dofs.q_index(f"{c}_{ws}") for c in S.W_LOCAL]
        for k, i in enumerate(idx):
            L.append(f"{ind}s[{k}] = q[{i}]")
            L.append(f"{ind}s[{4 + k}] = qd[{i}]")
        mass = [f"c[{MODEL_PARAMS.index(dofs.inertia_name(f'{cname}_{ws}'))}]" for cname in S.W_LOCAL]
        if kind == "rhs":
            L.append(f"{ind}wheelset_forces(s, c, V, f)")
            for k, (m, i) in enumerate(zip(mass, idx)):
                L.append(f"{ind}out[{nq + i}] += f[{k}] / {m}")
        else:
            L.append(f"{ind}wheelset_jacobian(s, c, V, g)")
            for k, (m, i) in enumerate(zip(mass, idx)):
                for col, jdx in enumerate(idx):
                    L.append(f"{ind}out[{nq + i}, {jdx}] += g[{k}, {col}] / {m}")
                    L.append(f"{ind}out[{nq + i}, {nq + jdx}] += g[{k}, {4 + col}] / {m}")
    return L
