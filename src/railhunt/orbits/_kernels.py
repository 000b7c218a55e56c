"""Compiled kernels of the shooting map (a template: :func:`railhunt.orbits.integrator.kernels` loads it).

Time is rescaled to ``s = t / T`` in [0, 1], so the period ``T`` is an unknown like
the initial state: ``dx/ds = T F(x; V)``. Integrated together with ``x`` (classical
RK4, ``N`` equal steps) are the sensitivities of ``x(s)`` to the initial state, the
period and the speed,

* ``dPhi/ds = T J(x) Phi``, ``Phi(0) = I``             (the monodromy matrix at s = 1),
* ``dx_T/ds = T J(x) x_T + F(x)``, ``x_T(0) = 0``,
* ``dx_V/ds = T J(x) x_V + T dF/dV(x)``, ``x_V(0) = 0``,

with ``J = dF/dx`` from the generated Jacobian and ``dF/dV`` by a central difference in
the speed. Runge-Kutta methods commute with linearisation, so away from the event
levels ``Phi`` and ``x_T`` are the exact derivatives of the discrete RK4 map.

``J Phi`` is a sparse product over a fixed pattern: about 350 of the 3844 entries of
``J`` are structurally non-zero (the suspension pattern, the identity ``dq/dt = v`` and
the 4 x 8 wheelset blocks), ~9 times fewer operations than a dense product.

The right-hand side ``rhs`` and Jacobian ``jac`` are module globals: the loader writes
this file with the two placeholder lines below replaced by the model's functions, so
that numba can cache the compiled kernels on disk (functions that take dispatchers as
arguments are recompiled in every process, ~10 s).
"""

import numpy as np
from numba import njit

rhs = None  # RHS-PLACEHOLDER
jac = None  # JAC-PLACEHOLDER


@njit(cache=True)
def _sparse_mul(Jd, rowptr, col, Z, scale, out):
    """out = scale * J[pattern] @ Z (row-major Z: contiguous inner loop over its columns, SIMD)."""
    n, m = Z.shape
    for i in range(n):
        orow = out[i]
        for j in range(m):
            orow[j] = 0.0
        for k in range(rowptr[i], rowptr[i + 1]):
            a = scale * Jd[i, col[k]]
            zr = Z[col[k]]
            for j in range(m):
                orow[j] += a * zr[j]


@njit(cache=True)
def _rk4(x, Z, H, T, V, c, dV, rowptr, col, var, xo, Zo, K, KZ, tx, tZ, F, Jd, ev_idx, ev_lvl, side,
         commit):
    """One classical RK4 step of length H in s (physical time H T): (x, Z) -> (xo, Zo).

    ``var`` False advances the state only (Z, Zo untouched). ``K`` (4 x n), ``KZ``
    (4 x n x m), ``tx``, ``tZ``, ``F`` (3 x n), ``Jd`` are workspace.
    ``side[e]`` (+1, -1 or 0) is the side of event level e this sub-step lies on. With
    ``commit`` (a sub-step known to stay on its sides), a stage state on the other side
    (the stage predictors of a sub-step that ends on a level overshoot it by O(H^3)) is
    evaluated on the level from the right side, so that every stage of a sub-step sees
    the same branch of the dead band: one stage on the wrong branch puts an O(H K_ry)
    error into Phi. Without ``commit`` nothing is moved; returns the number of stage
    states found on the wrong side.
    """
    n = x.size
    nm = Z.size
    Zf = Z.reshape(nm)
    tZf = tZ.reshape(nm)
    wrong = 0
    for st in range(4):
        a = 0.0 if st == 0 else (0.5 * H if st < 3 else H)
        for i in range(n):
            tx[i] = x[i] + a * K[st - 1, i] if st > 0 else x[i]
        if var and st > 0:
            kf = KZ[st - 1].reshape(nm)
            for i in range(nm):
                tZf[i] = Zf[i] + a * kf[i]
        for e in range(ev_idx.size):
            if side[e] != 0.0:
                d = tx[ev_idx[e]] - ev_lvl[e]
                if d * side[e] <= 0.0:
                    wrong += 1
                    if commit:
                        # on the level, nudged to the sub-step's side by one unit in the last place
                        tx[ev_idx[e]] = np.nextafter(ev_lvl[e], ev_lvl[e] + side[e])
        nv = 3 if var else 1
        for j in range(nv):  # F(x; V), F(x; V + dV), F(x; V - dV): one call site
            Vj = V if j == 0 else (V + dV if j == 1 else V - dV)
            rhs(tx, c, Vj, F[j])
        for i in range(n):
            K[st, i] = T * F[0, i]
        if var:
            jac(tx, c, V, Jd)
            kz = KZ[st]
            _sparse_mul(Jd, rowptr, col, Z if st == 0 else tZ, T, kz)
            for i in range(n):
                kz[i, n] += F[0, i]
                kz[i, n + 1] += T * (F[1, i] - F[2, i]) / (2.0 * dV)
    for i in range(n):
        xo[i] = x[i] + H / 6.0 * (K[0, i] + 2.0 * (K[1, i] + K[2, i]) + K[3, i])
    if var:
        Zof = Zo.reshape(nm)
        k0, k1, k2, k3 = KZ[0].reshape(nm), KZ[1].reshape(nm), KZ[2].reshape(nm), KZ[3].reshape(nm)
        for i in range(nm):
            Zof[i] = Zf[i] + H / 6.0 * (k0[i] + 2.0 * (k1[i] + k2[i]) + k3[i])
    return wrong


@njit(cache=True)
def _herm(s, a0, a1, d0, d1):
    s2 = s * s
    s3 = s2 * s
    return (2 * s3 - 3 * s2 + 1) * a0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * a1 + (s3 - s2) * d1


@njit(cache=True)
def _crossing(a0, a1, d0, d1):
    """First root in (0, 1] of the cubic Hermite interpolant with end values a0, a1 and slopes d0, d1.

    The interval is cut at the interpolant's extrema, so a level touched and left
    within one step (near grazing contact) is found too. Returns 2.0 if there is none.
    """
    cuts = np.empty(4)
    cuts[0] = 0.0
    nc = 1
    qa = 6 * a0 + 3 * d0 - 6 * a1 + 3 * d1
    qb = -6 * a0 - 4 * d0 + 6 * a1 - 2 * d1
    qc = d0
    if qa != 0.0:
        disc = qb * qb - 4 * qa * qc
        if disc > 0.0:
            r = np.sqrt(disc)
            s1 = (-qb - r) / (2 * qa)
            s2 = (-qb + r) / (2 * qa)
            if s1 > s2:
                s1, s2 = s2, s1
            if 0.0 < s1 < 1.0:
                cuts[nc] = s1
                nc += 1
            if 0.0 < s2 < 1.0:
                cuts[nc] = s2
                nc += 1
    elif qb != 0.0:
        s1 = -qc / qb
        if 0.0 < s1 < 1.0:
            cuts[nc] = s1
            nc += 1
    cuts[nc] = 1.0
    nc += 1
    for j in range(nc - 1):
        lo, hi = cuts[j], cuts[j + 1]
        plo = _herm(lo, a0, a1, d0, d1) if j > 0 else a0
        phi = _herm(hi, a0, a1, d0, d1) if j < nc - 2 else a1
        if plo == 0.0 and j > 0:
            return lo
        if plo * phi < 0.0:
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                pm = _herm(mid, a0, a1, d0, d1)
                if pm * plo > 0.0:
                    lo, plo = mid, pm
                else:
                    hi = mid
            return hi
    return 2.0


@njit(cache=True)
def _rate(x, c, V, k, r, f):
    """d x[k] / dt: the state ``r`` if given (r >= 0), else from the right-hand side."""
    if r >= 0:
        return x[r]
    rhs(x, c, V, f)
    return f[k]


@njit(cache=True)
def _integrate(x0, T, V, c, N, dV, rowptr, col, ev_idx, ev_lvl, ev_rate, ev_act, sub, var, rec):
    """RK4 over s in [0, 1] with N steps, split at crossings of the event levels.

    A step whose end lies on the other side of a level ``x[ev_idx[e]] = ev_lvl[e]``
    (the flange clearance of a wheelset) is redone as a step to the crossing (located
    on the cubic Hermite interpolant, then polished by Newton on the fraction) and
    the rest, so that no RK4 stage straddles the kink of the dead band: the discrete
    map then keeps the accuracy of RK4 through contact. The split fraction's own
    dependence on x0 is not differentiated: the vector field is continuous on the
    level, so that term vanishes to leading order (the saltation matrix is the
    identity) and ``Phi`` approximates the monodromy of the exact flow.

    While a level is on its active side (``(x - level) * ev_act > 0``: a wheelset
    on its flange, where the flange spring adds a ~130 rad/s lateral mode) steps are
    cut into ``sub`` equal parts. Returns ``(x(1), Z(1), number of splits)``.
    """
    n = x0.size
    m = n + 2
    x = x0.copy()
    Z = np.zeros((n, m))
    if var:
        for i in range(n):
            Z[i, i] = 1.0
    xn = np.empty(n)
    Zn = np.zeros((n, m))
    K = np.empty((4, n))
    KZ = np.empty((4, n, m))
    tx = np.empty(n)
    tZ = np.empty((n, m))
    F = np.empty((3, n))
    Jd = np.empty((n, n))
    f = np.empty(n)
    ne = ev_idx.size
    side = np.zeros(ne)
    h = 1.0 / N
    hs = h / sub
    nsplit = 0
    for i in range(n):
        rec[0, i] = x[i]
    for step in range(N):
        left = h
        skip = -1  # the level just landed on (exactly): its side is the one the motion enters
        pieces = 0
        while left > 1e-13 * h:
            pieces += 1
            if pieces > 64 * (ne + 1) * max(sub, 1):
                # a trajectory that blew up crosses the levels at ever smaller fractions: stop it (non-finite)
                for i in range(n):
                    x[i] = np.nan
                break
            active = False
            for e in range(ne):
                if e != skip:
                    d = x[ev_idx[e]] - ev_lvl[e]
                    side[e] = 1.0 if d > 0.0 else (-1.0 if d < 0.0 else 0.0)
                if side[e] * ev_act[e] > 0.0:
                    active = True
            L = left
            if active and sub > 1:
                # sub-steps on the grid h/sub of this step, the last one shortened to the step's end
                done = h - left
                j = int(np.floor(done / hs * (1.0 + 1e-12))) + 1
                L = min(left, j * hs - done)
                if L < 1e-13 * h:
                    L = min(left, hs)
            # mode 0: trial step; 1: redo on one side; 2: polish the crossing; 3: final step to the crossing
            mode = 0
            frac = 1.0
            e_hit = -1
            new_side = 0.0
            n_pol = 0
            while True:
                H = L if mode < 2 else frac * L
                wrong = _rk4(x, Z, H, T, V, c, dV, rowptr, col, var and mode != 2, xn, Zn, K, KZ, tx, tZ,
                             F, Jd, ev_idx, ev_lvl, side, mode > 0)
                if mode == 0:
                    frac = 2.0
                    for e in range(ne):
                        # a level just landed on has a0 = 0: only a later return through it counts
                        k = ev_idx[e]
                        a0 = x[k] - ev_lvl[e]
                        a1 = xn[k] - ev_lvl[e]
                        d0 = L * T * _rate(x, c, V, k, ev_rate[e], f)
                        d1 = L * T * _rate(xn, c, V, k, ev_rate[e], f)
                        if a0 * a1 < 0.0 or d0 * d1 < 0.0:
                            fr = _crossing(a0, a1, d0, d1)
                            if fr < frac:
                                frac, e_hit = fr, e
                    if e_hit < 0 or frac >= 1.0 - 1e-12 or frac * L < 1e-14:
                        e_hit = -1
                        if wrong > 0:  # no crossing, but a stage predictor stepped over a level: redo on one side
                            mode = 1
                            continue
                        break
                    k = ev_idx[e_hit]
                    new_side = -side[e_hit] if side[e_hit] != 0.0 else (1.0 if xn[k] > ev_lvl[e_hit] else -1.0)
                    mode = 2
                elif mode == 1 or mode == 3:
                    break
                else:
                    # the Hermite guess comes from a step that straddles the kink: Newton on the fraction (each
                    # trial lies on one side) until the sub-step ends on the level to rounding; an end off the
                    # level by eps would leave an O(eps K_ry / (dy/dt)) error in Phi
                    k = ev_idx[e_hit]
                    g = xn[k] - ev_lvl[e_hit]
                    dg = L * T * _rate(xn, c, V, k, ev_rate[e_hit], f)
                    n_pol += 1
                    fr = frac - g / dg if dg != 0.0 else -1.0
                    if abs(g) <= 1e-15 * max(1.0, abs(ev_lvl[e_hit])) or n_pol > 6 or not (0.0 < fr < 1.0):
                        if var:
                            mode = 3
                            continue
                        break
                    frac = fr
            x[:] = xn
            if var:
                Z[:, :] = Zn
            if e_hit < 0:
                left -= L
                skip = -1
            else:
                x[ev_idx[e_hit]] = ev_lvl[e_hit]
                left -= frac * L
                skip = e_hit
                side[e_hit] = new_side
                nsplit += 1
        finite = True
        for i in range(n):
            if not np.isfinite(x[i]):
                finite = False
            rec[step + 1, i] = x[i]
        if not finite:
            break
    return x, Z, nsplit


def flow_variational(x0, T, V, c, N, dV, rowptr, col, rec, events, sub):
    """State and sensitivities ``(xT, Z, n_split)`` over one period (see :func:`_integrate`).

    ``events = (ev_idx, ev_lvl, ev_rate, ev_act)``: state index, level, the index of the
    state's rate (or -1: take it from the right-hand side) and the active side (+1, -1
    or 0) of each event level; ``sub``: sub-steps per step while a level is active.
    """
    return _integrate(x0, T, V, c, N, dV, rowptr, col, *events, int(sub), True, rec)


def flow_period(x0, T, V, c, N, rowptr, col, rec, events, sub):
    """State only ``(xT, n_split)``: the same discrete map as :func:`flow_variational`, ~15 times cheaper."""
    x, _, ns = _integrate(x0, T, V, c, N, 1.0, rowptr, col, *events, int(sub), False, rec)
    return x, ns
