"""Parameter studies: linear and nonlinear critical speeds over a grid of two parameters.

Config section ``study``: the case and creep law, and two axes ``x`` and ``y``, each a parameter key (from
``parameters`` or from the case) with a list of values. Each grid point is one Snakemake job (wildcards
``i``, ``j``), so the study scales out on a cluster; :func:`gather` collects the points into a table.
A point whose critical speed cannot be computed is recorded with ``status = "failed"`` and the reason,
never dropped.
"""

from __future__ import annotations

import copy

from . import config as rh_config
from . import params
from .params import ConfigError


def axis_values(study: dict, axis: str) -> list[float]:
    return [float(v) for v in study[axis]["values"]]


def point_config(cfg: dict, i: int, j: int) -> dict:
    """The config of grid point (i, j): the two study parameters replaced, validated again.

    The point's values therefore get the same physical range checks as the config file.
    """
    study = cfg["study"]
    out = copy.deepcopy(cfg)
    case = study["case"]
    for axis, k in (("x", i), ("y", j)):
        key = study[axis]["key"]
        vals = axis_values(study, axis)
        if not 0 <= k < len(vals):
            raise ConfigError(f"study.{axis}: grid index {k} outside 0..{len(vals) - 1}")
        where = out["cases"][case] if key in out["cases"][case] else out["parameters"]
        where[key] = dict(where[key], value=vals[k])
    return rh_config.validate(out)


def point_parameters(cfg: dict, i: int, j: int) -> dict:
    """Resolved parameter values of grid point (i, j)."""
    pc = point_config(cfg, i, j)
    return params.resolve(pc["parameters"], pc["cases"][pc["study"]["case"]])


def run_point(model, p, grid_kmh, linear_settings: dict, sim_settings=None, ramp_settings=None, log=None) -> dict:
    """Linear critical speed, and (with settings) the nonlinear one by speed ramp and bisection."""
    from . import linear  # here: the rule files import this module while Snakemake builds the DAG

    out: dict = {"status": "ok"}
    try:
        res = linear.run_linear(model, p, grid_kmh, linear_settings)
    except linear.ConvergenceError as e:
        return {"status": "failed", "stage": "linear", "reason": str(e)}
    out["v_cr_kmh"] = res["summary"]["v_cr_kmh"]
    out["f_hopf_hz"] = res["summary"]["f_hopf_hz"]
    if sim_settings is not None:
        from .simulate import CycleSettings, SimulationError
        from .simulate.limitcycle import CycleLost
        from .simulate.ramp import RampSettings, run_ramp

        try:
            r = run_ramp(model, p, out["v_cr_kmh"], CycleSettings.from_config(sim_settings),
                         RampSettings.from_config(ramp_settings), log=log)
        except (CycleLost, SimulationError) as e:
            out.update(status="failed", stage="ramp", reason=str(e))
            return out
        if r["status"] != "found":
            out.update(status="failed", stage="ramp", reason=f"{r['status']}: {r['reason']}")
            return out
        out["v_nl_kmh"] = r["v_nl_bisect_kmh"]
        out["v_nl_ramp_kmh"] = r["v_nl_kmh"]
    return out


def gather(study: dict, points: dict) -> list[dict]:
    """Rows (x, y, v_cr, v_nl, status) of the grid, in (i, j) order; ``points[(i, j)]`` are run_point outputs."""
    xs, ys = axis_values(study, "x"), axis_values(study, "y")
    rows = []
    for i, xv in enumerate(xs):
        for j, yv in enumerate(ys):
            pt = points[(i, j)]
            rows.append({
                "i": i, "j": j, study["x"]["key"]: xv, study["y"]["key"]: yv,
                "v_cr_kmh": pt.get("v_cr_kmh"), "v_nl_kmh": pt.get("v_nl_kmh"),  # None: not computed (status)
                "status": pt["status"], "reason": pt.get("reason", ""),
            })
    return rows
