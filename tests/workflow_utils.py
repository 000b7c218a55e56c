"""Run Snakemake on the repository's workflow in a scratch working directory."""

from __future__ import annotations

import re
import subprocess
import sys

from railhunt import paths

SNAKEFILE = paths.REPO / "Snakefile"
SMOKE = paths.CONFIG_DIR / "smoke.yaml"
LINEAR_TARGETS = [f"results/smoke/{c}/{k}/linear.json" for c in ("I", "II") for k in ("linear", "heuristic")]


def command(workdir, *args, configfiles=(SMOKE,)) -> list[str]:
    """The command line ``snakemake -s <repo>/Snakefile -d <workdir> --cores 2 ... --configfile ...``."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(SNAKEFILE), "-d", str(workdir), "--cores", "2"]
    cmd += list(args)
    if configfiles:  # last: --configfile takes every following word
        cmd += ["--configfile", *map(str, configfiles)]
    return cmd


def snakemake(workdir, *args, configfiles=(SMOKE,), check=True, timeout=1800, env=None):
    """``snakemake -s <repo>/Snakefile -d <workdir> ...``; returns the CompletedProcess (stdout+stderr).

    ``env`` updates the environment of the run.
    """
    import os

    cmd = command(workdir, *args, configfiles=configfiles)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout,
                       env={**os.environ, **env} if env else None)
    r.output = r.stdout + r.stderr
    if check and r.returncode != 0:
        raise AssertionError(f"snakemake failed ({r.returncode}):\n{r.output[-4000:]}")
    return r


class Background:
    """A Snakemake run started now in its own process (output to ``<workdir>.log``), waited for later.

    ``context``: a context manager the run needs (a test cluster), entered before the start and left when the
    run has ended (:meth:`wait`, :meth:`stop`).
    """

    def __init__(self, workdir, *args, configfiles=(SMOKE,), context=None):
        import contextlib
        from pathlib import Path

        self.workdir = Path(workdir)
        self.log = self.workdir.with_name(self.workdir.name + ".log")
        self._context = contextlib.ExitStack()
        if context is not None:
            self._context.enter_context(context)
        try:
            with open(self.log, "w") as fh:
                self.proc = subprocess.Popen(command(workdir, *args, configfiles=configfiles), stdout=fh,
                                             stderr=subprocess.STDOUT, start_new_session=True)
        except BaseException:
            self._context.close()
            raise

    def wait(self, timeout=1800):
        """The working directory once the run has finished; AssertionError with the log's tail if it failed."""
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.stop()
            raise AssertionError(f"snakemake in {self.workdir} still running after {timeout} s") from None
        self._context.close()
        if rc != 0:
            raise AssertionError(f"snakemake failed ({rc}):\n{self.log.read_text()[-4000:]}")
        return self.workdir

    def output(self) -> str:
        """What the run has printed so far (stdout and stderr)."""
        return self.log.read_text()

    def stop(self):
        """End the run (and the jobs it started) if it is still going, then leave its context."""
        import os
        import signal

        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGTERM)
            self.proc.wait(timeout=60)
        self._context.close()


def scheduled_jobs(output: str) -> list[tuple[str, dict]]:
    """(rule, wildcards) of every job a dry run lists."""
    return [(rule, wc) for rule, wc, _ in job_priorities(output)]


def _job_blocks(output: str):
    """(rule, text) of every job a dry run lists: the lines from its ``rule`` header to the next job."""
    for block in re.split(r"\n(?=\[|(?:local)?rule \w+:)", output):
        m = re.match(r"(?:local)?rule (\w+):", block.strip())
        if m:
            yield m.group(1), block


def job_priorities(output: str) -> list[tuple[str, dict, int]]:
    """(rule, wildcards, priority) of every job a dry run lists (priority 0 where it prints none)."""
    out = []
    for rule, block in _job_blocks(output):
        w = re.search(r"wildcards: (.*)", block)
        wc = dict(kv.split("=", 1) for kv in w.group(1).split(", ")) if w else {}
        pr = re.search(r"^\s*priority: (-?\d+)", block, re.M)
        out.append((rule, wc, int(pr.group(1)) if pr else 0))
    return out


def job_inputs(output: str, rule: str) -> list[list[str]]:
    """The ``input:`` list of every job of ``rule`` a dry run lists (one list per job)."""
    inputs = []
    for name, block in _job_blocks(output):
        if name == rule:
            m = re.search(r"^\s*input: (.*)$", block, re.M)
            inputs.append(m.group(1).split(", ") if m else [])
    return inputs


def result_numbers(workdir) -> dict:
    """Every JSON and CSV result under ``workdir/results``, parsed, keyed by relative path."""
    import csv
    import json
    from pathlib import Path

    out = {}
    root = Path(workdir) / "results"
    for f in sorted(root.rglob("*")):
        if f.suffix == ".json":
            out[str(f.relative_to(root))] = json.loads(f.read_text())
        elif f.suffix == ".csv":
            with open(f, newline="") as fh:
                out[str(f.relative_to(root))] = list(csv.reader(fh))
    return out
