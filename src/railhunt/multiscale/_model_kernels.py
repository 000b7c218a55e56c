"""Compiled loops of the reduced modal system over batches of perturbations (a template:
:func:`railhunt.multiscale.vehicle.model_kernels` loads it with :func:`railhunt.model.bound.bind`).

The right-hand side ``rhs``, Jacobian ``jac`` and the wheelset forces ``wheelset_forces`` are module globals: the
loader writes this file with the placeholder lines below replaced by the model's functions, so that numba can
cache the compiled loops on disk (with the dispatchers as arguments, every process that built a modal system
compiled them again, 0.5-1 s).

The smooth nonlinearity f_s(x) = F(x_eq + x) - A x (Eq. 4, flange spring off) is evaluated by its only
nonlinear part. The generated F is the suspension, the body forces and the kinematics, all affine in x, plus
the force function W of each wheelset's eight local states s, divided by the wheelset's inertias
(railhunt.model.codegen). A = dF/dx at x_eq cancels the affine part exactly, so

    f_s(x) = F(x_eq) + (W(s_eq + s) - W(s_eq) - W'(s_eq) s) / m   on each wheelset's four rows,
    f_s(x) = F(x_eq)                                             on the other 46,

with F(x_eq) the equilibrium's residual. Evaluating F whole and subtracting A x gives the same numbers but for
the rounding of that cancellation, at about 2.6x (heuristic creep) to 3.8x (linear) the cost per row. The
central differences of f_s along y are those of the wheelset terms alone: f_s is constant on the other rows.
"""

import numpy as np
from numba import njit

rhs = None  # RHS-PLACEHOLDER
jac = None  # JAC-PLACEHOLDER
wheelset_forces = None  # MODEL-FUNCTION


@njit(cache=True)
def _local(X, j, wsq, w, out):
    """The local states (coordinates, then rates) of wheelset w in row j of X; ``wsq[w]`` its coordinates' indices."""
    nq = X.shape[1] // 2
    for k in range(4):
        out[k] = X[j, wsq[w, k]]
        out[4 + k] = X[j, nq + wsq[w, k]]


@njit(cache=True)
def batch_smooth(X, f_eq, wsq, inertia, s_eq, w_eq, g_eq, c, V, out):
    """out[j] = f_s(X[j]) (the module's docstring) for each row of X.

    ``f_eq`` = F(x_eq) (n,); per wheelset w: ``wsq[w]`` the indices of its four coordinates in q, ``inertia[w]``
    the positions of their inertias in c, ``s_eq[w]`` its local states at x_eq, ``w_eq[w]`` = W(s_eq[w]) and
    ``g_eq[w]`` = W'(s_eq[w]) (4 x 8).
    """
    nq = X.shape[1] // 2
    ds = np.empty(8)
    s = np.empty(8)
    f = np.empty(4)
    for j in range(X.shape[0]):
        for k in range(X.shape[1]):
            out[j, k] = f_eq[k]
        for w in range(wsq.shape[0]):
            _local(X, j, wsq, w, ds)
            for k in range(8):
                s[k] = s_eq[w, k] + ds[k]
            wheelset_forces(s, c, V, f)
            for k in range(4):
                acc = f[k] - w_eq[w, k]
                for col in range(8):
                    acc -= g_eq[w, k, col] * ds[col]
                out[j, nq + wsq[w, k]] += acc / c[inertia[w, k]]


@njit(cache=True)
def _shifted_forces(s_eq, w, ds, dy, t, c, V, s, f):
    """f = W(s_eq[w] + (ds + t dy)): the wheelset forces at the state shifted by t along dy."""
    for k in range(8):
        s[k] = s_eq[w, k] + (ds[k] + t * dy[k])
    wheelset_forces(s, c, V, f)


@njit(cache=True)
def batch_smooth_first(X, Y, h, wsq, inertia, s_eq, g_eq, c, V, out):
    """out[j] = (f_s(X[j] + h Y[j]) - f_s(X[j] - h Y[j])) / (2 h), the central first difference, row by row;
    zero on the rows where f_s is constant."""
    nq = X.shape[1] // 2
    ds = np.empty(8)
    dy = np.empty(8)
    s = np.empty(8)
    fp = np.empty(4)
    fm = np.empty(4)
    out[:, :] = 0.0
    for j in range(X.shape[0]):
        for w in range(wsq.shape[0]):
            _local(X, j, wsq, w, ds)
            _local(Y, j, wsq, w, dy)
            _shifted_forces(s_eq, w, ds, dy, h, c, V, s, fp)
            _shifted_forces(s_eq, w, ds, dy, -h, c, V, s, fm)
            for k in range(4):
                acc = (fp[k] - fm[k]) / (2.0 * h)
                for col in range(8):
                    acc -= g_eq[w, k, col] * dy[col]
                out[j, nq + wsq[w, k]] = acc / c[inertia[w, k]]


@njit(cache=True)
def batch_smooth_second(X, Y, h, wsq, inertia, s_eq, c, V, out):
    """out[j] = (-f_s(X[j] + 2hY[j]) + 16 f_s(X[j] + hY[j]) - 30 f_s(X[j]) + 16 f_s(X[j] - hY[j])
    - f_s(X[j] - 2hY[j])) / (12 h^2), the fourth-order central second difference, row by row (the linear terms
    of f_s, which it annihilates, left out); zero on the rows where f_s is constant."""
    nq = X.shape[1] // 2
    ds = np.empty(8)
    dy = np.empty(8)
    s = np.empty(8)
    f0 = np.empty(4)
    f1 = np.empty(4)
    fm1 = np.empty(4)
    f2 = np.empty(4)
    fm2 = np.empty(4)
    out[:, :] = 0.0
    for j in range(X.shape[0]):
        for w in range(wsq.shape[0]):
            _local(X, j, wsq, w, ds)
            _local(Y, j, wsq, w, dy)
            _shifted_forces(s_eq, w, ds, dy, 0.0, c, V, s, f0)
            _shifted_forces(s_eq, w, ds, dy, h, c, V, s, f1)
            _shifted_forces(s_eq, w, ds, dy, -h, c, V, s, fm1)
            _shifted_forces(s_eq, w, ds, dy, 2.0 * h, c, V, s, f2)
            _shifted_forces(s_eq, w, ds, dy, -2.0 * h, c, V, s, fm2)
            for k in range(4):
                d = (16.0 * (f1[k] + fm1[k]) - (f2[k] + fm2[k]) - 30.0 * f0[k]) / 12.0
                out[j, nq + wsq[w, k]] = d / (h * h) / c[inertia[w, k]]


@njit(cache=True)
def batch_modal_jac(X, x_eq, c, V, chiT, phi, base, out):
    """out[j] = chiT (J_F(x_eq + X[j])) phi - base for each row of X (chiT (P, n), phi (n, R)).

    J phi is accumulated over the nonzero entries of the (sparse) Jacobian only.
    """
    n = X.shape[1]
    P = chiT.shape[0]
    R = phi.shape[1]
    x = np.empty(n)
    J = np.empty((n, n))
    Jphi = np.empty((n, R), dtype=np.complex128)
    for j in range(X.shape[0]):
        for k in range(n):
            x[k] = x_eq[k] + X[j, k]
        jac(x, c, V, J)
        Jphi[:, :] = 0.0
        for k in range(n):
            for col in range(n):
                v = J[k, col]
                if v != 0.0:
                    for r in range(R):
                        Jphi[k, r] += v * phi[col, r]
        for p in range(P):
            for r in range(R):
                s = 0.0 + 0.0j
                for k in range(n):
                    s += chiT[p, k] * Jphi[k, r]
                out[j, p, r] = s - base[p, r]
