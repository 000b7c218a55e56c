"""The shooting map's integrator: loading the compiled kernels for a model, sparsity, a plain RK4.

:func:`kernels` returns the module of compiled kernels (:mod:`._kernels`) bound to one
pair of right-hand side and Jacobian; :func:`sparsity_pattern` the structure of the
Jacobian; :func:`flow` is an independent plain RK4 in physical time (no event splitting)
used to cross-check cycles that do not touch an event level.

The flange dead band (A.15) enters the generated Jacobian one-sided at its kinks; the
right-hand side is continuous there, so the exact flow map stays C^1 across transversal
contact onset (the saltation matrix is the identity). The kernels split RK4 steps at
the kinks so that no stage straddles one (see ``_kernels._integrate``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numba import njit

from ..model.bound import bind

#: the template :func:`kernels` reads as source (a code input of every rule that uses this module)
__code_files__ = ("_kernels.py",)

NO_EVENTS = (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0))


def kernels(rhs, jac):
    """The compiled shooting kernels (:mod:`._kernels`) for ``rhs``/``jac`` (numba dispatchers defined at module
    level), cached in ``$RAILHUNT_CACHE/orbits-kernels/`` (:func:`railhunt.model.bound.bind`)."""
    return bind(Path(__file__).parent / "_kernels.py", rhs, jac, "orbits-kernels", "railhunt_orbit_kernels")


def sparsity_pattern(jac, c, V, x_ref, scales, n_samples: int = 40, seed: int = 0):
    """CSR pattern (rowptr, col) of the structural non-zeros of ``jac`` near ``x_ref``.

    The union of the non-zero entries of the Jacobian at ``n_samples`` random states
    ``x_ref + scales * N(0, 1)``, half of them with the lateral states magnified 3x so
    that every branch of the flange dead band and of the saturation is visited. The
    generated Jacobian is a sum of fixed blocks, so the union is the structure; a
    missing entry would show as a wrong monodromy in the tests against finite differences.
    """
    n = x_ref.size
    rng = np.random.default_rng(seed)
    J = np.empty((n, n))
    mask = np.zeros((n, n), dtype=bool)
    for k in range(n_samples):
        amp = 1.0 if k % 2 == 0 else 3.0
        x = x_ref + amp * scales * rng.standard_normal(n)
        jac(np.ascontiguousarray(x), c, float(V), J)
        mask |= J != 0.0
    rowptr = np.zeros(n + 1, dtype=np.int64)
    cols = []
    for i in range(n):
        ci = np.nonzero(mask[i])[0]
        cols.append(ci)
        rowptr[i + 1] = rowptr[i] + ci.size
    return rowptr, np.concatenate(cols).astype(np.int64)


@njit(cache=False)
def flow(rhs, x0, c, V, dt, N, every, rec):
    """Plain RK4 in physical time: N steps of dt from x0; the state every ``every`` steps into ``rec``.

    Returns the final state (non-finite entries if the run blew up: the caller checks).
    """
    n = x0.size
    x = x0.copy()
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    t = np.empty(n)
    for i in range(n):
        rec[0, i] = x[i]
    for step in range(N):
        rhs(x, c, V, k1)
        for i in range(n):
            t[i] = x[i] + 0.5 * dt * k1[i]
        rhs(t, c, V, k2)
        for i in range(n):
            t[i] = x[i] + 0.5 * dt * k2[i]
        rhs(t, c, V, k3)
        for i in range(n):
            t[i] = x[i] + dt * k3[i]
        rhs(t, c, V, k4)
        finite = True
        for i in range(n):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
            if not np.isfinite(x[i]):
                finite = False
        if (step + 1) % every == 0:
            r = (step + 1) // every
            for i in range(n):
                rec[r, i] = x[i]
        if not finite:
            break
    return x
