"""Per-rule log files: inputs, parameter hash, settings, timings (one file per rule under logs/); the CPU time
of a stage process (:class:`StageClock`, read by :mod:`railhunt.cost`)."""

from __future__ import annotations

import contextlib
import json
import logging
import platform
import sys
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
        logger.info("done in %.2f s", time.perf_counter() - t0)
    finally:
        for h in handlers:
            h.close()
            logger.removeHandler(h)


def progress(iterable, desc: str, total: int | None = None):
    """A progress bar on stderr for long loops of a stage (tqdm; updates at most every 2 s)."""
    from tqdm import tqdm

    return tqdm(iterable, desc=desc, total=total, file=sys.stderr, mininterval=2.0, leave=False,
                disable=None if sys.stderr.isatty() else False)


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
