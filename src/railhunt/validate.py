"""Validation of the asymptotic branches against direct integration of the full model.

Kim & Seok (2010), Sec. 6.2: a steady state of the modulation equations is a limit cycle of the vehicle; its
reconstruction (Eq. 36a) is used as the initial state of a direct integration of the full 62-state model,
which must stay on a stable cycle and leave an unstable one. Here:

* :func:`crossings` - the steady states of a branch table at a given speed (linear interpolation between
  the rows that bracket it), refined by Newton at that speed (:func:`refine`);
* :func:`initial_state` - the physical state at phase zero of the k-th reconstruction;
* :func:`check` - integrate from it for ``check_s`` and classify: the motion **stays** when its final
  lateral amplitudes (all four wheelsets) are within ``stay_tol_rel`` of the start's and it has not settled
  to the equilibrium; otherwise it **leaves**. The predicted stability *held* when a stable point stays or
  an unstable one leaves;
* :func:`table1` - the paper's Table 1: at given speeds every stable cycle of the first and second
  approximations, its y_max from each and from direct integration started on it, and the percent errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from typing import TYPE_CHECKING

from . import continuation as ct
from . import dofs
from .params import sample_speeds
from .settings import from_section

if TYPE_CHECKING:
    from .simulate import CycleSettings

# the steady states (sympy) and the integrators (numba) are imported where they are used: the table helpers
# (crossings, pick_examples, relative_speeds, ...) serve the compare and figure jobs, which need neither

WHEELSETS = dofs.WHEELSETS
#: branch-table rows at a bifurcation: the continuation's marginal kinds and the two that railhunt.branches.analyse
#: relabels them to; their ``stable`` flag is the rounding of a zero eigenvalue
BIFURCATION_POINT_TYPES = ct.MARGINAL_POINT_TYPES + ("fold_degenerate", "hopf_eq")


@dataclass(frozen=True)
class ValidateSettings:
    """Config section ``validate`` (units in the names)."""

    order: int = 2
    check_s: float = 30.0
    stay_tol_rel: float = 0.15
    sample_step_kmh: float = 25.0
    newton_tol: float = 1e-7

    @classmethod
    def from_config(cls, d: dict) -> ValidateSettings:
        """From the ``validate`` section (``examples`` and ``table1`` are the figure's and Table 1's)."""
        return from_section(cls, d, "validate", skip=("examples", "table1"))


def problems_by_order(model, p, modes_path, expansion: dict, branch_settings, orders) -> dict:
    """``{k: steady problems of the k-th approximation}`` from the expansion stage's tracked modes (modes.npz)."""
    from . import branches
    from .multiscale import stage

    systems, _ = stage.systems_from_table(model, p, dict(np.load(modes_path)), expansion)
    return {k: branches.steady_problems(systems, k, branch_settings) for k in orders}


# --------------------------------------------------------------------------- steady states at a speed
def crossings(rows: list[dict], v_kmh: float, stable: bool | None = None) -> list[dict]:
    """Steady states of a branch table at speed ``v_kmh``: one per segment of a piece that brackets it.

    Rows are consecutive points of a continuation (same branch and piece); a segment whose two ends differ in
    stability is skipped (a special point lies inside it). A segment that ends at a bifurcation row
    (:data:`BIFURCATION_POINT_TYPES`) has the stability of its other end: the flag of the
    bifurcation row itself is the rounding of a zero eigenvalue. ``theta`` is interpolated on the shorter arc.
    """
    out = []
    for a, b in zip(rows[:-1], rows[1:]):
        if (a["branch"], a["piece"]) != (b["branch"], b["piece"]):
            continue
        if "failed" in (a["point_type"], b["point_type"]):
            continue
        ends = {r["stable"] for r in (a, b) if r["point_type"] not in BIFURCATION_POINT_TYPES}
        ends = ends or {a["stable"], b["stable"]}
        if len(ends) > 1:
            continue
        (seg_stable,) = ends
        va, vb = a["v_kmh"], b["v_kmh"]
        if not (min(va, vb) <= v_kmh <= max(va, vb)) or va == vb:
            continue
        if stable is not None and seg_stable != stable:
            continue
        s = (v_kmh - va) / (vb - va)
        dth = math.remainder(b["theta"] - a["theta"], 2 * math.pi)
        out.append({
            "v_kmh": float(v_kmh), "branch": a["branch"], "piece": a["piece"], "chart": a["chart"],
            "stable": bool(seg_stable), "a1": a["a1"] + s * (b["a1"] - a["a1"]),
            "a2": a["a2"] + s * (b["a2"] - a["a2"]), "theta": a["theta"] + s * dth,
            "y_max_m": a["y_max_m"] + s * (b["y_max_m"] - a["y_max_m"]),
        })
    return out


def refine(problems: dict, pt: dict, tol: float = 1e-7) -> dict:
    """Newton at the point's speed from the interpolated guess; the result carries the monitor y_max."""
    sp = problems[pt["chart"]]
    from .multiscale import steady

    u0 = steady.polar_to_chart(pt["a1"], pt["a2"], pt["theta"], pt["chart"])
    pr = sp.problem(len(u0))
    out = dict(pt)
    try:
        u, info = ct.newton(pr, u0, pt["v_kmh"], tol=tol, xtol=1e-7)
        out["refined"] = True
        out["newton_residual"] = float(info["residual"])
    except ct.ContinuationError as e:
        u = u0
        out["refined"] = False
        out["newton_error"] = str(e)[:300]
    a1, a2, th = steady.chart_to_polar(u, pt["chart"])
    out.update(a1=float(a1), a2=float(a2), theta=float(th), u=u.tolist(),
               y_max_m=float(sp.monitor(u, pt["v_kmh"])))
    return out


def reconstruction(problems: dict, pt: dict, order: int):
    """The ``order``-th reconstruction (Eq. 36a) of a refined point: its ModalSystem and the physical states
    (N phase points, 62) over one period, equilibrium included."""
    sp = problems[pt["chart"]]
    ex = sp.expansion(pt["v_kmh"], order)
    t = ex.terms(sp.amplitudes(np.asarray(pt["u"], float)), order)
    return ex.sys, ex.sys.info["x_eq"][None, :] + ex.sys.physical(ex.modal_series(t, order))


def initial_state(problems: dict, pt: dict, order: int) -> tuple[np.ndarray, dict]:
    """Physical state (62) at phase zero of the ``order``-th reconstruction, and its wheelset amplitudes."""
    sysm, X = reconstruction(problems, pt, order)
    x_eq = sysm.info["x_eq"]
    amps = {ws: float(np.abs(X[:, dofs.q_index(f"y_{ws}")] - x_eq[dofs.q_index(f"y_{ws}")]).max()) for ws in WHEELSETS}
    return X[0].copy(), amps


# --------------------------------------------------------------------------- direct integration
def modal_amplitudes(sysm, x_eq: np.ndarray, t: np.ndarray, x: np.ndarray, period: float) -> np.ndarray:
    """First-harmonic amplitudes A_n (b = +1 modes) of a simulated motion, over whole periods at its end.

    ``xi_n(t) = chi_n^T (x(t) - x_eq)``, ``A_n = mean(xi_n e^{-i omega t})`` with ``omega = 2 pi / period``
    (the same A_n = a_n e^{i theta_n} / 2 as Eq. 21b).
    """
    xi = sysm.chi_sel_T @ (np.asarray(x) - x_eq[None, :]).T
    if not (period and np.isfinite(period) and period > 0):
        return xi[:, -1]  # no period (settled, or no cycle resolved): the final state's modal coordinates
    n = int((t[-1] - t[0]) // period)
    if n < 1:
        return np.abs(xi[:, -1]) + 0j
    m = t >= t[-1] - n * period
    w = 2 * np.pi / period
    return np.mean(xi[:, m] * np.exp(-1j * w * t[m])[None, :], axis=1)


def phase_distance(A: np.ndarray, B: np.ndarray) -> float:
    """min over a common phase c of |A e^{ic} - B| (steady states are defined up to a time shift)."""
    A, B = np.asarray(A, complex), np.asarray(B, complex)
    return float(np.sqrt(max(np.vdot(A, A).real + np.vdot(B, B).real - 2 * abs(np.vdot(A, B)), 0.0)))


def amplitudes_of(pt: dict) -> np.ndarray:
    """A_n of a table point: (a1 e^{i theta-hat} / 2, a2 / 2) (theta_2 = 0, Eq. 21b)."""
    return np.array([0.5 * pt["a1"] * np.exp(1j * pt["theta"]), 0.5 * pt["a2"]])


#: how a branch point is judged (:func:`check`); validation.json carries this text
CRITERION = (
    "The motion's final first-harmonic modal amplitudes are compared (up to a common phase) with those of every "
    "predicted steady state at this speed (``neighbours``, the start among them) and with the equilibrium: it "
    "**stays** when the start is the nearest. Comparing modal amplitudes rather than y_max separates the "
    "approximation's error in amplitude (up to ~17 % on flange-contact branches) from a move to another "
    "attractor. An unstable start whose nearest other state is a stable one within 5 % cannot be told apart "
    "from it: \"indistinguishable\", excluded from the fractions."
)


def check(model, p, pt: dict, x0: np.ndarray, amps0: dict, sim: CycleSettings, vs: ValidateSettings, c=None,
          neighbours: list[dict] = (), sysm=None) -> tuple[dict, object]:
    """Integrate the full model from ``x0`` at the point's speed and classify: stays, leaves, indistinguishable.

    The criterion is :data:`CRITERION` (also written into validation.json). Returns the verdict (a JSON-able
    dict) and the simulation (:class:`railhunt.simulate.limitcycle.CycleResult`; None if it diverged).
    """
    from .simulate import SimulationError, run_to_cycle

    try:
        r = run_to_cycle(model, p, pt["v_kmh"], x0, sim, c=c, t_max_s=vs.check_s,
                         label=f"validation at {pt['v_kmh']:.2f} km/h")
    except SimulationError as e:
        return {"status": "diverged", "error": str(e), "verdict": "leaves", "stays": False,
                "held": not pt["stable"]}, None
    final = {ws: float(r.amp_m[ws]) for ws in WHEELSETS}
    ref = max(amps0.values())
    dev = max(abs(final[ws] - amps0[ws]) for ws in WHEELSETS) / ref if ref > 0 else math.inf
    out = {"status": r.status, "t_end_s": float(r.t_end), "amp_start_m": amps0, "amp_final_m": final,
           "rel_change": float(dev),
           "y_max_sim_m": float(r.amp_m["w11"] + abs(r.y_ref)) if np.isfinite(r.amp_m["w11"]) else None,
           "period_s": float(r.period_s) if r.period_s is not None and np.isfinite(r.period_s) else None}
    # the amplitude criterion: amplitudes within stay_tol_rel of the start, not settled
    stays_amp = r.status != "equilibrium" and dev <= vs.stay_tol_rel
    if sysm is None:
        out.update(verdict="stays" if stays_amp else "leaves", stays=bool(stays_amp),
                   held=bool(stays_amp == pt["stable"]))
        return out, r
    A_sim = modal_amplitudes(sysm, sysm.info["x_eq"], r.tail_t, r.tail_x, r.period_s)
    A0 = amplitudes_of(pt)
    cands = [("equilibrium", np.zeros(2, complex), True)] + [
        (f"branch {q['branch']} {'stable' if q['stable'] else 'unstable'} y_max {q['y_max_m'] * 1e3:.2f} mm",
         amplitudes_of(q), q["stable"]) for q in neighbours if q is not pt]
    d_start = phase_distance(A_sim, A0)
    d_other = [phase_distance(A_sim, Aq) for _, Aq, _ in cands]
    k = int(np.argmin(d_other))
    stays = d_start <= d_other[k]
    scale = max(np.linalg.norm(A0), 1e-12)
    close = [(name, st) for (name, Aq, st) in cands[1:] if phase_distance(A0, Aq) < 0.05 * scale and st]
    if stays and not pt["stable"] and close:
        verdict, held = "indistinguishable", None
    else:
        verdict, held = ("stays" if stays else "leaves"), bool(stays == pt["stable"])
    out.update(verdict=verdict, stays=bool(stays), held=held, modal_amplitudes_sim=[[z.real, z.imag] for z in A_sim],
               stays_amplitude=bool(stays_amp), held_amplitude=bool(stays_amp == pt["stable"]),
               distance_to_start_rel=d_start / scale,
               nearest_other=cands[k][0], distance_to_nearest_other_rel=d_other[k] / scale)
    return out, r


@dataclass
class StabilityCheck:
    """Result of :func:`stability_check`: ``summary`` (JSON, :meth:`to_json`) and, per checked point, the
    simulated (t, y_w11, dy_w11) (None where the integration diverged)."""

    summary: dict
    trajectories: list

    def to_json(self) -> dict:
        return dict(self.summary)


def stability_check(model, p, rows, problems, sim: CycleSettings, vs: ValidateSettings, v_range, log=None,
                    watch=None) -> StabilityCheck:
    """Every branch crossing of the sample speeds, integrated from its reconstruction; the fraction that held.

    ``status``: ``complete``, ``no_points`` (no branch crosses a sampled speed) or ``budget_exhausted``
    (``watch``, :class:`railhunt.stagelog.Watch`: the points checked before the budget was spent), with
    ``reason``.
    """
    from .stagelog import progress

    c = model.coefficients(p)
    points, traj = [], []
    speeds = sample_speeds(v_range, vs.sample_step_kmh)
    for v in progress(speeds, "validate: sampled speeds"):
        if watch is not None and watch.over():
            break
        here = [refine(problems, pt, vs.newton_tol) for pt in crossings(rows, float(v))]
        for pt in here:
            if watch is not None:
                watch.note(f"{v:.1f} km/h, branch {pt['branch']}: integrating the full model for {vs.check_s:g} s "
                           f"from the reconstructed steady state ({len(points)} points checked)")
                if watch.over():
                    break
            x0, amps0 = initial_state(problems, pt, vs.order)
            sysm = problems[pt["chart"]].expansion(pt["v_kmh"], vs.order).sys  # cached: built by initial_state
            res, r = check(model, p, pt, x0, amps0, sim, vs, c=c, neighbours=here, sysm=sysm)
            traj.append(None if r is None else (r.traj.t, r.traj["y_w11"], r.traj["d_y_w11"]))
            pt.update(res)
            points.append(pt)
            if log:
                log(f"{v:.1f} km/h branch {pt['branch']}: predicted {'stable' if pt['stable'] else 'unstable'}, "
                    f"{pt['verdict']} ({pt['status']}, nearest other: {pt.get('nearest_other')})")
    judged = [pt for pt in points if pt["held"] is not None]
    st = [pt for pt in judged if pt["stable"]]
    un = [pt for pt in judged if not pt["stable"]]
    frac = lambda xs: sum(q["held"] for q in xs) / len(xs) if xs else None  # noqa: E731
    if watch is not None and watch.exhausted_at is not None:
        status, reason = "budget_exhausted", f"{watch.reason()}; {len(points)} points checked"
    elif not points:
        status, reason = "no_points", (f"no branch point at the sampled speeds {speeds.tolist()} km/h (every "
                                       f"{vs.sample_step_kmh:g} km/h in {v_range[0]:g}-{v_range[1]:g})")
    else:
        status, reason = "complete", f"every branch point at the {speeds.size} sampled speeds checked"
    return StabilityCheck({
        "status": status, "reason": reason,
        "points": points, "n_points": len(points), "n_judged": len(judged),
        "n_indistinguishable": len(points) - len(judged), "n_held": sum(q["held"] for q in judged),
        "fraction_held": frac(judged), "fraction_held_stable": frac(st), "fraction_held_unstable": frac(un),
        "n_stable": len(st), "n_unstable": len(un),
        "fraction_held_amplitude_criterion": (sum(q["held_amplitude"] for q in points if "held_amplitude" in q)
                                              / len(points)) if points else None,
        "criterion": CRITERION,
    }, traj)


@dataclass
class Validation:
    """Result of :func:`run`: ``summary`` (validation.json, :meth:`to_json`) and ``arrays`` (the example
    trajectories of Figs. 5 and 6 and the approximations' cycles at the hunting speed for Fig. 4)."""

    summary: dict
    arrays: dict

    def to_json(self) -> dict:
        return dict(self.summary)


def run(model, p, problems_k: dict, rows_k: dict, sim: CycleSettings, vs: ValidateSettings, v_range, v_cr: float,
        ramp: dict, bifurcations: dict, n_examples: int = 3, hopf_spectrum=None, log=None, watch=None) -> Validation:
    """The validate stage for one case and creep law.

    ``problems_k``, ``rows_k``, ``bifurcations``: per order k, the steady problems, the branch table and the
    bifurcation summary; ``ramp``: the ramp stage's summary; ``hopf_spectrum``: optional (f_hz, db, freq_hz) of
    the simulation at the Hopf point. Runs :func:`stability_check` at order ``vs.order`` (``watch``: its budget),
    picks the examples, reconstructs each order's largest stable cycle just below ``v_cr`` and gathers the
    nonlinear critical speeds of the approximations and the ramp.
    """
    chk = stability_check(model, p, rows_k[vs.order], problems_k[vs.order], sim, vs, v_range,
                          log=log.info if log else None, watch=watch)
    summary = chk.to_json()
    if log and summary["status"] != "complete":
        log.warning("stability check %s: %s", summary["status"], summary["reason"])
    ex_idx = pick_examples(summary["points"], n_examples)
    arrays = {}
    for kind, idx in ex_idx.items():
        for n, i in enumerate(idx):
            if chk.trajectories[i] is not None:
                t, y, dy = chk.trajectories[i]
                arrays[f"{kind}{n}_t"], arrays[f"{kind}{n}_y"], arrays[f"{kind}{n}_dy"] = t, y, dy
    arrays["approx_v_kmh"] = v_cr
    for k in rows_k:
        cur = cycle_curve(problems_k[k], rows_k[k], v_cr - 1e-6, k, vs.newton_tol)
        if cur is not None:
            arrays[f"approx{k}_y"], arrays[f"approx{k}_dy"] = cur[0], cur[1]
    v_nl = {"ramp_kmh": ramp["v_nl_kmh"], "ramp_bisect_kmh": ramp["v_nl_bisect_kmh"]}
    for k in rows_k:
        v_nl[f"order{k}_kmh"] = bifurcations[k]["v_nl_kmh"]
    out = {"order": vs.order, "stability": summary, "examples": ex_idx, "v_nl": v_nl}
    if hopf_spectrum is not None:
        f_hz, db, freq = hopf_spectrum
        out["fundamental_above_harmonics_db"] = spectrum_margin_db(f_hz, db, freq)
    if log:
        log.info("stability held at %s of %d points; v_nl %s", summary["fraction_held"], summary["n_points"], v_nl)
    return Validation(out, arrays)


# --------------------------------------------------------------------------- Table 1
def relative_speeds(speeds_kmh, paper_v_nl: float, paper_v_cr: float, v_nl: float, v_cr: float) -> list[float]:
    """The speeds at the same relative place between our v_nl and v_cr as the paper's between its own."""
    return [v_nl + (s - paper_v_nl) / (paper_v_cr - paper_v_nl) * (v_cr - v_nl) for s in speeds_kmh]


def cycle_distance(q: dict, ref: dict) -> float:
    """Distance of two table points' complex modal amplitudes (:func:`amplitudes_of`), up to a common phase
    (:func:`phase_distance`), relative to those of ``ref``."""
    A = amplitudes_of(ref)
    return phase_distance(amplitudes_of(q), A) / max(float(np.linalg.norm(A)), 1e-12)


def distinct_cycles(cycles: list[dict], tol_rel: float = 1e-6) -> list[dict]:
    """The cycles without repeats: where two pieces of a branch overlap, one cycle crosses the speed on both
    (:func:`cycle_distance` within ``tol_rel``; the first is kept)."""
    out: list[dict] = []
    for q in cycles:
        if all(cycle_distance(k, q) > tol_rel for k in out):
            out.append(q)
    return out


def pair_cycles(second: list[dict], first: list[dict], tol_rel: float = 0.25) -> list[tuple]:
    """Pairs (q1, q2) of the same stable cycle in the first and second approximations at one speed.

    Two cycles are the same when their complex modal amplitudes differ by at most ``tol_rel`` of the second's
    (:func:`cycle_distance`). The phase difference of the two modes
    is part of the comparison: two cycles with the same a1 and a2, one in phase and one in antiphase, are different
    cycles (y_max 11.7 and 0.2 mm in one identified vehicle). Each cycle is paired at most once, nearest pairs
    first. Returns the second's cycles in their order (q1 None where none matches), then the first's unpaired ones
    (q2 None).
    """
    cand = [(cycle_distance(q1, q2), i2, i1) for i2, q2 in enumerate(second) for i1, q1 in enumerate(first)]
    match: dict = {}
    used1: set = set()
    for d, i2, i1 in sorted(cand):
        if d <= tol_rel and i2 not in match and i1 not in used1:
            match[i2] = i1
            used1.add(i1)
    pairs = [(first[match[i2]] if i2 in match else None, q2) for i2, q2 in enumerate(second)]
    return pairs + [(q1, None) for i1, q1 in enumerate(first) if i1 not in used1]


def table1(model, p, rows_by_order: dict, problems_by_order: dict, speeds: list[tuple[str, float]],
           sim: CycleSettings, vs: ValidateSettings, log=None) -> list[dict]:
    """Rows of Table 1: every stable cycle of the first and second approximations at each speed.

    ``speeds``: (label, v_kmh). Each stable cycle of the second approximation is paired with the same cycle of
    the first (:func:`pair_cycles`: complex modal amplitudes, the modes' phase difference included, one to one);
    a cycle only one approximation finds is reported with the other's columns empty ("not found"). The direct
    integration starts on the second-order reconstruction (the first-order one where only order 1 finds the
    cycle) and runs to convergence.
    """
    from .simulate import SimulationError, run_to_cycle

    c = model.coefficients(p)
    out = []
    for label, v in speeds:
        found = {k: distinct_cycles([refine(problems_by_order[k], pt, vs.newton_tol)
                                     for pt in crossings(rows_by_order[k], v, True)]) for k in (1, 2)}
        pairs = pair_cycles(found[2], found[1])
        for n, (q1, q2) in enumerate(pairs, 1):
            start = q2 if q2 is not None else q1
            order = 2 if q2 is not None else 1
            x0, amps0 = initial_state(problems_by_order[order], start, order)
            try:
                r = run_to_cycle(model, p, v, x0, sim, c=c, label=f"Table 1 at {v:.2f} km/h")
                y_sim = float(r.amp_m["w11"] + abs(r.y_ref)) if r.status != "equilibrium" else 0.0
                status = r.status
            except SimulationError as e:
                y_sim, status = None, f"diverged: {e}"  # an empty cell; sim_status says why
            row = {"speed": label, "v_kmh": float(v), "cycle": n, "sim_status": status, "y_max_sim_m": y_sim,
                   "branch_order2": q2["branch"] if q2 else "", "branch_order1": q1["branch"] if q1 else ""}
            for k, q in ((1, q1), (2, q2)):
                key = "first" if k == 1 else "second"
                if q is None:
                    row[f"y_max_{key}_m"] = ""
                    row[f"err_{key}_pct"] = ""
                    row[f"note_{key}"] = "not found by this approximation"
                else:
                    row[f"y_max_{key}_m"] = q["y_max_m"]
                    # no error relative to no cycle (diverged, or settled to the equilibrium): an empty cell
                    row[f"err_{key}_pct"] = 100.0 * (q["y_max_m"] - y_sim) / y_sim if y_sim else None
                    row[f"note_{key}"] = "" if q.get("refined", False) else "Newton failed: interpolated state"
            out.append(row)
            if log:
                log(f"Table 1 {label} {v:.2f} km/h cycle {n}: sim {y_sim} m ({status}), order 1 "
                    f"{row['y_max_first_m']}, order 2 {row['y_max_second_m']}")
        if not pairs:
            out.append({"speed": label, "v_kmh": float(v), "cycle": 0, "sim_status": "no stable cycle predicted",
                        "y_max_sim_m": "", "branch_order2": "", "branch_order1": "", "y_max_first_m": "",
                        "err_first_pct": "", "note_first": "no stable cycle", "y_max_second_m": "",
                        "err_second_pct": "", "note_second": "no stable cycle"})
    return out


TABLE1_COLUMNS = ("speed", "v_kmh", "cycle", "y_max_sim_m", "sim_status", "y_max_first_m", "err_first_pct",
                  "note_first", "y_max_second_m", "err_second_pct", "note_second", "branch_order1", "branch_order2")


def cycle_curve(problems: dict, rows: list[dict], v_kmh: float, order: int, tol: float = 1e-7):
    """(y_w11, dy_w11) over one period of the largest stable cycle of a branch table at ``v_kmh``; None if none."""
    cands = [refine(problems, pt, tol) for pt in crossings(rows, v_kmh, True)]
    if not cands:
        return None
    pt = max(cands, key=lambda q: q["y_max_m"])
    _, X = reconstruction(problems, pt, order)
    y, dy = X[:, dofs.Y_W11], X[:, dofs.DY_W11]
    return np.r_[y, y[:1]], np.r_[dy, dy[:1]], pt


def pick_examples(points: list[dict], n: int = 3) -> dict:
    """Indices of ``n`` stable and ``n`` unstable checked points for the paper's Figs. 5 and 6.

    Spread over the available points (sorted by speed, then y_max), preferring distinct branches.
    """
    out = {}
    for kind, want in (("stable", True), ("unstable", False)):
        idx = [i for i, q in enumerate(points)
               if q["stable"] == want and q.get("status") != "diverged" and q.get("held") is not None]
        idx.sort(key=lambda i: (points[i]["v_kmh"], points[i]["y_max_m"]))
        if len(idx) <= n:
            out[kind] = idx
            continue
        chosen, seen = [], set()
        for k in np.linspace(0, len(idx) - 1, 4 * n).round().astype(int):
            i = idx[k]
            if points[i]["branch"] not in seen or len(seen) >= len({points[j]["branch"] for j in idx}):
                chosen.append(i)
                seen.add(points[i]["branch"])
            if len(chosen) == n:
                break
        for i in idx:  # fill up if the distinct-branch preference left gaps
            if len(chosen) == n:
                break
            if i not in chosen:
                chosen.append(i)
        out[kind] = sorted(chosen, key=lambda i: points[i]["v_kmh"])
    return out


def spectrum_margin_db(f_hz: np.ndarray, db: np.ndarray, f0_hz: float, n_harm: int = 5) -> float:
    """Level of the fundamental above the largest of the harmonics 2..n_harm (dB), peaks within +/-10 %."""

    def peak(f):
        m = (f_hz > 0.9 * f) & (f_hz < 1.1 * f)
        return float(db[m].max()) if m.any() else -np.inf

    fund = peak(f0_hz)
    higher = max(peak(k * f0_hz) for k in range(2, n_harm + 1))
    return fund - higher
