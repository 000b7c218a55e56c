"""Which case parameter drives the difference between the cases' hunting speeds.

For each pair of cases (a, b) and each case key k (the dampings C_pz, C_sx, C_sy, C_sz), the linear critical
speed of case a with k set to case b's value: a one-at-a-time sensitivity that says which damper moves v_cr.
"""

from __future__ import annotations

import copy

import numpy as np

from . import linear, params


def swap_one(cfg: dict, case: str, other: str, key: str) -> dict:
    """Config with ``cases[case][key]`` replaced by ``cases[other][key]``.

    ``cfg`` is a validated config; the swapped entry comes from another validated case, so it is in range.
    """
    out = copy.deepcopy(cfg)
    out["cases"][case][key] = dict(out["cases"][other][key])
    return out


def one_at_a_time(model, cfg: dict, grid_kmh, settings: dict) -> dict:
    """v_cr of every case, and of every case with one case key swapped for each other case's value."""
    cases = list(cfg["analysis"]["cases"])
    out = {"base": {}, "swapped": []}
    for c in cases:
        out["base"][c] = linear.run_linear(model, params.case_vector(cfg, c), grid_kmh, settings)["summary"]["v_cr_kmh"]
    for c in cases:
        for o in cases:
            if o == c:
                continue
            for key in params.CASE_KEYS:
                if cfg["cases"][c][key]["value"] == cfg["cases"][o][key]["value"]:
                    continue
                sw = swap_one(cfg, c, o, key)
                try:
                    v = linear.run_linear(model, params.case_vector(sw, c), grid_kmh, settings)["summary"]["v_cr_kmh"]
                    err = None
                except linear.ConvergenceError as e:
                    v, err = None, str(e)
                out["swapped"].append({"case": c, "key": key, "value": cfg["cases"][o][key]["value"], "from_case": o,
                                       "v_cr_kmh": v, "change_kmh": None if v is None else v - out["base"][c],
                                       "error": err})
    return out


def saturation_at_rest(p: np.ndarray, x_eq: np.ndarray, V: float) -> dict:
    """The heuristic saturation argument beta and factor alpha (A.32) of every wheelset at the equilibrium.

    Evaluated from the symbolic model (the generated code computes the same expressions inside its kernels): at
    rest on tangent track the lateral creepages vanish, but the spin creepage of the coned wheels does not, so
    beta > 0 and alpha < 1 scale every creep force of the linearised heuristic model.
    """
    import sympy as sp

    from . import dofs
    from .model import symbolic as S

    wf = S.wheelset_forces("heuristic")
    args = S.state_symbols() + S.param_symbols() + [S.V]
    out = {}
    for ws in dofs.WHEELSETS:
        beta = sp.lambdify(args, wf.beta.xreplace(S.wheelset_substitution(ws)), "math")(*x_eq, *p, V)
        out[ws] = {"beta": float(beta), "alpha": float(S.saturation_piecewise(sp.Float(beta)))}
    return out


def creep_equivalent(model_linear, cfg: dict, case: str, alpha: float, grid_kmh, settings: dict) -> float:
    """v_cr of ``case`` with *linear* creep and every creep coefficient scaled by ``alpha`` (k_creep * alpha):
    how much of the heuristic law's lower hunting speed the saturation at rest explains."""
    p = params.case_vector(cfg, case)
    p[params.P_INDEX["k_creep"]] *= alpha
    return linear.run_linear(model_linear, p, grid_kmh, settings)["summary"]["v_cr_kmh"]
