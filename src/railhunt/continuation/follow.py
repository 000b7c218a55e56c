"""Pseudo-arclength continuation of one branch (Keller), through folds.

One step from an accepted point X_k with oriented unit tangent tau_k (scaled
coordinates, docs/continuation.md):

1. predictor X_k + ds tau_k;
2. corrector: Newton on G(X) = 0, tau_k . (X - X_k) = ds;
3. acceptance: the corrector converged, the tangent turned by less than
   ``max_turn`` and the chord to the new point leaves tau_k at an angle of at
   most the turn plus ``max_detour`` (and at most 45 degrees); otherwise ds is
   halved and the step retried. At ds_min a corrector failure records a failed
   point and stops this direction (no endless loop), unless a seam of the
   problem is within reach: then ds is halved on, down to SEAM_DS_FACTOR
   ds_min; or unless the shorter steps that replaced a step refused for its
   detour have not yet covered its length: then the branch goes back to that
   step's base and takes it after all (the points since are dropped, the
   step is logged in ``info["kinks"]``);
4. boundaries: leaving the valid domain, the problem's limit or lam_range is
   located on the step (bisection / Brent) and the branch ends there with an
   ``"end"`` point (reason ``"valid"``, ``"limit"``, ``"lam_range"``);
5. events: sign changes of the fold, Hopf and branch-point test functions
   (``detect``) are located and inserted as labelled points;
6. closed loop (back to the start, angles mod 2 pi) or joining a ``known``
   branch ends the branch without duplicating points;
7. step control: ds grows by ``growth`` after a corrector of <= 3 iterations
   and shrinks after >= 6, within [ds_min, ds_max].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .branch import Branch, SpecialPoint
from .geometry import same_curve, segment_distance
from .detect import NUMERIC_ERRORS, LocalChart, PointData, hopf_pair, point_data, stable_besides_zero, tangent
from .newton import correct, newton
from .problem import ContinuationError, Problem, Scaled

DETECT_ALL = ("fold", "hopf", "branch_point")
#: a step whose corrector fails at ds_min with a seam of the problem (``Problem.seams``) within reach is halved
#: further, down to this fraction of ds_min: at a contact onset the branch can turn within less than ds_min
SEAM_DS_FACTOR = 1e-3


class _Recorder:
    """Rows of a branch under construction."""

    def __init__(self):
        self.pts: list[PointData] = []
        self.types: list[str] = []
        self.special: list[tuple[str, int, dict]] = []
        self.failed: list[dict] = []

    def add(self, pd: PointData, ptype: str, kind: str | None = None, info: dict | None = None) -> int:
        self.pts.append(pd)
        self.types.append(ptype)
        if kind is not None:
            self.special.append((kind, len(self.pts) - 1, dict(info or {})))
        return len(self.pts) - 1

    def mark_end(self, reason: str, **extra) -> None:
        """Label the last solution row as the end of the branch."""
        i = len(self.pts) - 1
        while i >= 0 and self.types[i] == "failed":
            i -= 1
        for kind, idx, info in self.special:
            if kind == "end" and idx == i:  # the start is also the end (no step taken)
                info["stop"] = reason
                info.update(extra)
                return
        self.types[i] = "end"
        self.special.append(("end", i, dict(reason=reason, **extra)))


def _known_segments(sc: Scaled, branches) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per known branch: chord start and end points and the branch's end rows (scaled)."""
    out = []
    for br in branches:
        X = np.column_stack([br.u / sc.su, br.lam / sc.sl])
        pairs = br.segments()
        ok = np.flatnonzero(br.ok)
        ends = X[[ok[0], ok[-1]]] if (len(ok) and not br.closed) else np.zeros((0, sc.n + 1))
        if not pairs:
            out.append((np.zeros((0, sc.n + 1)), np.zeros((0, sc.n + 1)), ends))
            continue
        ia, ib = np.array(pairs).T
        out.append((X[ia], X[ib], ends))
    return out


@dataclass(frozen=True)
class FollowSettings:
    """How :func:`follow` steps, corrects and detects: one object passed whole (fields: see ``follow``)."""

    ds: float = 0.01
    ds_min: float = 1e-8
    ds_max: float = 0.1
    max_steps: int = 2000
    tol: float = 1e-10
    xtol: float = 1e-9
    max_corr_iter: int = 8
    growth: float = 1.5
    max_turn: float = 0.5
    max_detour: float = 0.05
    join_tol: float = 1e-5
    stab_tol: float = 1e-9
    detect: tuple = DETECT_ALL
    chord: bool = False


def follow(problem: Problem, u0, lam0: float, lam_range, settings: FollowSettings | None = None, *,
           direction: int = +1, tangent0=None, known=(), watch=None, **overrides) -> Branch:
    """Follow the branch of G(u, lam) = 0 through (u0, lam0) by pseudo-arclength continuation.

    Parameters
    ----------
    problem : Problem
    u0 : array_like (n,)
        A guess of a solution at lam0 (corrected by ``newton`` first).
    lam0 : float
        Start parameter, inside ``lam_range``.
    lam_range : (float, float)
        The branch ends (``"end"``, reason "lam_range") where it leaves this interval.
    settings : FollowSettings, optional
        The step, corrector and detection settings below (default ``FollowSettings()``); ``**overrides``
        replaces single fields (``follow(..., ds=0.05)``); an unknown name is a TypeError.
    ds, ds_min, ds_max : float
        Initial, minimum and maximum step in scaled arclength
        sqrt(|du / u_scale|^2 + (dlam / lam_scale)^2).
    max_steps : int
        Maximum number of accepted steps.
    direction : {+1, -1}
        Initial sign of dlam/ds (at a start exactly on a fold: sign of the largest
        tangent component). Ignored when ``tangent0`` is given.
    tol : float
        Residual tolerance max|G| of the corrector (units of G).
    xtol : float
        Tolerance on the last corrector step (scaled units).
    max_corr_iter : int
        Corrector iterations before a step counts as failed.
    growth : float
        Step growth / shrink factor.
    max_turn : float
        Largest accepted angle (rad) between consecutive tangents; guards against
        jumping between branches.
    max_detour : float
        Largest accepted excess (rad) of the chord's angle to tau_k over the tangent's turn. Along a smooth arc
        the chord lies within the cone of the arc's tangents, so its angle to tau_k is at most the largest turn
        within the step, the turn at its end if the curve bends one way. A larger angle means that the step
        skipped a bend or the corrector landed on a neighbouring curve whose tangent is parallel. Such a step
        is halved; if the shorter steps then end at a failed point before they have covered its length, the
        refused step is taken after all.
    tangent0 : array_like (n+1,), optional
        Initial direction (du, dlam) in the units of u and lam, e.g.
        ``-branch.tangent[-1]`` to reverse a branch from its last point.
    known : sequence of Branch
        Branches already found: this one ends (reason "joined") when it runs onto
        one of them with a parallel tangent, so no piece is computed twice.
    join_tol : float
        Distance (scaled) below which two branches / a loop's ends are identified;
        the tolerance used is max(join_tol, 0.1 x the local segment length).
    stab_tol : float
        Stable iff every eigenvalue has Re < -stab_tol max(1, max|eig|).
    detect : iterable of str
        Which special points to detect and locate.
    chord : bool
        Correct with the Jacobian of the point the predictor starts from (``correct`` with ``JX0``: the
        step's base point, or in an event's bracket the nearest point solved), refreshed only when an
        iteration contracts poorly, instead of a new Jacobian at every iterate; the step then grows when the
        correction needed at most two new Jacobians and shrinks at five (the Newton rule counts iterations,
        three and six). Fewer Jacobians per point; the points differ within the corrector's tolerances, and
        so does the sampling of the branch, which is not bit for bit the Newton corrector's.
    watch : object with ``note(str)`` and ``over() -> bool``, optional
        Told where the branch is at every step (:class:`railhunt.stagelog.Watch`); once ``over()``, the
        branch ends there (reason "budget").

    Returns
    -------
    Branch
        Starts with the corrected start point. Ends are labelled, failures recorded.

    Raises
    ------
    ContinuationError
        The start does not converge, lies outside lam_range or the valid domain.
    """
    fs = replace(settings or FollowSettings(), **overrides)
    ds, ds_min, ds_max, max_steps, tol, xtol = fs.ds, fs.ds_min, fs.ds_max, fs.max_steps, fs.tol, fs.xtol
    max_corr_iter, growth, max_turn, max_detour, join_tol, stab_tol = (
        fs.max_corr_iter, fs.growth, fs.max_turn, fs.max_detour, fs.join_tol, fs.stab_tol)
    chord = bool(fs.chord)
    detect = set(fs.detect)
    unknown = detect - set(DETECT_ALL)
    if unknown:
        raise ValueError(f"unknown detect entries {sorted(unknown)}; choose from {DETECT_ALL}")
    if not (0 < ds_min <= ds <= ds_max):
        raise ValueError(f"need 0 < ds_min <= ds <= ds_max, got ds_min={ds_min}, ds={ds}, ds_max={ds_max}")
    lo, hi = sorted(float(x) for x in lam_range)
    if not lo <= lam0 <= hi:
        raise ContinuationError(f"start lam = {lam0!r} outside lam_range [{lo}, {hi}]")
    u0 = np.asarray(u0, dtype=float).reshape(-1)
    n = len(u0)
    sc = Scaled(problem, n)
    u0, ninfo = newton(problem, u0, lam0, tol=tol, xtol=xtol)
    if not problem.is_valid(u0, lam0):
        raise ContinuationError(f"start solution at lam = {lam0!r}, u = {u0.tolist()} is outside the valid domain")
    X0 = sc.X(u0, lam0)

    # Initial tangent: SVD null vector oriented by tangent0 or by the requested dlam sign.
    JX0, _ = sc.J(X0)
    t0 = tangent(JX0, None)
    if tangent0 is not None:
        ref = np.asarray(tangent0, dtype=float).reshape(-1) / sc.s_all
        if ref.shape != (n + 1,) or not np.linalg.norm(ref) > 0:
            raise ValueError(f"tangent0 must be a non-zero vector of length {n + 1}")
        t0 = t0 if t0 @ ref >= 0 else -t0
    else:
        if direction not in (1, -1):
            raise ValueError(f"direction must be +1 or -1, got {direction!r}")
        k = n if abs(t0[n]) > 1e-12 else int(np.argmax(np.abs(t0)))
        t0 = t0 * (direction * np.sign(t0[k]))
    P0 = point_data(sc, X0, None, stab_tol, ninfo["residual"], tau=t0)

    rec = _Recorder()
    rec.add(P0, "end", "end", dict(reason="start"))
    kn = _known_segments(sc, known)
    info = dict(kinks=[], neutral_saddles=[], unexplained_stability_changes=[], unlocated_events=[])
    cos_max = math.cos(max_turn)
    cur, steps, far, closed = P0, 0, 0.0, False
    seam_retry = False
    refused = None  # the first step refused for its detour alone, until shorter steps have covered its length
    stop = None

    while stop is None:
        if steps >= max_steps:
            rec.mark_end("max_steps")
            stop = "max_steps"
            break
        if watch is not None:
            watch.note(f"continuation step {steps + 1} from lam = {sc.unscale(cur.X)[1]:.4f}, trying ds = {ds:.3g}")
            if watch.over():
                rec.mark_end("budget")
                stop = "budget"
                break
        X_pred = cur.X + ds * cur.tau
        Xn, cinfo = correct(sc, X_pred, cur.tau, cur.X, ds, tol, xtol, max_corr_iter, cur.JX if chord else None)
        new = None
        leaves_domain = False
        if Xn is not None:
            if not sc.valid(Xn):
                leaves_domain = True
            else:
                try:
                    new = point_data(sc, Xn, cur.tau, stab_tol, cinfo["residual"])
                except NUMERIC_ERRORS as e:
                    cinfo["reason"] = f"point data failed: {e}"
        elif not sc.in_domain(X_pred):
            # the residual may be undefined outside the domain; the limit lies where it is defined, but a
            # predictor, unlike a corrected point, may be where it is not (beyond the speeds of the problem)
            leaves_domain = True

        if new is not None and not leaves_domain:
            cos_turn = float(new.tau @ cur.tau)
            turned, jumped, detoured = _verdict(cos_turn, Xn - X_pred, ds, cos_max, max_detour)
            if (turned or jumped or detoured) and ds > ds_min:
                if refused is None and not (turned or jumped):
                    refused = _Refused(cur, steps, far, seam_retry, ds, X_pred, Xn, cinfo, new, rec, info)
                ds = max(0.5 * ds, ds_min)
                continue
            if turned or jumped or detoured:
                info["kinks"].append(dict(lam=sc.unscale(Xn)[1], turn_cos=cos_turn))
        elif not leaves_domain:  # corrector failure
            if ds <= ds_min and not seam_retry and _near_seam(sc, cur.X, X_pred, cinfo["X_last"]):
                seam_retry = True  # this step may go below ds_min until it succeeds or reaches the seam floor
            floor = ds_min * SEAM_DS_FACTOR if seam_retry else ds_min
            if ds > floor:
                ds = max(0.5 * ds, floor)
                continue
            if refused is not None:
                # the shorter steps that replaced a step refused for its detour end at a corner they cannot
                # pass: back to that step's base, and take the step after all
                dropped = len(rec.pts) - refused.n_rows
                cur, steps, far, seam_retry, ds, X_pred, Xn, cinfo, new = refused.restore(rec, info)
                refused = None
                info["kinks"].append(dict(lam=sc.unscale(Xn)[1], turn_cos=float(new.tau @ cur.tau),
                                          detour=True, rows_dropped=dropped))
        if new is None and not leaves_domain:
            Xl = cinfo["X_last"] if np.all(np.isfinite(cinfo["X_last"])) else X_pred
            ul, laml = sc.unscale(Xl)
            rec.failed.append(dict(lam=laml, u=ul, residual=cinfo["residual"], history=cinfo["history"],
                                   ds=ds, reason=cinfo["reason"], lam_pred=sc.unscale(X_pred)[1]))
            rec.mark_end("newton_failed")
            rec.add(PointData(X=Xl, tau=cur.tau, eig=np.full(cur.eig.size, np.nan + 0j), stable=False,
                              n_unstable=-1, psi=np.nan, bp=np.nan, residual=cinfo["residual"]), "failed")
            stop = "newton_failed"
            break

        # ---- the accepted step ends at s_end with point `end` (None: no new point)
        chart = LocalChart(sc, cur, tol, xtol, max_corr_iter, stab_tol, chord)
        s_end, end, end_reason = ds, new, None
        if leaves_domain:
            # A point counts as on the curve only if it passes the step acceptance test, so the
            # bisection cannot slide onto another branch that crosses near the boundary.
            def on_curve(s, X, chart=chart, cur=cur):
                pd = chart.point(s)
                return (pd is not None and pd.tau @ cur.tau >= cos_max
                        and np.linalg.norm(X - cur.X - s * cur.tau) <= s)

            s_end, s_out = chart.bisect(lambda s, X: sc.valid(X) and on_curve(s, X), ds, max(ds_min, 1e-6 * ds))
            X_out = chart.X(s_out)
            genuine = X_out is not None and not sc.valid(X_out) and on_curve(s_out, X_out)
            if not genuine and ds > ds_min:
                # the step failed (corrector jump or divergence), the curve did not leave the domain
                ds = max(0.5 * ds, ds_min)
                continue
            end = chart.point(s_end) if s_end > 1e-12 * ds else None
            end_reason = sc.exit_reason(X_out) if X_out is not None else "valid"
            if end is None:
                s_end = 0.0
        if end is not None:
            lam_e = sc.unscale(end.X)[1]
            if not lo <= lam_e <= hi:
                bound = hi if lam_e > hi else lo
                f = lambda pd, b=bound: sc.unscale(pd.X)[1] - b  # noqa: E731
                s_b, _ = chart.locate(f, s_end, f(cur), f(end), xtol=1e-12 * s_end)
                end = chart.point(s_b) if s_b > 1e-12 * s_end else None
                s_end = s_b if end is not None else 0.0
                end_reason = "lam_range"
                if end is not None:
                    end = _on_bound(problem, sc, end, bound, cur.tau, tol, xtol, stab_tol)

        # closed loop: the new chord passes the start (angles mod 2 pi)
        closing = None
        if end is not None and end_reason is None and steps >= 2:
            closing = _closes(sc, cur, end, P0, far, join_tol, tol, xtol)
            if closing is not None:
                s_end, end = float(cur.tau @ (closing.X - cur.X)), closing

        # joining a known branch: end exactly at that branch's end row (no gap, no overlap)
        joined = None
        if end is not None and closing is None:
            joined = _joins(sc, kn, end, s_end, join_tol, tol, xtol)
            if joined is not None:
                end, end_reason = None, "joined"
                for Xe in kn[joined][2]:
                    se = float(cur.tau @ sc.diff(Xe, cur.X))
                    if 1e-12 * ds < se <= 1.05 * s_end:
                        pe = chart.point(se)
                        if pe is not None and np.linalg.norm(sc.diff(pe.X, Xe)) <= max(join_tol, 1e-3 * se):
                            end, s_end = pe, se
                            break

        # ---- events on (0, s_end)
        if end is not None and s_end > 1e-12 * ds:
            if end is new:  # the step's corrected point, on the chart's hyperplane at ds: a predictor base
                chart.remember(s_end, end)
            events = _events(sc, chart, cur, end, s_end, detect, info)
            for _s_ev, kind, pd, einfo in sorted(events, key=lambda e: e[0]):
                rec.add(pd, kind, kind, einfo)
            a, b = cur.n_unstable, end.n_unstable
            if a != b and not events:
                info["unexplained_stability_changes"].append(
                    dict(lam=(sc.unscale(cur.X)[1], sc.unscale(end.X)[1]), n_unstable=(a, b)))

        if joined is not None:
            if end is None:
                rec.mark_end("joined", branch=joined)
            else:
                rec.add(end, "end", "end", dict(reason="joined", branch=joined))
            stop = "joined"
            break
        if closing is not None:
            closed = True
            stop = "closed"
            break
        if end is None:
            rec.mark_end(end_reason)
            stop = end_reason
            break
        if end_reason is not None:
            rec.add(end, "end", "end", dict(reason=end_reason))
            stop = end_reason
            break
        rec.add(end, "regular")
        steps += 1
        seam_retry = False
        far = max(far, float(np.linalg.norm(sc.diff(end.X, X0))))
        cur = end
        if refused is not None:
            refused.covered += s_end
            if refused.covered >= refused.step[0]:
                refused = None
        # Newton's work is its iterations, each with a Jacobian; the chord's is the Jacobians it evaluated, plus the
        # base point's, which the chord reuses
        work = cinfo["jacobians"] + 1 if chord else cinfo["iterations"]
        if work <= 3:
            ds = min(ds * growth, ds_max)
        elif work >= 6:
            ds = max(ds / growth, ds_min)

    if closed:  # no ends on a loop
        rec.types[0] = "regular"
        rec.special = [s for s in rec.special if not (s[0] == "end" and s[1] == 0)]
    info["stop"] = stop
    return _build(problem, sc, rec, closed, info)


class _Refused:
    """A step refused for its detour alone, with the state of ``follow`` at its base: ``restore`` goes back there
    (drops the rows and the info entries added since) and returns the state and the step."""

    def __init__(self, cur, steps, far, seam_retry, ds, X_pred, Xn, cinfo, new, rec: _Recorder, info: dict):
        self.state = (cur, steps, far, seam_retry)
        self.step = (ds, X_pred, Xn, cinfo, new)
        self.n_rows = len(rec.pts)
        self.n_special = len(rec.special)
        self.n_info = {k: len(v) for k, v in info.items() if isinstance(v, list)}
        self.covered = 0.0  # arclength of the steps accepted since

    def restore(self, rec: _Recorder, info: dict):
        del rec.pts[self.n_rows:], rec.types[self.n_rows:], rec.special[self.n_special:]
        for k, n in self.n_info.items():
            del info[k][n:]
        return self.state + self.step


def _verdict(cos_turn: float, correction: np.ndarray, ds: float, cos_max: float, max_detour: float):
    """(turned, jumped, detoured) of a corrected step: the tangent turned by more than max_turn; the chord
    leaves tau_k at more than 45 degrees (the corrector moved more than ds from the predictor, normal to
    tau_k); the chord's angle to tau_k exceeds the turn by more than max_detour."""
    dist = float(np.linalg.norm(correction))
    turn = math.acos(min(1.0, max(-1.0, cos_turn)))
    return cos_turn < cos_max, dist > ds, math.atan2(dist, ds) > turn + max_detour


def _near_seam(sc: Scaled, X0: np.ndarray, X_pred: np.ndarray, X_last: np.ndarray) -> bool:
    """True if a seam of the problem lies within the step: a seam function changes sign between the step's base
    X0 and its predictor or the corrector's last iterate, or is nearer zero at X0 than its change to the
    predictor (the base has just crossed it)."""
    m0 = sc.seams(X0)
    if m0.size == 0:
        return False
    try:
        mp = sc.seams(X_pred)
        if np.any(np.sign(mp) != np.sign(m0)) or np.any(np.abs(m0) <= np.abs(mp - m0)):
            return True
        if np.all(np.isfinite(X_last)) and np.any(np.sign(sc.seams(X_last)) != np.sign(m0)):
            return True
    except NUMERIC_ERRORS:
        pass
    return False


def _closes(sc, cur: PointData, end: PointData, P0: PointData, far: float, join_tol, tol, xtol):
    """The start point (its image nearest cur) if the chord cur -> end passes it on the same curve, else None."""
    dist, _, L = segment_distance(sc, P0.X, cur.X[None, :], end.X[None, :])
    tolc = max(join_tol, 0.1 * L[0])
    if (dist[0] < tolc and far > 4 * tolc and end.tau @ P0.tau > 0
            and same_curve(sc, cur.X, end.X, P0.X, join_tol, tol, xtol)):
        return PointData(**{**P0.__dict__, "X": cur.X + sc.diff(P0.X, cur.X)})
    return None


def _joins(sc, kn, end: PointData, s_end: float, join_tol, tol, xtol) -> int | None:
    """Index of the first known branch that the new point lies on (parallel chord, same curve), else None."""
    for j, (A, B, _) in enumerate(kn):
        if len(A) == 0:
            continue
        dist, dirs, L = segment_distance(sc, end.X, A, B)
        tolj = np.maximum(join_tol, 0.1 * np.maximum(L, s_end))
        hit = np.flatnonzero((dist < tolj) & (np.abs(dirs @ end.tau) > 0.9))
        if hit.size:
            k = hit[np.argmin(dist[hit])]
            if same_curve(sc, A[k], B[k], end.X, join_tol, tol, xtol):
                return j
    return None


def _on_bound(problem, sc, pd: PointData, bound: float, tau_ref, tol, xtol, stab_tol) -> PointData:
    """Polish a located boundary point to lam = bound exactly (Newton at fixed lam), if that stays close."""
    u, _ = sc.unscale(pd.X)
    try:
        u2, ninfo = newton(problem, u, bound, tol=tol, xtol=xtol, max_iter=8, line_search=False)
        X2 = sc.X(u2, bound)
        if np.linalg.norm(X2 - pd.X) <= 1e-6:
            return point_data(sc, X2, tau_ref, stab_tol, ninfo["residual"])
    except (ContinuationError,) + NUMERIC_ERRORS:
        pass
    return pd


def _events(sc, chart: LocalChart, a: PointData, b: PointData, s_b: float, detect, info) -> list:
    """Locate the sign changes of the test functions between accepted points a and b."""
    n = sc.n
    out = []
    # to the corrector's own precision (its xtol, scaled units): finer digits of s are only the corrector's scatter,
    # and below it Brent bisects that scatter, one corrector solve and stability matrix per step
    xt = max(1e-13, 1e-12 * s_b, chart.xtol)
    lam_a, lam_b = sc.unscale(a.X)[1], sc.unscale(b.X)[1]

    def unlocated(kind):  # never silently dropped
        info["unlocated_events"].append(dict(kind=kind, lam=(lam_a, lam_b)))

    sideless_fold = False  # a fold located on this step with no stable side
    if "fold" in detect and (a.tau[n] > 0) != (b.tau[n] > 0):
        s, pd, ok = chart.locate_point(lambda pd: pd.tau[n], s_b, a.tau[n], b.tau[n], xt)
        if pd is None:
            unlocated("fold")
        else:
            # a side of the fold is stable only if all but the fold's zero eigenvalue are: the step's end points
            # can be stable through an event the test functions miss (e.g. a Hopf just past the fold whose pair
            # forms from two real eigenvalues, so that psi changes sign twice within the step)
            side = stable_besides_zero(pd.eig, chart.stab_tol)
            sideless_fold = not side
            out.append((s, "fold", pd, dict(turn="max" if a.tau[n] > 0 else "min", stable_before=a.stable and side,
                                            stable_after=b.stable and side, located=ok)))
    if "hopf" in detect and np.isfinite(a.psi) and np.isfinite(b.psi) and (a.psi > 0) != (b.psi > 0):
        s, pd, ok = chart.locate_point(lambda pd: pd.psi, s_b, a.psi, b.psi, xt)
        if pd is None:
            unlocated("hopf")
        else:
            l1, l2, is_pair = hopf_pair(pd.eig)
            if is_pair:
                out.append((s, "hopf", pd, dict(omega=abs(float(l1.imag)), to_unstable=b.n_unstable > a.n_unstable,
                                                stable_before=a.stable, stable_after=b.stable, located=ok)))
            else:
                info["neutral_saddles"].append(dict(lam=sc.unscale(pd.X)[1], eig=(complex(l1), complex(l2))))
    if sideless_fold and (a.stable or b.stable) and not any(kind == "hopf" for _, kind, _, _ in out):
        info["unexplained_stability_changes"].append(dict(lam=(lam_a, lam_b), n_unstable=(a.n_unstable, b.n_unstable),
                                                          note="a stable end point beside a fold with no stable side"))
    if "branch_point" in detect and np.isfinite(a.bp) and np.isfinite(b.bp) and (a.bp > 0) != (b.bp > 0):
        s, pd, ok = chart.locate_point(lambda pd: pd.bp, s_b, a.bp, b.bp, xt)
        if pd is None:
            unlocated("branch_point")
        else:
            out.append((s, "branch_point", pd, dict(stable_before=a.stable, stable_after=b.stable, located=ok)))
    return out


def _build(problem: Problem, sc: Scaled, rec: _Recorder, closed: bool, info: dict) -> Branch:
    N, n = len(rec.pts), sc.n
    m = rec.pts[0].eig.size
    lam = np.empty(N)
    u = np.empty((N, n))
    eig = np.full((N, m), np.nan + 0j)
    mon = np.full(N, np.nan)
    tau = np.empty((N, n + 1))
    stable = np.zeros(N, dtype=bool)
    for i, pd in enumerate(rec.pts):
        u[i], lam[i] = sc.unscale(pd.X)
        tau[i] = pd.tau * sc.s_all
        if rec.types[i] != "failed":
            eig[i] = pd.eig
            stable[i] = pd.stable
        try:
            mon[i] = problem.mon(u[i], lam[i])
        except NUMERIC_ERRORS:
            if rec.types[i] != "failed":
                raise
    special = [SpecialPoint(kind, idx, float(lam[idx]), u[idx].copy(), inf) for kind, idx, inf in rec.special]
    special.sort(key=lambda sp: sp.index)
    return Branch(lam=lam, u=u, stable=stable, eigenvalues=eig, monitor=mon,
                  point_type=np.array(rec.types, dtype="<U12"), special=special, failed=rec.failed,
                  closed=closed, tangent=tau, names=problem.component_names(n),
                  periodic=tuple(problem.periodic), info=info)
