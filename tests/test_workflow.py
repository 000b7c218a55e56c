"""The Snakemake workflow: full DAG dry run, the smoke run of model and linear, per-case reruns."""

from __future__ import annotations

import json

import pytest
import yaml

from railhunt import paths

from .workflow_utils import LINEAR_TARGETS, scheduled_jobs, snakemake

pytestmark = pytest.mark.workflow


def test_full_dag_dry_run(tmp_path, cfg):
    """The default DAG: the paper run, and every identified vehicle as a run of its own sharing the paper run's
    generated model."""
    r = snakemake(tmp_path, "-n", configfiles=())
    jobs = scheduled_jobs(r.output)
    runs = {"paper", *cfg["identify"]["runs"]}
    assert len(runs) > 1
    for run in runs:
        linear = {(w["case"], w["creep"]) for rule, w in jobs if rule == "linear" and w["run"] == run}
        assert linear == {("I", "linear"), ("I", "heuristic"), ("II", "linear"), ("II", "heuristic")}, run
    assert {w["run"] for _, w in jobs if "run" in w} == runs
    assert sorted(w["run"] for rule, w in jobs if rule == "model") == ["paper", "paper"]
    assert {rule for rule, _ in jobs} >= {"identify_chunk", "identify_summary", "vnl_sensitivity", "run_summary"}


def test_identified_runs_take_their_parameters_from_the_frozen_overlays(cfg):
    from railhunt.identify.frozen import identified_parameters

    got = identified_parameters(cfg, paths.CONFIG_DIR / "identified")
    assert set(got) == set(cfg["identify"]["runs"])
    for name, pars in got.items():
        overlay = yaml.safe_load((paths.CONFIG_DIR / "identified" / f"{name}.yaml").read_text())
        for k, e in overlay["parameters"].items():
            assert pars[k]["value"] == e["value"] and pars[k]["source"] == "ident"
        untouched = set(pars) - set(overlay["parameters"])
        assert all(pars[k] == cfg["parameters"][k] for k in untouched)


def test_a_broken_identified_overlay_stops_the_workflow(tmp_path):
    bad = tmp_path / "runs.yaml"
    bad.write_text(yaml.safe_dump({"identify": {"runs": ["nosuchrun"]}}))
    r = snakemake(tmp_path, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", bad), check=False)
    assert r.returncode != 0
    assert "identify.runs: 'nosuchrun' has no overlay" in r.output and "Traceback" not in r.output


def test_bad_config_stops_before_any_stage(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"parameters": {"conicity": {"value": 1.5, "source": "std"}}}))
    r = snakemake(tmp_path, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", bad), check=False)
    assert r.returncode != 0
    assert "config error: parameters.conicity.value = 1.5: must be < 1" in r.output
    assert not (tmp_path / "results").exists()


def test_smoke_run_of_model_and_linear(smoke_dir):
    for t in LINEAR_TARGETS:
        d = json.loads((smoke_dir / t).read_text())
        assert d["param_hash"] and d["railhunt_version"]
        assert 250 < d["v_cr_kmh"] < 500
        assert d["biorthonormality_residual"] < 1e-10
    case_I = json.loads((smoke_dir / LINEAR_TARGETS[0]).read_text())
    assert case_I["v_cr_kmh"] == pytest.approx(377.0, abs=0.5)
    for creep in ("linear", "heuristic"):
        m = json.loads((smoke_dir / f"results/smoke/model/{creep}/manifest.json").read_text())
        assert m["creep"] == creep and len(m["model_hash"]) == 16
    assert (smoke_dir / "logs/smoke/linear_II_heuristic.log").read_text().count("param_hash") == 1


def test_nothing_to_do_after_the_run(smoke_dir):
    r = snakemake(smoke_dir, "-n", *LINEAR_TARGETS)
    assert scheduled_jobs(r.output) == []


def test_editing_a_case_II_damping_reruns_only_case_II_linear(smoke_dir, tmp_path):
    edit = tmp_path / "edit.yaml"
    edit.write_text(yaml.safe_dump({"cases": {"II": {"C_sz": {"value": 90.0e3, "source": "paper"}}}}))
    r = snakemake(smoke_dir, "-n", *LINEAR_TARGETS, configfiles=(paths.CONFIG_DIR / "smoke.yaml", edit))
    jobs = scheduled_jobs(r.output)
    assert {(rule, w.get("case"), w.get("creep")) for rule, w in jobs} == {
        ("linear", "II", "linear"),
        ("linear", "II", "heuristic"),
    }


def test_editing_a_shared_parameter_never_regenerates_the_model(smoke_dir, tmp_path):
    edit = tmp_path / "edit.yaml"
    edit.write_text(yaml.safe_dump({"parameters": {"K_py": {"value": 4.0e6, "source": "zhai"}}}))
    r = snakemake(smoke_dir, "-n", *LINEAR_TARGETS, configfiles=(paths.CONFIG_DIR / "smoke.yaml", edit))
    rules = [rule for rule, _ in scheduled_jobs(r.output)]
    assert "model" not in rules
    assert sorted(rules) == ["linear"] * 4
