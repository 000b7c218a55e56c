"""The equations appendix (docs/equations.md), written from the symbolic model itself.

    python -m railhunt.model.equations            write docs/equations.md
    python -m railhunt.model.equations --check    exit 1 if docs/equations.md is not current

Every expression is printed from :mod:`.symbolic`, so the page cannot drift from the code
(``tests/test_equations.py`` checks that it is current). Rates print as ``x'``.
"""

from __future__ import annotations

import argparse
import functools
import re
import sys

import sympy as sp

from .. import dofs, paths
from . import symbolic as S
from .options import DEFAULT, ModelOptions

PATH = paths.REPO / "docs" / "equations.md"

#: the paper's suspension equations: (equation, printed name, coordinate kind, bodies)
GROUPS = (
    ("A.1", "F_syc", "y", ("c",)), ("A.2", "F_szc", "z", ("c",)), ("A.3", "M_sxc", "phi", ("c",)),
    ("A.4", "M_syc", "gamma", ("c",)), ("A.5", "M_szc", "psi", ("c",)),
    ("A.6", "F_syti", "y", dofs.BOGIES), ("A.7", "F_szti", "z", dofs.BOGIES), ("A.8", "M_sxti", "phi", dofs.BOGIES),
    ("A.9", "M_syti", "gamma", dofs.BOGIES), ("A.10", "M_szti", "psi", dofs.BOGIES),
    ("A.11", "F_sywij", "y", dofs.WHEELSETS), ("A.12", "F_szwij", "z", dofs.WHEELSETS),
    ("A.13", "M_szwij", "psi", dofs.WHEELSETS), ("A.14", "M_sxwij", "phi", dofs.WHEELSETS),
)
AXES = "xyz"


def _txt(expr) -> str:
    """Plain-text form of an expression; rates ``d_q`` as ``q'``."""
    s = sp.sstr(expr, order="none")
    return re.sub(r"\bd_([A-Za-z0-9_]+)", r"\1'", s)


@functools.cache
def _lin(expr) -> str:
    """A linear form in the coordinates, each coefficient factored: ``y_t1 - y_c + (h_0 + h_G - h)*phi_c``."""
    expr = sp.expand(expr)
    syms = [s for s in S.state_symbols() if expr.has(s)]
    parts = sp.collect(expr, syms, evaluate=False)
    terms = []
    for s in syms + [sp.S.One]:
        if s in parts:
            c = sp.factor(parts[s])
            terms.append(c * s if s != sp.S.One else c)
    return _txt(sp.Add(*terms, evaluate=False)) if terms else "0"


def generalised_forces(options: ModelOptions = DEFAULT) -> list[str]:
    """Each coordinate's suspension force as one line per element: ``- count*coef * (d) * (dd/dq)``."""
    lines: dict[str, list[str]] = {n: [] for n in dofs.Q_NAMES}
    check = {n: sp.S.Zero for n in dofs.Q_NAMES}
    for el in S.suspension_elements(options):
        d = el.deflection(rates=el.kind == "damper")
        dq = el.deflection()
        for n in dofs.Q_NAMES:
            arm = sp.diff(dq, S.Q[n])
            if arm != 0:
                k = f"{el.count}*{el.coef}" if el.count != 1 else f"{el.coef}"
                lines[n].append(f"    - {k} * ({_lin(d)}) * ({_txt(sp.factor(arm))})    [{el.name}]")
                check[n] += -el.count * el.coef * d * arm
    L = []
    for (eq, name, coord, bodies) in GROUPS:
        L += [f"### ({eq}) {name}", "", "```"]
        for b in bodies:
            L += [f"Q({coord}_{b}) ="] + (lines[f"{coord}_{b}"] or ["    0"])
        L += ["```", ""]
    # the element lines add up to the model's forces (so the page is the model)
    for n, total in zip(dofs.Q_NAMES, S.suspension_forces(options)):
        if sp.expand(check[n] - total) != 0:
            raise AssertionError(f"element lines of {n} differ from the model's suspension force")
    return L


def _displacement(body: str, point, axis: int) -> sp.Expr:
    """Displacement of an attachment point along the element axis, without the curvature input."""
    u0, theta = S._body_rotation(body, S.Q)
    r = sp.Matrix(point) - sp.Matrix(S.body_position(body))
    return sp.expand((u0 + theta.cross(r))[axis])


def lever_arms(options: ModelOptions = DEFAULT) -> list[str]:
    L = ["| element | coefficient x count | axis | bodies A - B | point on A | along the axis, A | along the axis, B | "
         "curvature input |", "|---|---|---|---|---|---|---|---|"]
    for el in S.suspension_elements(options):
        pa, pb = el.points
        ua = _displacement(el.body_a, pa, el.axis)
        ub = _displacement(el.body_b, pb, el.axis)
        zero = {s: 0 for s in S.state_symbols()}
        ci = sp.factor_terms(sp.expand(el.deflection().xreplace(zero)))
        point = "(" + ", ".join(_txt(sp.simplify(c)) for c in pa) + ")"
        if pb != pa:
            point += " on A; (" + ", ".join(_txt(sp.simplify(c)) for c in pb) + ") on B"
        L.append(f"| `{el.name}` | `{el.coef}` x {el.count} | {AXES[el.axis]} | {el.body_a} - {el.body_b} | "
                 f"`{point}` | `{_lin(ua)}` | `{_lin(ub)}` | `{_txt(ci)}` |")
    return L


def preload_terms() -> list[str]:
    """Stiffness added by ``preload_stiffness`` (nonzero entries, per coordinate pair)."""
    K0, _ = S.suspension_matrices()
    K1, _ = S.suspension_matrices(ModelOptions(preload_stiffness=True))
    D = (K1 - K0).applyfunc(sp.factor)
    L = ["| coordinate | added stiffness K(q, q) |", "|---|---|"]
    for i, n in enumerate(dofs.Q_NAMES):
        for j, m in enumerate(dofs.Q_NAMES):
            if D[i, j] != 0:
                L.append(f"| `{n}`" + ("" if i == j else f", `{m}`") + f" | `{_txt(D[i, j])}` |")
    loads = S.static_loads()
    L += ["", "Static compression of one element: " + ", ".join(f"`{k}`: `{_txt(v)}`" for k, v in loads.items()) + "."]
    return L


#: contact quantities of one wheel, in the paper's order: (key in WheelsetForces.parts, printed name, equation)
CONTACT = (
    ("r", "r_p", "rolling radius"), ("xi_x", "Vxi_px", "A.26, A.29 (longitudinal creepage times V)"),
    ("xi_y", "Vxi_py", "A.27, A.30 (lateral creepage times V)"),
    ("xi_sp", "Vxi_psp", "A.27, A.28 (spin creepage times V)"),
    ("Fx_star", "F*_px", "A.26, A.29"), ("Fy_star", "F*_py", "A.27, A.30"), ("Mz_star", "M*_pz", "A.28, A.31"),
    ("Fx", "F_px", "A.16, A.21"), ("Fy", "F_py", "A.17, A.22"), ("Fz", "F_pz", "A.18, A.23"),
    ("Mx", "M_px", "A.19, A.24"), ("Mz", "M_pz", "A.20, A.25"), ("Nz", "N_pz", "A.34"), ("Ny", "N_py", "A.35"),
    ("Rx", "R_px", "A.36, A.39"), ("Ry", "R_py", "A.37, A.40"), ("Rz", "R_pz", "A.38, A.41"),
    ("beta", "beta_p", "A.33"),
)


def resultants(wf: S.WheelsetForces) -> list[sp.Expr]:
    """The four resultants written in the named parts of each wheel (``F_Ly``, ``N_Rz``, ...).

    Substituting the parts gives the model's forces exactly (checked here), so the printed
    composition is the one the code uses.
    """
    sym = {(side, key): _part_symbol(side, name) for side in "LR" for key, name, _ in CONTACT}
    a, p = S.ALPHA, S.P
    g = lambda key: [sym[(side, key)] for side in "LR"]  # noqa: E731
    Fx, Fy, Fz, Mx, Mz, Ny, Nz, Rx, Ry, Rz = (
        g(k) for k in ("Fx", "Fy", "Fz", "Mx", "Mz", "Ny", "Nz", "Rx", "Ry", "Rz"))
    out = [
        sum(a * Fy[i] + Ny[i] for i in range(2)) - S.F_T,
        sum(a * Fz[i] + Nz[i] for i in range(2)),
        sum(Rx[i] * a * Fy[i] - Ry[i] * a * Fx[i] + Rx[i] * Ny[i] + a * Mz[i] for i in range(2))
        - p["I_wy"] * S.V * S.WDPHI / p["r_0"],
        sum(Ry[i] * (a * Fz[i] + Nz[i]) - Rz[i] * (a * Fy[i] + Ny[i]) + a * Mx[i] for i in range(2))
        - p["I_wy"] * S.V * (S.V * p["curv"] - S.WDPSI) / p["r_0"],
    ]
    alpha = S.ALPHA if wf.forces[0].has(S.ALPHA) else sp.S.One
    sub = {s: wf.parts[side][key] for (side, key), s in sym.items()}
    for mine, model in zip(out, wf.forces):
        if sp.expand(mine.xreplace({S.ALPHA: alpha}).xreplace(sub) - model) != 0:
            raise AssertionError(f"printed resultant {mine} differs from the model")
    return out


def _part_symbol(side: str, name: str) -> sp.Symbol:
    return sp.Symbol(name.replace("_p", "_" + side, 1))


def _by_ratio(e, known):
    """``e`` as (simple factor) x (one known quantity), if there is such a form; else None."""
    best = None
    for q, sym in known:
        if not (e.free_symbols >= q.free_symbols):
            continue
        r = sp.cancel(e / q)
        n = sp.count_ops(r)
        if n <= 4 and (best is None or n < best[0]):
            best = (n, sp.factor(r) * sym)
    return None if best is None else best[1]


def _express(e, known: list):
    """``e`` written with the quantities printed before it: direct subtrees, one known sum split off, or a
    known quantity times a simple factor (sums and products flatten, so a plain substitution misses them)."""
    best = e.xreplace(dict(known))
    ratio = _by_ratio(e, known)
    if ratio is not None:
        return ratio
    ee = sp.expand(e)
    for q, sym in reversed(known):
        if isinstance(q, sp.Add):
            d = sp.expand(ee - sp.expand(q))
            rest = _by_ratio(d, known) if d != 0 else sp.S.Zero
            if rest is not None:
                cand = sym + rest
                if sp.count_ops(cand) < sp.count_ops(best):
                    best = cand
    return best


def _beta(side: str, parts: dict) -> sp.Expr:
    """(A.33) of one wheel in its named parts, checked against the model's expression."""
    n = {k: _part_symbol(side, nm) for k, nm, _ in CONTACT}
    form = sp.sqrt(n["Fx_star"] ** 2 + n["Fy_star"] ** 2) / (S.P["mu"] * sp.sqrt(n["Ny"] ** 2 + n["Nz"] ** 2))
    sub = {n[k]: parts[k] for k in ("Fx_star", "Fy_star", "Ny", "Nz")}
    if sp.simplify(form.xreplace(sub) - parts["beta"]) != 0:
        raise AssertionError(f"printed beta_{side} differs from the model")
    return form


def contact(creep: str = "heuristic") -> list[str]:
    """Each wheel's quantities, each printed in terms of the ones above it (A.26-A.41)."""
    wf = S.wheelset_forces(creep)
    L = []
    for side, word in (("L", "left (s = +1)"), ("R", "right (s = -1)")):
        L += [f"### {word} wheel", "", "```"]
        parts = wf.parts[side]
        known: list = []
        for key, name, eq in CONTACT:
            e = parts[key]
            if key == "beta":
                shown = _beta(side, parts)
            elif key in ("Fx_star", "Fy_star", "Mz_star", "Fx", "Fy", "Fz", "Mx", "Mz", "Ny"):
                shown = _express(e, known)
            else:
                shown = e
            L.append(f"{_part_symbol(side, name).name:8s} = {_txt(shown)}    # {eq}")
            if key not in ("r", "beta", "Rx", "Ry", "Rz"):
                known.append((e, _part_symbol(side, name)))
        L += ["```", ""]
    rs = S.wheelset_forces(creep, ModelOptions(roll_shift=True)).parts["L"]["Nz"]
    L += ["With `roll_shift` the left normal force is `N_Lz = " + _txt(rs) + "` (the right one mirrored).", ""]
    L += ["### resultants on the wheelset, (2a)-(2d), with (A.15) and (A.32)", "", "```"]
    for name, g in zip(("lateral (2a)", "vertical (2b)", "yaw (2c)", "roll (2d)"), resultants(wf)):
        L.append(f"{name:13s} = {_txt(g)}")
    L += ["beta          = (beta_L + beta_R)/2    # A.33",
          "alpha         = 1 - beta/3 + beta**2/27 (beta <= 3), 1/beta (beta > 3)    # A.32",
          "F_t           = K_ry*(y - delta) (y > delta), K_ry*(y + delta) (y < -delta), 0 otherwise    # A.15",
          "```", ""]
    return L


def render() -> str:
    """The whole page."""
    L = ["# Equations of the implemented model (generated)", "",
         "Written by `python -m railhunt.model.equations` from `src/railhunt/model/symbolic.py`; do not edit "
         "(`tests/test_equations.py` fails when it is not current). docs/model.md explains the model and lists "
         "where it differs from the printed appendix of Kim & Seok (2010); this page gives every term, so each "
         "printed equation can be set beside ours line by line.", "",
         "Conventions: x forward, y left, z up; `phi` roll about x (left side up), `gamma` pitch about y "
         "(right-handed: **nose down** positive), `psi` yaw about z; `x'` is the rate of `x`. Each body's "
         "coordinates are measured from the track frame at its own mass centre; `curv` = 1/R_y (positive: the "
         "curve turns towards -y). The default model (all switches off, consistent lateral arms) is printed; the "
         "switches' terms are listed in their own sections.", "",
         "## Suspension: the 31 generalised forces (the paper's A.1-A.14)", "",
         "`Q(q)` is the suspension force or moment on coordinate `q`, one line per element [its name]: "
         "`- count*coef * (d) * (arm)` with `d` the element's deflection (its rate for a damper) and `arm = dd/dq` "
         "its lever arm on `q`. A `curv` term in a spring's deflection is its curvature input. The lines add up to "
         "the model's force exactly (checked when the page is written).", ""]
    L += generalised_forces()
    L += ["## Suspension elements: lever arms on each body", "",
          "Each element's deflection is `d = u_B - u_A` along its axis, `u` the displacement of its attachment point "
          "as a point of that body (its coefficients are the lever arms), plus the curvature input; forces follow "
          "from the energy `coef d^2 / 2`. Points are relative to the carbody centre at x = 0 and the plane of the "
          "wheelset centres.", ""]
    L += lever_arms()
    L += ["", "With `lateral_arms: printed` the primary lateral elements are:", ""]
    L += [row for row in lever_arms(ModelOptions(lateral_arms="printed"))[:2]]
    L += [row for row in lever_arms(ModelOptions(lateral_arms="printed"))[2:] if "`K_py/" in row or "`C_py/" in row]
    L += ["", "## Preload stiffness (`preload_stiffness`)", ""]
    L += preload_terms()
    L += ["", "## Wheel-rail contact of one wheelset (the paper's A.15-A.41)", "",
          "Local states `y, z, psi, phi` of the wheelset and their rates; `alpha` the saturation factor (1 for "
          "linear creep), `F_t` the flange force. Printed for heuristic creep.", ""]
    L += contact()
    return "\n".join(L).rstrip() + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="write (or check) docs/equations.md from the symbolic model")
    ap.add_argument("--check", action="store_true", help="exit 1 if the page is not current")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = PATH.exists() and PATH.read_text() == text
        print(f"{PATH}: {'current' if current else 'NOT current: run python -m railhunt.model.equations'}")
        return 0 if current else 1
    from ..io import atomic_write_text

    atomic_write_text(PATH, text)
    print(f"wrote {PATH}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
