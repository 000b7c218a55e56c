"""Stage logs: a long stage never goes silent, and a budget stops it with a stated outcome."""

from __future__ import annotations

import logging
import time

import numpy as np
import pytest

from railhunt.stagelog import BudgetExhausted, Watch


class _Lines(logging.Handler):
    def __init__(self):
        super().__init__()
        self.lines = []

    def emit(self, record):
        self.lines.append((time.perf_counter(), record.getMessage()))


@pytest.fixture
def log():
    lg = logging.getLogger("railhunt.test_watch")
    lg.setLevel(logging.INFO)
    lg.propagate = False
    h = _Lines()
    lg.addHandler(h)
    lg.lines = h
    yield lg
    lg.removeHandler(h)


@pytest.mark.slow
def test_a_quiet_stage_reports_where_it_is(log):
    """Busy in one long call for 1 s with every_s = 0.2: the heartbeat logs the latest note ~every 0.2 s."""
    h = log.lines
    with Watch(log, every_s=0.2, stage="test") as w:
        w.note("correcting the cycle at 644.3 km/h")
        time.sleep(1.0)
        log.info("a line of the stage itself")
        time.sleep(0.1)
    beats = [(t, m) for t, m in h.lines if m.startswith("still working")]
    assert 3 <= len(beats) <= 6
    assert all(m.endswith(": correcting the cycle at 644.3 km/h") for _, m in beats)
    gaps = np.diff([t for t, _ in h.lines])
    assert gaps.max() < 0.2 + 0.3  # never silent for much longer than every_s (1 s polling granularity / 4)
    n = len(h.lines)
    time.sleep(0.5)
    assert len(h.lines) == n  # the heartbeat stopped with the stage


def test_the_budget_is_spent_once_and_named(log):
    h = log.lines
    with Watch(log, budget_s=0.2, every_s=10.0, stage="orbits") as w:
        w.note("branch hopf, point 12")
        assert not w.over()
        w.check()
        time.sleep(0.25)
        w.note("branch hopf, point 13")
        assert w.over() and w.over()
        with pytest.raises(BudgetExhausted,
                           match=r"budget of 0.2 s \(budget_s.orbits\) reached at: branch hopf, point 13"):
            w.check()
    warnings = [m for _, m in h.lines if m.startswith("budget of")]
    assert len(warnings) == 1  # said once, where it was reached
    assert not Watch(None).over()  # no budget: never over
