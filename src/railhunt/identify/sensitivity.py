"""Which unprinted parameter moves the nonlinear critical speed most.

One at a time, each free group of the identification (and the flange and friction parameters, which do not enter
the linear speeds) is moved by ``step`` of its range from the baseline, and the linear critical speed and the
nonlinear one (constant-speed bisection of direct integration, :func:`railhunt.study.run_point`) are computed
again. The result is a finite-difference sensitivity in km/h per ``step`` of each range: the two fitted numbers
see only v_cr, so a parameter that moves v_nl much and v_cr little is one the identification cannot pin.
"""

from __future__ import annotations

from collections.abc import Mapping

from .. import params, study
from .space import FitSpace


def perturbed(space: FitSpace, parameters: Mapping, name: str, step: float) -> tuple[dict, float, float]:
    """``parameters`` with group ``name`` moved by ``step`` of its range (backwards at the top of the range).

    Returns the new section, the signed step actually taken and the group's new value.
    """
    g = next(g for g in space.groups if g.name == name)
    u = g.unit(float(parameters[g.keys[0]]["value"]))
    du = step if u + step <= 1.0 else -step
    value = g.value(min(max(u + du, 0.0), 1.0))
    out = {k: dict(v) for k, v in parameters.items()}
    for k in g.keys:
        out[k]["value"] = value
    return out, du, value


def run(model, parameters: Mapping, case_entry: Mapping, space: FitSpace, step: float, grid_kmh, lin: dict,
        sim: dict, ramp: dict, log=None) -> dict:
    """Baseline and one-at-a-time perturbed critical speeds of one case and creep law."""
    def point(pars):
        return study.run_point(model, params.vector(params.resolve(pars, case_entry)), grid_kmh, lin, sim, ramp)

    base = point(parameters)
    rows = []
    for g in space.groups:
        pars, du, value = perturbed(space, parameters, g.name, step)
        r = point(pars)
        row = {"parameter": g.name, "keys": list(g.keys), "baseline": float(parameters[g.keys[0]]["value"]),
               "value": value, "step_of_range": du, "status": r["status"], "reason": r.get("reason", ""),
               "v_cr_kmh": r.get("v_cr_kmh"), "v_nl_kmh": r.get("v_nl_kmh")}
        for q in ("v_cr", "v_nl"):
            a, b = base.get(f"{q}_kmh"), r.get(f"{q}_kmh")
            # per +step of the range, whichever way the step went
            row[f"d_{q}_kmh"] = None if a is None or b is None else (b - a) * step / du
        rows.append(row)
        if log is not None:
            log(f"{g.name} = {value:.4g}: v_cr {row['v_cr_kmh']}, v_nl {row['v_nl_kmh']} ({r['status']})")
    rows.sort(key=lambda r: -abs(r["d_v_nl_kmh"]) if r["d_v_nl_kmh"] is not None else 0.0)
    return {"step_of_range": step, "baseline": base, "rows": rows}
