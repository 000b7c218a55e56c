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

import hashlib
import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
from numba import njit

#: the template :func:`kernels` reads as source (a code input of every rule that uses this module)
__code_files__ = ("_kernels.py",)

NO_EVENTS = (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0))
_LOADED: dict = {}


def _cache_root() -> Path:
    from ..paths import cache_dir

    return cache_dir() / "orbits-kernels"


def kernels(rhs, jac):
    """The compiled shooting kernels for ``rhs``/``jac`` (numba dispatchers defined at module level).

    Writes ``_kernels.py`` with the dispatchers' module as the source of ``rhs`` and
    ``jac`` into the cache directory (``$RAILHUNT_CACHE/orbits-kernels/<hash>/``, keyed
    by that module's name and the template text) and imports it; numba caches the
    compiled code next to it, so only the first process on a machine compiles.
    """
    mod_name = rhs.py_func.__module__
    if jac.py_func.__module__ != mod_name:
        raise ValueError("kernels: rhs and jac must come from the same module")
    template = (Path(__file__).parent / "_kernels.py").read_text()
    key = hashlib.sha256((mod_name + "\n" + rhs.__name__ + "\n" + jac.__name__ + "\n" + template).encode())
    key = key.hexdigest()[:16]
    if key in _LOADED:
        return _LOADED[key]
    if mod_name not in sys.modules:
        importlib.import_module(mod_name)
    header = (f"import sys as _sys\n_src = _sys.modules[{mod_name!r}]\n")
    src = template.replace("rhs = None  # RHS-PLACEHOLDER", header + f"rhs = _src.{rhs.__name__}")
    src = src.replace("jac = None  # JAC-PLACEHOLDER", f"jac = _src.{jac.__name__}")
    d = _cache_root() / key
    path = d / "kernels.py"
    if not path.exists() or path.read_text() != src:
        from ..io import atomic_write_text

        d.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, src)
    name = f"railhunt_orbit_kernels_{key}"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    _LOADED[key] = mod
    return mod


def first_use(kern):
    """A lock for the first call of the kernels module ``kern`` (where numba compiles it, or loads its cache):
    one process of a machine compiles, another that starts meanwhile waits and then loads the cache."""
    from ..io import exclusive

    return exclusive(Path(kern.__file__).with_suffix(".lock"))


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
