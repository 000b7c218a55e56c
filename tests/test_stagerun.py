"""The stage scripts' shared prologue: one hash rule for every stage, the log, the parameters."""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import pytest
from snakemake.iocontainers import Namedlist

from railhunt import config, params, stagerun

SCRIPTS = Path(__file__).resolve().parents[1] / "workflow" / "scripts"


def _named(**kw) -> Namedlist:
    return Namedlist(fromdict=kw)


def _job(tmp_path, run="paper", budget=100, settings=None, model_hash="abc123", parameters=None):
    manifest = tmp_path / f"{model_hash}" / "manifest.json"
    manifest.parent.mkdir(exist_ok=True)
    manifest.write_text(json.dumps({"model_hash": model_hash, "creep": "linear"}))
    values = parameters or params.resolve(config.load()["parameters"], config.load()["cases"]["I"])
    return SimpleNamespace(
        wildcards=_named(run=run, case="I", creep="linear"),
        params=_named(parameters=values, settings=settings or {"tol": 1e-7}, budget_s=budget),
        input=_named(manifest=str(manifest), modes=str(tmp_path / "modes.npz")),
        log=[str(tmp_path / "logs" / f"{run}.log")],
    )


def _hash(sm):
    return stagerun.stage_hash(stagerun._named(sm.wildcards), stagerun._named(sm.params),
                               stagerun.model_hashes(stagerun._named(sm.input)))


def test_hash_ignores_the_run_name_and_the_budget(tmp_path):
    base = _hash(_job(tmp_path))
    assert _hash(_job(tmp_path, run="smoke")) == base
    assert _hash(_job(tmp_path, budget=1)) == base


def test_hash_covers_settings_parameters_and_model(tmp_path):
    base = _hash(_job(tmp_path))
    assert _hash(_job(tmp_path, settings={"tol": 1e-6})) != base
    values = params.resolve(config.load()["parameters"], config.load()["cases"]["I"])
    assert _hash(_job(tmp_path, parameters={**values, "C_sx": values["C_sx"] * 1.01})) != base
    assert _hash(_job(tmp_path, model_hash="other")) != base


def test_start_logs_the_hash_and_gives_the_parameter_vector(tmp_path):
    sm = _job(tmp_path)
    with stagerun.start(sm, "linear", settings={"a": 1}) as st:
        assert st.hash == _hash(sm)
        assert st.p.shape == (len(params.MODEL_PARAMS),)
        st.log.info("inside")
    text = Path(sm.log[0]).read_text()
    assert f"param_hash: {st.hash}" in text and "case: I" in text and "inside" in text
    assert "run: paper" not in text  # the run name is not part of what the result depends on


def test_every_stage_script_hashes_through_the_prologue():
    """One hash rule: no script computes its own ``param_hash``; every script that writes one opens stagerun."""
    own = [p.name for p in SCRIPTS.glob("*.py") if re.search(r"\bparam_hash\(", p.read_text())]
    assert not own, f"scripts with their own hash rule: {own}"
    for p in SCRIPTS.glob("*.py"):
        text = p.read_text()
        if "param_hash=" in text:
            assert "stagerun.start(" in text, f"{p.name} writes a param_hash without stagerun.start"


def test_model_hashes_of_a_list_input(tmp_path):
    a, b = tmp_path / "a" / "manifest.json", tmp_path / "b" / "manifest.json"
    for f, h in ((a, "h1"), (b, "h2")):
        f.parent.mkdir()
        f.write_text(json.dumps({"model_hash": h}))
    assert stagerun.model_hashes({"manifests": [str(a), str(b)], "other": "x.csv"}) == ["h1", "h2"]


def test_missing_manifest_is_an_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        stagerun.model_hashes({"manifest": str(tmp_path / "none" / "manifest.json")})
