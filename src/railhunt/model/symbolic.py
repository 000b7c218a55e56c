"""Symbolic equations of motion of the 31-DOF vehicle (Kim & Seok 2010, Eqs. 1-2, App. A).

Parameters stay symbols (:data:`railhunt.params.MODEL_PARAMS`), so the generated
code never has to be regenerated after a parameter edit.

Structure of the model, chosen so that each fact lives in one place:

* **Suspension** (App. A.1-A.3): every spring and damper is an *element* with a
  stiffness (or damping) coefficient, a direction (x, y or z), the two bodies it
  joins and the point where it sits. Its deflection is the difference of the
  small-motion displacements of that point on the two bodies; forces and moments
  follow from the element's energy ``k d^2 / 2`` (Rayleigh ``c d'^2 / 2``), so each
  element acts equally and oppositely on the two bodies by construction and the
  stiffness and damping matrices are symmetric. This replaces the printed,
  typo-laden Eqs. (A.1)-(A.14); docs/model.md lists the differences.
* **Wheelset local forces** (Eqs. 2a-2d, App. A.4-A.8): wheel-rail contact of one
  wheelset as a function of its own 8 states only: creepages and Kalker's linear
  creep (A.26-A.31), rotation into the track frame (A.16-A.25), normal forces
  (A.34-A.35), contact position vectors (A.36-A.41), the saturation factor
  ``alpha`` (A.32-A.33), flange force (A.15) and gyroscopic couples.
* **Body forces**: gravity, centrifugal and cant terms of Eqs. (1a)-(2b).

Model variants (:class:`.options.ModelOptions`) are passed as ``options`` to the
functions that depend on them; the defaults give the documented model.

The non-smooth pieces, ``alpha(beta)`` and the flange dead band, are represented
by the placeholder symbols ``alpha`` and ``F_t`` with their arguments ``beta``
and ``y``: the code generator emits explicit branches for them, and
:func:`full_rhs` substitutes ``Piecewise`` forms for reference evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache

import sympy as sp

from .. import dofs
from ..params import MODEL_PARAMS
from .options import DEFAULT, ModelOptions

#: parameter symbols by name
P = {n: sp.Symbol(n, real=True) for n in MODEL_PARAMS}
#: forward speed (m/s)
V = sp.Symbol("V", positive=True)
#: generalised coordinates and their rates
Q = {n: sp.Symbol(n, real=True) for n in dofs.Q_NAMES}
QD = {n: sp.Symbol("d_" + n, real=True) for n in dofs.Q_NAMES}

#: local states of one wheelset, in the order the local force function takes them
W_LOCAL = dofs.WHEELSET_COORDS
WY, WZ, WPSI, WPHI = (sp.Symbol(c, real=True) for c in W_LOCAL)
WDY, WDZ, WDPSI, WDPHI = (sp.Symbol("d_" + c, real=True) for c in W_LOCAL)
W_STATES = (WY, WZ, WPSI, WPHI, WDY, WDZ, WDPSI, WDPHI)
#: placeholders of the non-smooth pieces
ALPHA = sp.Symbol("alpha", real=True)
F_T = sp.Symbol("F_t", real=True)

CREEP_LAWS = ("linear", "heuristic")


# --------------------------------------------------------------------------- geometry
def body_position(body: str) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Nominal position of a body's mass centre (x forward, z up from the wheelset-centre plane).

    Carbody at height ``h``, bogie frames at ``h_G`` and ``x = +/- L_c``, wheelsets
    at ``x = x_bogie +/- L_t1`` (leading wheelset ahead).
    """
    if body == "c":
        return (sp.S.Zero, sp.S.Zero, P["h"])
    if body in dofs.BOGIES:
        return (bogie_x(body), sp.S.Zero, P["h_G"])
    bogie = dofs.WHEELSET_BOGIE[body]
    return (bogie_x(bogie) + wheelset_sign(body) * P["L_t1"], sp.S.Zero, sp.S.Zero)


def bogie_x(bogie: str) -> sp.Expr:
    return P["L_c"] if bogie == "t1" else -P["L_c"]


def wheelset_sign(ws: str) -> int:
    """+1 for a leading wheelset (j = 1), -1 for a trailing one (j = 2)."""
    return 1 if ws[-1] == "1" else -1


def _body_rotation(body: str, S: dict) -> tuple[sp.Matrix, sp.Matrix]:
    coords = dofs.BODY_COORDS[body]
    g = lambda c: S[f"{c}_{body}"] if c in coords else sp.S.Zero  # noqa: E731
    return sp.Matrix([0, g("y"), g("z")]), sp.Matrix([g("phi"), g("gamma"), g("psi")])


def point_displacement(body: str, point, rates: bool = False) -> sp.Matrix:
    """Small-motion displacement (or velocity) of a point fixed in a body.

    ``u = (0, y, z) + theta x r`` with ``theta = (phi, gamma, psi)`` and ``r`` the
    point relative to the body's mass centre (wheelsets have no pitch). Each body's
    coordinates are measured from the track frame at its own mass centre; the
    displacement is expressed in the track frame at the point itself, which on a
    curve adds :func:`curvature_input` (constant: no velocity).
    """
    u0, theta = _body_rotation(body, QD if rates else Q)
    r = sp.Matrix(point) - sp.Matrix(body_position(body))
    u = u0 + theta.cross(r)
    return u if rates else u + curvature_input(r)


def curvature_input(r) -> sp.Matrix:
    """Offset of a body point ``r`` (from the mass centre) in the track frame at the point, on a curve.

    The track frame at arc distance ``xi = r_x`` ahead is yawed by ``-xi * curv`` and its
    origin lies ``-xi^2 curv / 2`` to the side (``curv > 0``: the curve turns towards -y,
    the side the cant and centrifugal terms of (1a) imply). A point fixed in a body at
    rest on its own track frame is therefore offset ``(-r_y xi curv, xi^2 curv / 2, 0)``
    in the local frame (first order in ``curv``): the suspension's curvature inputs.
    """
    xi, eta = r[0], r[1]
    c = P["curv"]
    return sp.Matrix([-eta * xi * c, xi**2 * c / 2, 0])


def point_displacement_second_order(body: str, point) -> sp.Matrix:
    """Second-order part of the displacement of a body point: ``theta x (theta x r) / 2``.

    The part that depends on the rotation sequence is antisymmetric in the angles (products
    such as ``psi * phi``); on this vehicle it cancels between the symmetric pairs of elements
    that carry a preload, so the sequence-free form is enough for the preload stiffness.
    """
    _, theta = _body_rotation(body, Q)
    r = sp.Matrix(point) - sp.Matrix(body_position(body))
    return theta.cross(theta.cross(r)) / 2


@dataclass(frozen=True)
class Element:
    """A linear spring or damper joining two bodies at a point.

    ``coef`` is the stiffness (N/m) or damping (N s/m) of one element, ``count`` how
    many identical elements act in parallel, ``axis`` 0/1/2 for x/y/z. ``point`` is
    where it sits on both bodies, unless ``point_b`` gives a different attachment
    point on ``body_b`` (the printed lever arms). ``preload`` is the static force
    ``coef * d`` of one element at the static equilibrium (a spring that carries weight).
    """

    name: str
    kind: str  # "spring" or "damper"
    coef: sp.Expr
    axis: int
    body_a: str
    body_b: str
    point: tuple
    count: int = 1
    point_b: tuple | None = None
    preload: sp.Expr = sp.S.Zero

    @property
    def points(self) -> tuple[tuple, tuple]:
        """Attachment points on ``body_a`` and ``body_b``."""
        return self.point, self.point if self.point_b is None else self.point_b

    def deflection(self, rates: bool = False) -> sp.Expr:
        pa, pb = self.points
        ua = point_displacement(self.body_a, pa, rates)
        ub = point_displacement(self.body_b, pb, rates)
        return sp.expand(ub[self.axis] - ua[self.axis])

    def deflection_second_order(self) -> sp.Expr:
        """Second-order part of the deflection in the rotations (for the preload stiffness)."""
        pa, pb = self.points
        ua = point_displacement_second_order(self.body_a, pa)
        ub = point_displacement_second_order(self.body_b, pb)
        return sp.expand(ub[self.axis] - ua[self.axis])


def static_loads() -> dict[str, sp.Expr]:
    """Static compression of one vertical spring: secondary (carbody weight over four springs) and
    primary (carbody and bogie weight over eight axle boxes)."""
    p = P
    return {"K_sz": p["m_c"] * p["g"] / 4, "K_pz": (p["m_c"] / 2 + p["m_t"]) * p["g"] / 4}


def suspension_elements(options: ModelOptions = DEFAULT) -> list[Element]:
    """All primary and secondary springs and dampers of the vehicle."""
    p = P
    els: list[Element] = []
    z_s = p["h_G"] + p["h_0"]  # secondary suspension height above the wheelset centres
    load = static_loads()
    for bog in dofs.BOGIES:
        x = bogie_x(bog)
        els += [
            Element(f"K_sy/{bog}", "spring", p["K_sy"], 1, "c", bog, (x, 0, z_s), 2),
            Element(f"C_sy/{bog}", "damper", p["C_sy"], 1, "c", bog, (x, 0, z_s), 2),
        ]
        for side, s in (("L", 1), ("R", -1)):
            els += [
                Element(f"K_sx/{bog}/{side}", "spring", p["K_sx"], 0, "c", bog, (x, s * p["b_c1"], z_s)),
                Element(f"C_sx/{bog}/{side}", "damper", p["C_sx"], 0, "c", bog, (x, s * p["b_c2"], z_s)),
                Element(f"K_sz/{bog}/{side}", "spring", p["K_sz"], 2, "c", bog, (x, s * p["b_c3"], z_s),
                        preload=load["K_sz"]),
                Element(f"C_sz/{bog}/{side}", "damper", p["C_sz"], 2, "c", bog, (x, s * p["b_c4"], z_s)),
            ]
    for ws in dofs.WHEELSETS:
        bog = dofs.WHEELSET_BOGIE[ws]
        sj = wheelset_sign(ws)
        xw = body_position(ws)[0]
        if options.lateral_arms == "consistent":
            # lateral spring offset L_w outward from the axle; lateral damper at arm L_t2
            els += [
                Element(f"K_py/{ws}", "spring", p["K_py"], 1, bog, ws, (xw + sj * p["L_w"], 0, 0), 2),
                Element(f"C_py/{ws}", "damper", p["C_py"], 1, bog, ws, (bogie_x(bog) + sj * p["L_t2"], 0, 0), 2),
            ]
        else:
            # (A.6): bogie arms L_t1 (spring) and L_t2 (damper), wheelset arm L_w for both
            xt = bogie_x(bog)
            els += [
                Element(f"K_py/{ws}", "spring", p["K_py"], 1, bog, ws, (xt + sj * p["L_t1"], 0, 0), 2,
                        point_b=(xw + sj * p["L_w"], 0, 0)),
                Element(f"C_py/{ws}", "damper", p["C_py"], 1, bog, ws, (xt + sj * p["L_t2"], 0, 0), 2,
                        point_b=(xw + sj * p["L_w"], 0, 0)),
            ]
        for side, s in (("L", 1), ("R", -1)):
            els += [
                Element(f"K_px/{ws}/{side}", "spring", p["K_px"], 0, bog, ws, (xw, s * p["b_t1"], 0)),
                Element(f"C_px/{ws}/{side}", "damper", p["C_px"], 0, bog, ws, (xw, s * p["b_t2"], 0)),
                Element(f"K_pz/{ws}/{side}", "spring", p["K_pz"], 2, bog, ws, (xw, s * p["b_t3"], 0),
                        preload=load["K_pz"]),
                Element(f"C_pz/{ws}/{side}", "damper", p["C_pz"], 2, bog, ws, (xw, s * p["b_t4"], 0)),
            ]
    return els


def element_forces(el: Element, options: ModelOptions = DEFAULT) -> dict[str, sp.Expr]:
    """Generalised forces of one element on every coordinate it touches.

    ``Q_k = -count * coef * d * dd/dq_k`` with ``d`` the deflection (spring) or
    deflection rate (damper); for a damper ``dd'/dq'_k = dd/dq_k``. With
    ``options.preload_stiffness`` a preloaded spring adds ``-count * preload * dd2/dq_k``
    (``d2`` the second-order deflection): the linear term of ``coef (d_s + d + d2)^2 / 2``
    that the first-order deflection leaves out; it is linear in q.
    """
    d = el.deflection(rates=(el.kind == "damper"))
    d_q = el.deflection(rates=False)
    d2 = el.deflection_second_order() if options.preload_stiffness and el.preload != 0 else sp.S.Zero
    out: dict[str, sp.Expr] = {}
    for n in dofs.Q_NAMES:
        dd = sp.diff(d_q, Q[n])
        f = -el.count * el.coef * d * dd if dd != 0 else sp.S.Zero
        dd2 = sp.diff(d2, Q[n])
        if dd2 != 0:
            f += -el.count * el.preload * dd2
        if f != 0:
            out[n] = sp.expand(f)
    return out


@cache
def suspension_forces(options: ModelOptions = DEFAULT) -> tuple[sp.Expr, ...]:
    """Sum of all suspension generalised forces, one per coordinate (linear in q, q')."""
    tot = {n: sp.S.Zero for n in dofs.Q_NAMES}
    for el in suspension_elements(options):
        for n, f in element_forces(el, options).items():
            tot[n] += f
    return tuple(sp.expand(tot[n]) for n in dofs.Q_NAMES)


def suspension_matrices(options: ModelOptions = DEFAULT) -> tuple[sp.Matrix, sp.Matrix]:
    """Stiffness and damping matrices: suspension forces = -(K q + C q')."""
    f = sp.Matrix(suspension_forces(options))
    qv = sp.Matrix([Q[n] for n in dofs.Q_NAMES])
    qdv = sp.Matrix([QD[n] for n in dofs.Q_NAMES])
    return -f.jacobian(qv), -f.jacobian(qdv)


# --------------------------------------------------------------------------- inertia
def mass_diagonal() -> tuple[sp.Expr, ...]:
    """Diagonal of the mass matrix in coordinate order (Eqs. 1a-1e, 2a-2d)."""
    return tuple(P[dofs.inertia_name(n)] for n in dofs.Q_NAMES)


def body_forces() -> tuple[sp.Expr, ...]:
    """Gravity, centrifugal and cant terms of Eqs. (1a), (1b), (2a), (2b)."""
    p = P
    m = mass_diagonal()
    out = []
    for i, n in enumerate(dofs.Q_NAMES):
        coord = n.split("_", 1)[0]
        if coord == "y":
            out.append(m[i] * (V**2 * p["curv"] - p["g"] * p["phi_se"]))
        elif coord == "z":
            out.append(m[i] * (-p["g"] - V**2 * p["phi_se"] * p["curv"]))
        else:
            out.append(sp.S.Zero)
    return tuple(out)


# --------------------------------------------------------------------------- contact
@dataclass
class WheelsetForces:
    """Local generalised forces of one wheelset: lateral, vertical, yaw, roll.

    ``forces`` depend on the 8 local states, ``V``, the parameters and the
    placeholders ``alpha`` and ``F_t``; ``beta`` is the saturation argument
    (A.33) and ``flange_arg`` the argument of the dead band (A.15). ``parts``
    holds the intermediate quantities of each wheel (``"L"``, ``"R"``) under the
    paper's names (creepages times V, Kalker forces, track-frame components, normal
    forces, contact position) for the equations appendix.
    """

    forces: tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]
    beta: sp.Expr
    flange_arg: sp.Expr
    parts: dict = field(default_factory=dict)


def wheelset_forces(creep: str, options: ModelOptions = DEFAULT) -> WheelsetForces:
    """Wheel-rail and gyroscopic forces on one wheelset, Eqs. (2a)-(2d) with App. A.4-A.8.

    Conical wheels on knife-edge rails, contact angle ``delta_0`` on both sides
    with mirrored signs for the right wheel, rolling radii ``r_0 +/- conicity*y``,
    small-angle forms. ``s = +1`` for the left wheel, ``-1`` for the right.
    The saturation factor multiplies every creep force and moment component
    (for ``creep="linear"`` it is 1). ``options.roll_shift`` adds the shift of the
    contact point on the cone under roll to the normal penetration.
    """
    if creep not in CREEP_LAWS:
        raise ValueError(f"creep law {creep!r}: expected one of {CREEP_LAWS}")
    p = P
    lam, d0, r0, a = p["conicity"], p["delta_0"], p["r_0"], p["a"]
    k = p["k_creep"]
    f11, f12, f22, f33 = (k * p[n] for n in ("f_11", "f_12", "f_22", "f_33"))
    c = p["curv"]
    y, z, psi, phi = WY, WZ, WPSI, WPHI
    dy, dpsi, dphi = WDY, WDPSI, WDPHI
    alpha = ALPHA if creep == "heuristic" else sp.S.One
    # roll arm of the penetration: a as printed (A.34); a - lambda r_0 when the contact point moves
    # down the cone by lambda r_0 phi as the wheelset rolls (the motion whose rate r phi' is in A.27)
    a_roll = a - lam * r0 if options.roll_shift else a

    Fy = Fz = Mz = Mx = sp.S.Zero
    beta_sides = []
    parts = {}
    for side, s in (("L", 1), ("R", -1)):
        r = r0 + s * lam * y  # rolling radius
        # Kalker's linear theory (A.26)-(A.31): creepages times V
        xi_x = V * (1 + s * a * c - r / r0) - s * a * dpsi
        xi_y = dy + r * dphi - V * psi
        xi_sp = dpsi - V * c - s * V * d0 / r0
        Fx_s = -f33 / V * xi_x
        Fy_s = -f11 / V * xi_y - f12 / V * xi_sp
        Mz_s = f12 / V * xi_y - f22 / V * xi_sp
        # contact-plane normal: lateral component -(s*delta_0 + phi) per unit vertical (A.35)
        tilt = s * d0 + phi
        # creep forces in the track frame (A.16)-(A.25)
        Fx_c = Fx_s - Fy_s * psi
        Fy_c = Fx_s * psi + Fy_s
        Fz_c = Fy_s * tilt
        Mx_c = Mz_s * tilt * psi
        Mz_c = Mz_s
        # normal forces (A.34), (A.35), right wheel the mirror of the left
        Nz = -p["K_rz"] * (z - s * lam * y + s * a_roll * phi)
        Ny = -Nz * tilt
        # contact position vector (A.36)-(A.41)
        Rx, Ry, Rz = -s * a * psi, s * a + r * phi, s * a * phi - r
        # resultant on the wheelset
        Fy += alpha * Fy_c + Ny
        Fz += alpha * Fz_c + Nz
        Mz += Rx * (alpha * Fy_c) - Ry * (alpha * Fx_c) + Rx * Ny + alpha * Mz_c
        Mx += Ry * (alpha * Fz_c + Nz) - Rz * (alpha * Fy_c + Ny) + alpha * Mx_c
        beta_sides.append(sp.sqrt(Fx_s**2 + Fy_s**2) / (p["mu"] * sp.sqrt(Ny**2 + Nz**2)))
        parts[side] = dict(r=r, xi_x=xi_x, xi_y=xi_y, xi_sp=xi_sp, Fx_star=Fx_s, Fy_star=Fy_s, Mz_star=Mz_s,
                           Fx=Fx_c, Fy=Fy_c, Fz=Fz_c, Mx=Mx_c, Mz=Mz_c, Nz=Nz, Ny=Ny, Rx=Rx, Ry=Ry, Rz=Rz,
                           beta=beta_sides[-1])
    # flange contact (A.15) acts laterally
    Fy += -F_T
    # gyroscopic couples of the spinning wheelset (wheel spin V/r_0), moved to the right-hand side
    Mz += -p["I_wy"] * V * dphi / r0
    Mx += -p["I_wy"] * V * (V * c - dpsi) / r0
    beta = (beta_sides[0] + beta_sides[1]) / 2
    return WheelsetForces((Fy, Fz, Mz, Mx), beta, y, parts)


def saturation_piecewise(beta: sp.Expr) -> sp.Expr:
    """Heuristic saturation factor, Eq. (A.32)."""
    return sp.Piecewise((1 - beta / 3 + beta**2 / 27, beta <= 3), (1 / beta, True))


def flange_piecewise(y: sp.Expr) -> sp.Expr:
    """Flange contact force as a dead-band spring, Eq. (A.15), blended over ``delta +- flange_width``.

    With ``flange_width = 0`` (the default) the blend pieces are empty: the exact dead band.
    """
    K, d, w = P["K_ry"], P["delta"], P["flange_width"]
    return sp.Piecewise((K * (y - d), y >= d + w), (K * (y + d), y <= -d - w),
                        (flange_blend(y), y > d - w), (-flange_blend(-y), y < w - d), (0, True))


def flange_blend(y: sp.Expr) -> sp.Expr:
    """The dead band's smoothing for ``delta - w <= y <= delta + w`` (``w = flange_width > 0``).

    ``F = 2 K w t^3 (1 - t / 2)`` with ``t = (y - delta + w) / (2 w)``: its slope ``K (3 t^2 - 2 t^3)``
    rises from 0 to ``K_ry`` with zero curvature at both ends, so the force is C^2 and equals the
    dead band exactly outside the interval (the equilibrium and the linear stability are untouched).
    Mirrored (``-F(-y)``) for the other flange.
    """
    K, d, w = P["K_ry"], P["delta"], P["flange_width"]
    t = (y - d + w) / (2 * w)
    return 2 * K * w * t**3 * (1 - t / 2)


def wheelset_substitution(ws: str) -> dict:
    """Map local wheelset symbols to the global coordinates of wheelset ``ws``."""
    sub = {}
    for c, sym, dsym in zip(W_LOCAL, W_STATES[:4], W_STATES[4:]):
        sub[sym] = Q[f"{c}_{ws}"]
        sub[dsym] = QD[f"{c}_{ws}"]
    return sub


def full_rhs(creep: str, options: ModelOptions = DEFAULT) -> list[sp.Expr]:
    """The complete right-hand side dx/dt = F(x; p, V) as 62 sympy expressions.

    For reference evaluation and tests; the saturation and flange pieces appear as
    ``Piecewise``. The generated numeric code must agree with this.
    """
    m = mass_diagonal()
    f = list(suspension_forces(options))
    b = body_forces()
    wf = wheelset_forces(creep, options)
    for ws in dofs.WHEELSETS:
        sub = wheelset_substitution(ws)
        alpha = saturation_piecewise(wf.beta.xreplace(sub)) if creep == "heuristic" else 1
        ft = flange_piecewise(wf.flange_arg.xreplace(sub))
        for c, force in zip(W_LOCAL, wf.forces):
            i = dofs.q_index(f"{c}_{ws}")
            f[i] += force.xreplace(sub).xreplace({ALPHA: alpha, F_T: ft})
    acc = [(f[i] + b[i]) / m[i] for i in range(dofs.N_DOF)]
    return [QD[n] for n in dofs.Q_NAMES] + acc


def state_symbols() -> list[sp.Symbol]:
    """The 62 state symbols in state order."""
    return [Q[n] for n in dofs.Q_NAMES] + [QD[n] for n in dofs.Q_NAMES]


def param_symbols() -> list[sp.Symbol]:
    return [P[n] for n in MODEL_PARAMS]
