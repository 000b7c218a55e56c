"""Shared fixtures: the validated config, the compiled models, the paper's case parameters."""

from __future__ import annotations

import collections
import contextlib
import os
import signal
import warnings

import numpy as np
import pytest

from railhunt import config as rh_config
from railhunt import params
from railhunt.model import load


@pytest.fixture(scope="session")
def cfg():
    """The shipped full config (config/config.yaml), validated."""
    return rh_config.load()


@pytest.fixture(scope="session")
def model_linear():
    return load("linear")


@pytest.fixture(scope="session")
def model_heuristic():
    return load("heuristic")


@pytest.fixture(scope="session", params=["linear", "heuristic"])
def model(request):
    return load(request.param)


@pytest.fixture(scope="session")
def p_I(cfg):
    return params.case_vector(cfg, "I")


@pytest.fixture(scope="session")
def p_II(cfg):
    return params.case_vector(cfg, "II")


@pytest.fixture(autouse=True)
def _quiet_numpy():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        with np.errstate(all="ignore"):
            yield


#: the stop of each background run still going (its process group, and the test cluster's daemons, outlive a
#: killed session otherwise); :func:`stop_on_sigterm` calls them
ON_SIGTERM: list = []


def stop_on_sigterm(signum, frame):
    """SIGTERM (a killed job or session): stop the background runs, then end the process at once, as the default
    action would. Not as Ctrl-C: a KeyboardInterrupt raised inside a numerical callback can come out as another
    exception, fail that one test and let the session go on."""
    signal.signal(signum, signal.SIG_DFL)
    for stop in reversed(ON_SIGTERM):
        with contextlib.suppress(Exception):
            stop()
    os._exit(128 + signum)


def pytest_configure(config):
    signal.signal(signal.SIGTERM, stop_on_sigterm)


def _background(run):
    """``run`` (a background run with ``stop()``) for the session: stopped at its end, or on SIGTERM."""
    ON_SIGTERM.append(run.stop)
    try:
        yield run
    finally:
        ON_SIGTERM.remove(run.stop)
        run.stop()


SMOKE_FIXTURES = ("smoke_dir", "smoke_linear_dir")
STUDY_FIXTURE = "smoke_study"


def _reads_smoke_run(item) -> bool:
    return any(f in getattr(item, "fixturenames", ()) for f in SMOKE_FIXTURES)


def _reads_study(item) -> bool:
    return STUDY_FIXTURE in getattr(item, "fixturenames", ())


def pytest_collection_modifyitems(config, items):
    """The tests that read the background runs go last (stable order otherwise): the smoke run and the study
    are started when the session starts (``_smoke_run``, ``_study_run``), and the other tests use the second
    core meanwhile."""
    items.sort(key=lambda item: (_reads_smoke_run(item) or _reads_study(item)))


@pytest.fixture(scope="session", autouse=True)
def _smoke_run(request, tmp_path_factory):
    """The smoke overlay's whole default DAG (rule all), started at the session's first test if any selected
    test reads it; None otherwise."""
    if not any(map(_reads_smoke_run, request.session.items)):
        yield None
        return
    from .workflow_utils import Background

    yield from _background(Background(tmp_path_factory.mktemp("smoke")))


@pytest.fixture(scope="session", autouse=True)
def _study_run(request, tmp_path_factory):
    """The smoke study (tests/slurm_cluster.py: through SLURM where a one-node cluster can start), started at the
    session's first test if the test that reads it is selected; None otherwise."""
    if not any(map(_reads_study, request.session.items)):
        yield None
        return
    from .slurm_cluster import StudyRun

    scratch = tmp_path_factory.mktemp("study")
    yield from _background(StudyRun(scratch / "workdir", scratch / "slurm"))


@pytest.fixture(scope="session")
def smoke_study(_study_run):
    """(workdir, number of SLURM jobs or None where it ran locally) of the finished smoke study."""
    return _study_run.wait()


@pytest.fixture(scope="session")
def smoke_dir(_smoke_run):
    """A scratch workdir where the smoke overlay has run the whole default DAG (rule all)."""
    return _smoke_run.wait()


@pytest.fixture(scope="session")
def smoke_linear_dir(smoke_dir):
    """A workdir where (at least) the model and linear stages of the smoke overlay have run."""
    return smoke_dir


@pytest.fixture(scope="session")
def full_dry_run(tmp_path_factory) -> str:
    """The output of ``snakemake -n`` for the default config (rule all) in an empty working directory: read by
    every test of the full DAG's jobs, so that the workflow is read for it once (~4 s)."""
    from .workflow_utils import snakemake

    return snakemake(tmp_path_factory.mktemp("full_dry_run"), "-n", configfiles=()).output


def pytest_terminal_summary(terminalreporter):
    """The schema leaves the config property tests exercised (tests/test_config_fuzz.py)."""
    import sys

    fuzz = sys.modules.get("tests.test_config_fuzz")
    if fuzz is None or not fuzz.EXERCISED:
        return
    done = [p for p, _ in fuzz.LEAVES if sum(fuzz.EXERCISED[p].values())]
    total = collections.Counter()
    for c in fuzz.EXERCISED.values():
        total.update(c)
    terminalreporter.write_line(
        f"config property tests: {len(done)} of {len(fuzz.LEAVES)} schema leaves exercised with "
        f"{sum(total.values())} bad values ({total['refused']} refused in one line naming the key, "
        f"{total['accepted']} accepted and every stage's settings built)")
