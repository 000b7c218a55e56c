"""The railhunt source files a workflow script runs: its import closure, the code inputs of its rule.

A rule lists these files as inputs so that editing any module its script uses, directly or through other
modules, reruns the rule. The closure is read from the source with :mod:`ast` (nothing is imported), and it
counts every ``import`` statement in a file, including those inside functions, so it may list a module a
particular run does not reach, never miss one it does. A module that reads another source file as code
(a template) names it in a module-level ``__code_files__`` tuple, paths relative to the module's folder.
"""

from __future__ import annotations

import ast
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
    tree = ast.parse(path.read_text(), filename=str(path))
    package = list(path.relative_to(src).parent.parts) if path.is_relative_to(src) else None
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                if package is None:
                    continue
                parts = package[: len(package) - node.level + 1] + ([node.module] if node.module else [])
                mod = ".".join(parts)
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
    return {n for n in out if n == PACKAGE or n.startswith(PACKAGE + ".")}


def code_files(path: Path) -> list[Path]:
    """The files a module declares in its module-level ``__code_files__`` (relative to its folder)."""
    tree = ast.parse(Path(path).read_text(), filename=str(path))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__code_files__"
                                                for t in node.targets):
            return [Path(path).parent / name for name in ast.literal_eval(node.value)]
    return []


def closure(script: Path | str, src: Path | str) -> list[Path]:
    """Every railhunt source file that running ``script`` may execute, sorted: the modules it imports, the
    modules those import, and the ``__init__.py`` of every package on the way (importing ``a.b.c`` runs
    ``a/__init__.py`` and ``a/b/__init__.py``), and the files each declares in ``__code_files__``."""
    src = Path(src)
    seen: set[Path] = set()
    todo = [Path(script)]
    while todo:
        f = todo.pop()
        for name in imported_names(f, src):
            parts = name.split(".")
            for k in range(1, len(parts) + 1):
                m = module_file(src, ".".join(parts[:k]))
                if m is not None and m not in seen:
                    seen.add(m)
                    todo.append(m)
                    seen.update(code_files(m))
    return sorted(seen)
