"""The `orbits` stage for one case and creep law: branches of hunting cycles of the full model.

:func:`run_orbits` starts one branch at the Hopf point (:func:`.start.hopf_start`)
and one at the cycle the simulation settles to above the linear critical speed
(:func:`.start.simulate_cycle`), continues them in speed (:func:`.branch.follow`),
and returns the table rows, the JSON summary (nonlinear critical speed from the
folds, special points, convergence and validation facts) and per-point arrays.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..model.bound import first_use
from ..stagelog import Watch
from . import shooting as sh
from . import start as st_
from .branch import OrbitBranch, OrbitPoint, OrbitSettings, detect, follow, make_point
from .system import OrbitSystem, vehicle_system

#: the columns of orbits.csv, in order
COLUMNS = ("v_kmh", "period_s", "y_max_m", "stable", "max_abs_multiplier", "point_type", "branch")
#: leading non-trivial multipliers kept per point in orbits.npz
N_MU = 6


def continuation_settings(settings: dict, v_cr_kmh: float) -> OrbitSettings:
    """:class:`OrbitSettings` from the config's ``orbits`` section (speed window relative to v_cr)."""
    c = dict(settings["continuation"])
    lo, hi = settings["speed_window_kmh"]
    return OrbitSettings(
        ds=c["ds"], ds_min=c["ds_min"], ds_max=c["ds_max"], max_points=c["max_points"], max_turn=c["max_turn"],
        tol=c["tol"], max_iter=c["max_iter"], neutral_tol=settings["neutral_tol"],
        v_min_kmh=v_cr_kmh + lo, v_max_kmh=v_cr_kmh + hi,
        amp_min_m=settings["amplitude_min_m"], amp_max_m=settings["amplitude_max_m"],
        stall_iter=int(c.get("stall_iter", 0)),
    )


def point_type(pt: OrbitPoint, neutral_tol: float) -> str:
    """The CSV label of a point: its special kind, or ``neutral`` for a regular point with |mu|max = 1."""
    if pt.kind == "regular" and pt.stability(neutral_tol) == "neutral":
        return "neutral"
    return pt.kind


def _row(pt: OrbitPoint, branch: str, neutral_tol: float) -> dict:
    return {
        "v_kmh": pt.v_kmh, "period_s": pt.cycle.T, "y_max_m": pt.y_max,
        "stable": pt.stability(neutral_tol) == "stable", "max_abs_multiplier": pt.floquet.max_abs,
        "point_type": point_type(pt, neutral_tol), "branch": branch,
    }


def _on_branch(system: OrbitSystem, pt: OrbitPoint, br: OrbitBranch, st: OrbitSettings, tol: float = 1e-6):
    """Whether the cycle ``pt`` lies on branch ``br``: corrected at pt's speed from the nearest segment.

    Returns ``(joined, distance)`` with distance the scaled max-norm gap between ``pt``
    and the cycle on ``br`` at the same speed (inf if no segment spans that speed).
    """
    best = np.inf
    pts = br.points
    r = sh.unit_row(system, -1)  # fix the speed at pt's
    for a, b in zip(pts[:-1], pts[1:]):
        Va, Vb = a.cycle.V, b.cycle.V
        if not (min(Va, Vb) <= pt.cycle.V <= max(Va, Vb)) or Va == Vb:
            continue
        w = (pt.cycle.V - Va) / (Vb - Va)
        guess = a.u + w * (b.u - a.u)
        if np.max(np.abs(guess - pt.u)) > 50 * st.ds_max:
            continue
        try:
            cyc = sh.correct(system, guess, r, float(pt.u[-1]), N=pt.cycle.N, tol=st.tol, max_iter=3 * st.max_iter,
                             stall_iter=st.stall_iter)
        except sh.ShootingError:
            continue
        best = min(best, float(np.max(np.abs(cyc.u - pt.u))))
    return best < tol, best


def equilibrium_hopf(system: OrbitSystem, v_kmh: float, omega: float, half_width_kmh: float = 5.0,
                     tol_kmh: float = 1e-4):
    """A Hopf point of the equilibrium near ``v_kmh``: Re lambda(V) = 0 of the eigenvalue nearest i omega.

    Brent's method on the real part of the eigenvalue of dF/dx at the equilibrium whose
    imaginary part is nearest ``omega`` (rad/s). Returns ``(v_kmh, omega)`` or None
    without a sign change within ``half_width_kmh``.
    """
    from scipy.optimize import brentq

    J = np.empty((system.n, system.n))

    def lam(v):
        system.jac(np.ascontiguousarray(system.reference(v / 3.6)), system.c, v / 3.6, J)
        ev = np.linalg.eigvals(J)
        return ev[np.argmin(np.abs(ev - 1j * omega))]

    lo, hi = v_kmh - half_width_kmh, v_kmh + half_width_kmh
    if lam(lo).real * lam(hi).real > 0:
        return None
    v = brentq(lambda x: lam(x).real, lo, hi, xtol=tol_kmh)
    return float(v), float(lam(v).imag)


def _branch_stats(br: OrbitBranch) -> dict:
    it = np.array([q.cycle.iterations for q in br.points])
    res = np.array([q.cycle.residual for q in br.points])
    triv = np.array([abs(q.floquet.trivial - 1.0) for q in br.points])
    return {
        "n_points": len(br.points), "end_reason": br.end_reason, "rejected_steps": br.rejected,
        "v_min_kmh": min(q.v_kmh for q in br.points), "v_max_kmh": max(q.v_kmh for q in br.points),
        "y_max_max_m": max(q.y_max for q in br.points),
        "newton_iterations_median": float(np.median(it)), "newton_iterations_max": int(it.max()),
        "monodromy_evaluations": int(sum(q.cycle.jac_evals for q in br.points)),
        "final_residual_max": float(res.max()), "trivial_multiplier_max_deviation": float(triv.max()),
        "trivial_multiplier_max_deviation_regular": float(max(
            [abs(q.floquet.trivial - 1.0) for q in br.points if q.kind not in ("fold", "branch_point")] or [0.0])),
        "flow_invariance_max": float(max(q.floquet.invariance for q in br.points)),
        "failures": br.failures,
    }


def _special(pt: OrbitPoint, branch: str) -> dict:
    mu = pt.floquet.mu
    info = {k: v for k, v in pt.info.items() if k not in ("order",)}
    return {
        "kind": pt.kind, "branch": branch, "v_kmh": pt.v_kmh, "period_s": pt.cycle.T, "y_max_m": pt.y_max,
        "max_abs_multiplier": pt.floquet.max_abs, "leading_multiplier": [float(mu[0].real), float(mu[0].imag)],
        "trivial_multiplier": [pt.floquet.trivial.real, pt.floquet.trivial.imag], **info,
    }


def relocate_fold(system: OrbitSystem, br: OrbitBranch, fold: OrbitPoint, st: OrbitSettings, dt_factor: float = 0.5):
    """The fold of ``br`` recomputed with the RK4 step scaled by ``dt_factor`` (a discretisation check).

    The fold's neighbours on the branch are re-corrected at their speeds with the finer
    step; the fold between them is located as in :func:`.branch.detect`. Returns the
    fold point or None.
    """
    i = next(k for k, q in enumerate(br.points) if q is fold)
    a, b = br.points[i - 1], br.points[i + 1]
    fine = replace(system, dt_max=system.dt_max * dt_factor)
    r = sh.unit_row(system, system.amp_index)  # the amplitude is monotone through a fold of the hunting branch
    pts = []
    for q in (a, b):
        cyc = sh.correct(fine, q.u, r, float(r @ q.u), N=fine.steps(q.cycle.T), tol=st.tol, max_iter=3 * st.max_iter,
                         stall_iter=st.stall_iter)
        pts.append(make_point(fine, cyc, r * np.sign(b.u[system.amp_index] - a.u[system.amp_index])))
    for sp in detect(fine, pts[0], pts[1], st, r):
        if sp.kind == "fold":
            return sp
    return None


def multiplier_check(system: OrbitSystem, pt: OrbitPoint, periods: int, eps: float) -> dict:
    """Direct-simulation check of the leading Floquet multiplier of ``pt``.

    Perturbs the cycle's start along the (real part of the) leading non-trivial
    eigenvector by ``eps`` (scaled max-norm) and integrates ``periods`` periods with the
    shooting's own discrete flow. The stroboscopic deviations, projected along the flow
    direction F(x0) onto the phase section (the projection under which the non-trivial
    multipliers are eigenvalues, so a phase drift along the cycle does not count), grow
    like ``|mu|^k``: the measured rate is the least-squares slope of their logarithm.
    """
    fl = pt.floquet
    v = np.real(fl.vectors[:, 0])
    if np.max(np.abs(v / system.x_scale)) < 1e-3 * np.max(np.abs(fl.vectors[:, 0] / system.x_scale)):
        v = np.imag(fl.vectors[:, 0])
    v = v / np.max(np.abs(v / system.x_scale))
    cyc = pt.cycle
    f = np.empty(system.n)
    system.rhs(np.ascontiguousarray(cyc.x0), system.c, cyc.V, f)
    k = system.phase_index

    def proj(d):
        return d - f * (d[k] / f[k])

    x = cyc.x0 + eps * v
    rec = np.empty((cyc.N + 1, system.n))
    dist = []
    for _ in range(periods):
        x, _ = system.kern.flow_period(x, cyc.T, cyc.V, system.c, cyc.N, system.rowptr, system.col, rec, system.events,
                                    system.contact_substeps)
        dist.append(float(np.max(np.abs(proj(x - cyc.x0) / system.x_scale))))
    kk = np.arange(periods + 1)
    logd = np.log(np.concatenate([[eps], dist]))
    rate = float(np.exp(np.polyfit(kk, logd, 1)[0]))
    return {"v_kmh": pt.v_kmh, "stable": pt.stability(1e-6) == "stable", "max_abs_multiplier": fl.max_abs,
            "leading_multiplier": [float(fl.mu[0].real), float(fl.mu[0].imag)], "periods": periods,
            "eps_scaled": eps, "distance_scaled": dist, "measured_rate": rate}


class _Skipped(Exception):
    """A part of the stage not run because the budget is spent."""


def outcome(v_nl, branches: dict, st: OrbitSettings, watch: Watch, n_points: int) -> tuple[str, str]:
    """``status`` and ``reason`` of the stage's v_nl: ``found``, ``not_found`` or ``budget_exhausted``."""
    ends = "; ".join(f"branch {name} ended by {br.end_reason}" for name, br in branches.items())
    if watch.exhausted_at is not None:
        got = f"the lowest fold found so far is {v_nl:.3f} km/h" if v_nl is not None else "no fold found so far"
        return "budget_exhausted", f"{watch.reason()}; {n_points} cycles computed, {got} ({ends})"
    if v_nl is None:
        return "not_found", (f"no fold of cycles (a minimum of the speed) in the speed window "
                             f"{st.v_min_kmh:.1f}-{st.v_max_kmh:.1f} km/h ({ends})")
    return "found", f"lowest fold of the cycle branches at {v_nl:.3f} km/h"


def run_orbits(model, p, modes: dict, settings: dict, log, label: str = "", watch: Watch | None = None) -> dict:
    """Branches of periodic orbits of the full model for one parameter vector.

    Parameters
    ----------
    model : CompiledModel
    p : ndarray
        Parameter vector.
    modes : dict
        From the linear stage (``linear_modes.npz``): ``v_cr_kmh``, ``lam`` (4), ``phi``
        (62 x 4, phi_1 first, y_w11 entry 1), ``x_eq``.
    settings : dict
        The config's ``orbits`` section.
    log : logging.Logger
    watch : Watch, optional
        Progress and budget (``budget_s.orbits``): once the budget is spent, the branch under way ends, the
        later parts are skipped and the summary says so (``status = "budget_exhausted"``).

    Returns
    -------
    dict with ``rows`` (orbits.csv), ``summary`` (orbits.json, with ``status`` and ``reason`` of v_nl) and
    ``arrays`` (orbits.npz).
    """
    watch = watch or Watch(None)
    t0 = time.perf_counter()
    v_cr = float(modes["v_cr_kmh"])
    omega = float(np.asarray(modes["lam"])[0].imag)
    phi1 = np.asarray(modes["phi"])[:, 0]
    x_eq = np.asarray(modes["x_eq"], dtype=float)
    system = vehicle_system(model, p, settings, omega, label=label)
    st = continuation_settings(settings, v_cr)
    log.info("v_cr = %.4f km/h, omega = %.4f rad/s; dt_max = %.2e s, contact sub-steps %d; window %.1f-%.1f km/h",
             v_cr, omega, system.dt_max, system.contact_substeps, st.v_min_kmh, st.v_max_kmh)
    t_compile = time.perf_counter()
    watch.note("compiling (first use of this model) or loading the shooting kernels")
    with first_use(system.kern):  # two jobs of one model compile once: the second waits and loads
        sh.residual(system, system.pack(x_eq, 2 * np.pi / omega, v_cr / 3.6), 4)
    t_compile = time.perf_counter() - t_compile

    # ---- (a) from the Hopf point
    A0 = float(settings["hopf_amplitude_m"])
    watch.note(f"correcting the first cycle at the Hopf point ({v_cr:.3f} km/h, amplitude {A0:g} m)")
    start = st_.hopf_start(system, v_cr / 3.6, omega, phi1, x_eq, A0, tol=st.tol)
    log.info("hopf start: A = %.2e m at V = %.4f km/h, T = %.5f s, residual history %s", A0, start.v_kmh,
             start.cycle.T, start.cycle.history)
    branches = {"hopf": follow(system, start, st, "hopf", log, watch=watch)}

    # ---- (b) from the cycle the simulation settles to
    sim_cfg = settings["simulation"]
    v_sim = v_cr + float(sim_cfg["offset_kmh"])
    sim_info: dict = {"v_kmh": v_sim}
    watch.note(f"simulating at {v_sim:.2f} km/h until the cycle settles (at most {sim_cfg['t_max_s']:g} s)")
    try:
        if watch.over():
            raise _Skipped(watch.reason())
        x_start = system.reference(v_sim / 3.6) + float(sim_cfg["start_amplitude_m"]) * np.real(phi1)
        sc = st_.simulate_cycle(system, x_start, v_sim / 3.6, t_max=float(sim_cfg["t_max_s"]),
                                tol_rel=float(sim_cfg["tol_rel"]), amp_limit=float(settings["amplitude_max_m"]))
        sim_pt = st_.shoot_at_speed(system, sc.x0, sc.T, v_sim / 3.6, tol=st.tol, start="simulation")
        joined, dist = _on_branch(system, sim_pt, branches["hopf"], st)
        sim_info.update({
            "settled_after_s": sc.t_settle, "sim_amplitude_m": sc.amplitude, "sim_period_s": sc.T,
            "shooting_y_max_m": sim_pt.y_max, "shooting_period_s": sim_pt.cycle.T,
            "shooting_iterations": sim_pt.cycle.iterations, "shooting_history": sim_pt.cycle.history,
            "max_abs_multiplier": sim_pt.floquet.max_abs, "stable": sim_pt.stability(st.neutral_tol) == "stable",
            "on_hopf_branch": bool(joined),
            "distance_to_hopf_branch_scaled": dist if np.isfinite(dist) else None,
        })
        log.info("simulation at %.2f km/h settled after %.1f s (amplitude %.5f mm, period %.5f s); shooting: "
                 "y_max %.5f mm, T %.6f s, %d iterations %s; on the Hopf branch: %s (distance %.2e)", v_sim,
                 sc.t_settle, 1e3 * sc.amplitude, sc.T, 1e3 * sim_pt.y_max, sim_pt.cycle.T, sim_pt.cycle.iterations,
                 sim_pt.cycle.history, joined, dist)
        if joined:
            branches["simulation"] = OrbitBranch(name="simulation", points=[sim_pt], end_reason="on_hopf_branch")
        else:
            hopf_u = np.array([q.u for q in branches["hopf"].points])

            def joins_hopf(b):
                # cheap filter (nearest point of the Hopf branch), then a corrector at b's speed
                if np.min(np.max(np.abs(hopf_u - b.u), axis=1)) > st.ds_max:
                    return None
                return "joined_hopf_branch" if _on_branch(system, b, branches["hopf"], st)[0] else None

            fwd = follow(system, sim_pt, st, "simulation", log, stop=joins_hopf, watch=watch)
            back_start = replace(sim_pt, tau=-sim_pt.tau, info=dict(sim_pt.info))
            bwd = follow(system, back_start, st, "simulation", log, stop=joins_hopf, watch=watch)
            pts = list(reversed(bwd.points[1:])) + fwd.points
            branches["simulation"] = OrbitBranch(name="simulation", points=pts,
                                                 end_reason=f"{bwd.end_reason}/{fwd.end_reason}",
                                                 rejected=fwd.rejected + bwd.rejected,
                                                 failures=fwd.failures + bwd.failures, info={**bwd.info, **fwd.info})
            if "hopf_estimate" in bwd.info:  # reached backwards: the Hopf row goes first
                branches["simulation"].info["hopf_at_start"] = True
    except _Skipped as e:
        sim_info["skipped"] = str(e)
        log.warning("no simulation start: %s", e)
    except (st_.NoCycle, sh.ShootingError) as e:
        sim_info["error"] = str(e)
        log.warning("no cycle from simulation at %.2f km/h: %s", v_sim, e)

    # ---- branches that returned to the equilibrium end at a Hopf point: locate it on the equilibrium
    end_hopf = {}
    for name, br in branches.items():
        est = br.info.get("hopf_estimate")
        if est:
            found = equilibrium_hopf(system, est["v_kmh"], 2 * np.pi / est["period_s"])
            end_hopf[name] = {"kind": "hopf", "branch": name, "v_kmh": found[0] if found else est["v_kmh"],
                              "period_s": 2 * np.pi / found[1] if found else est["period_s"], "y_max_m": 0.0,
                              "max_abs_multiplier": 1.0, "located": bool(found),
                              "method": "Re lambda = 0 of the equilibrium" if found else
                                        "linear interpolation of the cycle start through the equilibrium",
                              "estimate_from_branch_kmh": est["v_kmh"]}
            log.info("branch %s ends at the Hopf point %.4f km/h of the equilibrium (estimate from the branch "
                     "%.4f km/h)", name, end_hopf[name]["v_kmh"], est["v_kmh"])

    # ---- special points, v_nl, checks
    specials = [{"kind": "hopf", "branch": "hopf", "v_kmh": v_cr, "period_s": 2 * np.pi / omega, "y_max_m": 0.0,
                 "max_abs_multiplier": 1.0, "located": True, "method": "linear stage (v_cr)"}]
    specials += [_special(q, name) for name, br in branches.items() for q in br.points
                 if q.kind not in ("regular", "start", "end")]
    specials += list(end_hopf.values())
    folds = [(q, name) for name, br in branches.items() for q in br.points if q.kind == "fold"]
    low = [f for f in folds if f[0].info.get("turn") == "min"]
    v_nl = min((q.v_kmh for q, _ in low), default=None)
    dt_check = None
    if low and settings.get("dt_check", True) and watch.over():
        dt_check = {"skipped": watch.reason()}
    elif low and settings.get("dt_check", True):
        watch.note("relocating the lowest fold with half the RK4 step (dt check)")
        q, name = min(low, key=lambda f: f[0].v_kmh)
        try:
            fine = relocate_fold(system, branches[name], q, st)
            dt_check = {"dt_factor": 0.5, "v_fold_kmh": q.v_kmh,
                        "v_fold_fine_kmh": None if fine is None else fine.v_kmh,
                        "difference_kmh": None if fine is None else fine.v_kmh - q.v_kmh}
            log.info("dt check: fold at %.5f km/h with dt, %s with dt/2", q.v_kmh,
                     "not found" if fine is None else f"{fine.v_kmh:.5f} km/h")
        except sh.ShootingError as e:
            dt_check = {"error": str(e)}
    checks = []
    hb = branches["hopf"]
    for want in ("stable", "unstable"):
        cand = [q for q in hb.points if q.kind == "regular" and q.stability(st.neutral_tol) == want
                and abs(q.floquet.max_abs - 1.0) > 0.05]
        if cand and watch.over():
            checks.append({"skipped": watch.reason(), "stable": want == "stable"})
        elif cand:
            watch.note(f"checking the leading multiplier of a {want} cycle by direct simulation")
            q = cand[len(cand) // 2]
            checks.append(multiplier_check(system, q, int(settings["multiplier_check_periods"]), 1e-4))
            log.info("multiplier check (%s cycle at %.2f km/h): |mu|max = %.5f, measured %.5f per period", want,
                     q.v_kmh, q.floquet.max_abs, checks[-1]["measured_rate"])

    rows = [{"v_kmh": v_cr, "period_s": 2 * np.pi / omega, "y_max_m": 0.0, "stable": False,
             "max_abs_multiplier": 1.0, "point_type": "hopf", "branch": "hopf"}]
    for name, br in branches.items():
        brows = [_row(q, name, st.neutral_tol) for q in br.points]
        if name in end_hopf:
            h = end_hopf[name]
            hrow = {"v_kmh": h["v_kmh"], "period_s": h["period_s"], "y_max_m": 0.0, "stable": False,
                    "max_abs_multiplier": 1.0, "point_type": "hopf", "branch": name}
            brows = [hrow] + brows if br.info.get("hopf_at_start") else brows + [hrow]
        rows += brows
    all_pts = [(name, q) for name, br in branches.items() for q in br.points]
    rel = [sh.relative_periodicity(system, q.cycle.x0, q.cycle.traj[-1], q.cycle.V) for _, q in all_pts]
    arrays = {
        "branch": np.array([name for name, _ in all_pts]),
        "point_type": np.array([point_type(q, st.neutral_tol) for _, q in all_pts]),
        "v_kmh": np.array([q.v_kmh for _, q in all_pts]),
        "period_s": np.array([q.cycle.T for _, q in all_pts]),
        "y_max_m": np.array([q.y_max for _, q in all_pts]),
        "contact_max_m": np.array([q.contacts for _, q in all_pts]),
        "multipliers": np.array([np.pad(q.floquet.mu[:N_MU], (0, max(0, N_MU - q.floquet.mu.size)))
                                 for _, q in all_pts]),
        "trivial_multiplier": np.array([q.floquet.trivial for _, q in all_pts]),
        "flow_invariance": np.array([q.floquet.invariance for _, q in all_pts]),
        "x0": np.array([q.cycle.x0 for _, q in all_pts]),
        "newton_iterations": np.array([q.cycle.iterations for _, q in all_pts]),
        "final_residual": np.array([q.cycle.residual for _, q in all_pts]),
        "relative_periodicity": np.array(rel),
        "steps": np.array([q.cycle.N for _, q in all_pts]),
    }
    total = time.perf_counter() - t0
    n_pts = len(all_pts)
    status, reason = outcome(v_nl, branches, st, watch, n_pts)
    summary = {
        "v_cr_kmh": v_cr, "v_nl_kmh": v_nl, "status": status, "reason": reason,
        "v_nl_source": "lowest fold (turn = min) of the cycle branches" if v_nl is not None else
                       "no fold of cycles found in the speed window",
        "special_points": specials,
        "branches": {name: _branch_stats(br) for name, br in branches.items()},
        "simulation_start": sim_info,
        "dt_check": dt_check,
        "multiplier_checks": checks,
        "max_relative_periodicity": float(max(rel)),
        "trivial_multiplier_max_deviation": float(max(abs(q.floquet.trivial - 1.0) for _, q in all_pts)),
        "trivial_multiplier_note": "eigenvalue of the monodromy matrix nearest 1; at a fold a second multiplier "
                                   "meets it and the defective pair splits by ~sqrt(rounding): see flow_invariance",
        "flow_invariance_max": float(max(q.floquet.invariance for _, q in all_pts)),
        "numerics": {"dt_max_s": system.dt_max, "contact_substeps": system.contact_substeps,
                     "jacobian_nonzeros": int(system.rowptr[-1]), "tol_scaled": st.tol,
                     "neutral_tol": st.neutral_tol},
        "n_points": n_pts,
    }
    # wall times are logged, not stored: result files are deterministic
    log.info("v_nl = %s km/h; %d points in %.1f s (%.3f s per point; kernels loaded in %.2f s)", v_nl, n_pts, total,
             total / max(n_pts, 1), t_compile)
    return {"rows": rows, "summary": summary, "arrays": arrays, "branches": branches, "system": system}
