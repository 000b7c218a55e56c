"""Pseudo-arclength continuation of periodic orbits in (x0, T, V) with special-point detection.

Keller's method on the shooting system (:mod:`.shooting`): from an accepted point
``u_k`` with unit tangent ``tau_k`` (scaled unknowns), predict ``u_k + ds tau_k`` and
correct on the hyperplane ``tau_k . (u - u_k) = ds``. The new tangent solves
``[[Ju], [tau_k^T]] tau = e``, so ``tau . tau_k > 0`` and the direction survives folds.
A step is rejected (ds halved) when the corrector fails, the tangent turns by more
than ``max_turn`` or the corrector moves farther than ds from the predictor.

Special points between consecutive points ``a`` and ``b`` are located by Brent's
method on the arclength of the chart at ``a`` (each evaluation a corrector solve):

* ``fold``: the speed component of the tangent changes sign (a fold of cycles: a
  multiplier passes +1; the lowest fold speed is the nonlinear critical speed);
* ``branch_point``: a real multiplier passes +1 without a fold;
* ``period_doubling``: a real multiplier passes -1;
* ``torus``: a complex pair leaves or enters the unit circle (Neimark-Sacker);
* ``grazing``: the largest wheelset excursion passes the flange clearance (contact
  onset, where the right-hand side stops being smooth along the cycle).

A multiplier counts as on the unit circle when ``||mu| - 1| <= neutral_tol``; such
``neutral`` cycles (the vertical family of the linear-creep model inside the flange
clearance) are neither stable nor unstable and are skipped by the multiplier tests.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from . import shooting as sh
from .system import OrbitSystem


@dataclass(eq=False)
class OrbitPoint:
    """An accepted point of a branch: the cycle, its multipliers and tangent, its monitors."""

    cycle: sh.Cycle
    floquet: sh.Floquet
    tau: np.ndarray
    y_max: float
    contacts: np.ndarray
    kind: str = "regular"
    info: dict = field(default_factory=dict)

    @property
    def u(self) -> np.ndarray:
        return self.cycle.u

    @property
    def v_kmh(self) -> float:
        return self.cycle.V * 3.6

    @property
    def contact(self) -> float:
        """Largest excursion of any contact state (m); 0 without contact states."""
        return float(np.max(self.contacts)) if self.contacts.size else 0.0

    def stability(self, neutral_tol: float) -> str:
        """'stable', 'unstable' or 'neutral' from the largest non-trivial multiplier."""
        m = self.floquet.max_abs
        if m < 1.0 - neutral_tol:
            return "stable"
        if m > 1.0 + neutral_tol:
            return "unstable"
        return "neutral"

    def n_out(self, neutral_tol: float) -> int:
        return int(np.sum(np.abs(self.floquet.mu) > 1.0 + neutral_tol))

    def has_neutral(self, neutral_tol: float) -> bool:
        return bool(np.any(np.abs(np.abs(self.floquet.mu) - 1.0) <= neutral_tol))


@dataclass(eq=False)
class OrbitBranch:
    """A continued branch of cycles in arclength order, with its special points and end."""

    name: str
    points: list = field(default_factory=list)
    end_reason: str = ""
    rejected: int = 0
    failures: list = field(default_factory=list)
    info: dict = field(default_factory=dict)

    def special(self) -> list:
        return [pt for pt in self.points if pt.kind != "regular"]


@dataclass
class OrbitSettings:
    """Continuation settings (from the config's ``orbits`` section, :func:`.run.continuation_settings`).

    Arclengths ``ds*`` are in scaled units; ``tol`` is the Newton tolerance on the scaled
    residual; a step grows 1.5x after at most ``fast_iter`` Newton iterations and shrinks
    after ``slow_iter`` or more; ``stall_iter > 0`` stops a corrector that has not halved its
    residual in that many iterations (:func:`.shooting.stalled`; 0: off).
    """

    ds: float = 0.05
    ds_min: float = 1e-4
    ds_max: float = 0.3
    max_points: int = 150
    max_turn: float = 0.5
    tol: float = 1e-9
    max_iter: int = 12
    neutral_tol: float = 1e-6
    v_min_kmh: float = 0.0
    v_max_kmh: float = 1e9
    amp_min_m: float = 0.0
    amp_max_m: float = np.inf
    locate_xtol: float = 1e-5
    fast_iter: int = 5
    grazing_accept_tol: float = 1e-5
    slow_iter: int = 9
    stall_iter: int = 0


# --------------------------------------------------------------------------- points
def make_point(system: OrbitSystem, cyc: sh.Cycle, r_orient: np.ndarray, kind: str = "regular", **info) -> OrbitPoint:
    """An :class:`OrbitPoint` from a converged cycle; the tangent is oriented by ``r_orient``."""
    tau = sh.tangent(cyc.Ju, r_orient)
    return OrbitPoint(cycle=cyc, floquet=sh.floquet(system, cyc), tau=tau, y_max=sh.amplitude(system, cyc),
                      contacts=sh.contact_max(system, cyc), kind=kind, info=dict(info))


def chart_point(system, a: OrbitPoint, b: OrbitPoint, r: np.ndarray, sigma: float, st: OrbitSettings,
                accept_tol: float | None = None) -> OrbitPoint:
    """The cycle with ``r . u = sigma`` between a and b (predictor: the secant), tangent oriented from a to b."""
    sa, sb = float(r @ a.u), float(r @ b.u)
    w = (sigma - sa) / (sb - sa) if sb != sa else 0.0
    cyc = sh.correct(system, a.u + w * (b.u - a.u), r, sigma, N=a.cycle.N, Ju0=a.cycle.Ju, tol=st.tol,
                     max_iter=3 * st.max_iter, accept_tol=accept_tol, stall_iter=st.stall_iter)
    return make_point(system, cyc, r * (1.0 if sb >= sa else -1.0))


# --------------------------------------------------------------------------- detection
def _tau_v(pt: OrbitPoint) -> float:
    return float(pt.tau[-1])


def _crossing_multiplier(a: OrbitPoint, b: OrbitPoint, tol: float):
    """The multiplier that crossed the unit circle between a and b (from the side where it is outside)."""
    na, nb = a.n_out(tol), b.n_out(tol)
    src = b if nb > na else a
    mu = src.floquet.mu
    out = mu[np.abs(mu) > 1.0 + tol]
    return complex(out[np.argmin(np.abs(out))])


def _kind_of(mu: complex) -> str:
    ang = abs(np.angle(mu))
    if ang < 1e-6:
        return "branch_point"
    if abs(ang - np.pi) < 1e-6:
        return "period_doubling"
    return "torus"


def _tracked_modulus(mu_ref: complex):
    def g(pt: OrbitPoint) -> float:
        mu = pt.floquet.mu
        return float(np.abs(mu[np.argmin(np.abs(mu - mu_ref))]) - 1.0)

    return g


def detect(system: OrbitSystem, a: OrbitPoint, b: OrbitPoint, st: OrbitSettings, r: np.ndarray | None = None,
           log=None, watch=None) -> list[OrbitPoint]:
    """Special points between consecutive points a and b, located and in arclength order.

    ``r`` is the chart row the step from a to b was taken on (default ``a.tau``, the
    pseudo-arclength chart); each test function is located by Brent's method on
    ``sigma = r . u`` between a and b, every evaluation a corrector solve. ``watch``
    (:class:`railhunt.stagelog.Watch`) is told which location is under way.
    """
    r = a.tau if r is None else r
    tests = []  # (kind, g(point) -> float, info)
    ta, tb = _tau_v(a), _tau_v(b)
    tiny = 1e-7
    fold = abs(ta) > tiny and abs(tb) > tiny and np.sign(ta) != np.sign(tb)
    if fold:
        tests.append(("fold", _tau_v, {"turn": "max" if ta > 0 else "min"}))
    neutral = a.has_neutral(st.neutral_tol) or b.has_neutral(st.neutral_tol)
    if not neutral and a.n_out(st.neutral_tol) != b.n_out(st.neutral_tol):
        mu = _crossing_multiplier(a, b, st.neutral_tol)
        kind = _kind_of(mu)
        if not (fold and kind == "branch_point"):  # the +1 crossing of a fold is the fold itself
            tests.append((kind, _tracked_modulus(mu), {"multiplier": [mu.real, mu.imag]}))
    gap = system.contact_gap
    for j in range(a.contacts.size):  # contact onset (or end) of each contact state: a grazing cycle
        if (a.contacts[j] - gap) * (b.contacts[j] - gap) < 0:
            name = system.contact_names[j] if j < len(system.contact_names) else str(j)
            tests.append(("grazing", lambda pt, j=j: pt.contacts[j] - gap,
                          {"contact": name, "onset": bool(b.contacts[j] > gap)}))
    found = []
    sa, sb = float(r @ a.u), float(r @ b.u)
    for kind, g, info in tests:
        ga, gb = g(a), g(b)
        info = dict(info)
        cache = {}
        # exactly at grazing the discrete map is not smooth and Newton may stall near 1e-6 (1 nm)
        acc = st.grazing_accept_tol if kind == "grazing" else None

        def gs(sig, acc=acc, cache=cache, kind=kind, g=g):
            if sig not in cache:
                if watch is not None:
                    watch.note(f"locating a {kind} between V = {a.v_kmh:.4f} and {b.v_kmh:.4f} km/h "
                               f"(corrector {len(cache) + 1} of Brent's method)")
                cache[sig] = chart_point(system, a, b, r, sig, st, accept_tol=acc)
            return g(cache[sig])

        pt = None
        if ga * gb < 0:
            try:
                sig = brentq(gs, sa, sb, xtol=st.locate_xtol * max(abs(sb - sa), 1e-14), maxiter=40)
                pt = cache.get(sig) or chart_point(system, a, b, r, sig, st, accept_tol=acc)
                info["located"] = True
                info["g"] = float(g(pt))
                if not pt.cycle.converged:
                    info["residual"] = pt.cycle.residual
            except (ValueError, RuntimeError, np.linalg.LinAlgError, sh.ShootingError) as e:
                info["located"] = False
                info["reason"] = f"{type(e).__name__}: {e}"
        else:
            info["located"] = False
            info["reason"] = f"test function does not change sign on the chart ({ga:.3e}, {gb:.3e})"
        if pt is None:  # linear interpolation between a and b; the row is marked unlocated
            w = ga / (ga - gb) if ga != gb else 0.5
            try:
                pt = chart_point(system, a, b, r, sa + w * (sb - sa), st, accept_tol=acc)
            except (sh.ShootingError, np.linalg.LinAlgError) as e:
                if log:
                    log.warning("  %s between %.3f and %.3f km/h not located: %s", kind, a.v_kmh, b.v_kmh, e)
                continue
        pt.kind = kind
        pt.info = info
        pt.info["order"] = float((r @ pt.u - sa) / (sb - sa)) if sb != sa else 0.5
        if kind == "fold":
            pt.info["stable_before"] = a.stability(st.neutral_tol)
            pt.info["stable_after"] = b.stability(st.neutral_tol)
        found.append(pt)
        if log:
            log.info("  %s at V = %.4f km/h, T = %.5f s, y_max = %.4f mm (located: %s)", kind, pt.v_kmh,
                     pt.cycle.T, 1e3 * pt.y_max, info["located"])
    found.sort(key=lambda q: q.info["order"])
    return found


# --------------------------------------------------------------------------- continuation
def _amplitude_step(system: OrbitSystem, a: OrbitPoint, st: OrbitSettings, log=None):
    """Past a corner of the branch: a step on the amplitude chart ``u[amp] = u_a[amp] +- dA``.

    Grazing contact bends a branch within micrometres of amplitude (the map is C^1
    there but its curvature is unbounded), so sharply that the pseudo-arclength
    hyperplane at ``ds_min`` may miss it; the amplitude of y_w11 at the start of the
    cycle keeps growing through such corners. Returns ``(point, chart row)`` or None.
    """
    r = sh.unit_row(system, system.amp_index)
    sgn0 = 1.0 if a.tau[system.amp_index] >= 0 else -1.0
    for sgn in (sgn0, -sgn0):
        for dA in (4 * st.ds_min, 16 * st.ds_min, 64 * st.ds_min):
            try:
                cyc = sh.correct(system, a.u, r, float(r @ a.u) + sgn * dA, N=a.cycle.N, Ju0=a.cycle.Ju, tol=st.tol,
                                 max_iter=3 * st.max_iter, stall_iter=st.stall_iter)
            except (sh.ShootingError, np.linalg.LinAlgError):
                continue
            b = make_point(system, cyc, sgn * r)
            b.info["chart"] = "amplitude"
            if log:
                log.info("  corner passed on the amplitude chart (dA = %+.1e scaled) at V = %.4f km/h", sgn * dA,
                         b.v_kmh)
            return b, sgn * r
    return None


def follow(system: OrbitSystem, start: OrbitPoint, st: OrbitSettings, name: str, log=None, stop=None,
           watch=None) -> OrbitBranch:
    """Continue from ``start`` along ``start.tau`` until a speed/amplitude bound, a failure or ``max_points``.

    ``stop(point) -> str | None`` may end the branch (e.g. on joining another branch). ``watch``
    (:class:`railhunt.stagelog.Watch`) hears every step; once its budget is spent the branch ends
    (``end_reason = "budget"``) with the points found so far.
    """
    br = OrbitBranch(name=name, points=[start])
    ds = st.ds
    a = start
    while True:
        n_regular = sum(1 for q in br.points if q.kind in ("regular", "start"))
        if n_regular >= st.max_points:
            br.end_reason = "max_points"
            break
        if watch is not None:
            watch.note(f"branch {name}, point {len(br.points)}: from V = {a.v_kmh:.4f} km/h, y_max = "
                       f"{1e3 * a.y_max:.4f} mm, trying the step ds = {ds:.3g}")
            if watch.over():
                br.end_reason = "budget"
                break
        u_pred = a.u + ds * a.tau
        x0p, Tp, Vp = system.unpack(u_pred)
        b = None
        try:
            cyc = sh.correct(system, u_pred, a.tau, float(a.tau @ a.u) + ds, N=system.steps(Tp), Ju0=a.cycle.Ju,
                             tol=st.tol, max_iter=st.max_iter, max_step=2.0 * ds + 0.01, stall_iter=st.stall_iter)
            b = make_point(system, cyc, a.tau)
            turn = float(np.arccos(np.clip(b.tau @ a.tau, -1.0, 1.0)))
            moved = float(np.linalg.norm(cyc.u - u_pred))
            why = None
            if turn > st.max_turn:
                why = f"tangent turned {turn:.3f} rad"
            elif moved > ds:
                why = f"corrector moved {moved:.3g} > ds"
        except (sh.ShootingError, ValueError, np.linalg.LinAlgError) as e:
            why = str(e)
        r = a.tau
        if why is not None:
            br.rejected += 1
            if ds > st.ds_min * 1.000001:
                ds = max(0.5 * ds, st.ds_min)
                continue
            if b is not None and why.startswith("tangent"):
                if log:
                    log.info("  kink accepted at ds_min: %s at V = %.3f km/h", why, b.v_kmh)
                b.info["kink"] = why
            else:
                step = _amplitude_step(system, a, st, log)
                if step is None:
                    br.failures.append({"v_kmh": Vp * 3.6, "reason": why})
                    br.end_reason = "newton_failed"
                    if log:
                        log.warning("  branch %s ends at ds_min near V = %.3f km/h: %s", name, Vp * 3.6, why)
                    break
                b, r = step
        ref = system.reference(b.cycle.V)[system.phase_sign_index] / system.x_scale[system.phase_sign_index]
        start_b = float(b.u[system.phase_sign_index] - ref)
        if start_b <= 0.0:
            # the start of the cycle passed through the equilibrium: the branch went through a Hopf point
            # (beyond it lie the same cycles shifted by half a period); end at a, estimate the Hopf point
            start_a = float(a.u[system.phase_sign_index] - ref)
            w = start_a / (start_a - start_b)
            br.info["hopf_estimate"] = {"v_kmh": a.v_kmh + w * (b.v_kmh - a.v_kmh),
                                        "period_s": a.cycle.T + w * (b.cycle.T - a.cycle.T)}
            br.end_reason = "equilibrium"
            if log:
                log.info("  branch %s returned to the equilibrium near V = %.3f km/h (a Hopf point)", name,
                         br.info["hopf_estimate"]["v_kmh"])
            break
        for sp in detect(system, a, b, st, r, log, watch):
            br.points.append(sp)
        br.points.append(b)
        if log:
            fl = b.floquet
            log.info("%s #%d: V = %.3f km/h, T = %.5f s, y_max = %.4f mm, contact = %.4f mm, |mu|max = %.6f, "
                     "|mu_triv - 1| = %.1e, N = %d, newton %d it (%d jac): %s", name, len(br.points) - 1, b.v_kmh,
                     b.cycle.T, 1e3 * b.y_max, 1e3 * b.contact, fl.max_abs, abs(fl.trivial - 1), b.cycle.N,
                     b.cycle.iterations, b.cycle.jac_evals, " ".join(f"{h:.1e}" for h in b.cycle.history))
        V_kmh = b.v_kmh
        if V_kmh < st.v_min_kmh or V_kmh > st.v_max_kmh:
            br.end_reason = "speed_range"
            break
        if b.y_max > st.amp_max_m:
            br.end_reason = "amplitude_max"
            break
        if b.y_max < st.amp_min_m or start_b * system.x_scale[system.phase_sign_index] < st.amp_min_m:
            br.end_reason = "amplitude_min"
            break
        if stop is not None:
            reason = stop(b)
            if reason:
                br.end_reason = reason
                break
        it = b.cycle.iterations
        if r is not a.tau:
            ds = 4 * st.ds_min  # after a corner: restart the step control
        elif it <= st.fast_iter:
            ds = min(1.5 * ds, st.ds_max)
        elif it >= st.slow_iter:
            ds = max(0.6 * ds, st.ds_min)
        a = b
    br.points[-1].kind = "end" if br.points[-1].kind == "regular" else br.points[-1].kind
    br.points[-1].info.setdefault("reason", br.end_reason)
    return br
