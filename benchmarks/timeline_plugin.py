"""A pytest plugin that records where a test session's time goes (``-p timeline_plugin``, this folder on
``PYTHONPATH``, the output file in ``$RAILHUNT_TIMELINE``; benchmarks/bench_tests.py loads it).

One JSON line per test: its node id, start (s after the session's start), wall time, CPU time of the session's
process and of its waited-for children during the test (``getrusage``), and whether it reads a background run of
tests/conftest.py (the smoke run or the study; those go last). A last line gives the session's wall time and
when the background smoke run's log was last written (its end; None if the session started none).
"""

from __future__ import annotations

import json
import os
import resource
import time

import pytest

#: the fixtures of tests/conftest.py that wait for a background run
BACKGROUND_FIXTURES = ("smoke_dir", "smoke_linear_dir", "smoke_study")

_T0 = time.time()


def _cpu() -> tuple[float, float]:
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime, c.ru_utime + c.ru_stime


def _write(record: dict) -> None:
    with open(os.environ["RAILHUNT_TIMELINE"], "a") as fh:
        fh.write(json.dumps(record) + "\n")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    t, (a, b) = time.time(), _cpu()
    yield
    a2, b2 = _cpu()
    _write({"id": item.nodeid, "start": t - _T0, "wall": time.time() - t, "cpu": a2 - a, "cpu_children": b2 - b,
            "background": any(f in getattr(item, "fixturenames", ()) for f in BACKGROUND_FIXTURES)})


def pytest_sessionfinish(session, exitstatus):
    log = session.config._tmp_path_factory.getbasetemp() / "smoke0.log"
    _write({"session_wall": time.time() - _T0, "smoke_end": log.stat().st_mtime - _T0 if log.exists() else None})
