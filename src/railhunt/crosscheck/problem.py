"""The vehicle as an AUTO-07p problem: the C equation file and the fixed constants.

The equation file is the model's C code (:mod:`railhunt.model.ccode`, printed from the same
sympy derivation as the numba code) followed by AUTO's user routines with the signatures of
``auto_f2c.h``:

* ``func``: the right-hand side in scaled unknowns ``U = (x - x_ref) / x_scale`` (positions in
  mm, rates in mm x omega_hopf, the railhunt orbit scales), its Jacobian (``JAC=1``) and the
  derivatives in ``PAR(1)`` and ``PAR(2)``;
* ``stpnt``: the equilibrium ``x_ref`` (the static equilibrium; ``U = 0``) at the start speed;
* ``pvls``: solution measures written as parameters: ``PAR(3)`` the largest y_w11 over the cycle
  (mm, from ``x_ref``), ``PAR(4)``-``PAR(7)`` the largest ``|y|`` of each wheelset (mm).

Parameters: ``PAR(1)`` the speed in km/h, ``PAR(2)`` the flange smoothing width ``flange_width``
(m; 0 is the exact dead band), ``PAR(11)`` the period (AUTO's). The vehicle parameter vector
and the scales are compiled into the file, so one file is one case and creep law.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import dofs
from ..model import ccode
from ..params import MODEL_PARAMS, P_INDEX

#: AUTO parameter indices (1-based, as AUTO counts)
PAR_SPEED, PAR_WIDTH, PAR_YMAX = 1, 2, 3
PAR_CONTACT = (4, 5, 6, 7)  # max |y| of w11, w12, w21, w22
PAR_PERIOD = 11
#: AUTO's names of them (at most 13 characters: the width of a b-file column)
PARNAMES = {PAR_SPEED: "v_kmh", PAR_WIDTH: "width_m", PAR_YMAX: "y_max_mm",
            **{k: f"y_{w}_mm" for k, w in zip(PAR_CONTACT, dofs.WHEELSETS)}, PAR_PERIOD: "period_s"}


@dataclass(frozen=True)
class Problem:
    """One case and creep law as an AUTO problem.

    Attributes
    ----------
    creep : str
    p : ndarray
        Parameter vector (:data:`railhunt.params.MODEL_PARAMS` order); its ``flange_width`` entry
        is replaced by ``PAR(2)`` at run time.
    x_ref : ndarray (62)
        Reference state (the static equilibrium): ``U = 0``.
    x_scale : ndarray (62)
        Units of the scaled unknowns.
    v0_kmh : float
        Start speed of the equilibrium continuation.
    width_m : float
        Flange smoothing width at the start (``PAR(2)``).
    """

    creep: str
    p: np.ndarray
    x_ref: np.ndarray
    x_scale: np.ndarray
    v0_kmh: float
    width_m: float = 0.0

    def to_scaled(self, x: np.ndarray) -> np.ndarray:
        """Physical states (..., 62) to AUTO's unknowns."""
        return (np.asarray(x) - self.x_ref) / self.x_scale

    def to_physical(self, u: np.ndarray) -> np.ndarray:
        """AUTO's unknowns (..., 62) to physical states."""
        return self.x_ref + np.asarray(u) * self.x_scale


def scales(position_m: float, omega: float) -> np.ndarray:
    """State units: ``position_m`` for the coordinates, ``position_m * omega`` for their rates."""
    q = np.full(dofs.N_DOF, float(position_m))
    return np.concatenate([q, q * float(omega)])


def _array(name: str, values) -> str:
    body = ", ".join(repr(float(v)) for v in values)
    return f"static const double {name}[{len(values)}] = {{{body}}};"


def equation_source(prob: Problem) -> str:
    """The C equation file (``<name>.c``) for AUTO-07p."""
    n = dofs.N_STATES
    if prob.p.size != len(MODEL_PARAMS) or prob.x_ref.size != n or prob.x_scale.size != n:
        raise ValueError("crosscheck problem: parameter vector or state arrays of the wrong size")
    y_idx = [dofs.q_index(f"y_{w}") for w in dofs.WHEELSETS]
    body = ccode.generate_c_source(prob.creep)
    glue = f"""
/* ---- AUTO-07p user routines (railhunt.crosscheck.problem) ---- */
{_array("RH_P", prob.p)}
{_array("RH_XREF", prob.x_ref)}
{_array("RH_XS", prob.x_scale)}
#define RH_N {n}
#define RH_IFW {P_INDEX["flange_width"]}
#define RH_KMH (1.0 / 3.6)

static double rh_c[RAILHUNT_N_COEF];
static int rh_ready = 0;

/* coefficients of the model with flange_width = w (only the flange branch reads it) */
static const double *rh_coef(double w)
{{
    if (!rh_ready) {{ railhunt_prepare(RH_P, rh_c); rh_ready = 1; }}
    rh_c[RH_IFW] = w;
    return rh_c;
}}

int func(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac,
         doublereal *f, doublereal *dfdu, doublereal *dfdp)
{{
    double x[RH_N], fx[RH_N];
    const double V = par[0] * RH_KMH;
    const double *c = rh_coef(par[1]);
    (void)icp;
    for (int i = 0; i < RH_N; ++i) x[i] = RH_XREF[i] + RH_XS[i] * u[i];
    railhunt_rhs(x, c, V, fx);
    for (int i = 0; i < RH_N; ++i) f[i] = fx[i] / RH_XS[i];
    if (ijac == 0) return 0;
    double J[RH_N * RH_N];
    railhunt_jac(x, c, V, J);
    for (int i = 0; i < RH_N; ++i)
        for (int j = 0; j < RH_N; ++j)
            dfdu[i + j * ndim] = J[i * RH_N + j] * RH_XS[j] / RH_XS[i];
    if (ijac == 1) return 0;
    double dV[RH_N], dw[RH_N];
    railhunt_dfdp(x, c, V, dV, dw);
    for (int i = 0; i < RH_N; ++i) {{
        dfdp[i] = dV[i] * RH_KMH / RH_XS[i];
        dfdp[i + ndim] = dw[i] / RH_XS[i];
    }}
    return 0;
}}

int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par)
{{
    (void)t;
    for (int i = 0; i < ndim; ++i) u[i] = 0.0;
    par[0] = {prob.v0_kmh!r};
    par[1] = {prob.width_m!r};
    return 0;
}}

int pvls(integer ndim, const doublereal *u, doublereal *par)
{{
    static const int iy[4] = {{{", ".join(str(i) for i in y_idx)}}};
    (void)ndim;
    par[{PAR_YMAX - 1}] = 1e3 * RH_XS[iy[0]] * getp("MAX", iy[0] + 1, u);
    for (int k = 0; k < 4; ++k) {{
        double hi = getp("MAX", iy[k] + 1, u), lo = getp("MIN", iy[k] + 1, u);
        double m = hi > -lo ? hi : -lo;
        par[{PAR_CONTACT[0] - 1} + k] = 1e3 * RH_XS[iy[k]] * m;
    }}
    return 0;
}}

int bcnd(integer ndim, const doublereal *par, const integer *icp, integer nbc, const doublereal *u0,
         const doublereal *u1, integer ijac, doublereal *fb, doublereal *dbc)
{{ (void)ndim; (void)par; (void)icp; (void)nbc; (void)u0; (void)u1; (void)ijac; (void)fb; (void)dbc; return 0; }}

int icnd(integer ndim, const doublereal *par, const integer *icp, integer nint, const doublereal *u,
         const doublereal *uold, const doublereal *udot, const doublereal *upold, integer ijac,
         doublereal *fi, doublereal *dint)
{{
    (void)ndim; (void)par; (void)icp; (void)nint; (void)u; (void)uold; (void)udot; (void)upold; (void)ijac;
    (void)fi; (void)dint;
    return 0;
}}

int fopt(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac,
         doublereal *fs, doublereal *dfdu, doublereal *dfdp)
{{ (void)ndim; (void)u; (void)icp; (void)par; (void)ijac; (void)fs; (void)dfdu; (void)dfdp; return 0; }}
"""
    return '#include "auto_f2c.h"\n' + body + glue
