"""Nonlinear critical speed by simulation: a slow speed ramp down from the large cycle, and bisection.

Speed ramp (the standard estimate). Start on the converged hunting cycle above the
linear critical speed and lower the speed at a constant rate ``r`` (km/h per s)
inside the compiled RK4 loop. Each cycle of ``y_w11`` gives one point of the
amplitude-versus-speed trace (speed at the cycle's mid time). The motion has
**collapsed** at the first cycle whose amplitude ``max |y_w11 - y_eq|`` is below the
threshold ``collapse_amp_m`` (default 1 mm, a ninth of the flange clearance: the
large cycle runs in flange contact, |y| > delta, so 1 mm is far below any cycle
on the large branch and well above the linear decay's start); the collapse speed
``v_nl`` is interpolated linearly in amplitude between the last cycle above and
the first below. The ramp is repeated at ``r / 2``: for a quasi-static ramp the two
agree (the difference is reported).

A ramp lags behind the fold it passes (the motion needs time to leave the ghost
of the vanished cycle and to decay to the threshold), so ``v_nl(r) < v_fold`` and
``v_nl(r) -> v_fold`` only slowly as ``r -> 0``. Bisection gives the ``r -> 0`` value:
hold the speed constant and classify it by :func:`hold` (the cycle **survives**
if it converges to a cycle above the threshold, **collapses** if the amplitude falls
below it); the lowest surviving speed, to ``bisect_tol_kmh``, is ``v_nl_bisect``.
Each hold starts from the converged cycle at the lowest speed known to survive,
so the motion starts on the large cycle.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import numpy as np

from .. import dofs, linear
from ..params import kmh_to_ms
from . import cycles as cy
from .integrate import Trajectory, rk4, y_limit_m
from ..settings import from_section
from ..stagelog import BudgetExhausted
from .limitcycle import CycleLost, CycleSettings, _concat, perturbed_state, run_to_cycle


@dataclass(frozen=True)
class RampSettings:
    """Config section ``ramp`` (units in the names)."""

    start_above_kmh: float = 50.0
    rate_kmh_per_s: float = 0.05
    collapse_amp_m: float = 1.0e-3
    v_floor_kmh: float = 100.0
    bisect_tol_kmh: float = 0.25
    bisect_margin_kmh: float = 10.0
    hold_s: float = 120.0
    perturb_m: float = 0.01
    bisect_max_jump_kmh: float = 10.0

    @classmethod
    def from_config(cls, section: dict) -> RampSettings:
        return from_section(cls, section, "ramp")


@dataclass
class RampResult:
    """One speed ramp: the collapse speed and the amplitude-versus-speed trace (one point per cycle)."""

    rate_kmh_per_s: float
    v_start_kmh: float
    v_nl_kmh: float
    t_collapse_s: float
    v_kmh: np.ndarray
    amp_m: np.ndarray
    period_s: np.ndarray
    amp_all_m: dict = field(default_factory=dict)
    snapshots: list = field(default_factory=list, repr=False)

    def state_above(self, v_kmh: float) -> tuple[float, np.ndarray]:
        """The full-state snapshot (taken at the end of each chunk) at the lowest speed >= ``v_kmh``."""
        cand = [(v, x) for v, x in self.snapshots if v >= v_kmh]
        if not cand:
            raise ValueError(f"no ramp snapshot at or above {v_kmh:.2f} km/h")
        return min(cand, key=lambda vx: vx[0])

    def trace(self) -> dict:
        out = {"v_kmh": self.v_kmh, "y_w11_amp_m": self.amp_m, "period_s": self.period_s}
        out.update({f"y_{b}_amp_m": a for b, a in self.amp_all_m.items()})
        return out


class _CycleTracker:
    """Cycles of ``y_w11`` collected chunk by chunk, with the largest |y - y_eq| of other bodies per cycle.

    Each :meth:`feed` gets the last two chunks; cycles starting after the last one
    already collected are appended (a crossing time depends only on its sampling
    interval, so the same crossing found in two overlapping windows is identical).
    """

    def __init__(self, y_ref: float, hyst_frac: float, window: int, cols: dict):
        self.y_ref, self.hyst_frac, self.window, self.cols = y_ref, hyst_frac, window, cols
        self.t_start, self.period, self.amp = [], [], []
        self.col_max = {b: [] for b in cols}

    def feed(self, tr: Trajectory) -> None:
        cyc = cy.find_cycles(tr.t, tr["y_w11"], tr["d_y_w11"], self.y_ref, self.hyst_frac, self.window)
        last = self.t_start[-1] if self.t_start else -np.inf
        for k in range(cyc.n):
            t0, T = cyc.t_start[k], cyc.period[k]
            if t0 <= last + 1e-9:
                continue
            self.t_start.append(t0)
            self.period.append(T)
            self.amp.append(cyc.amplitude[k])
            i0, i1 = np.searchsorted(tr.t, [t0, t0 + T])
            for b, (name, ref) in self.cols.items():
                self.col_max[b].append(float(np.max(np.abs(tr[name][i0:i1] - ref))) if i1 > i0 else np.nan)


def speed_ramp(model, p, x_start, v_start_kmh: float, rate_kmh_per_s: float, settings: CycleSettings,
               collapse_amp_m: float = 1e-3, v_floor_kmh: float = 100.0, *, c=None, label: str = "",
               watch=None) -> RampResult:
    """Lower the speed from ``v_start_kmh`` at ``rate_kmh_per_s`` until the cycle collapses.

    ``x_start`` should lie on the converged cycle at ``v_start_kmh``. The equilibrium
    reference ``y_eq`` is taken at the start speed (exact on tangent track, where it
    is zero by symmetry).

    Raises
    ------
    CycleLost
        No collapse before the speed reaches ``v_floor_kmh``.
    SimulationError
        The run diverged.
    BudgetExhausted
        ``watch`` (:class:`railhunt.stagelog.Watch`) says the stage's budget is spent.
    """
    if rate_kmh_per_s <= 0:
        raise ValueError(f"speed_ramp: rate must be > 0 km/h/s, got {rate_kmh_per_s}")
    c = model.coefficients(p) if c is None else c
    s = settings
    V0 = float(kmh_to_ms(v_start_kmh))
    a = -float(kmh_to_ms(rate_kmh_per_s))
    x_eq = linear.equilibrium(model, p, V0, c)
    y_ref = float(x_eq[dofs.Y_W11])
    ylim = y_limit_m(p, s.y_limit_delta)
    win = max(3, int(round(s.window_s / s.record_dt)))
    n_chunk = max(s.save_every, int(round(s.chunk_s / s.dt / s.save_every)) * s.save_every)
    t_floor = (v_start_kmh - v_floor_kmh) / rate_kmh_per_s
    x, t = np.asarray(x_start, dtype=float), 0.0
    snapshots = [(float(v_start_kmh), x.copy())]
    cols = {b: (f"y_{b}", float(x_eq[dofs.q_index(f"y_{b}")])) for b in dofs.WHEELSETS[1:] + dofs.BOGIES}
    tracker = _CycleTracker(y_ref, s.hyst_frac, win, cols)
    prev = None
    while True:
        if watch is not None:
            watch.note(f"speed ramp at {rate_kmh_per_s:g} km/h/s from {v_start_kmh:.2f} km/h: now at "
                       f"{v_start_kmh - rate_kmh_per_s * t:.2f} km/h, {len(tracker.amp)} cycles, waiting for the "
                       f"amplitude to fall below {collapse_amp_m:g} m")
            watch.check()
        tr = rk4(model, c, x, V0 + a * t, s.dt, n_chunk, save_every=s.save_every, dVdt=a, t0=t, y_limit=ylim,
                 label=label)
        x, t = tr.x_final, tr.t[-1]
        snapshots.append((float(v_start_kmh - rate_kmh_per_s * t), x.copy()))
        # the cycles of the last two chunks (the overlap keeps cycles across the chunk boundary whole)
        tracker.feed(_concat([prev, tr]) if prev is not None else tr)
        prev = tr
        amp = np.asarray(tracker.amp)
        below = np.nonzero(amp < collapse_amp_m)[0]
        if below.size and below[0] == 0:
            raise CycleLost(f"{label + ': ' if label else ''}speed ramp from {v_start_kmh:.2f} km/h starts below "
                            f"the collapse threshold {collapse_amp_m:g} m: not on the large cycle")
        if below.size:
            break
        if t >= t_floor:
            last = amp[-1] if amp.size else np.nan
            raise CycleLost(f"{label + ': ' if label else ''}speed ramp at {rate_kmh_per_s:g} km/h/s: no collapse "
                            f"down to {v_floor_kmh:.1f} km/h (last amplitude {last:.3g} m)")
    t_start, period = np.asarray(tracker.t_start), np.asarray(tracker.period)
    t_mid = t_start + 0.5 * period
    v_mid = v_start_kmh - rate_kmh_per_s * t_mid
    k = below[0]
    A0, A1 = amp[k - 1], amp[k]
    w = (A0 - collapse_amp_m) / (A0 - A1)
    t_col = t_mid[k - 1] + w * (t_mid[k] - t_mid[k - 1])
    v_nl = v_start_kmh - rate_kmh_per_s * t_col
    amp_all = {b: np.asarray(v) for b, v in tracker.col_max.items()}
    return RampResult(rate_kmh_per_s=rate_kmh_per_s, v_start_kmh=v_start_kmh, v_nl_kmh=float(v_nl),
                      t_collapse_s=float(t_col), v_kmh=v_mid, amp_m=amp, period_s=period,
                      amp_all_m=amp_all, snapshots=snapshots)


def hold(model, p, v_kmh: float, x0, settings: CycleSettings, collapse_amp_m: float, hold_s: float, *, c=None,
         label: str = ""):
    """Hold the speed constant from ``x0``: ``"cycle"`` (survives), ``"collapsed"`` or ``"not_converged"``.

    Returns the :class:`~railhunt.simulate.limitcycle.CycleResult`.
    """
    return run_to_cycle(model, p, v_kmh, x0, settings, c=c, settle_amp=collapse_amp_m, settle_status="collapsed",
                        label=label, t_max_s=hold_s)


@dataclass
class BisectResult:
    """Lowest speed where the held cycle survives: bracket ``[v_lo (collapses), v_hi (survives)]``."""

    v_lo_kmh: float
    v_hi_kmh: float
    y_w11_amp_hi_m: float
    tests: list

    @property
    def v_nl_kmh(self) -> float:
        return self.v_hi_kmh


def bisect_nl(model, p, v_lo_kmh: float, v_hi_kmh: float, x_hi, settings: CycleSettings, collapse_amp_m: float,
              hold_s: float, tol_kmh: float, *, margin_kmh: float = 10.0, v_floor_kmh: float = 100.0, c=None,
              label: str = "", log=None, max_jump_kmh: float = 10.0, watch=None, tests: list | None = None
              ) -> BisectResult:
    """Bisect for the lowest speed at which the held cycle survives.

    ``x_hi`` is a state on the cycle at ``v_hi_kmh`` (verified here: it must survive);
    if ``v_lo_kmh`` survives too, the bracket moves down by ``margin_kmh`` until it
    collapses (not below ``v_floor_kmh``). A hold that neither converges nor collapses within
    ``hold_s`` counts as surviving (the motion stayed on the cycle for the whole hold)
    and is flagged ``"unresolved"`` in ``tests``.

    Each test speed is reached from the lowest surviving speed in steps of at most
    ``max_jump_kmh`` (intermediate holds): the large cycle's basin is thin, and a
    jump of tens of km/h onto a speed where the cycle exists can still lose it,
    which would bias the bisection upward. If an intermediate speed collapses, so
    does the test speed (it lies below).

    ``tests`` (a list) receives every hold as it is done, so a caller sees them even when the bisection
    stops early (``watch``: :class:`railhunt.stagelog.Watch`, checked before every hold).
    """
    c = model.coefficients(p) if c is None else c
    tests = [] if tests is None else tests

    def hold_logged(v, x):
        if watch is not None:
            watch.note(f"bisection: holding {v:.3f} km/h for at most {hold_s:g} s (bracket {lo:.3f}-{hi:.3f} km/h)")
            watch.check()
        r = hold(model, p, v, x, settings, collapse_amp_m, hold_s, c=c, label=label)
        if log:
            log(f"hold {v:.3f} km/h: {r.status} (y_w11 amplitude {r.amp_m['w11']:.4g} m, t = {r.t_end:.1f} s)")
        return r

    def classify(v, x, v_from=None):
        if v_from is not None and v_from - v > max_jump_kmh:
            n = int(np.ceil((v_from - v) / max_jump_kmh - 1e-9))
            for vv in np.linspace(v_from, v, n + 1)[1:-1]:
                r = hold_logged(float(vv), x)
                if r.status == "collapsed":
                    tests.append({"v_kmh": float(v), "status": "collapsed", "survives": False, "t_s": r.t_end,
                                  "y_w11_amp_m": r.amp_m["w11"], "unresolved": False,
                                  "collapsed_on_the_way_at_kmh": float(vv)})
                    return False, r
                x = r.x_final
        r = hold_logged(v, x)
        ok = r.status != "collapsed"
        tests.append({"v_kmh": float(v), "status": r.status, "survives": ok, "t_s": r.t_end,
                      "y_w11_amp_m": r.amp_m["w11"], "unresolved": r.status == "not_converged"})
        return ok, r

    lo, hi = v_lo_kmh, v_hi_kmh
    ok, r_hi = classify(v_hi_kmh, x_hi)
    if not ok:
        raise CycleLost(f"{label + ': ' if label else ''}bisection: the cycle does not survive at the upper "
                        f"bracket {v_hi_kmh:.2f} km/h")
    x_hi, amp_hi = r_hi.x_final, r_hi.amp_m["w11"]
    lo, hi = v_lo_kmh, v_hi_kmh
    ok, r = classify(lo, x_hi, hi)
    while ok:
        # the lower bracket survives too (the ramp's lag was small): move the bracket down
        if lo - margin_kmh < v_floor_kmh:
            raise CycleLost(f"{label + ': ' if label else ''}bisection: the cycle survives down to {lo:.2f} km/h "
                            f"(floor {v_floor_kmh:.1f} km/h)")
        hi, x_hi, amp_hi = lo, r.x_final, r.amp_m["w11"]
        lo -= margin_kmh
        ok, r = classify(lo, x_hi, hi)
    while hi - lo > tol_kmh:
        mid = 0.5 * (lo + hi)
        ok, r = classify(mid, x_hi, hi)
        if ok:
            hi, x_hi, amp_hi = mid, r.x_final, r.amp_m["w11"]
        else:
            lo = mid
    return BisectResult(v_lo_kmh=lo, v_hi_kmh=hi, y_w11_amp_hi_m=amp_hi, tests=tests)


@dataclass
class RampOutcome:
    """What :func:`run_ramp` found: ``summary`` (the content of ``ramp.json``, :meth:`to_json`) and the
    simulations behind it (the start cycle, the two ramps), for a caller that wants their trajectories.

    ``outcome[key]`` reads the summary."""

    summary: dict
    start: object = None  # limitcycle.CycleResult of the ramp start
    ramps: list = field(default_factory=list)  # RampResult at rate and rate / 2

    def __getitem__(self, key):
        return self.summary[key]

    def to_json(self) -> dict:
        return dict(self.summary)


def run_ramp(model, p, v_cr_kmh: float, settings: CycleSettings, rs: RampSettings, *, label: str = "", log=None,
             watch=None, clock=None) -> RampOutcome:
    """The whole ramp stage for one case and creep law (its summary is the content of ``ramp.json``).

    1. Converge the large cycle at ``v_cr + start_above_kmh`` from the equilibrium
       with ``y_w11 += perturb_m`` (an unconverged start within ``t_max_s`` is
       accepted if its amplitude is above the collapse threshold; its status is reported).
    2. Ramp down at ``rate`` and at ``rate / 2``; ``v_nl_kmh`` is the collapse speed at
       ``rate``, ``rate_halving_diff_kmh`` the change at ``rate / 2``.
    3. Bisect between the slower ramp's collapse speed (collapses at constant speed:
       the ramp lags the fold) and ``bisect_margin_kmh`` above it.

    ``status`` says how it ended, ``reason`` why: ``found``; ``no_large_cycle`` (no cycle at the start),
    ``no_collapse`` (the cycle survives down to ``v_floor_kmh``) or ``budget_exhausted`` (``watch``,
    :class:`railhunt.stagelog.Watch`), each with every number found up to there and None for the rest.

    ``clock`` (a :class:`railhunt.stagelog.StageClock`) times the bisection as its phase ``"bisection"``.
    """
    log = log or (lambda *_: None)
    bisection = clock.phase("bisection") if clock is not None else contextlib.nullcontext()
    c = model.coefficients(p)
    v0 = v_cr_kmh + rs.start_above_kmh
    out = {"v_cr_kmh": v_cr_kmh, "v_start_kmh": v0, "status": "found", "reason": "",
           "rate_kmh_per_s": rs.rate_kmh_per_s, "v_nl_kmh": None, "v_nl_half_rate_kmh": None,
           "rate_halving_diff_kmh": None, "v_nl_bisect_kmh": None, "bisect_bracket_kmh": None,
           "bisect_tol_kmh": rs.bisect_tol_kmh, "bisect_unresolved": [], "bisect_tests": [],
           "y_w11_amp_at_v_nl_bisect_m": None, "collapse_amp_m": rs.collapse_amp_m, "start_cycle": None,
           "trace": None, "trace_half_rate": None}
    res = RampOutcome(out)
    tests: list = []
    try:
        if watch is not None:
            watch.note(f"converging the large cycle at the ramp start {v0:.2f} km/h")
            watch.check()
        x0 = perturbed_state(model, p, v0, {"y_w11": rs.perturb_m}, c)
        start = run_to_cycle(model, p, v0, x0, settings, c=c, label=label)
        out["start_cycle"], res.start = start.summary(), start
        if start.lost(rs.collapse_amp_m):
            raise _Outcome("no_large_cycle", f"no large cycle at the ramp start {v0:.2f} km/h "
                                             f"(status {start.status}, amplitude {start.amp_m['w11']:.3g} m, "
                                             f"threshold {rs.collapse_amp_m:g} m)")
        log(f"start cycle at {v0:.2f} km/h: amplitude {start.amp_m['w11']:.4g} m, period {start.period_s:.4f} s")
        for rate, key in ((rs.rate_kmh_per_s, "v_nl_kmh"), (rs.rate_kmh_per_s / 2, "v_nl_half_rate_kmh")):
            r = speed_ramp(model, p, start.x_final, v0, rate, settings, rs.collapse_amp_m, rs.v_floor_kmh, c=c,
                           label=label, watch=watch)
            log(f"ramp at {rate:g} km/h/s: collapse at {r.v_nl_kmh:.3f} km/h")
            out[key] = r.v_nl_kmh
            out["trace" if key == "v_nl_kmh" else "trace_half_rate"] = r.trace()
            res.ramps.append(r)
        r1, r2 = res.ramps
        out["rate_halving_diff_kmh"] = r1.v_nl_kmh - r2.v_nl_kmh
        # bisection bracket: the slow ramp's collapse speed (below the fold) and a speed above it, on the cycle
        v_lo = r2.v_nl_kmh
        v_hi, x_hi = r2.state_above(min(v0, v_lo + rs.bisect_margin_kmh))
        kw = dict(margin_kmh=rs.bisect_margin_kmh, v_floor_kmh=rs.v_floor_kmh, c=c, label=label, log=log,
                  max_jump_kmh=rs.bisect_max_jump_kmh, watch=watch, tests=tests)
        with bisection:
            try:
                bis = bisect_nl(model, p, v_lo, v_hi, x_hi, settings, rs.collapse_amp_m, rs.hold_s,
                                rs.bisect_tol_kmh, **kw)
            except CycleLost:
                # the margin was not enough above the fold: restart the bracket from the start cycle
                bis = bisect_nl(model, p, v_lo, v0, start.x_final, settings, rs.collapse_amp_m, rs.hold_s,
                                rs.bisect_tol_kmh, **kw)
        out.update(v_nl_bisect_kmh=bis.v_nl_kmh, bisect_bracket_kmh=[bis.v_lo_kmh, bis.v_hi_kmh],
                   y_w11_amp_at_v_nl_bisect_m=bis.y_w11_amp_hi_m,
                   reason=f"lowest speed where the held cycle survives, to {rs.bisect_tol_kmh:g} km/h")
    except _Outcome as e:
        out.update(status=e.status, reason=str(e))
    except CycleLost as e:
        out.update(status="no_collapse", reason=str(e))
    except BudgetExhausted:
        done = [k for k in ("v_nl_kmh", "v_nl_half_rate_kmh") if out[k] is not None]
        out.update(status="budget_exhausted", reason=f"{watch.reason()}; found so far: "
                   + (", ".join(f"{k} = {out[k]:.3f} km/h" for k in done) or "nothing")
                   + f", {len(tests)} bisection holds")
    surv = [tt["v_kmh"] for tt in tests if tt["survives"]]
    if out["status"] != "found" and surv:  # the lowest speed seen to survive: an upper bound of v_nl
        out["v_survives_down_to_kmh"] = min(surv)
    out["bisect_tests"] = tests
    out["bisect_unresolved"] = [tt["v_kmh"] for tt in tests if tt["unresolved"]]
    return res


class _Outcome(Exception):
    """The stage ends here with this status (what it looked for is not there)."""

    def __init__(self, status: str, reason: str):
        super().__init__(reason)
        self.status = status
