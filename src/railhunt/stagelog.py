"""Per-rule log files: inputs, parameter hash, settings, timings (one file per rule under logs/); the CPU time
of a stage process (:class:`StageClock`, read by :mod:`railhunt.cost`)."""

from __future__ import annotations

import contextlib
import json
import logging
import platform
import sys
import threading
import time
from pathlib import Path

from . import __version__
from .io import atomic_write_text

PROCESS = "process"  # the row of a CPU file with the whole stage process


@contextlib.contextmanager
def stage_log(path, stage: str, **context):
    """Log a stage run to ``path`` (and stderr): context at the start, wall time at the end.

    Yields a :class:`logging.Logger`. An exception is logged with its message and re-raised.
    """
    logger = logging.getLogger(f"railhunt.{stage}.{id(context)}")
    logger.setLevel(logging.INFO)
    logger.propagate = False
    handlers = [logging.StreamHandler(sys.stderr)]
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(path, mode="w"))
    fmt = logging.Formatter("%(asctime)s %(levelname)s [" + stage + "] %(message)s")
    for h in handlers:
        h.setFormatter(fmt)
        logger.addHandler(h)
    t0 = time.perf_counter()
    logger.info("railhunt %s, python %s, %s", __version__, platform.python_version(), platform.node())
    for k, v in context.items():
        logger.info("%s: %s", k, json.dumps(v, default=str, sort_keys=True) if not isinstance(v, str) else v)
    try:
        yield logger
    except BaseException as e:
        logger.error("failed after %.2f s: %s: %s", time.perf_counter() - t0, type(e).__name__, e)
        raise
    else:
        # the process's CPU time from interpreter start (imports, numba loading): read by benchmarks/bench_pipeline.py
        logger.info("done in %.2f s (process CPU %.2f s)", time.perf_counter() - t0, time.process_time())
    finally:
        for h in handlers:
            h.close()
            logger.removeHandler(h)


def progress(iterable, desc: str, total: int | None = None):
    """A progress bar on stderr for long loops of a stage (tqdm; updates at most every 2 s)."""
    from tqdm import tqdm

    return tqdm(iterable, desc=desc, total=total, file=sys.stderr, mininterval=2.0, leave=False,
                disable=None if sys.stderr.isatty() else False)


#: a long stage logs where it is at least this often (s)
PROGRESS_EVERY_S = 30.0


class BudgetExhausted(Exception):
    """A stage reached its wall-clock budget; the message says where it was."""


class _Clock(logging.Handler):
    """Notes the time of every line a stage logs (whoever writes it)."""

    def __init__(self, watch):
        super().__init__()
        self.watch = watch

    def emit(self, record):
        self.watch._last = time.perf_counter()


class Watch:
    """Progress and budget of a long stage: it never goes silent, and it stops where its budget ends.

    ``note(...)`` records where the stage is and what it tries (cheap; call it in every loop). A background
    thread logs the latest note whenever nothing has been logged for ``every_s`` seconds, so a stage that
    is busy in one long computation still reports every ``every_s`` (``still at ...``). ``over()`` says
    whether ``budget_s`` (wall clock since the watch started; None: no budget) is spent; the stage then
    stops at its next check and states the outcome; ``check()`` raises :class:`BudgetExhausted`.

    Use as a context manager (the thread runs inside the ``with``).
    """

    def __init__(self, log: logging.Logger | None, budget_s: float | None = None, every_s: float = PROGRESS_EVERY_S,
                 stage: str = ""):
        self.log, self.budget_s, self.every_s, self.stage = log, budget_s, every_s, stage
        self.t0 = time.perf_counter()
        self.where = "starting"
        self.exhausted_at: str | None = None
        self._last = time.perf_counter()
        self._stop = threading.Event()
        self._thread = None
        self._handler = None

    def __enter__(self):
        self.t0 = self._last = time.perf_counter()
        if self.log is not None:
            self._handler = _Clock(self)
            self.log.addHandler(self._handler)
            self._thread = threading.Thread(target=self._beat, name=f"watch-{self.stage}", daemon=True)
            self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5.0)
        if self._handler is not None:
            self.log.removeHandler(self._handler)
        return False

    def _beat(self):
        while not self._stop.wait(min(1.0, self.every_s / 4)):
            if time.perf_counter() - self._last >= self.every_s:
                budget = f" of {self.budget_s:g} s" if self.budget_s else ""
                self.log.info("still working (%.0f s%s): %s", self.elapsed, budget, self.where)

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.t0

    def note(self, where: str) -> None:
        """Where the stage is and what it tries now (logged by the heartbeat if the stage stays quiet)."""
        self.where = where

    def over(self) -> bool:
        """True once the budget is spent (and from then on); the first time, the place is kept and logged."""
        if self.budget_s is None or self.elapsed < self.budget_s:
            return False
        if self.exhausted_at is None:
            self.exhausted_at = self.where
            if self.log is not None:
                self.log.warning("budget of %g s reached after %.1f s at: %s; stopping with what was found",
                                 self.budget_s, self.elapsed, self.where)
        return True

    def check(self) -> None:
        if self.over():
            raise BudgetExhausted(self.reason())

    def reason(self) -> str:
        return (f"wall-clock budget of {self.budget_s:g} s (budget_s.{self.stage}) reached at: "
                f"{self.exhausted_at or self.where}")
class StageClock:
    """CPU time (s) of a stage process and of named phases of it, written as a two-column TSV.

    Kept out of the result JSON/CSV files, which are compared byte for byte between runs.

    >>> clock = StageClock()
    >>> with clock.phase("bisection"):
    ...     pass
    >>> sorted(clock.phases)
    ['bisection']
    """

    def __init__(self):
        self.phases: dict[str, float] = {}

    @contextlib.contextmanager
    def phase(self, name: str):
        t0 = time.process_time()
        try:
            yield
        finally:
            self.phases[name] = self.phases.get(name, 0.0) + time.process_time() - t0

    def text(self) -> str:
        rows = [(PROCESS, time.process_time())] + sorted(self.phases.items())
        return "phase\tcpu_s\n" + "".join(f"{k}\t{v:.3f}\n" for k, v in rows)

    def write(self, path) -> None:
        """Write ``process`` (the whole process so far) and every phase, atomically."""
        atomic_write_text(path, self.text())
