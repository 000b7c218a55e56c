"""The railhunt source files a workflow script runs: its import closure, the code inputs of its rule.

A rule lists these files as inputs so that editing any module its script uses, directly or through other
modules, reruns the rule. The closure is read from the source with :mod:`ast` (nothing is imported), and it
counts every ``import`` statement in a file, including those inside functions, so it may list a module a
particular run does not reach, never miss one it does. A module that reads another source file as code
(a template) names it in a module-level ``__code_files__`` tuple, paths relative to the module's folder.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

PACKAGE = "railhunt"


def module_file(src: Path, dotted: str) -> Path | None:
    """The file of module ``dotted`` under ``src`` (a package's ``__init__.py``), or None if there is none
    (a name imported from a module, e.g. ``railhunt.io.read_json``)."""
    base = Path(src).joinpath(*dotted.split("."))
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def imported_names(path: Path, src: Path) -> set[str]:
    """Dotted names under :data:`PACKAGE` that ``path`` imports, and each ``from M import x`` as ``M.x``
    (``x`` may be a submodule); relative imports are resolved for files under ``src``."""
    path, src = Path(path), Path(src)
    package = list(path.relative_to(src).parent.parts) if path.is_relative_to(src) else None
    out: set[str] = set()
    for level, module, names in _scan(*_key(path))[0]:
        if level is None:  # import a, b
            out.update(names)
            continue
        if level:
            if package is None:
                continue
            module = ".".join(package[: len(package) - level + 1] + ([module] if module else []))
        out.add(module)
        out.update(f"{module}.{n}" for n in names)
    return {n for n in out if n == PACKAGE or n.startswith(PACKAGE + ".")}


def code_files(path: Path) -> list[Path]:
    """The files a module declares in its module-level ``__code_files__`` (relative to its folder)."""
    return list(_scan(*_key(path))[1])


def _statements(node):
    """Every statement under ``node``, nested ones included (imports are statements: expressions, the bulk of
    a module's nodes, need not be visited)."""
    for name in ("body", "orelse", "finalbody", "handlers", "cases"):
        for child in getattr(node, name, ()) or ():
            if isinstance(child, (ast.stmt, ast.excepthandler, ast.match_case)):
                yield child
                yield from _statements(child)


def _key(path) -> tuple[Path, int, int]:
    """A file with its modification time and size, the cache key of :func:`_scan` (an edited file is read again)."""
    path = Path(path)
    st = path.stat()
    return path, st.st_mtime_ns, st.st_size


@functools.cache
def _scan(path: Path, _mtime_ns: int, _size: int) -> tuple[tuple, tuple]:
    """One parse of ``path``: its import statements as ``(level, module, names)`` (level None for ``import``)
    and its ``__code_files__``. Every Snakemake invocation takes the closure of ~40 scripts over the same ~60
    modules: parsing each file once, not once per script that reaches it, saves seconds per invocation."""
    tree = ast.parse(path.read_text(), filename=str(path))
    imports = []
    for node in _statements(tree):
        if isinstance(node, ast.Import):
            imports.append((None, "", tuple(a.name for a in node.names)))
        elif isinstance(node, ast.ImportFrom):
            imports.append((node.level, node.module or "", tuple(a.name for a in node.names)))
    files: tuple = ()
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__code_files__"
                                                for t in node.targets):
            files = tuple(path.parent / name for name in ast.literal_eval(node.value))
    return tuple(imports), files


@functools.cache
def _direct(path: Path, _mtime_ns: int, _size: int, src: Path) -> tuple[tuple[Path, Path | None], ...]:
    """``(module file, None)`` for every module importing ``path`` runs directly, the ``__init__.py`` of every
    package on the way included (importing ``a.b.c`` runs ``a/__init__.py`` and ``a/b/__init__.py``), each
    followed by ``(code file, module file)`` for the files it declares in ``__code_files__``. Cached
    like :func:`_scan` (an edited file is resolved again; within one process, a module file created later is
    seen once a file that imports it changes): the ~40 scripts' closures share their modules, and resolving
    the same names to files again for each script was half the time of every invocation."""
    out: dict = {}  # ordered and once each: every name under a package lists that package's __init__.py again
    for name in sorted(imported_names(path, src)):
        parts = name.split(".")
        for k in range(1, len(parts) + 1):
            m = module_file(src, ".".join(parts[:k]))
            if m is not None and (m, None) not in out:
                out[(m, None)] = None
                out.update(dict.fromkeys((f, m) for f in code_files(m)))
    return tuple(out)


def closure(script: Path | str, src: Path | str) -> list[Path]:
    """Every railhunt source file that running ``script`` may execute, sorted: the modules it imports, the
    modules those import, and the ``__init__.py`` of every package on the way (importing ``a.b.c`` runs
    ``a/__init__.py`` and ``a/b/__init__.py``), and the files each declares in ``__code_files__``."""
    src = Path(src)
    seen: set[Path] = set()
    todo = [Path(script)]
    while todo:
        for m, declared_by in _direct(*_key(todo.pop()), src):
            if declared_by is None and m not in seen:  # a module: read its imports too
                todo.append(m)
            seen.add(m)  # a module, or a file its module declares in __code_files__
    return sorted(seen)
