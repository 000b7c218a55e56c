"""The pipeline for a git revision and for the working tree, one after the other: per-rule time and ratios.

    .venv/bin/python benchmarks/bench_pipeline.py REV [--smoke] [--target T ...] [--cores 2] [--keep DIR]

Each side runs in a fresh directory holding that side's files (``git archive REV`` for the revision; the
working tree's tracked and untracked-but-not-ignored files as they are, uncommitted edits included), with
an empty model cache (``RAILHUNT_CACHE``), as on a fresh machine, and ``PYTHONPATH`` pointing to its own
``src``. Both use this interpreter's packages (a revision with other pins in constraints.txt is run with
these). The revision runs first, then the tree, in one invocation, so that both see the same machine.

Per job: wall time from Snakemake's metadata (start and end of the job), CPU time from the stage log's
last line (``process CPU``: the job's interpreter from start to the written result); per rule the sums,
and the ratio tree / revision. A ratio below 1 is a speed-up. Rules whose logs carry no CPU time (the
revision predates it, or the rule runs no railhunt stage) show ``-``. Last, every outcome of a stage (v_nl, labels,
branch counts...) that differs between the two sides' results (``python -m railhunt.rundiff --outcomes``).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from collections import defaultdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# this repository's railhunt (its rundiff compares the two sides), not the one the interpreter has installed
sys.path.insert(0, str(REPO / "src"))
CPU_LINE = re.compile(r"done in [0-9.]+ s \(process CPU ([0-9.]+) s\)")


def check_revision(rev: str) -> None:
    """Stop unless ``rev`` names a commit of this repository."""
    subprocess.run(["git", "-C", str(REPO), "rev-parse", "--verify", f"{rev}^{{commit}}"], check=True,
                   capture_output=True)


@contextlib.contextmanager
def bench_root(keep: Path | None, prefix: str):
    """The directory a benchmark works in: ``keep`` (created, kept) or a temporary one, removed afterwards."""
    root = keep or Path(tempfile.mkdtemp(prefix=prefix))
    root.mkdir(parents=True, exist_ok=True)
    try:
        yield root
    finally:
        if not keep:
            shutil.rmtree(root, ignore_errors=True)


def export_revision(rev: str, dest: Path) -> None:
    """The files of ``rev`` into ``dest`` (git archive)."""
    with tempfile.TemporaryFile() as fh:
        subprocess.run(["git", "-C", str(REPO), "archive", "--format=tar", rev], stdout=fh, check=True)
        fh.seek(0)
        with tarfile.open(fileobj=fh) as tar:
            tar.extractall(dest, filter="data")


def export_tree(dest: Path) -> None:
    """The working tree's tracked and untracked, not ignored files, as they are on disk, into ``dest``."""
    out = subprocess.run(["git", "-C", str(REPO), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         capture_output=True, check=True).stdout.decode()
    for name in filter(None, out.split("\0")):
        src = REPO / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def jobs(workdir: Path) -> list[dict]:
    """One entry per job of a finished run: rule, wall (s), CPU (s, or None), from Snakemake's metadata."""
    seen, out = set(), []
    for f in sorted((workdir / ".snakemake" / "metadata").glob("*")):
        rec = json.loads(f.read_text())
        key = (rec["rule"], rec.get("job_hash"))  # every output file of a job has a record with the job's hash
        if key in seen or rec.get("starttime") is None or rec.get("endtime") is None:
            continue
        seen.add(key)
        cpu = None
        for log in rec.get("log") or ():
            p = workdir / log
            if p.is_file():
                m = CPU_LINE.findall(p.read_text(errors="replace"))
                if m:
                    cpu = float(m[-1])
        out.append({"rule": rec["rule"], "wall_s": rec["endtime"] - rec["starttime"], "cpu_s": cpu})
    return out


def run_side(name: str, export, args, root: Path) -> dict:
    """Run the pipeline in ``root/name``; its per-rule sums and the invocation's wall time."""
    work = root / name
    work.mkdir(parents=True)
    export(work)
    env = {**os.environ, "PYTHONPATH": str(work / "src"), "RAILHUNT_CACHE": str(root / f"{name}-cache"),
           "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    cmd = [str(Path(sys.executable).parent / "snakemake"), "--cores", str(args.cores), *args.target]
    if args.smoke:
        cmd += ["--configfile", "config/config.yaml", "config/smoke.yaml"]
    print(f"[{name}] {' '.join(cmd)}  (in {work})", flush=True)
    t0 = time.perf_counter()
    with open(root / f"{name}.log", "w") as log:
        r = subprocess.run(cmd, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(f"bench_pipeline: the {name} run failed (rc {r.returncode}); see {root / f'{name}.log'}")
    rules: dict = defaultdict(lambda: {"jobs": 0, "wall_s": 0.0, "cpu_s": 0.0, "cpu_known": True})
    for j in jobs(work):
        r_ = rules[j["rule"]]
        r_["jobs"] += 1
        r_["wall_s"] += j["wall_s"]
        if j["cpu_s"] is None:
            r_["cpu_known"] = False
        else:
            r_["cpu_s"] += j["cpu_s"]
    return {"wall_s": wall, "rules": dict(rules)}


def table(base: dict, new: dict) -> list[str]:
    """Per rule: jobs, summed job wall and CPU of both sides, and the ratios tree / revision."""
    def fmt(v):
        return "-" if v is None else f"{max(v, 0.0):.1f}"  # a job of no measurable length can show -0.0

    def ratio(a, b):
        return "-" if a is None or b is None or a < 0.05 or b < 0.05 else f"{b / a:.2f}"

    def cpu(r):
        return r["cpu_s"] if r and r["cpu_known"] else None

    L = ["| rule | jobs | wall rev (s) | wall tree (s) | wall ratio | CPU rev (s) | CPU tree (s) | CPU ratio |",
         "|---|---|---|---|---|---|---|---|"]
    names = sorted(set(base["rules"]) | set(new["rules"]),
                   key=lambda n: -(new["rules"].get(n) or base["rules"][n])["wall_s"])
    for n in names:
        a, b = base["rules"].get(n), new["rules"].get(n)
        L.append(f"| {n} | {(b or a)['jobs']} | {fmt(a and a['wall_s'])} | {fmt(b and b['wall_s'])} | "
                 f"{ratio(a and a['wall_s'], b and b['wall_s'])} | {fmt(cpu(a))} | {fmt(cpu(b))} | "
                 f"{ratio(cpu(a), cpu(b))} |")
    sa = sum(r["wall_s"] for r in base["rules"].values())
    sb = sum(r["wall_s"] for r in new["rules"].values())
    L.append(f"| all jobs | | {sa:.1f} | {sb:.1f} | {ratio(sa, sb)} | | | |")
    L.append(f"| invocation (wall) | | {base['wall_s']:.1f} | {new['wall_s']:.1f} | "
             f"{ratio(base['wall_s'], new['wall_s'])} | | | |")
    return L


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("rev", help="the git revision to compare with (e.g. HEAD, origin/main, a commit)")
    ap.add_argument("--smoke", action="store_true", help="the smoke overlay (config/smoke.yaml) on both sides")
    ap.add_argument("--target", nargs="*", default=["all"], help="Snakemake targets (default: all)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--keep", type=Path, help="run in this (new) directory and keep it")
    args = ap.parse_args(argv)
    check_revision(args.rev)
    with bench_root(args.keep, "bench_pipeline.") as root:
        base = run_side("revision", lambda d: export_revision(args.rev, d), args, root)
        new = run_side("tree", export_tree, args, root)
        print(f"\n{args.rev} against the working tree, {' '.join(args.target)}"
              f"{' (smoke)' if args.smoke else ''}, {args.cores} cores:\n")
        print("\n".join(table(base, new)))
        # what a change that is not exact moved: the stages' outcomes (every number is in railhunt.rundiff)
        from railhunt import rundiff

        print("\nWhat the stages found, revision (A) against tree (B):\n", flush=True)
        rundiff.compare_outcomes(root / "revision" / "results", root / "tree" / "results")
    return 0


if __name__ == "__main__":
    sys.exit(main())
