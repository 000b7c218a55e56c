"""Benchmark of railhunt.orbits: monodromy cost per period, sparse vs dense J*Phi, Newton iterations per point.

    .venv/bin/python benchmarks/bench_orbits.py [--case I] [--creep linear] [--points 40]

Prints (one line each): the cost of one period of the plain shooting map and of the map with its
variational equations (monodromy, d/dT, d/dV) for a flange-contact cycle, with and without contact
sub-steps; the same variational period with a dense J*Phi product; a short continuation from the
Hopf point with the Newton iterations, monodromy evaluations and wall time per point.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from numba import njit

from railhunt import config, linear, params
from railhunt.model import load
from railhunt.orbits import branch, shooting, start
from railhunt.orbits.system import vehicle_system


def timeit(fn, repeat: int) -> float:
    fn()
    t = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t) / repeat


@njit(cache=False)
def _dense_period(rhs, jac, x0, T, V, c, N):
    """RK4 of x and the full 62 x 64 sensitivities with a dense J @ Z (the reference cost)."""
    n = x0.size
    m = n + 2
    x = x0.copy()
    Z = np.zeros((n, m))
    for i in range(n):
        Z[i, i] = 1.0
    h = 1.0 / N
    J = np.empty((n, n))
    f = np.empty(n)
    K = np.empty((4, n))
    KZ = np.empty((4, n, m))
    for _ in range(N):
        for st in range(4):
            a = 0.0 if st == 0 else (0.5 * h if st < 3 else h)
            xs = x + a * K[st - 1] if st > 0 else x.copy()
            Zs = Z + a * KZ[st - 1] if st > 0 else Z
            rhs(xs, c, V, f)
            jac(xs, c, V, J)
            K[st] = T * f
            KZ[st] = T * (J @ Zs)
        x = x + h / 6.0 * (K[0] + 2.0 * (K[1] + K[2]) + K[3])
        Z = Z + h / 6.0 * (KZ[0] + 2.0 * (KZ[1] + KZ[2]) + KZ[3])
    return x, Z


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="I")
    ap.add_argument("--creep", default="linear")
    ap.add_argument("--points", type=int, default=40)
    args = ap.parse_args()
    cfg = config.load()
    p = params.case_vector(cfg, args.case)
    m = load(args.creep)
    rl = linear.root_locus(m, p, np.arange(300.0, 451.0, 10.0))
    hopf = linear.hunting_speed(m, p, rl)
    sys = vehicle_system(m, p, cfg["orbits"], hopf.omega)
    print(f"Case {args.case}, {args.creep} creep: v_cr = {hopf.v_cr_kmh:.3f} km/h; Jacobian non-zeros "
          f"{sys.rowptr[-1]} of {sys.n ** 2}; dt_max = {sys.dt_max:.1e} s")
    # a flange-contact cycle (unstable, between contact onset and the fold) by the amplitude chart
    t = time.perf_counter()
    pt = start.hopf_start(sys, hopf.v_cr_kmh / 3.6, hopf.omega, hopf.phi[:, 0], hopf.x_eq, 9.2e-3)
    print(f"contact cycle at {pt.v_kmh:.3f} km/h (y_max 9.2 mm, T = {pt.cycle.T:.4f} s, N = {pt.cycle.N} steps, "
          f"|mu|max = {pt.floquet.max_abs:.4f}) in {time.perf_counter() - t:.2f} s")
    u, N = pt.u, pt.cycle.N
    for sub in (1, 2, 4, 8):
        s2 = type(sys)(**{**sys.__dict__, "contact_substeps": sub})
        tp = timeit(lambda s2=s2: shooting.residual(s2, u, N), 20)
        tv = timeit(lambda s2=s2: shooting.evaluate(s2, u, N), 5)
        print(f"contact sub-steps {sub}: plain period {1e3 * tp:.2f} ms, with monodromy {1e3 * tv:.1f} ms "
              f"({tv / tp:.0f}x)")
    x0, T, V = sys.unpack(u)
    td = timeit(lambda: _dense_period(m.rhs, m.jac, x0, T, V, sys.c, N), 2)
    tv = timeit(lambda: shooting.evaluate(sys, u, N), 5)
    print(f"dense J @ Z: {1e3 * td:.1f} ms per period; sparse {1e3 * tv:.1f} ms ({td / tv:.1f}x faster)")
    # continuation from the Hopf point
    st = branch.OrbitSettings(ds=0.1, ds_max=2.0, v_min_kmh=hopf.v_cr_kmh - 200, v_max_kmh=hopf.v_cr_kmh + 100,
                         max_points=args.points, amp_max_m=0.025)
    p0 = start.hopf_start(sys, hopf.v_cr_kmh / 3.6, hopf.omega, hopf.phi[:, 0], hopf.x_eq, 5e-4)
    t = time.perf_counter()
    br = branch.follow(sys, p0, st, "bench")
    wall = time.perf_counter() - t
    it = np.array([q.cycle.iterations for q in br.points[1:]])
    je = np.array([q.cycle.jac_evals for q in br.points[1:]])
    print(f"continuation: {len(br.points)} points ({len(br.special())} special) in {wall:.2f} s = "
          f"{1e3 * wall / len(br.points):.0f} ms per point; Newton iterations per point median {np.median(it):.0f}, "
          f"max {it.max()}; monodromies per point {je.mean():.2f}; rejected steps {br.rejected}; "
          f"reached {br.points[-1].v_kmh:.1f} km/h ({br.end_reason})")


if __name__ == "__main__":
    main()
