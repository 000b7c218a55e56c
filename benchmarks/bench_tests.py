"""The test session of a git revision and of the working tree, alternating: wall time, CPU and the ratio.

    .venv/bin/python benchmarks/bench_tests.py REV [--rounds 2] [--keep DIR] [-- PYTEST_ARGS ...]

Each side is exported once into a fresh directory (as in benchmarks/bench_pipeline.py: ``git archive REV``, the
working tree's files as they are) and runs ``python -m pytest -q`` there, with its own ``src`` on
``PYTHONPATH``, one BLAS thread (as ``make test``) and, for every run, an empty model cache and no
``__pycache__`` (numba's caches of the library's kernels live there), as on a fresh clone. The sides alternate,
the revision first, for ``--rounds`` rounds, so that a machine whose speed drifts weighs on both alike. The
copies are not git checkouts, so the one test that greps the tracked files skips on both sides.

Per run: pytest's wall time, the CPU (user + system) of the session and its children (SLURM jobs, children of
slurmd, are not in it), and from the timeline plugin (benchmarks/timeline_plugin.py): when the background smoke
run ended, when the tests that read no background run ended, and the tail after that of the tests that read one
(they go last).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_pipeline import bench_root, check_revision, export_revision, export_tree  # noqa: E402


def timeline(path: Path) -> dict:
    """Summary of a timeline file: the session's wall time, the background smoke run's end, the end of the tests
    that read no background run, the tail of those that do, and the five longest tests."""
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    tests = [r for r in rows if "id" in r]
    last = next((r for r in reversed(rows) if "session_wall" in r), {})
    fore = [r["start"] + r["wall"] for r in tests if not r["background"]]
    back = [r for r in tests if r["background"]]
    return {"session_s": last.get("session_wall"), "smoke_end_s": last.get("smoke_end"),
            "others_end_s": max(fore, default=None),
            "tail_s": sum(r["wall"] for r in back),
            "longest": [(r["id"], r["wall"]) for r in sorted(tests, key=lambda r: -r["wall"])[:5]]}


def run_once(side: Path, root: Path, tag: str, pytest_args: list[str]) -> dict:
    """One test session in ``side``: wall time, CPU of the session and its children, exit status, timeline."""
    for d in list(side.rglob("__pycache__")):
        shutil.rmtree(d, ignore_errors=True)
    cache, line = root / f"{tag}-cache", root / f"{tag}.timeline.jsonl"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(side / "src"), str(Path(__file__).resolve().parent)]),
           "RAILHUNT_CACHE": str(cache), "RAILHUNT_TIMELINE": str(line),
           "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "timeline_plugin", *pytest_args]
    print(f"[{tag}] {' '.join(cmd)}  (in {side})", flush=True)
    before = os.times()
    t0 = time.perf_counter()
    with open(root / f"{tag}.log", "w") as log:
        r = subprocess.run(cmd, cwd=side, env=env, stdout=log, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t0
    after = os.times()
    shutil.rmtree(cache, ignore_errors=True)
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return {"wall_s": wall, "cpu_s": cpu, "status": r.returncode, **timeline(line)}


def table(runs: dict[str, list[dict]]) -> list[str]:
    """One row per run and the medians per side, with the ratio tree / revision of the medians."""
    def f(v):
        return "-" if v is None else f"{v:.1f}"

    L = ["| side | round | pytest exit | wall (s) | CPU (s) | smoke run ends (s) | other tests end (s) | tail (s) |",
         "|---|---|---|---|---|---|---|---|"]
    for side, rs in runs.items():
        for k, r in enumerate(rs, 1):
            L.append(f"| {side} | {k} | {r['status']} | {f(r['wall_s'])} | {f(r['cpu_s'])} | {f(r['smoke_end_s'])} "
                     f"| {f(r['others_end_s'])} | {f(r['tail_s'])} |")
    med = {s: (statistics.median(r["wall_s"] for r in rs), statistics.median(r["cpu_s"] for r in rs))
           for s, rs in runs.items()}
    (wa, ca), (wb, cb) = med["revision"], med["tree"]
    L.append(f"| median ratio tree / revision | | | {wb / wa:.2f} | {cb / ca:.2f} | | | |")
    return L


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    pytest_args = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n\n")[0])
    ap.add_argument("rev", help="the git revision to compare with (e.g. HEAD, a commit)")
    ap.add_argument("--rounds", type=int, default=2, help="runs of each side, alternating (default 2)")
    ap.add_argument("--keep", type=Path, help="run in this (new) directory and keep it")
    args = ap.parse_args(argv)
    if args.rounds < 1:
        raise SystemExit(f"bench_tests: --rounds = {args.rounds}: must be at least 1")
    check_revision(args.rev)
    with bench_root(args.keep, "bench_tests.") as root:
        sides = {"revision": root / "revision", "tree": root / "tree"}
        for d in sides.values():
            d.mkdir()
        export_revision(args.rev, sides["revision"])
        export_tree(sides["tree"])
        runs: dict[str, list[dict]] = {"revision": [], "tree": []}
        for k in range(1, args.rounds + 1):
            for name, d in sides.items():
                runs[name].append(run_once(d, root, f"{name}{k}", pytest_args))
        print(f"\n{args.rev} against the working tree, {args.rounds} round{'s' if args.rounds > 1 else ''}:\n")
        print("\n".join(table(runs)))
        for name, rs in runs.items():
            print(f"\nlongest tests ({name}, last round): "
                  + "; ".join(f"{i} {w:.1f} s" for i, w in rs[-1]["longest"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
