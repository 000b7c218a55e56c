"""benchmarks/bench_pipeline.py: per-job times from Snakemake's metadata and the stage logs, the ratio table."""

from __future__ import annotations

import base64
import importlib.util
import json

from railhunt import paths


def _bench():
    spec = importlib.util.spec_from_file_location("bench_pipeline", paths.REPO / "benchmarks" / "bench_pipeline.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _record(workdir, output, rule, job_hash, start, end, log):
    meta = workdir / ".snakemake" / "metadata"
    meta.mkdir(parents=True, exist_ok=True)
    name = base64.b64encode(output.encode()).decode()
    (meta / name).write_text(json.dumps({"rule": rule, "job_hash": job_hash, "starttime": start, "endtime": end,
                                         "log": [log]}))


def test_jobs_take_wall_from_metadata_and_cpu_from_the_stage_log(tmp_path):
    b = _bench()
    (tmp_path / "logs").mkdir()
    (tmp_path / "logs/linear_I.log").write_text("... INFO [linear] done in 3.50 s (process CPU 2.75 s)\n")
    (tmp_path / "logs/fig.log").write_text("no stage log line\n")
    _record(tmp_path, "results/I/linear.json", "linear", 1, 100.0, 104.0, "logs/linear_I.log")
    _record(tmp_path, "results/I/rootlocus.npz", "linear", 1, 100.0, 104.0, "logs/linear_I.log")  # same job
    _record(tmp_path, "results/fig.png", "fig", 2, 104.0, 105.5, "logs/fig.log")
    jobs = sorted(b.jobs(tmp_path), key=lambda j: j["rule"])
    assert jobs == [{"rule": "fig", "wall_s": 1.5, "cpu_s": None}, {"rule": "linear", "wall_s": 4.0, "cpu_s": 2.75}]


def test_the_table_gives_ratios_tree_over_revision():
    b = _bench()
    base = {"wall_s": 100.0, "rules": {"linear": {"jobs": 4, "wall_s": 40.0, "cpu_s": 30.0, "cpu_known": True},
                                      "fig": {"jobs": 1, "wall_s": 2.0, "cpu_s": 0.0, "cpu_known": False}}}
    new = {"wall_s": 50.0, "rules": {"linear": {"jobs": 4, "wall_s": 10.0, "cpu_s": 15.0, "cpu_known": True},
                                     "fig": {"jobs": 1, "wall_s": 2.0, "cpu_s": 0.0, "cpu_known": False}}}
    t = b.table(base, new)
    assert "| linear | 4 | 40.0 | 10.0 | 0.25 | 30.0 | 15.0 | 0.50 |" in t
    assert "| fig | 1 | 2.0 | 2.0 | 1.00 | - | - | - |" in t
    assert t[-1] == "| invocation (wall) | | 100.0 | 50.0 | 0.50 | | | |"


def test_a_job_of_no_measurable_length_shows_zero_and_no_ratio():
    b = _bench()
    side = {"wall_s": 1.0, "rules": {"sources": {"jobs": 1, "wall_s": -1e-6, "cpu_s": 0.0, "cpu_known": False}}}
    assert "| sources | 1 | 0.0 | 0.0 | - | - | - | - |" in b.table(side, side)


def test_the_outcome_comparison_uses_this_repositorys_railhunt(monkeypatch):
    # run with an interpreter whose installed railhunt is another clone's, the last step compared with that one
    import sys

    monkeypatch.setattr(sys, "path", list(sys.path))
    bench = _bench()
    assert sys.path[0] == str(bench.REPO / "src") == str(paths.REPO / "src")
