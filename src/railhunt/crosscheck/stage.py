"""One cross-check job: railhunt and AUTO-07p on the same vehicle with one flange smoothing width.

:func:`run_width` computes, for one case, creep law and width ``w`` (``flange_width``):

1. railhunt's branch of cycles from the Hopf point (:func:`railhunt.orbits.start.hopf_start` and
   :func:`railhunt.orbits.branch.follow`, shooting with RK4) on the smoothed model, down through
   its folds and back up to the upper end of ``v_cr + speed_window_kmh``;
2. AUTO's equilibrium continuation in speed (IPS=1) over ``v_cr + hopf_window_kmh`` with its Hopf
   points, then the cycles from the critical Hopf point (IPS=2, orthogonal collocation) over the
   same speed range, with folds and Floquet multipliers;
3. where AUTO stops without convergence (``MX``) before the end, a restart from railhunt's own
   cycle a few points farther along the branch (AUTO's ``dat`` start), up to ``max_restarts``;
4. railhunt's own cycles at the speeds of AUTO's points (:func:`railhunt_at`), so that periods and
   stability are compared between computed cycles, not against an interpolation.

Both tools run in the same process one after the other, so their times (wall and CPU) form a
ratio measured under the same load. The result is a plain dict (the job's JSON).
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from .. import dofs
from ..orbits import shooting as sh
from ..orbits.branch import follow
from ..orbits.run import continuation_settings, point_type
from ..orbits.start import hopf_start
from ..orbits.system import vehicle_system
from ..params import P_INDEX
from . import auto as ax
from . import compare, driver
from . import problem as pb

EQUATION = "veh"
#: free parameters of AUTO's cycle runs: speed, period, then the measures written by pvls
ICP_CYCLES = [pb.PAR_SPEED, pb.PAR_PERIOD, pb.PAR_YMAX, *pb.PAR_CONTACT]


def with_width(p: np.ndarray, width: float) -> np.ndarray:
    q = np.array(p, dtype=float)
    q[P_INDEX["flange_width"]] = float(width)
    return q


# --------------------------------------------------------------------------- railhunt
def railhunt_branch(model, p, modes: dict, orbit_settings: dict, v_stop_kmh: float, log) -> dict:
    """railhunt's branch from the Hopf point of the (smoothed) model ``p``, as arrays, with its times."""
    v_cr = float(modes["v_cr_kmh"])
    omega = float(np.asarray(modes["lam"])[0].imag)
    x_eq = np.asarray(modes["x_eq"], dtype=float)
    sys_ = vehicle_system(model, p, orbit_settings, omega, label="railhunt")
    st = replace(continuation_settings(orbit_settings, v_cr), v_max_kmh=float(v_stop_kmh))
    T0 = 2 * np.pi / omega
    sh.residual(sys_, sys_.pack(x_eq, T0, v_cr / 3.6), sys_.steps(T0))  # compile or load the kernels first
    t0, c0 = time.perf_counter(), time.process_time()
    start = hopf_start(sys_, v_cr / 3.6, omega, np.asarray(modes["phi"])[:, 0], x_eq,
                       float(orbit_settings["hopf_amplitude_m"]), tol=st.tol)
    br = follow(sys_, start, st, "hopf", log)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    log.info("railhunt: %d points to %s in %.1f s (CPU %.1f s)", len(br.points), br.end_reason, wall, cpu)
    return {**branch_arrays(sys_, br, st.neutral_tol), "end": br.end_reason, "wall_s": wall, "cpu_s": cpu,
            "system": sys_, "branch": br}


def branch_arrays(sys_, br, neutral_tol: float) -> dict:
    """Per point: speed, period, y_max, stability, point type, and the branch as a curve in arclength.

    ``s`` is the cumulative chord length in railhunt's scaled unknowns and ``dv_ds``, ``dT_ds``
    the speed (km/h) and period (s) components of the unit tangent per unit ``s``, so that each
    step can be interpolated by a cubic Hermite curve (:func:`.compare.periods_at_speed`).
    """
    pts = br.points
    u = np.array([q.u for q in pts])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(u, axis=0), axis=1))])
    n = sys_.n
    return {
        "v_kmh": [q.v_kmh for q in pts],
        "period_s": [q.cycle.T for q in pts],
        "y_max_m": [q.y_max for q in pts],
        "stability": [q.stability(neutral_tol) for q in pts],
        "max_abs_multiplier": [q.floquet.max_abs for q in pts],
        "point_type": [point_type(q, neutral_tol) for q in pts],
        "turn": [q.info.get("turn", "") for q in pts],
        "s": s.tolist(),
        "dv_ds": [float(q.tau[n + 1] * sys_.V_scale * 3.6) for q in pts],
        "dT_ds": [float(q.tau[n] * sys_.T_scale) for q in pts],
    }


def railhunt_at(rh: dict, rows: dict, plan: list[dict], tol: float, neutral_tol: float,
                skip_kinds=("fold", "hopf")) -> dict:
    """railhunt's own cycles at the speeds of AUTO's points (``rows``), each on the piece of its branch that
    :func:`.compare.piece_plan` assigns: a shooting solve at fixed speed from the cubic Hermite interpolation
    of railhunt's step there (all unknowns), its period and Floquet stability. None where the solve fails
    (the comparison then interpolates)."""
    sys_, pts, s = rh["system"], rh["branch"].points, np.asarray(rh["s"])
    n = len(rows["v_kmh"])
    out = {"period_s": [None] * n, "stability": [None] * n}
    r = sh.unit_row(sys_, -1)
    for piece in plan:
        if piece["steps"] is None:
            continue
        for i in range(piece["rows"][0], piece["rows"][1] + 1):
            if rows["point_type"][i] in skip_kinds:
                continue
            c = compare.match_point(rh, float(rows["v_kmh"][i]), float(rows["period_s"][i]), piece["steps"])
            if c is None:
                continue
            k, t = c[2], c[4]
            a, b, h = pts[k], pts[k + 1], s[k + 1] - s[k]
            guess = compare.hermite(t, a.u, b.u, a.tau, b.tau, h)
            V = float(rows["v_kmh"][i]) / 3.6
            try:
                cyc = sh.correct(sys_, guess, r, V / sys_.V_scale, N=sys_.steps(guess[-2] * sys_.T_scale), tol=tol,
                                 max_iter=20, max_step=max(2.0 * h, 0.05))
                mu = sh.floquet(sys_, cyc).max_abs
            except (sh.ShootingError, np.linalg.LinAlgError):
                continue
            out["period_s"][i] = cyc.T
            out["stability"][i] = ("stable" if mu < 1 - neutral_tol
                                   else ("unstable" if mu > 1 + neutral_tol else "neutral"))
    return out


# --------------------------------------------------------------------------- AUTO
def auto_problem(creep: str, p: np.ndarray, modes: dict, width: float, v0_kmh: float, position_m: float):
    omega = float(np.asarray(modes["lam"])[0].imag)
    return pb.Problem(creep=creep, p=with_width(p, width), x_ref=np.asarray(modes["x_eq"], dtype=float),
                      x_scale=pb.scales(position_m, omega), v0_kmh=float(v0_kmh), width_m=float(width))


def _auto_rows(br: driver.AutoBranch, name: str, from_hopf: bool) -> dict:
    """AUTO's points as columns. The first point of a run is its start and carries no Floquet multipliers:
    from a Hopf point it is that point (zero amplitude, the critical multipliers 1), from an orbit it is left out."""
    t = br.table
    kinds = {"LP": "fold", "TR": "torus", "PD": "period_doubling", "BP": "branch_point", "HB": "hopf",
             "EP": "end", "MX": "no_convergence", "UZ": "end"}
    kind = [kinds.get(str(k), "regular") for k in t["TY"]]
    mu = [br.max_abs_multiplier(i) for i in range(len(br))]
    keep = list(range(len(br)))
    if from_hopf:
        kind[0], mu[0] = "hopf", 1.0
    elif not np.isfinite(mu[0]):
        keep = keep[1:]
    missing = [i for i in keep if not np.isfinite(mu[i])]
    if missing:
        raise ax.AutoError(f"AUTO run {name}: no Floquet multipliers in the d-file for point(s) "
                           f"{[int(t['PT'][i]) for i in missing]}")
    col = lambda a: [a[i] for i in keep]  # noqa: E731
    return {
        "branch": [name] * len(keep),
        "v_kmh": col(t[pb.PARNAMES[pb.PAR_SPEED]].tolist()),
        "period_s": col(t[pb.PARNAMES[pb.PAR_PERIOD]].tolist()),
        "y_max_m": col((1e-3 * t[pb.PARNAMES[pb.PAR_YMAX]]).tolist()),
        "contact_max_m": [col((1e-3 * t[pb.PARNAMES[k]]).tolist()) for k in pb.PAR_CONTACT],
        "stable": col([bool(v) for v in t["stable"]]),
        "max_abs_multiplier": col(mu),
        "point_type": col(kind),
    }


def _restart_point(rh: dict, v_kmh: float, period_s: float, ahead: int) -> int | None:
    """Index of railhunt's point ``ahead`` points past the one nearest AUTO's last (v, T), away from folds."""
    v, T = np.asarray(rh["v_kmh"]), np.asarray(rh["period_s"])
    k = int(np.argmin(np.hypot((v - v_kmh) / 1.0, (T - period_s) / (1e-3 * period_s))))
    for j in range(k + ahead, len(v)):
        if rh["point_type"][j] in ("regular", "neutral") and abs(rh["dv_ds"][j]) > 1e-3 * max(map(abs, rh["dv_ds"])):
            return j
    return None


def auto_branches(workdir, log_path, prob: pb.Problem, v_cr: float, cfg: dict, rh: dict | None, log) -> dict:
    """AUTO's Hopf points and its branch of cycles from the critical one (with restarts from railhunt's cycles)."""
    settings = driver.AutoSettings.from_config(cfg["auto"])
    lo, hi = cfg["hopf_window_kmh"]
    window = (v_cr + float(cfg["speed_window_kmh"][0]), v_cr + float(cfg["speed_window_kmh"][1]))
    uz = {pb.PAR_YMAX: 1e3 * float(cfg["amplitude_max_m"])}
    out: dict = {"pieces": [], "restarts": []}
    with ax.Session(workdir, log_path) as s:
        s.write(f"{EQUATION}.c", pb.equation_source(prob))
        eq, hbs = driver.hopf_points(s, EQUATION, dofs.N_STATES, pb.PAR_SPEED, (v_cr + lo, v_cr + hi),
                                     parnames=pb.PARNAMES)
        out["hopf_points"] = [{"v_kmh": h["par"], "period_s": h["period"], "f_hz": 1.0 / h["period"]} for h in hbs]
        out["equilibrium_wall_s"] = eq.wall_s  # includes compiling the equation file
        if not hbs:
            raise ax.AutoError(f"AUTO found no Hopf point of the equilibrium in {v_cr + lo:.2f}-{v_cr + hi:.2f} km/h")
        # the critical Hopf point by AUTO's own account: the first where its (stable) equilibrium loses stability
        out["equilibrium_stable_at_start"] = bool(eq.table["stable"][0])
        crit = min(hbs, key=lambda h: h["par"])
        log.info("AUTO: Hopf points %s km/h (critical %.6f km/h, f = %.7f Hz); equilibrium run %.1f s",
                 [round(h["par"], 6) for h in hbs], crit["par"], 1 / crit["period"], eq.wall_s)
        br = driver.cycles(s, eq.diagram(crit["label"]), ICP_CYCLES, window, settings, parnames=pb.PARNAMES,
                           uzstop=uz, sv="po0")
        pieces = [("hopf", br)]
        log.info("AUTO: %d points from the Hopf point, end %s, %.1f s (CPU %.1f s)", len(br), br.end, br.wall_s,
                 br.cpu_s)
        while br.end == "MX" and rh is not None and len(out["restarts"]) < int(cfg["max_restarts"]):
            last = -1
            j = _restart_point(rh, float(br.table["v_kmh"][last]), float(br.table["period_s"][last]),
                               int(cfg["restart_ahead_points"]))
            if j is None:
                break
            q = rh["branch"].points[j]
            t = np.linspace(0.0, q.cycle.T, q.cycle.traj.shape[0])
            name = driver.write_dat(s, f"restart{len(out['restarts']) + 1}", t, prob.to_scaled(q.cycle.traj))
            sign = 1.0 if rh["dv_ds"][j] > 0 else -1.0
            log.info("AUTO stopped without convergence at %.4f km/h: restart from railhunt's cycle #%d at %.4f km/h "
                     "(T = %.6f s), direction %+d in speed", float(br.table["v_kmh"][last]), j, q.v_kmh, q.cycle.T,
                     sign)
            br = driver.cycles(s, name, ICP_CYCLES, window, settings, parnames=pb.PARNAMES, uzstop=uz,
                               sv=f"po{len(out['restarts']) + 1}", e=EQUATION, NDIM=dofs.N_STATES,
                               PAR={pb.PAR_SPEED: q.v_kmh, pb.PAR_WIDTH: prob.width_m}, ds_sign=sign)
            out["restarts"].append({"after_v_kmh": float(pieces[-1][1].table["v_kmh"][last]),
                                    "from_railhunt_point": j, "v_kmh": q.v_kmh, "period_s": q.cycle.T,
                                    "n_points": len(br), "end": br.end})
            pieces.append((f"restart{len(out['restarts'])}", br))
            log.info("AUTO: %d points from the restart, end %s, %.1f s", len(br), br.end, br.wall_s)
    for name, b in pieces:
        out["pieces"].append({"name": name, "end": b.end, "n_points": len(b), "wall_s": b.wall_s, "cpu_s": b.cpu_s,
                              "rows": _auto_rows(b, name, from_hopf=name == "hopf")})
    out["wall_s"] = sum(b.wall_s for _, b in pieces)
    out["cpu_s"] = sum(b.cpu_s for _, b in pieces)
    out["settings"] = {k.lower(): v for k, v in settings.constants().items()}
    return out


def run_width(model, p, modes: dict, orbit_settings: dict, cfg: dict, width: float, workdir, auto_log, log) -> dict:
    """Both tools on the model with ``flange_width = width`` (see the module docstring); the job's JSON."""
    v_cr = float(modes["v_cr_kmh"])
    v_stop = v_cr + float(cfg["speed_window_kmh"][1])
    settings = dict(orbit_settings, amplitude_max_m=float(cfg["amplitude_max_m"]),
                    speed_window_kmh=[float(x) for x in cfg["speed_window_kmh"]])
    pw = with_width(p, width)
    log.info("width %.3g m: railhunt from the Hopf point at %.4f km/h to %.2f km/h", width, v_cr, v_stop)
    rh = railhunt_branch(model, pw, modes, settings, v_stop, log)
    prob = auto_problem(model.creep, p, modes, width, v_cr + float(cfg["hopf_window_kmh"][0]),
                        float(orbit_settings["scales"]["position_m"]))
    au = auto_branches(workdir, auto_log, prob, v_cr, cfg, rh, log)
    # railhunt's cycles at AUTO's speeds (after the timing: the comparison's own cost)
    t0 = time.perf_counter()
    tol = {"fold_kmh": np.inf, "period_rel": np.inf}  # pairing only: the checks are made in the comparison
    pl = compare.plans(au, rh, compare.fold_match(au, rh, tol))
    st = continuation_settings(settings, v_cr)
    for piece in au["pieces"]:
        piece["railhunt_at"] = railhunt_at(rh, piece["rows"], pl[piece["name"]], st.tol, st.neutral_tol)
    got = sum(v is not None for piece in au["pieces"] for v in piece["railhunt_at"]["period_s"])
    log.info("railhunt's cycles at %d of AUTO's %d speeds in %.1f s", got,
             sum(len(p["rows"]["v_kmh"]) for p in au["pieces"]), time.perf_counter() - t0)
    rh_out = {k: v for k, v in rh.items() if k not in ("system", "branch")}
    timing = {"auto_wall_s": au.pop("wall_s"), "auto_cpu_s": au.pop("cpu_s"), "railhunt_wall_s": rh_out.pop("wall_s"),
              "railhunt_cpu_s": rh_out.pop("cpu_s"), "auto_points": sum(x["n_points"] for x in au["pieces"]),
              "railhunt_points": len(rh_out["v_kmh"])}
    timing["wall_ratio"] = timing["auto_wall_s"] / timing["railhunt_wall_s"]
    timing["cpu_ratio"] = timing["auto_cpu_s"] / timing["railhunt_cpu_s"]
    log.info("AUTO / railhunt on the same branch: wall %.2f, CPU %.2f (%d and %d points)", timing["wall_ratio"],
             timing["cpu_ratio"], timing["auto_points"], timing["railhunt_points"])
    return {"width_m": float(width), "v_cr_kmh": v_cr, "v_stop_kmh": v_stop, "auto": au, "railhunt": rh_out,
            "timing": timing}
