"""benchmarks/bench_tests.py and its timeline plugin: the summary of a session's timeline, the ratio table."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import pytest

from railhunt import paths


def _bench():
    spec = importlib.util.spec_from_file_location("bench_tests", paths.REPO / "benchmarks" / "bench_tests.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_timeline_summary_splits_the_tests_that_wait_for_a_background_run(tmp_path):
    rows = [{"id": "a", "start": 0.0, "wall": 10.0, "cpu": 9.0, "cpu_children": 0.0, "background": False},
            {"id": "b", "start": 10.0, "wall": 30.0, "cpu": 1.0, "cpu_children": 20.0, "background": False},
            {"id": "c", "start": 40.0, "wall": 5.0, "cpu": 0.1, "cpu_children": 4.0, "background": True},
            {"id": "d", "start": 45.0, "wall": 2.5, "cpu": 0.1, "cpu_children": 2.0, "background": True},
            {"session_wall": 48.0, "smoke_end": 38.0}]
    f = tmp_path / "t.jsonl"
    f.write_text("".join(json.dumps(r) + "\n" for r in rows))
    s = _bench().timeline(f)
    assert (s["session_s"], s["smoke_end_s"], s["others_end_s"], s["tail_s"]) == (48.0, 38.0, 40.0, 7.5)
    assert s["longest"][0] == ("b", 30.0)


def test_the_table_gives_the_ratio_of_the_medians():
    def run(w, c):
        return {"wall_s": w, "cpu_s": c, "status": 0, "smoke_end_s": None, "others_end_s": 1.0, "tail_s": 0.5}

    rows = _bench().table({"revision": [run(400.0, 600.0), run(420.0, 640.0), run(410.0, 620.0)],
                           "tree": [run(380.0, 600.0), run(360.0, 620.0), run(370.0, 610.0)]})
    assert rows[-1] == "| median ratio tree / revision | | | 0.90 | 0.98 | | | |"
    assert "| revision | 2 | 0 | 420.0 | 640.0 | - | 1.0 | 0.5 |" in rows


def test_the_plugin_records_each_test_and_the_session(tmp_path):
    (tmp_path / "test_x.py").write_text("import time\n\ndef test_one():\n    time.sleep(0.2)\n\n"
                                        "def test_two(tmp_path):\n    pass\n")
    out = tmp_path / "timeline.jsonl"
    env = {"PYTHONPATH": str(paths.REPO / "benchmarks"), "RAILHUNT_TIMELINE": str(out), "PATH": "/usr/bin:/bin"}
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "timeline_plugin",
                        "--rootdir", str(tmp_path), str(tmp_path / "test_x.py")], capture_output=True, text=True,
                       env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [x.get("id", "").split("::")[-1] for x in rows[:2]] == ["test_one", "test_two"]
    assert rows[0]["wall"] >= 0.2 and not rows[0]["background"]
    assert rows[-1]["session_wall"] >= 0.2 and rows[-1]["smoke_end"] is None


def test_rounds_below_one_are_refused():
    with pytest.raises(SystemExit, match="--rounds = 0: must be at least 1"):
        _bench().main(["HEAD", "--rounds", "0"])
