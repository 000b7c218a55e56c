"""Code inputs of the workflow's rules: each script's import closure (railhunt.codeinputs)."""

from __future__ import annotations

from pathlib import Path

import pytest

from railhunt import codeinputs, paths


def _package(root: Path) -> Path:
    """A small package ``railhunt`` under ``root/src`` with every kind of import the closure must follow."""
    files = {
        "railhunt/__init__.py": "",
        "railhunt/a.py": "from . import b\nfrom .sub import c\n",
        "railhunt/b.py": "import numpy\n\ndef f():\n    from .sub.d import g  # lazy: still a dependency\n",
        "railhunt/sub/__init__.py": "",
        "railhunt/sub/c.py": "from ..b import f  # a name, not a module: b is already there\n",
        "railhunt/sub/d.py": "g = 1\n__code_files__ = ('template.py',)  # read as text\n",
        "railhunt/unused.py": "",
    }
    for name, text in files.items():
        f = root / "src" / name
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
    script = root / "script.py"
    script.write_text("import os\nfrom railhunt.a import x\n")
    return script


def test_closure_follows_relative_lazy_and_package_imports(tmp_path):
    script = _package(tmp_path)
    src = tmp_path / "src"
    got = [p.relative_to(src).as_posix() for p in codeinputs.closure(script, src)]
    assert got == ["railhunt/__init__.py", "railhunt/a.py", "railhunt/b.py", "railhunt/sub/__init__.py",
                   "railhunt/sub/c.py", "railhunt/sub/d.py", "railhunt/sub/template.py"]  # not unused.py, numpy, os


def test_imports_inside_nested_statements_are_found(tmp_path):
    src = tmp_path / "src"
    (src / "railhunt").mkdir(parents=True)
    for name in ("__init__", "p", "q", "r", "s"):
        (src / "railhunt" / f"{name}.py").write_text("")
    script = tmp_path / "script.py"
    script.write_text("class A:\n    def f(self):\n        try:\n            import railhunt.p\n"
                      "        except ImportError:\n            from railhunt import q\n"
                      "with open('x') as fh:\n    if fh:\n        pass\n    else:\n        import railhunt.r\n"
                      "x = [i for i in range(3)]\n")
    got = {p.name for p in codeinputs.closure(script, src)}
    assert got == {"__init__.py", "p.py", "q.py", "r.py"}  # not s.py


def test_an_edited_module_is_read_again(tmp_path):
    """The parse of each file is cached by modification time and size: an edit in the same process counts."""
    import os

    script = _package(tmp_path)
    src = tmp_path / "src"
    assert src / "railhunt/unused.py" not in codeinputs.closure(script, src)
    a = src / "railhunt/a.py"
    st = a.stat()
    a.write_text(a.read_text() + "from . import unused\n")
    os.utime(a, ns=(st.st_atime_ns, st.st_mtime_ns + 1))  # a new time stamp even on a coarse clock
    assert src / "railhunt/unused.py" in codeinputs.closure(script, src)


def test_module_file_tells_modules_from_names(tmp_path):
    _package(tmp_path)
    src = tmp_path / "src"
    assert codeinputs.module_file(src, "railhunt.sub") == src / "railhunt/sub/__init__.py"
    assert codeinputs.module_file(src, "railhunt.sub.d") == src / "railhunt/sub/d.py"
    assert codeinputs.module_file(src, "railhunt.b.f") is None


@pytest.fixture(scope="module")
def rules(tmp_path_factory):
    """The workflow's rules as Snakemake parses them (smoke overlay), without running anything."""
    from snakemake.api import SnakemakeApi
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings

    with SnakemakeApi(OutputSettings(quiet={"all"})) as api:
        wf = api.workflow(resource_settings=ResourceSettings(cores=1),
                          config_settings=ConfigSettings(configfiles=[paths.DEFAULT_CONFIG,
                                                                      paths.CONFIG_DIR / "smoke.yaml"]),
                          snakefile=paths.REPO / "workflow" / "Snakefile", workdir=tmp_path_factory.mktemp("wf"))
        return {r.name: r for r in wf._workflow.rules}


@pytest.mark.workflow
def test_every_script_rule_declares_its_scripts_import_closure(rules):
    """The stale-dependency case: a rule that lists fewer modules than its script imports reruns nothing when
    an unlisted one is edited (validate had 25 of 35, compare 5 of 46)."""
    scripts = {name: r.script for name, r in rules.items() if getattr(r, "script", None)}
    assert len(scripts) >= 30
    for name, script in scripts.items():
        path = (paths.REPO / "workflow" / "rules" / script).resolve()
        want = {str(p) for p in codeinputs.closure(path, paths.SRC)}
        code = rules[name].input.get("code")
        assert code is not None, f"rule {name} has no code inputs"
        assert set(code) == want, f"rule {name}: missing {sorted(want - set(code))}, extra {sorted(set(code) - want)}"
    # the one shell rule that runs railhunt code: the article's TeX log check
    assert str(paths.SRC / "railhunt" / "texlog.py") in rules["paper"].input.get("code")


@pytest.mark.workflow
def test_every_name_a_script_reads_is_declared_by_each_rule_that_runs_it(rules):
    """A script shared by rules (linear.py by `linear` and `variant_linear`, ...) reads ``snakemake.output.cpu``,
    ``snakemake.params.budget_s`` ...: every rule that runs it must declare each such name, or its jobs fail at
    the end of their work (found when the variants target was run)."""
    import re

    methods = {"get", "items", "keys", "values"}
    missing = []
    for name, r in rules.items():
        script = getattr(r, "script", None)
        if not script:
            continue
        text = (paths.REPO / "workflow" / "rules" / script).resolve().read_text()
        # outputs and params (input functions and unpack() are only resolved per job)
        for kind, attr in set(re.findall(r"\bsm\.(output|params)\.(\w+)", text)):
            if attr in methods:
                continue
            declared = {"output": r.output, "params": r.params}[kind].keys()
            if attr not in declared:
                missing.append(f"{name}: {kind}.{attr} ({script})")
    assert not missing, missing
