"""Benchmark of the simulation stage (not a test): right-hand side, RK4 throughput, one ramp.

    .venv/bin/python benchmarks/bench_simulate.py            # full: both creep laws, a full-settings ramp
    .venv/bin/python benchmarks/bench_simulate.py --quick    # shorter timing loops, ramp at 10x the rate

Measures, on one core (the compiled loops are serial):

1. the right-hand-side evaluation time of the generated code (called from a
   compiled loop) against plain ``sympy.lambdify`` of the same 62 expressions
   (``symbolic.full_rhs``) and against an independent hand-written numba right-hand
   side (benchmarks/handwritten_rhs.py), and checks that generated and hand-written
   agree to ~1e-12 relative on states in and out of flange contact;
2. RK4 throughput in simulated seconds per wall second (dt from the config);
3. the wall time of one speed ramp (Case I, linear creep, full config settings).

Targets: generated >= 100x faster than lambdify and within 2x of hand-written; RK4 >= 100 s/s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).parent))
import handwritten_rhs as hw  # noqa: E402

from railhunt import config, dofs, linear, params  # noqa: E402
from railhunt.model import load, symbolic  # noqa: E402
from railhunt.simulate import CycleSettings, perturbed_state, rk4, run_to_cycle  # noqa: E402
from railhunt.simulate.ramp import RampSettings, speed_ramp  # noqa: E402
from railhunt.simulate.section import integration_section  # noqa: E402


@njit
def _loop_generated(rhs, x, c, V, out, n):
    acc = 0.0
    for _ in range(n):
        x[0] += 1e-15  # keeps the calls from being hoisted
        rhs(x, c, V, out)
        acc += out[dofs.DY_W11]
    return acc


@njit
def _loop_hand(x, kp, ki, kv, cp, ci, cv, b0, b2, ws, cc, heur, V, out, n):
    acc = 0.0
    for _ in range(n):
        x[0] += 1e-15
        hw.rhs(x, kp, ki, kv, cp, ci, cv, b0, b2, ws, cc, heur, V, out)
        acc += out[dofs.DY_W11]
    return acc


def best_of(fn, repeat=5):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts)


def test_states(m, p, V, rng, k=50):
    """Equilibrium plus random lateral offsets, half of them past the flange clearance."""
    x_eq = linear.equilibrium(m, p, V)
    lat = dofs.lateral_mask()
    xs = []
    for i in range(k):
        x = x_eq.copy()
        scale = 0.004 if i % 2 else 0.011
        x[lat] += rng.uniform(-1, 1, lat.sum()) * scale * np.where(np.arange(62)[lat] < dofs.N_DOF, 1.0, 10.0)
        xs.append(x)
    return xs


def bench_rhs(creep, p, n_calls, rng):
    m = load(creep)
    c = m.coefficients(p)
    V = params.kmh_to_ms(400.0)
    f_hand, args = hw.make(p, creep)
    # agreement of generated and hand-written code
    worst = 0.0
    worst_comp = 0.0
    for x in test_states(m, p, V, rng):
        a = m.f(x, p, V, c)
        b = f_hand(x, V, np.empty(62))
        worst = max(worst, np.max(np.abs(a - b)) / np.max(np.abs(a)))
        floor = 1e-6 * np.max(np.abs(a))
        worst_comp = max(worst_comp, np.max(np.abs(a - b) / np.maximum(np.abs(a), floor)))
    x = test_states(m, p, V, rng, 1)[0]
    out = np.empty(62)
    _loop_generated(m.rhs, x.copy(), c, V, out, 10)
    _loop_hand(x.copy(), *args, V, out, 10)
    t_gen = best_of(lambda: _loop_generated(m.rhs, x.copy(), c, V, out, n_calls)) / n_calls
    t_hand = best_of(lambda: _loop_hand(x.copy(), *args, V, out, n_calls)) / n_calls
    t_py = best_of(lambda: [m.rhs(x, c, V, out) for _ in range(20000)]) / 20000
    t0 = time.perf_counter()
    exprs = symbolic.full_rhs(creep)
    import sympy as sp

    f_lam = sp.lambdify([symbolic.state_symbols(), symbolic.param_symbols(), symbolic.V], exprs)
    t_build = time.perf_counter() - t0
    # numpy's select evaluates every branch, the flange's smoothed ones divide by flange_width = 0 (unused there);
    # the warning would print the whole generated expression
    with np.errstate(divide="ignore", invalid="ignore"):
        lam_val = np.array(f_lam(x, p, V), dtype=float)
        lam_err = np.max(np.abs(lam_val - m.f(x, p, V, c))) / np.max(np.abs(lam_val))
        n_lam = 300
        t_lam = best_of(lambda: [f_lam(x, p, V) for _ in range(n_lam)], repeat=3) / n_lam
    return dict(creep=creep, t_gen_us=t_gen * 1e6, t_hand_us=t_hand * 1e6, t_py_call_us=t_py * 1e6,
                t_lambdify_us=t_lam * 1e6, lambdify_build_s=t_build, agree_rel=worst, agree_rel_component=worst_comp,
                lambdify_rel=lam_err)


def bench_rk4(creep, p, dt, sim_s):
    m = load(creep)
    c = m.coefficients(p)
    v = 400.0
    x0 = perturbed_state(m, p, v, {"y_w11": 0.01})
    V = params.kmh_to_ms(v)
    rk4(m, c, x0, V, dt, 10)  # compile
    n = int(round(sim_s / dt))
    wall = best_of(lambda: rk4(m, c, x0, V, dt, n, save_every=2, y_limit=0.0273), repeat=3)
    return sim_s / wall


def bench_ramp(p, cfg, quick):
    m = load("linear")
    s = CycleSettings.from_config(integration_section(cfg["simulate"]))  # the named runs are not settings
    rs = RampSettings.from_config(cfg["ramp"])
    rate = rs.rate_kmh_per_s * (10 if quick else 1)
    v0 = 377.0 + rs.start_above_kmh
    start = run_to_cycle(m, p, v0, perturbed_state(m, p, v0, {"y_w11": rs.perturb_m}), s)
    t0 = time.perf_counter()
    r = speed_ramp(m, p, start.x_final, v0, rate, s, rs.collapse_amp_m, rs.v_floor_kmh)
    wall = time.perf_counter() - t0
    return dict(rate_kmh_per_s=rate, v_start_kmh=v0, v_nl_kmh=r.v_nl_kmh, sim_s=(v0 - r.v_nl_kmh) / rate, wall_s=wall)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args(argv)
    cfg = config.load()
    p = params.case_vector(cfg, "I")
    rng = np.random.default_rng(0)
    n_calls = 200_000 if a.quick else 2_000_000
    print("right-hand side (Case I, 400 km/h), per evaluation:")
    ok = True
    for creep in ("linear", "heuristic"):
        r = bench_rhs(creep, p, n_calls, rng)
        ratio_lam = r["t_lambdify_us"] / r["t_gen_us"]
        ratio_hand = r["t_gen_us"] / r["t_hand_us"]
        print(f"  {creep:9s} generated {r['t_gen_us']:.3f} us (from Python {r['t_py_call_us']:.2f} us), "
              f"hand-written {r['t_hand_us']:.3f} us, lambdify {r['t_lambdify_us']:.1f} us "
              f"(built in {r['lambdify_build_s']:.1f} s)")
        print(f"  {'':9s} lambdify / generated = {ratio_lam:.0f}x (target >= 100), generated / hand-written = "
              f"{ratio_hand:.2f} (target <= 2)")
        print(f"  {'':9s} generated vs hand-written: max|diff|/max|F| = {r['agree_rel']:.1e}, worst component "
              f"{r['agree_rel_component']:.1e}; vs lambdify {r['lambdify_rel']:.1e}")
        ok &= ratio_lam >= 100 and ratio_hand <= 2 and r["agree_rel"] < 1e-12
    dt = cfg["simulate"]["dt_s"]
    for creep in ("linear", "heuristic"):
        thr = bench_rk4(creep, p, dt, 50.0 if a.quick else 200.0)
        print(f"RK4 throughput ({creep}, dt = {dt:g} s, in flange contact at 400 km/h): {thr:.0f} simulated s "
              f"per wall s (target >= 100)")
        ok &= thr >= 100
    r = bench_ramp(p, cfg, a.quick)
    print(f"one ramp (Case I, linear, {r['rate_kmh_per_s']:g} km/h/s from {r['v_start_kmh']:.0f} km/h to the "
          f"collapse at {r['v_nl_kmh']:.2f} km/h, {r['sim_s']:.0f} s simulated): {r['wall_s']:.2f} s wall")
    print("all targets met" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
