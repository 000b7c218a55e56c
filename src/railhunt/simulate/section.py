"""The config's ``simulate`` section: which keys are integration settings, which runs need the linear stage.

Light on purpose (no numba): the workflow's rule files read it while Snakemake builds the DAG.
"""

from __future__ import annotations

#: keys of the config's ``simulate`` section that name runs and figures, not integration settings
NOT_SETTINGS = ("runs", "figure04")
#: integration-section keys of the simulate stage itself (the start of a "cycle" run, the recording stride)
STAGE_KEYS = ("start_above_kmh", "step_down_kmh", "rrd_every")


def integration_section(simulate: dict) -> dict:
    """The integration settings of the config's ``simulate`` section (all but the named runs and the
    Fig. 4 choice): what the simulate and ramp stages pass to :meth:`.limitcycle.CycleSettings.from_config`."""
    return {k: v for k, v in simulate.items() if k not in NOT_SETTINGS}


def needs_linear(spec: dict) -> bool:
    """Whether a run needs the linear stage's v_cr (speed "hopf" or a start on the cycle)."""
    return spec["speed_kmh"] == "hopf" or spec.get("initial", {}).get("kind") == "cycle"
