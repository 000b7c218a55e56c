"""The prologue every stage script shares: the stage hash, the log, the parameters, the model, the CPU clock.

A workflow script is a short adapter between Snakemake's ``snakemake`` object and a library function::

    with stagerun.start(snakemake, "linear", settings=settings) as st:
        result = linear.run_linear(st.model(), st.p, grid, settings)
        write_json(snakemake.output.summary, result["summary"], param_hash=st.hash)
        st.clock.write(snakemake.output.cpu)

The hash written into every result (``param_hash``) follows one rule in every stage, :func:`stage_hash`: it
covers what decides whether Snakemake reruns the job apart from its input files, i.e. the wildcards (but the run
name, so two runs of the same vehicle share it), every rule param but the wall-clock budget (which only stops a
job early, and says so in the result), and the hash of the generated model the job loads. Two results with the
same hash therefore come from the same parameters, settings and model.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import params
from .stagelog import StageClock, stage_log

#: rule params a result does not depend on: the wall-clock budget only ends a job early (the result says so)
UNHASHED_PARAMS = ("budget_s",)
#: wildcards a result does not depend on: the run directory's name
UNHASHED_WILDCARDS = ("run",)


def _named(namedlist) -> dict:
    """The named entries of a Snakemake Namedlist (or a plain mapping)."""
    return dict(namedlist.items()) if hasattr(namedlist, "items") else {}


def model_hashes(inputs: Mapping) -> list[str]:
    """The ``model_hash`` of every generated-model manifest among a job's named inputs, in input order."""
    out = []
    for value in inputs.values():
        for path in value if isinstance(value, (list, tuple)) else [value]:
            if str(path).endswith("manifest.json"):
                out.append(json.loads(Path(path).read_text())["model_hash"])
    return out


def stage_hash(wildcards: Mapping, rule_params: Mapping, models: list[str]) -> str:
    """The one hash rule of every stage (module docstring): wildcards but ``run``, rule params but the budget,
    the model hashes."""
    wc = {k: str(v) for k, v in wildcards.items() if k not in UNHASHED_WILDCARDS}
    ps = {k: v for k, v in rule_params.items() if k not in UNHASHED_PARAMS}
    return params.param_hash(np.empty(0), {"wildcards": wc, "params": ps, "models": list(models)})


@dataclass
class StageRun:
    """What a stage script gets from :func:`start`."""

    sm: object
    log: object  # logging.Logger of the stage's log file
    hash: str
    clock: StageClock
    wildcards: dict

    @property
    def p(self) -> np.ndarray:
        """The model parameter vector of the rule's ``parameters`` param (resolved values of one case)."""
        return params.vector(self.sm.params.parameters)

    def model(self, creep: str | None = None):
        """The generated model of the job's ``manifest`` input (for ``creep``, default the wildcard)."""
        from .model import compiled

        return compiled.load(creep or self.wildcards["creep"], Path(self.sm.input.manifest).parent)


@contextlib.contextmanager
def start(sm, stage: str, *, log_path=None, **context):
    """Open the stage's log (``sm.log[0]`` unless ``log_path``) with the wildcards, the stage hash and
    ``context``; yield a :class:`StageRun`. The CPU clock starts here."""
    clock = StageClock()
    wildcards = _named(sm.wildcards)
    h = stage_hash(wildcards, _named(sm.params), model_hashes(_named(sm.input)))
    shown = {k: v for k, v in wildcards.items() if k not in UNHASHED_WILDCARDS}
    with stage_log(log_path if log_path is not None else sm.log[0], stage, **shown, param_hash=h,
                   **context) as log:
        yield StageRun(sm=sm, log=log, hash=h, clock=clock, wildcards=wildcards)
