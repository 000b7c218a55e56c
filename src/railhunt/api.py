"""railhunt without the workflow: a config, a vehicle's parameters, its compiled model, and the stages.

Each function here is what one pipeline stage runs for one case and creep law, with the settings taken from
the config's section of the same name, so a notebook gets the numbers the pipeline writes (docs/api.md has a
worked example, run by the tests)::

    from railhunt import api
    cfg = api.load_config(overlays=["config/smoke.yaml"])
    p = api.parameters(cfg, "II", C_sx=200e3)         # Case II with one parameter changed (range-checked)
    model = api.model("linear", cfg)                  # generated and compiled once per model hash
    lin = api.linear(model, p, cfg)                   # lin["summary"]["v_cr_kmh"], ["f_hopf_hz"], ...
    orb = api.orbits(model, p, lin, cfg)              # orb["summary"]["v_nl_kmh"], orb["rows"]
    ramp = api.ramp(model, p, lin, cfg)               # ramp["v_nl_kmh"], ramp["v_nl_bisect_kmh"]

The stage functions return the dictionaries the stage scripts write (JSON summaries, table rows, arrays);
:mod:`railhunt.linear`, :mod:`railhunt.orbits`, :mod:`railhunt.simulate` and :mod:`railhunt.branches` hold
the algorithms and their documentation.
"""

from __future__ import annotations

import copy
import logging
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from . import config as _config
from . import params as _params

__all__ = ["load_config", "parameters", "model", "linear", "orbits", "ramp"]


def load_config(path: Path | str | None = None, overlays=()) -> dict:
    """The validated config: ``path`` (default ``config/config.yaml``) with ``overlays`` merged in order.

    Raises :class:`railhunt.params.ConfigError` (one line, naming the key and value) on a bad config.
    """
    return _config.load(path, list(overlays))


def set_parameter(cfg: dict, case: str, name: str, value: float) -> None:
    """Set the value of parameter ``name`` for ``case`` in ``cfg`` (in place, not yet validated): the case's
    own entry when the case sets it, else the shared one."""
    where = cfg["cases"][case] if name in cfg["cases"][case] else cfg["parameters"]
    if name not in where:
        raise _params.ConfigError(f"{name!r} is not a parameter of the config")
    where[name]["value"] = float(value)


def parameters(cfg: Mapping, case: str, **changes: float) -> np.ndarray:
    """The parameter vector of ``case`` (:data:`railhunt.params.MODEL_PARAMS` order), with ``changes``
    (``name=value``, SI units as in the config) applied through the config schema's range checks."""
    cfg = copy.deepcopy(dict(cfg))
    if case not in cfg.get("cases", {}):
        raise _params.ConfigError(f"case {case!r}: not a case of the config (cases: {', '.join(cfg['cases'])})")
    for name, value in changes.items():
        set_parameter(cfg, case, name, value)
    return _params.case_vector(_config.validate(cfg, check_files=False), case)


def model(creep: str, cfg: Mapping | None = None):
    """The compiled model (:class:`railhunt.model.compiled.CompiledModel`) of ``creep`` ("linear" or
    "heuristic") and of the config's model switches (section ``model``; default: the printed model)."""
    from .model import compiled

    return compiled.load(creep, options=None if cfg is None else cfg["model"])


def linear(model, p: np.ndarray, cfg: Mapping) -> dict:
    """The linear stage: equilibrium, root locus over ``linear.rootlocus_kmh``, hunting speed, Hopf
    frequency, principal modes (:func:`railhunt.linear.run_linear`): ``summary``, ``rootlocus``, ``modes``."""
    from . import linear as _linear

    return _linear.run_linear(model, p, _params.speed_grid(cfg["linear"]["rootlocus_kmh"]), cfg["linear"])


def orbits(model, p: np.ndarray, lin: Mapping, cfg: Mapping, log: logging.Logger | None = None) -> dict:
    """The exact periodic orbits of the full model from the Hopf point of ``lin`` (the result of
    :func:`linear`), with the config's ``orbits`` settings (:func:`railhunt.orbits.run.run_orbits`):
    ``summary`` (``v_nl_kmh``, folds, status), ``rows`` (one per orbit), ``arrays``."""
    from .orbits.run import run_orbits

    return run_orbits(model, p, dict(lin["modes"]), cfg["orbits"], log or _quiet("orbits"))


def ramp(model, p: np.ndarray, lin: Mapping, cfg: Mapping) -> dict:
    """The nonlinear critical speed by direct integration: slow speed ramps down from above the hunting
    speed of ``lin``, then constant-speed bisection (:func:`railhunt.simulate.ramp.run_ramp`), with the
    config's ``simulate`` and ``ramp`` settings."""
    from .simulate import CycleSettings, integration_section
    from .simulate.ramp import RampSettings, run_ramp

    cycle = CycleSettings.from_config(integration_section(cfg["simulate"]))
    out = run_ramp(model, p, float(lin["summary"]["v_cr_kmh"]), cycle, RampSettings.from_config(cfg["ramp"]))
    return out.to_json()


def _quiet(stage: str) -> logging.Logger:
    log = logging.getLogger(f"railhunt.api.{stage}")
    if not log.handlers:
        log.addHandler(logging.NullHandler())
        log.propagate = False
    return log
