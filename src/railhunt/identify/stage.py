"""The identification study: settings, the fit of one chunk of starts, and the summary of all chunks.

:func:`fit_chunk` solves from its share of the start points (one Snakemake job per chunk);
:func:`summarise` checks every converged solution again with the linear stage itself
(:func:`railhunt.linear.run_linear` on the pipeline's root-locus grid), keeps the distinct ones, measures
identifiability, predicts the other linear critical speeds of every solution, orders the solutions for the
pipeline runs (the one nearest the textbook baseline first, then the most different ones) and compares the
frozen overlays (``config/identified/*.yaml``) with what the fit finds.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .. import linear, published
from ..params import ConfigError
from ..settings import from_section
from . import fit as F
from . import frozen as frozen_mod
from .space import FitSpace
from .speeds import NoCrossing, SpeedWindow
from .vehicle import SpeedTargets, Target, case_vector

#: provenance tag of a fitted value
SOURCE = "ident"


@dataclass(frozen=True)
class IdentifySettings:
    """The config's ``identify`` section."""

    targets: tuple[str, ...]
    predictions: tuple[str, ...]
    free: Mapping
    n_starts: int
    chunks: int
    seed: int
    tol_kmh: float
    max_nfev: int
    window: SpeedWindow
    distinct_rms: float
    runs: tuple[str, ...]
    homotopy_steps: int

    @classmethod
    def from_config(cls, section: Mapping) -> IdentifySettings:
        """From the ``identify`` section (strict; ``report`` and ``sensitivity`` are the workflow's)."""
        sec = dict(section)
        if isinstance(sec.get("window_kmh"), Mapping):
            w = sec["window_kmh"]
            sec["window_kmh"] = SpeedWindow(w["start"], w["stop"], w["step"])
        s = from_section(cls, sec, "identify", rename={"window_kmh": "window"}, skip=("report", "sensitivity"))
        for where, keys in (("targets", s.targets), ("predictions", s.predictions)):
            for k in keys:
                _target(k, f"identify.{where}")
        if s.chunks > s.n_starts:
            raise ConfigError(f"identify.chunks = {s.chunks}: more chunks than starts (n_starts = {s.n_starts})")
        clash = set(s.targets) & set(s.predictions)
        if clash:
            raise ConfigError(f"identify.predictions: {sorted(clash)} is also a fit target")
        return s


def _target(key: str, where: str) -> Target:
    """A published linear critical speed ``v_cr/<case>/<creep>`` as a :class:`Target`."""
    parts = key.split("/")
    if len(parts) != 3 or parts[0] != "v_cr" or key not in published.BY_KEY:
        known = ", ".join(k for k in published.BY_KEY if k.startswith("v_cr/"))
        raise ConfigError(f"{where}: {key!r} is not a published linear critical speed; allowed: {known}")
    return Target(parts[1], parts[2], float(published.value(key)))


def targets(settings: IdentifySettings) -> list[Target]:
    return [_target(k, "identify.targets") for k in settings.targets]


def space_of(settings: IdentifySettings, parameters: Mapping) -> FitSpace:
    """The fit's space; a parameter no linear critical speed depends on (the flange's) cannot be one of its keys."""
    space = FitSpace.from_config(settings.free, parameters)
    unseen = [k for k in space.keys if k in frozen_mod.SHARED]
    if unseen:
        raise ConfigError(f"identify.free: {unseen[0]!r}: no linear critical speed depends on it, so the fit "
                          "cannot identify it (identify.sensitivity.extra measures what it does)")
    return space


def sensitivity_space(settings: IdentifySettings, section: Mapping, parameters: Mapping) -> FitSpace:
    """The free groups plus the parameters that only the nonlinear behaviour sees (``identify.sensitivity.extra``),
    restricted to ``identify.sensitivity.only`` where that is given."""
    groups = {**settings.free, **section["sensitivity"]["extra"]}
    only = section["sensitivity"].get("only")
    if only:
        unknown = [g for g in only if g not in groups]
        if unknown:
            raise ConfigError(f"identify.sensitivity.only: {unknown} are not groups of identify.free or "
                              f"identify.sensitivity.extra ({', '.join(groups)})")
        groups = {g: groups[g] for g in only}
    return FitSpace.from_config(groups, parameters)


def start_points(settings: IdentifySettings, space: FitSpace, parameters: Mapping) -> np.ndarray:
    """All start points: the baseline first (clipped into the cube), then a scrambled Sobol' sequence."""
    return F.starts(space.dim, settings.n_starts, settings.seed, first=space.unit_of(parameters))


def chunk_indices(settings: IdentifySettings, chunk: int) -> list[int]:
    if not 0 <= chunk < settings.chunks:
        raise ConfigError(f"identify: chunk {chunk} outside 0..{settings.chunks - 1}")
    return list(range(chunk, settings.n_starts, settings.chunks))


def solution_record(s: F.Solution, space: FitSpace) -> dict:
    """One start's outcome as JSON (no timings: results are deterministic; the log has them)."""
    return {"start": s.start, "converged": s.converged, "max_abs_residual_kmh": s.max_abs_residual,
            "residual_kmh": s.r.tolist(), "nfev": s.nfev, "message": s.message,
            "u0": s.u0.tolist(), "u": s.u.tolist(), "jac": None if s.jac is None else np.asarray(s.jac).tolist(),
            "values": space.values(s.u)}


def fit_chunk(models: Mapping, cfg: Mapping, chunk: int, log=None) -> list[dict]:
    """Solve from the start points of one chunk; one record per start (converged or not, with the reason)."""
    st = IdentifySettings.from_config(cfg["identify"])
    space = space_of(st, cfg["parameters"])
    U0 = start_points(st, space, cfg["parameters"])
    out = []
    for i in chunk_indices(st, chunk):
        res = SpeedTargets(models, cfg["parameters"], cfg["cases"], space, targets(st), st.window)
        t0 = time.perf_counter()
        try:
            s = solve_homotopy(res, U0[i], st, start=i)
            rec = solution_record(s, space)
        except (NoCrossing, linear.ConvergenceError, ValueError) as e:
            rec = {"start": i, "converged": False, "message": f"start point not evaluable: {e}", "u0": U0[i].tolist()}
        out.append(rec)
        if log is not None:
            log.info("start %d: %s in %.1f s, %d residual evaluations (%s)", i,
                     "converged" if rec["converged"] else "not converged", time.perf_counter() - t0,
                     res.evaluations, rec["message"])
    return out


def solve_homotopy(res: SpeedTargets, u0: np.ndarray, st: IdentifySettings, start: int) -> F.Solution:
    """Solve for the targets from ``u0`` along a homotopy: the goal moves from the start's own speeds to the
    targets in ``homotopy_steps`` equal steps, each solved from the last.

    A direct jump of a few hundred km/h often crosses the speed at which another, low-speed mode turns unstable
    (a cliff in the lowest critical speed); small steps follow the smooth branch instead.
    """
    goal = res.goal.copy()
    v0 = res.speeds(u0)
    u = np.asarray(u0, dtype=float)
    s = None
    for j in range(1, st.homotopy_steps + 1):
        res.goal = v0 + (goal - v0) * j / st.homotopy_steps
        last = j == st.homotopy_steps
        # the steps on the way need not be exact: they only bring the start near the branch
        s = F.solve(res, u, st.tol_kmh if last else max(st.tol_kmh, 0.5), st.max_nfev, jacobian=res.jacobian,
                    start=start)
        u = s.u
    res.goal = goal
    s.u0 = np.asarray(u0, dtype=float)
    return s


def _as_solution(rec: dict) -> F.Solution:
    return F.Solution(start=rec["start"], u0=np.array(rec["u0"]), u=np.array(rec["u"]), r=np.array(rec["residual_kmh"]),
                      nfev=rec["nfev"], converged=rec["converged"], message=rec["message"],
                      jac=None if rec.get("jac") is None else np.array(rec["jac"]))


def pipeline_speeds(models: Mapping, parameters: Mapping, cases: Mapping, keys, grid_kmh, lin_settings: Mapping
                    ) -> dict[str, float | None]:
    """Linear critical speed of each published key ``v_cr/<case>/<creep>`` by the linear stage itself."""
    out = {}
    for key in keys:
        t = _target(key, "identify")
        try:
            r = linear.run_linear(models[t.creep], case_vector(parameters, cases, t.case), grid_kmh, lin_settings)
            out[key] = r["summary"]["v_cr_kmh"] if r["summary"]["stable_below_v_cr"] else None
        except linear.ConvergenceError:
            out[key] = None
    return out


def summarise(models: Mapping, cfg: Mapping, records: list[dict], frozen: Mapping[str, Mapping], grid_kmh,
              log=None) -> dict:
    """The study's result (JSON-able): every start, the verified distinct solutions with their predictions,
    identifiability, the run order, and the frozen overlays against the fit.

    ``frozen`` maps a run name to its frozen vehicle, ``{"parameters", "cases"}``
    (:func:`railhunt.identify.frozen.identified_vehicles`). Each is checked with its own values, and its values
    that the config now has otherwise are listed (``differs_from_config``): the fit above is the config's.
    """
    st = IdentifySettings.from_config(cfg["identify"])
    space = space_of(st, cfg["parameters"])
    tg = targets(st)
    lin = cfg["linear"]
    base_u = space.unit_of(cfg["parameters"])
    sols = [_as_solution(r) for r in records if r.get("converged")]
    # the linear stage itself: a solution counts only if it reproduces every target there
    verified = []
    for s in F.distinct(sols, st.distinct_rms):
        pars = space.apply(cfg["parameters"], s.u, SOURCE)
        v = pipeline_speeds(models, pars, cfg["cases"], st.targets + st.predictions, grid_kmh, lin)
        ok = all(v[k] is not None and abs(v[k] - t.v_kmh) <= max(st.tol_kmh, lin["tol_kmh"]) for k, t in
                 zip(st.targets, tg))
        if log is not None:
            log.info("solution from start %d: %s (%s)", s.start, "verified" if ok else "rejected by the linear stage",
                     ", ".join(f"{k} = {x if x is None else round(x, 3)}" for k, x in v.items()))
        if ok:
            verified.append((s, v))
    order = F.spread_order([s for s, _ in verified],
                           first=int(np.argmin([F.rms_distance(s.u, base_u) for s, _ in verified])) if verified else 0)
    verified = [verified[i] for i in order]
    solutions = []
    for rank, (s, v) in enumerate(verified):
        solutions.append({"rank": rank, "start": s.start, "u": s.u.tolist(), "values": space.values(s.u),
                          "distance_to_baseline": F.rms_distance(s.u, base_u), "speeds_kmh": v})
    ident = F.identifiability([s for s, _ in verified], space.names)
    preds = {}
    for k in st.predictions:
        xs = [sol["speeds_kmh"][k] for sol in solutions if sol["speeds_kmh"][k] is not None]
        preds[k] = _stats(xs, published.value(k))
    frozen_check = {}
    for name, veh in frozen.items():
        u = space.unit_of(veh["parameters"])
        near = min(solutions, key=lambda sol: F.rms_distance(u, sol["u"])) if solutions else None
        # the frozen vehicle as it was fitted: its own parameters and case dampings
        v = pipeline_speeds(models, veh["parameters"], veh["cases"], st.targets, grid_kmh, lin)
        frozen_check[name] = {"speeds_kmh": v, "u": u.tolist(),
                              "nearest_solution_rank": None if near is None else near["rank"],
                              "distance_to_nearest": None if near is None else F.rms_distance(u, near["u"]),
                              "reproduces_targets": all(v[k] is not None and abs(v[k] - t.v_kmh) <= lin["tol_kmh"]
                                                        + st.tol_kmh for k, t in zip(st.targets, tg)),
                              "differs_from_config": frozen_mod.differences(veh, cfg, fitted=space.keys)}
    n_conv = sum(bool(r.get("converged")) for r in records)
    return {
        "status": "ok" if solutions else "no_solution",
        "reason": "" if solutions else f"none of {len(records)} starts converged to a verified solution",
        "targets": {k: t.v_kmh for k, t in zip(st.targets, tg)}, "tol_kmh": st.tol_kmh,
        "free": [{"name": g.name, "keys": list(g.keys), "range": [g.lo, g.hi], "scale": "log" if g.log else "linear",
                  "baseline": g.value(float(u))} for g, u in zip(space.groups, base_u)],
        "n_starts": len(records), "n_converged": n_conv, "n_distinct_verified": len(solutions),
        "solutions": solutions, "identifiability": ident, "predictions": preds, "frozen": frozen_check,
    }


def _stats(xs: list[float], paper) -> dict:
    if not xs:
        return {"n": 0, "median": None, "min": None, "max": None, "paper": paper}
    return {"n": len(xs), "median": float(np.median(xs)), "min": float(min(xs)), "max": float(max(xs)),
            "paper": paper}


def overlay_text(name: str, solution: dict, space: FitSpace, parameters: Mapping, cases: Mapping) -> str:
    """The config overlay (YAML) of one solution, a whole frozen vehicle (:mod:`railhunt.identify.frozen`): run
    name, the free parameters (tagged ``ident``, six significant digits), then every other parameter but the
    shared ones and every case damping as the fit had them (exactly, with their own tags)."""
    speeds = ", ".join(f"{k} = {v:.2f}" for k, v in solution["speeds_kmh"].items())
    L = [f"# Identified vehicle {name}: the unprinted parameters and k_creep fitted to the paper's linear-creep",
         "# critical speeds only; every other number is a prediction. The linear stage gives (km/h):",
         f"# {speeds}.",
         f"# Written by `snakemake identify_fit` (solution rank {solution['rank']}, start {solution['start']}).",
         "# The fitted values, then every other value as the fit had them: an edit of the config leaves this",
         f"# vehicle as it was fitted. The flange's {', '.join(frozen_mod.SHARED)}, which no linear critical speed",
         "# depends on, are the config's.",
         f"#   snakemake --configfile config/identified/{name}.yaml   runs the whole pipeline on it",
         f"run: {name}", "parameters:"]
    for k in space.keys:
        unit = parameters[k].get("unit", "")
        L.append(f"  {k}: {{value: {frozen_mod.yaml_number(solution['values'][k], 6)}, source: {SOURCE}}}   # "
                 f"{unit}; baseline {frozen_mod.yaml_number(float(parameters[k]['value']), 6)}")

    def entry(k, e):
        return f"{k}: {{value: {frozen_mod.yaml_number(e['value'])}, source: {e['source']}}}"

    L += [f"  {entry(k, e)}" for k, e in parameters.items() if k not in space.keys and k not in frozen_mod.SHARED]
    L.append("cases:")
    for c, entries in cases.items():
        L.append(f"  {c}:")
        L += [f"    {entry(k, e)}" for k, e in entries.items() if k != "description"]
    return "\n".join(L) + "\n"


def run_order(summary: dict, n: int) -> list[dict]:
    """The first ``n`` verified solutions in run order (nearest the baseline, then the most different)."""
    return summary["solutions"][:n]
