"""Shared fixtures: the validated config, the compiled models, the paper's case parameters."""

from __future__ import annotations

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


@pytest.fixture(scope="session")
def smoke_dir(tmp_path_factory):
    """A scratch workdir where the smoke overlay has run the whole default DAG (rule all)."""
    from .workflow_utils import snakemake

    d = tmp_path_factory.mktemp("smoke")
    snakemake(d)
    return d


@pytest.fixture(scope="session")
def smoke_linear_dir(smoke_dir):
    """A workdir where (at least) the model and linear stages of the smoke overlay have run."""
    return smoke_dir
