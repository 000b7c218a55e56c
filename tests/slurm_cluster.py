"""A one-node SLURM cluster on this machine (Debian's slurm-wlm and munge), for the scheduler test.

The controller and the node daemon run as root with their state, spool, pid and log files in a scratch
directory and no accounting. The configuration must be ``/etc/slurm/slurm.conf``: Snakemake's job-step
executor strips every ``SLURM_*`` variable but the job's identity from the environment of its ``srun``, so a
``SLURM_CONF`` elsewhere reaches ``sbatch`` but not the job step. The file is written only where there is none
(a machine that has a cluster of its own is left alone) and removed again on exit.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import time
from pathlib import Path

CONF = Path("/etc/slurm/slurm.conf")
MUNGE_SOCKET = Path("/run/munge/munge.socket.2")
MUNGE_PID = Path("/run/munge/munged.pid")
MARK = "# railhunt one-node test cluster"
DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol")


def unavailable() -> str | None:
    """Why this machine cannot start the test cluster (``None``: it can)."""
    missing = [d for d in DAEMONS if shutil.which(d) is None and not Path("/usr/sbin", d).exists()]
    if missing:
        return f"not installed: {', '.join(missing)} (apt-get install slurm-wlm munge)"
    if os.geteuid() != 0:
        return "the daemons of the test cluster run as root"
    if CONF.exists() and MARK not in CONF.read_text():
        return f"{CONF} exists: this machine has a SLURM configuration of its own"
    return None


def config(scratch: Path) -> str:
    """slurm.conf of the one-node cluster: the node line as ``slurmd -C`` reports this machine."""
    node = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout.splitlines()[0]
    host = socket.gethostname()
    return "\n".join([
        MARK,
        "ClusterName=railhunt",
        f"SlurmctldHost={host}",
        "SlurmUser=root",
        "SlurmdUser=root",
        "AuthType=auth/munge",
        f"StateSaveLocation={scratch}/state",
        f"SlurmdSpoolDir={scratch}/spool",
        f"SlurmctldPidFile={scratch}/slurmctld.pid",
        f"SlurmdPidFile={scratch}/slurmd.pid",
        f"SlurmctldLogFile={scratch}/slurmctld.log",
        f"SlurmdLogFile={scratch}/slurmd.log",
        "ProctrackType=proctrack/linuxproc",   # no cgroups in a container
        "TaskPlugin=task/none",
        "SelectType=select/cons_tres",
        "SelectTypeParameters=CR_Core",
        "JobAcctGatherType=jobacct_gather/none",
        "AccountingStorageType=accounting_storage/none",   # hence squeue, not sacct, for the job status
        "MpiDefault=none",
        "ReturnToService=2",
        f"{node} State=UNKNOWN",
        "PartitionName=compute Nodes=ALL Default=YES MaxTime=INFINITE State=UP",
        "",
    ])


def _run(*cmd: str) -> None:
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")


def munge_alive(path: Path = MUNGE_SOCKET) -> bool:
    """Whether a daemon (munged) answers on the socket ``path``: a socket file can outlive its daemon (one killed
    with its session, or one that a package's install script started and that has since gone)."""
    with socket.socket(socket.AF_UNIX) as s:
        try:
            s.connect(str(path))
        except OSError:
            return False
    return True


def _pids_named(names) -> list[int]:
    """The running processes whose command name (``/proc/<pid>/comm``) is one of ``names``."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            with contextlib.suppress(OSError):
                if (d / "comm").read_text().strip() in names:
                    pids.append(int(d.name))
    return _alive(pids)


def stop_leftover(conf: Path = CONF, names=("slurmctld", "slurmd"), timeout_s: float = 20.0) -> list[int]:
    """Stop the daemons a test session that ended without its clean-up (killed, say) left running; the pids
    stopped.

    Such a session leaves its ``conf`` behind: where that file is the test cluster's, every daemon of
    ``names`` on this machine was started against it (they read ``/etc/slurm/slurm.conf``), and a new
    slurmctld would not start beside the old one. Each gets SIGTERM (a clean shutdown), then SIGKILL after
    ``timeout_s``. Two test sessions on one machine at once share that file and cannot both have a cluster.
    """
    if not conf.exists() or MARK not in conf.read_text():
        return []
    pids = _pids_named(names)
    for pid in pids:
        _stop(pid, timeout_s, signal=15)
    return pids


def _alive(pids) -> list[int]:
    out = []
    for pid in pids:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            continue
        # a zombie (a child of this process not yet reaped) has ended
        with contextlib.suppress(OSError):
            if Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z":
                out.append(pid)
    return out


def _last_error(log: Path) -> str:
    lines = [ln for ln in log.read_text(errors="replace").splitlines() if "error" in ln] if log.exists() else []
    return f"{log.name}: {lines[-1] if lines else 'no error logged'}"


def _wait_idle(scratch: Path, timeout_s: float = 60.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        r = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True)
        if r.returncode == 0 and r.stdout.strip() == "idle":
            return
        time.sleep(0.5)
    said = (r.stdout or r.stderr).strip().splitlines()
    raise RuntimeError(f"the test cluster's node is not idle after {timeout_s:.0f} s (sinfo: "
                       f"{said[-1] if said else ''!r}; "
                       f"{_last_error(scratch / 'slurmctld.log')}; {_last_error(scratch / 'slurmd.log')})")


@contextlib.contextmanager
def one_node_cluster(scratch: Path):
    """Start munged (unless it runs), slurmctld and slurmd; yield the scratch directory; stop what was started."""
    why = unavailable()
    if why:
        raise RuntimeError(why)
    for d in ("state", "spool"):
        (scratch / d).mkdir(parents=True, exist_ok=True)
    started_munge = False
    stop_leftover()
    CONF.parent.mkdir(parents=True, exist_ok=True)
    CONF.write_text(config(scratch))
    try:
        if not munge_alive():
            MUNGE_SOCKET.parent.mkdir(parents=True, exist_ok=True)
            shutil.chown(MUNGE_SOCKET.parent, "munge", "munge")
            # --force: past a stale socket and lock file left by a daemon that is gone
            _run("runuser", "-u", "munge", "--", "munged", "--force")
            started_munge = True
        _run("slurmctld")
        _run("slurmd")
        _wait_idle(scratch)
        yield scratch
    finally:
        subprocess.run(["scontrol", "shutdown"], capture_output=True)
        for pidfile in ("slurmd.pid", "slurmctld.pid"):
            _wait_gone(scratch / pidfile)
        if started_munge:
            _wait_gone(MUNGE_PID, signal=15)
        CONF.unlink(missing_ok=True)


def _wait_gone(pidfile: Path, timeout_s: float = 20.0, signal: int | None = None) -> None:
    """Wait for the daemon of ``pidfile`` to exit (``scontrol shutdown`` returns before it has), after sending it
    ``signal`` if given; kill it after ``timeout_s``."""
    if not pidfile.exists():
        return
    try:
        pid = int(pidfile.read_text().strip())
    except ValueError:
        return
    _stop(pid, timeout_s, signal)


def _stop(pid: int, timeout_s: float, signal: int | None = None) -> None:
    """Wait for process ``pid`` to end, after sending it ``signal`` if given; SIGKILL after ``timeout_s``."""
    if signal is not None:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal)
    t0 = time.monotonic()
    while _alive([pid]) and time.monotonic() - t0 < timeout_s:
        time.sleep(0.2)
    if _alive([pid]):
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, 9)


#: what a cluster without accounting needs (profiles/slurm/profile.yaml): job status from squeue (sacct sees
#: no job end there and the run would wait forever) and no account; then short status intervals for the test
SLURM_NO_ACCOUNTING = ["--slurm-status-command", "squeue", "--slurm-no-account"]
SLURM_FAST_STATUS = ["--slurm-init-seconds-before-status-checks", "1", "--seconds-between-status-checks", "2"]


class StudyRun:
    """The smoke study (target ``study``) started now in ``workdir``: through the SLURM profile on the one-node
    cluster (its files in ``scratch``) where this machine can start one, else locally, unless
    ``RAILHUNT_REQUIRE_SLURM`` is set (then :meth:`wait` fails).

    Through SLURM it mostly waits: each of its three rounds of jobs (model, grid points, gather) takes about
    12 s for 2-6 s of work, because the executor plugin lengthens its status interval by 10 s after every
    check that finds no job finished. So the test session starts it with the smoke run and reads it last.
    """

    def __init__(self, workdir: Path, scratch: Path):
        from .workflow_utils import Background

        self.why = unavailable()
        self.run = None
        self.error = None  # why the cluster or the run did not start: the study's test fails, not the session
        try:
            if self.why is None:
                from railhunt import paths

                self.run = Background(workdir, "--profile", str(paths.REPO / "profiles" / "slurm"), "study",
                                      *SLURM_NO_ACCOUNTING, *SLURM_FAST_STATUS, context=one_node_cluster(scratch))
            elif os.environ.get("RAILHUNT_REQUIRE_SLURM"):
                self.error = f"RAILHUNT_REQUIRE_SLURM is set but the test cluster cannot start: {self.why}"
            else:
                self.run = Background(workdir, "study")
        except Exception as e:
            self.error = f"the smoke study did not start: {e}"

    def wait(self) -> tuple[Path, int | None]:
        """The working directory and the number of SLURM jobs (None: run locally), once the study has ended."""
        if self.error is not None:
            raise AssertionError(self.error)
        workdir = self.run.wait()
        if self.why is not None:
            return workdir, None
        import re

        return workdir, len(re.findall(r"has been submitted with SLURM jobid", self.run.output()))

    def stop(self) -> None:
        if self.run is not None:
            self.run.stop()
