"""A hand-written numba right-hand side of the vehicle model, independent of the code generator.

Suspension: ``-M^-1 K`` and ``-M^-1 C`` as sparse (CSR) matrices evaluated numerically
from :func:`railhunt.model.symbolic.suspension_matrices` for one parameter vector.
Wheel-rail contact: the formulas of Eqs. (2a)-(2d) and App. A.15-A.41 coded by hand
for one wheelset (conical wheels on knife-edge rails, Kalker's linear creep, the
heuristic saturation A.32-A.33, the flange dead band A.15, gyroscopic couples), the
same model as ``symbolic.wheelset_forces`` but without sympy, CSE or generated code.
Used by bench_simulate.py as the "hand-written compiled evaluation" and as an
independent check of the generated code.
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from numba import njit

from railhunt import dofs
from railhunt.model import symbolic as S
from railhunt.params import MODEL_PARAMS, P_INDEX

# per-wheelset parameter block for the contact function
CONTACT_KEYS = ("conicity", "delta_0", "r_0", "a", "k_creep", "f_11", "f_12", "f_22", "f_33", "curv", "K_rz",
                "mu", "K_ry", "delta", "I_wy", "m_w", "I_wz", "I_wx")


def _csr(M: np.ndarray):
    rows, cols = np.nonzero(M)
    indptr = np.zeros(M.shape[0] + 1, dtype=np.int64)
    np.add.at(indptr, rows + 1, 1)
    return np.cumsum(indptr), cols.astype(np.int64), M[rows, cols].astype(float)


def prepare(p: np.ndarray) -> dict:
    """Numeric pieces of the hand-written model for parameter vector ``p``."""
    K, C = S.suspension_matrices()
    m = S.mass_diagonal()
    sub = dict(zip(S.param_symbols(), [float(v) for v in p]))
    Kn = np.array(sp.Matrix(K).xreplace(sub), dtype=float)
    Cn = np.array(sp.Matrix(C).xreplace(sub), dtype=float)
    mn = np.array([float(sp.sympify(e).xreplace(sub)) for e in m])
    g = lambda n: float(p[P_INDEX[n]])  # noqa: E731
    # body forces per unit mass (Eqs. 1a, 1b, 2a, 2b): b0 + V^2 b2
    b0 = np.zeros(dofs.N_DOF)
    b2 = np.zeros(dofs.N_DOF)
    for i, n in enumerate(dofs.Q_NAMES):
        coord = n.split("_", 1)[0]
        if coord == "y":
            b0[i], b2[i] = -g("g") * g("phi_se"), g("curv")
        elif coord == "z":
            b0[i], b2[i] = -g("g"), -g("phi_se") * g("curv")
    ws_idx = np.array([[dofs.q_index(f"{c}_{w}") for c in ("y", "z", "psi", "phi")] for w in dofs.WHEELSETS])
    kp, ki, kv = _csr(-Kn / mn[:, None])
    cp, ci, cv = _csr(-Cn / mn[:, None])
    return {"kp": kp, "ki": ki, "kv": kv, "cp": cp, "ci": ci, "cv": cv, "b0": b0, "b2": b2, "ws": ws_idx,
            "cc": np.array([g(k) for k in CONTACT_KEYS])}


@njit(cache=True, error_model="numpy", inline="always")
def _wheel(s, y, z, psi, phi, dy, dpsi, dphi, V, cc):
    """Creep forces (Kalker, A.26-A.31) and normal forces (A.34-A.35) of one wheel (s = +1 left, -1 right)."""
    lam, d0, r0, a, k = cc[0], cc[1], cc[2], cc[3], cc[4]
    curv, Krz = cc[9], cc[10]
    r = r0 + s * lam * y
    xi_x = V * (1.0 + s * a * curv - r / r0) - s * a * dpsi
    xi_y = dy + r * dphi - V * psi
    xi_sp = dpsi - V * curv - s * V * d0 / r0
    Fx = -k * cc[8] / V * xi_x
    Fy = -k * cc[5] / V * xi_y - k * cc[6] / V * xi_sp
    Mz = k * cc[6] / V * xi_y - k * cc[7] / V * xi_sp
    Nz = -Krz * (z - s * lam * y + s * a * phi)
    Ny = -Nz * (s * d0 + phi)
    return Fx, Fy, Mz, Nz, Ny


@njit(cache=True, error_model="numpy", inline="always")
def _resultant(s, alpha, Fx, Fy, Mz, Nz, Ny, y, psi, phi, cc):
    """Wheel forces rotated into the track frame (A.16-A.25) and their moments about the axle centre (A.36-A.41)."""
    lam, d0, r0, a = cc[0], cc[1], cc[2], cc[3]
    r = r0 + s * lam * y
    tilt = s * d0 + phi
    Fxc = alpha * (Fx - Fy * psi)
    Fyc = alpha * (Fx * psi + Fy)
    Fzc = alpha * Fy * tilt
    Mxc = alpha * Mz * tilt * psi
    Mzc = alpha * Mz
    Rx, Ry, Rz = -s * a * psi, s * a + r * phi, s * a * phi - r
    return (Fyc + Ny, Fzc + Nz, Rx * Fyc - Ry * Fxc + Rx * Ny + Mzc,
            Ry * (Fzc + Nz) - Rz * (Fyc + Ny) + Mxc)


@njit(cache=True, error_model="numpy")
def contact(y, z, psi, phi, dy, dz, dpsi, dphi, V, cc, heuristic):
    """Lateral, vertical, yaw and roll force of the rails on one wheelset (hand-coded Eqs. 2a-2d)."""
    r0, mu, Kry, delta, Iwy, curv = cc[2], cc[11], cc[12], cc[13], cc[14], cc[9]
    FxL, FyL, MzL, NzL, NyL = _wheel(1.0, y, z, psi, phi, dy, dpsi, dphi, V, cc)
    FxR, FyR, MzR, NzR, NyR = _wheel(-1.0, y, z, psi, phi, dy, dpsi, dphi, V, cc)
    alpha = 1.0
    if heuristic:
        beta = 0.5 * (np.sqrt(FxL * FxL + FyL * FyL) / (mu * np.sqrt(NyL * NyL + NzL * NzL))
                      + np.sqrt(FxR * FxR + FyR * FyR) / (mu * np.sqrt(NyR * NyR + NzR * NzR)))
        alpha = 1.0 - beta / 3.0 + beta * beta / 27.0 if beta <= 3.0 else 1.0 / beta
    a1, a2, a3, a4 = _resultant(1.0, alpha, FxL, FyL, MzL, NzL, NyL, y, psi, phi, cc)
    b1, b2, b3, b4 = _resultant(-1.0, alpha, FxR, FyR, MzR, NzR, NyR, y, psi, phi, cc)
    Fy = a1 + b1
    if y > delta:
        Fy -= Kry * (y - delta)
    elif y < -delta:
        Fy -= Kry * (y + delta)
    Mz = a3 + b3 - Iwy * V * dphi / r0
    Mx = a4 + b4 - Iwy * V * (V * curv - dpsi) / r0
    return Fy, a2 + b2, Mz, Mx


@njit(cache=True, error_model="numpy")
def rhs(x, kp, ki, kv, cp, ci, cv, b0, b2, ws, cc, heuristic, V, out):
    """dx/dt of the 62-state model: sparse suspension, body forces and hand-coded contact."""
    n = b0.size
    V2 = V * V
    for i in range(n):
        acc = b0[i] + V2 * b2[i]
        for j in range(kp[i], kp[i + 1]):
            acc += kv[j] * x[ki[j]]
        for j in range(cp[i], cp[i + 1]):
            acc += cv[j] * x[n + ci[j]]
        out[n + i] = acc
        out[i] = x[n + i]
    mw, Iwz, Iwx = cc[15], cc[16], cc[17]
    for w in range(ws.shape[0]):
        iy, iz, ipsi, iphi = ws[w, 0], ws[w, 1], ws[w, 2], ws[w, 3]
        Fy, Fz, Mz, Mx = contact(x[iy], x[iz], x[ipsi], x[iphi], x[n + iy], x[n + iz], x[n + ipsi], x[n + iphi],
                                 V, cc, heuristic)
        out[n + iy] += Fy / mw
        out[n + iz] += Fz / mw
        out[n + ipsi] += Mz / Iwz
        out[n + iphi] += Mx / Iwx


def make(p: np.ndarray, creep: str):
    """``f(x, V, out)`` closing over the prepared pieces (for use from Python), and the pieces."""
    d = prepare(p)
    heur = creep == "heuristic"
    args = (d["kp"], d["ki"], d["kv"], d["cp"], d["ci"], d["cv"], d["b0"], d["b2"], d["ws"], d["cc"], heur)

    def f(x, V, out):
        rhs(x, *args, V, out)
        return out

    return f, args


assert set(CONTACT_KEYS) <= set(MODEL_PARAMS)
