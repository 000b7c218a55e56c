"""Parameter study: grid points as separate jobs, gathered; run through the SLURM profile on a one-node cluster
where one can be started (tests/slurm_cluster.py), and the profile's resources checked by a dry run."""

from __future__ import annotations

import copy
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

import pytest

from railhunt import config, paths, study, tables
from railhunt.params import ConfigError

from .slurm_cluster import MARK, munge_alive, stop_leftover
from .workflow_utils import scheduled_jobs, snakemake


@pytest.fixture(scope="module")
def smoke_cfg():
    return config.load(overlays=[paths.CONFIG_DIR / "smoke.yaml"])


def test_point_parameters_vary_exactly_the_two_keys(smoke_cfg):
    base = study.point_parameters(smoke_cfg, 0, 0)
    pt = study.point_parameters(smoke_cfg, 1, 1)
    assert (base["conicity"], base["C_sx"]) == (0.025, 100e3)
    assert (pt["conicity"], pt["C_sx"]) == (0.03, 200e3)
    changed = {k for k in base if base[k] != pt[k]}
    assert changed == {"conicity", "C_sx", "delta_0"}  # delta_0 = arctan(conicity) follows


def test_point_values_get_the_config_range_checks(smoke_cfg):
    bad = copy.deepcopy(smoke_cfg)
    bad["study"]["x"]["values"] = [0.025, 1.5]
    with pytest.raises(ConfigError, match=r"parameters.conicity.value = 1.5: must be < 1"):
        study.point_parameters(bad, 1, 0)


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda s: s["x"].__setitem__("key", "m_cx"), "study.x.key = 'm_cx': not a parameter of the config"),
        (lambda s: s["y"].__setitem__("key", "conicity"), "study.y.key = 'conicity': must differ from study.x.key"),
        (lambda s: s.__setitem__("case", "III"), "study.case = 'III': not defined"),
        (lambda s: s["x"].__setitem__("key", "delta_0"), "a derived value cannot be varied"),
    ],
)
def test_bad_study_configs(smoke_cfg, mutate, message):
    bad = copy.deepcopy(smoke_cfg)
    mutate(bad["study"])
    with pytest.raises(ConfigError, match=message):
        config.validate(bad)


@pytest.mark.workflow
@pytest.mark.slow
def test_a_socket_file_whose_daemon_is_gone_is_not_a_live_munged(tmp_path):
    # the test cluster starts munged unless one answers: a socket file left by a daemon that is gone (killed with
    # its session, or started by the package's install script and since ended) once made every SLURM call fail
    path = tmp_path / "munge.socket.2"
    with socket.socket(socket.AF_UNIX) as server:
        server.bind(str(path))
        server.listen()
        assert munge_alive(path)
    assert path.exists() and not munge_alive(path)
    assert not munge_alive(tmp_path / "absent")


@pytest.mark.parametrize("ignores_sigterm", [False, True])
def test_daemons_left_by_a_killed_session_are_stopped(tmp_path, ignores_sigterm):
    # a session killed before its clean-up leaves the cluster's conf and daemons; the next one stops them (a
    # copy of sleep stands in for slurmd: its command name is its file name) and leaves any other machine's alone
    name = "rh-leftover-d"
    daemon = tmp_path / name
    shutil.copy(shutil.which("sleep"), daemon)

    def start():
        ignore = (lambda: signal.signal(signal.SIGTERM, signal.SIG_IGN)) if ignores_sigterm else None
        proc = subprocess.Popen([str(daemon), "60"], preexec_fn=ignore)
        comm = Path(f"/proc/{proc.pid}/comm")
        while comm.read_text().strip() != name:  # until the fork has become the daemon (exec)
            time.sleep(0.01)
        return proc

    conf = tmp_path / "slurm.conf"
    conf.write_text("ClusterName=elsewhere\n")
    proc = start()
    try:
        assert stop_leftover(conf, names=(name,)) == []
        assert proc.poll() is None
    finally:
        proc.kill()
        proc.wait()
    conf.write_text(f"{MARK}\nClusterName=railhunt\n")
    proc = start()
    try:
        assert stop_leftover(conf, names=(name,), timeout_s=0.5) == [proc.pid]
        assert proc.wait(timeout=5) == (-signal.SIGKILL if ignores_sigterm else -signal.SIGTERM)
    finally:
        proc.kill()
        proc.wait()


def test_smoke_study_runs_a_2x2_grid(smoke_study):
    # its own workdir, not the smoke run's: the study needs only the model, so it runs beside the smoke run in
    # the background from the session's start (tests/conftest.py)
    workdir, n_slurm = smoke_study
    assert n_slurm in (None, 6)  # through SLURM: the model, four grid points and the gather, each a SLURM job
    table = workdir / "results/smoke/study/I_linear/study.csv"
    rows = tables.read_csv(table).rows
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows)
    by = {(float(r["conicity"]), float(r["C_sx"])): r for r in rows}
    assert float(by[(0.025, 200e3)]["v_cr_kmh"]) == pytest.approx(377.0, abs=0.5)  # the calibrated point
    for r in rows:
        assert 100 < float(r["v_nl_kmh"]) <= float(r["v_cr_kmh"]) + 1e-6  # subcritical: v_nl below v_cr
    assert (workdir / "results/smoke/figures/study_I_linear.png").stat().st_size > 1000


@pytest.mark.workflow
def test_slurm_profile_dry_run(tmp_path):
    r = snakemake(tmp_path, "-n", "--profile", str(paths.REPO / "profiles" / "slurm"), "study")
    jobs = scheduled_jobs(r.output)
    assert sum(rule == "study_point" for rule, _ in jobs) == 4
    assert "slurm_partition=compute" in r.output and "runtime=30" in r.output
