"""Numba kernels bound to one generated model, cached on disk.

A numba function that takes the model's ``rhs`` or ``jac`` dispatcher as an argument cannot be cached: it is
compiled again in every process that calls it (about 1 s for a loop around ``rhs``, 10 s for the shooting
kernels). A kernel module that has them as module globals can. :func:`bind` writes such a module from a
template whose two placeholder lines

    rhs = None  # RHS-PLACEHOLDER
    jac = None  # JAC-PLACEHOLDER

become the model's functions, into ``$RAILHUNT_CACHE/<cache_name>/<key>/kernels.py`` (the key hashes the
generated module's name, which holds the model hash, the two function names and the template text), and
imports it; numba caches the compiled kernels beside it, so only the first process on a machine compiles.
A line ``name = None  # MODEL-FUNCTION`` becomes the generated module's function ``name`` (for example its
``wheelset_forces``).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import re
import sys
from pathlib import Path
from types import ModuleType

#: bound modules of this process by (cache folder, template, module and names of rhs and jac): a second call
#: neither reads the template nor hashes it (a template does not change while a process runs)
_LOADED: dict[tuple, ModuleType] = {}


def import_file(path: Path, name: str) -> ModuleType:
    """The module in the file ``path`` under the name ``name`` (the one already in ``sys.modules``, if any)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[name]
        raise
    return mod


def bind(template: Path, rhs, jac, cache_name: str, module_prefix: str) -> ModuleType:
    """The module ``template`` with ``rhs`` and ``jac`` (numba dispatchers of one module) as its globals.

    ``cache_name`` is the folder under the cache directory; ``module_prefix`` the start of the module's name
    in ``sys.modules``. Loaded once per process and key.
    """
    mod_name = rhs.py_func.__module__
    if jac.py_func.__module__ != mod_name:
        raise ValueError(f"bind: rhs and jac must come from the same module, got {mod_name} and "
                         f"{jac.py_func.__module__}")
    memo = (cache_name, str(template), mod_name, rhs.__name__, jac.__name__)
    if memo in _LOADED:
        return _LOADED[memo]
    text = Path(template).read_text()
    key = hashlib.sha256((mod_name + "\n" + rhs.__name__ + "\n" + jac.__name__ + "\n" + text).encode())
    key = key.hexdigest()[:16]
    if mod_name not in sys.modules:
        importlib.import_module(mod_name)
    header = f"import sys as _sys\n_src = _sys.modules[{mod_name!r}]\n"
    src = text.replace("rhs = None  # RHS-PLACEHOLDER", header + f"rhs = _src.{rhs.__name__}")
    src = src.replace("jac = None  # JAC-PLACEHOLDER", f"jac = _src.{jac.__name__}")
    src = re.sub(r"^(\w+) = None  # MODEL-FUNCTION$", r"\1 = _src.\1", src, flags=re.M)
    from ..paths import cache_dir

    d = cache_dir() / cache_name / key
    path = d / "kernels.py"
    if not path.exists() or path.read_text() != src:
        from ..io import atomic_write_text

        d.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, src)
    _LOADED[memo] = mod = import_file(path, f"{module_prefix}_{key}")
    return mod


def first_use(kern: ModuleType):
    """A lock for the first call of a bound module ``kern`` (where numba compiles it, or loads its cache):
    one process of a machine compiles, another that starts meanwhile waits and then loads the cache."""
    from ..io import exclusive

    return exclusive(Path(kern.__file__).with_suffix(".lock"))
