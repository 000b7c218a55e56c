"""Compiled loops of the reduced modal system over batches of perturbations (a template:
:func:`railhunt.multiscale.vehicle.model_kernels` loads it with :func:`railhunt.model.bound.bind`).

The right-hand side ``rhs`` and Jacobian ``jac`` are module globals: the loader writes this file with the two
placeholder lines below replaced by the model's functions, so that numba can cache the compiled loops on disk
(with the dispatchers as arguments, every process that built a modal system compiled them again, 0.5-1 s).
"""

import numpy as np
from numba import njit

rhs = None  # RHS-PLACEHOLDER
jac = None  # JAC-PLACEHOLDER


@njit(cache=True)
def batch_rhs(X, x_eq, c, V, indptr, indices, data, out):
    """out[j] = F(x_eq + X[j]) - A X[j] for each row of X (f of Eq. 4 at the perturbation X[j]).

    A is given in CSR form (indptr, indices, data): it is sparse.
    """
    n = X.shape[1]
    x = np.empty(n)
    o = np.empty(n)
    for j in range(X.shape[0]):
        for k in range(n):
            x[k] = x_eq[k] + X[j, k]
        rhs(x, c, V, o)
        for k in range(n):
            s = o[k]
            for q in range(indptr[k], indptr[k + 1]):
                s -= data[q] * X[j, indices[q]]
            out[j, k] = s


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
