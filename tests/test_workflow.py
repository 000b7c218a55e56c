"""The Snakemake workflow: full DAG dry run, the smoke run of model and linear, per-case reruns."""

from __future__ import annotations

import json
import re

import pytest
import yaml

from railhunt import config as rh_config
from railhunt import paths
from railhunt.params import ConfigError

from .workflow_utils import LINEAR_TARGETS, scheduled_jobs, snakemake

pytestmark = pytest.mark.workflow


def test_full_dag_dry_run(full_dry_run, cfg):
    """The default DAG: the paper run, and every identified vehicle as a run of its own sharing the paper run's
    generated model."""
    jobs = scheduled_jobs(full_dry_run)
    runs = {"paper", *cfg["identify"]["runs"]}
    assert len(runs) > 1
    for run in runs:
        linear = {(w["case"], w["creep"]) for rule, w in jobs if rule == "linear" and w["run"] == run}
        assert linear == {("I", "linear"), ("I", "heuristic"), ("II", "linear"), ("II", "heuristic")}, run
    assert {w["run"] for _, w in jobs if "run" in w} == runs
    assert sorted(w["run"] for rule, w in jobs if rule == "model") == ["paper", "paper"]
    # one simulate job per case and creep law of the paper run, for all the named runs
    sims = [(w["case"], w["creep"]) for rule, w in jobs if rule == "simulate" and w["run"] == "paper"]
    assert sorted(sims) == sorted((c, k) for c in ("I", "II") for k in ("linear", "heuristic"))
    assert not any("name" in w for rule, w in jobs if rule == "simulate")
    assert {rule for rule, _ in jobs} >= {"identify_chunk", "identify_summary", "vnl_sensitivity", "run_summary"}


def test_the_long_jobs_and_the_stages_they_wait_for_start_first(full_dry_run):
    """Of the jobs that are ready Snakemake starts the higher priority first: the model, the linear stage and the
    expansion (which every branch job waits for) come before the branch jobs, order 3 before 2 before 1, and
    every branch job of order 2 or 3 before the orbits, ramps and validations; figures and tables last."""
    from .workflow_utils import job_priorities

    jobs = job_priorities(full_dry_run)

    def prio(rule, **wc):
        return [p for r, w, p in jobs if r == rule and all(w.get(k) == v for k, v in wc.items())]

    br = {k: prio("branches", order=str(k)) for k in (1, 2, 3)}
    assert all(br.values())
    assert min(prio("model")) > max(prio("linear")) and min(prio("linear")) > max(prio("expansion"))
    assert min(prio("expansion")) > max(br[3])
    assert min(br[3]) > max(br[2]) and min(br[2]) > max(br[1])
    assert min(br[2]) > max(prio("orbits")) > max(prio("ramp")) > max(prio("validate")) > 0
    assert min(prio("identify_chunk")) > max(prio("identify_summary"))
    assert set(prio("fig10") + prio("table1") + prio("report")) == {0}


def test_identified_runs_take_their_vehicles_from_the_frozen_overlays(cfg):
    """Every parameter and case damping of an identified run is its overlay's, but the flange's (the config's)."""
    from railhunt.identify.frozen import SHARED, identified_vehicles

    got = identified_vehicles(cfg, paths.CONFIG_DIR / "identified")
    assert set(got) == set(cfg["identify"]["runs"])
    for name, veh in got.items():
        overlay = yaml.safe_load((paths.CONFIG_DIR / "identified" / f"{name}.yaml").read_text())
        for k, e in overlay["parameters"].items():
            assert veh["parameters"][k]["value"] == e["value"] and veh["parameters"][k]["source"] == e["source"]
        for c, entries in overlay["cases"].items():
            assert {k: e["value"] for k, e in entries.items()} == {
                k: e["value"] for k, e in veh["cases"][c].items() if k != "description"}
        assert set(veh["parameters"]) - set(overlay["parameters"]) == set(SHARED)
        assert all(veh["parameters"][k] == cfg["parameters"][k] for k in SHARED)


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


def _bad_overlays(d):
    """A sample of bad config files (the kinds a new user writes), each as it would be passed to snakemake (the
    other kinds are refused by the same code: tests/test_config.py)."""
    import numpy as np

    text = paths.DEFAULT_CONFIG.read_text()
    files = {
        "copy_without_K_py.yaml": "\n".join(ln for ln in text.splitlines() if not ln.startswith("  K_py:")),
        "reversed_modes.yaml": "expansion:\n  modes_kmh: {start: 470.0, stop: 290.0, step: 5.0}\n",
        "hopf_offset.yaml": "simulate:\n  runs:\n    below20_small: {offset_kmh: -900.0}\n",
        "file_without_path.yaml": "simulate:\n  runs:\n    mine: {speed_kmh: 400.0, initial: {kind: file}}\n",
        "short_state.yaml": "simulate:\n  runs:\n"
                            "    mine: {speed_kmh: 400.0, initial: {kind: file, path: short.npz}}\n",
        "unknown_state.yaml": "simulate:\n  runs:\n"
                              "    mine: {speed_kmh: 400.0, initial: {kind: perturb, y_w13: 1.0e-3}}\n",
    }
    np.savez(d / "short.npz", x0=np.zeros(61))
    for name, t in files.items():
        (d / name).write_text(t)
    return list(files)


def test_bad_files_stop_snakemake_with_the_config_line(tmp_path, monkeypatch):
    """snakemake -n itself: non-zero exit, the one line the config module gives for the same file, no traceback."""
    monkeypatch.chdir(tmp_path)  # relative paths resolve as in the workflow's working directory
    for name in _bad_overlays(tmp_path):
        with pytest.raises(ConfigError) as err:
            rh_config.layered([paths.CONFIG_DIR / "smoke.yaml", tmp_path / name])
        line = str(err.value)
        assert line.startswith("config error: ") and "\n" not in line
        r = snakemake(tmp_path, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", tmp_path / name), check=False)
        assert r.returncode != 0, name
        assert line in r.output.splitlines(), f"{name}: {line}\n{r.output[-2000:]}"
        assert "Traceback" not in r.output and "Error in" not in r.output, name
    assert not (tmp_path / "results").exists()


def test_broken_yaml_stops_snakemake_and_railhunt_config_names_the_line(tmp_path):
    from railhunt.cli import main

    bad = tmp_path / "broken.yaml"
    bad.write_text("ramp:\n  hold_s: 30.0\n   rate_kmh_per_s: 1.0\n")
    r = snakemake(tmp_path, "-n", configfiles=(bad,), check=False)
    # Snakemake parses --configfile itself, before the workflow: its message names neither file nor line ...
    assert r.returncode != 0 and "Traceback" not in r.output and "not valid JSON or YAML" in r.output
    # ... the command line does
    with pytest.raises(ConfigError, match=rf"^config error: {re.escape(str(bad))}:3:"):
        rh_config.read_yaml(bad)
    assert main(["config", str(bad)]) == 2


def test_a_run_writes_the_effective_config_with_sources(smoke_dir):
    log = (smoke_dir / "logs/smoke/config.log").read_text().splitlines()
    assert log[0] == "effective config: config/config.yaml (base), then config/smoke.yaml (overlay)"
    assert any(re.match(r'run = "smoke" +# config/smoke.yaml$', ln) for ln in log)
    assert any(re.match(r"parameters.m_c.value = 34000.0 +# config/config.yaml$", ln) for ln in log)
