"""Interrupted and repeated runs: kill -9 mid-stage leaves no half-written output; reruns are identical."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from .workflow_utils import LINEAR_TARGETS, SMOKE, SNAKEFILE, result_numbers, snakemake

pytestmark = pytest.mark.workflow


def _complete(path):
    """True if a result file parses completely (JSON, NPZ); False if it is truncated."""
    try:
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as d:
                [d[k] for k in d.files]
        elif path.suffix == ".py":
            compile(path.read_text(), str(path), "exec")
        return True
    except Exception:
        return False


#: what the interrupted run asks for: every linear stage, and the orbits and ramp of one case (model, linear,
#: shooting, direct integration: each kind of stage and of result file), not the whole smoke DAG, which the
#: fixture has run already
TARGETS = LINEAR_TARGETS + ["results/smoke/II/linear/orbits.json", "results/smoke/II/linear/ramp.json"]


def test_kill_9_mid_stage_then_rerun_completes_identically(tmp_path, smoke_dir):
    """kill -9 of a smoke run mid-stage; the same command completes it with the same numbers.

    The comparison with the uninterrupted run of the fixture is also the determinism test of the pipeline.
    """
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-d", str(tmp_path), "--cores", "2",
           *TARGETS, "--configfile", str(SMOKE)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    # wait until the model stage is done and later stages are under way, then kill the process group
    deadline = time.time() + 240
    logs = tmp_path / "logs" / "smoke"
    while time.time() < deadline and not (logs.exists() and any(logs.glob("linear_*.log"))):
        time.sleep(0.2)
    time.sleep(4.0)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    results = tmp_path / "results"
    finished = [f for f in results.rglob("*") if f.is_file() and not f.name.startswith(".")] if results.exists() else []
    assert all(_complete(f) for f in finished), [f for f in finished if not _complete(f)]
    assert not all((tmp_path / t).exists() for t in TARGETS)  # it really was interrupted
    # the same command completes the work (the workflow profile sets rerun-incomplete and nolock)
    snakemake(tmp_path, *TARGETS)
    assert all((tmp_path / t).exists() for t in TARGETS)
    # and gives the same numbers as the uninterrupted run of the whole DAG: results are deterministic
    got = result_numbers(tmp_path)
    ref = result_numbers(smoke_dir)
    assert {t.removeprefix("results/") for t in TARGETS} <= set(got) <= set(ref)
    for k in got:
        assert got[k] == ref[k], f"{k} differs between two runs"


#: a session whose one test waits while a background run is registered for SIGTERM; its conftest takes the hook
#: under test
CONFTEST = "from tests.conftest import pytest_configure  # noqa: F401\n"
SESSION = """
import pathlib, time
from tests.conftest import ON_SIGTERM

class Run:
    def stop(self):
        pathlib.Path("stopped").write_text("yes")

def test_waits():
    ON_SIGTERM.append(Run().stop)
    pathlib.Path("started").write_text("yes")
    time.sleep(60)
"""


@pytest.mark.slow
def test_a_terminated_session_stops_its_background_runs_and_ends(tmp_path):
    # the background runs are the smoke run, the study and the test cluster, whose daemons would outlive a
    # session that SIGTERM ends by default
    (tmp_path / "conftest.py").write_text(CONFTEST)
    (tmp_path / "test_held.py").write_text(SESSION)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_held.py"],
                            cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    t0 = time.monotonic()
    while not (tmp_path / "started").exists():
        assert proc.poll() is None and time.monotonic() - t0 < 60, proc.communicate()[0]
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    out = proc.communicate(timeout=30)[0]
    assert proc.returncode == 128 + signal.SIGTERM, out  # ended at once, as by the default action
    assert (tmp_path / "stopped").read_text() == "yes", out
