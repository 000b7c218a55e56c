"""Limit-cycle branches of the vehicle: steady states of the modulation equations in speed.

Kim & Seok (2010), Secs. 5 and 6.3: the steady states (39a)-(39c) of the k-th
approximation are found by Newton-Raphson from seeds (near the Hopf points of the
equilibrium and on a grid of amplitudes and phase differences at several speeds),
followed in speed by pseudo-arclength continuation (``railhunt.continuation``),
their stability judged by Lyapunov's indirect method (Appendix B), and the special
points labelled: the Hopf points of the equilibrium (point A, sub- or
supercritical), the folds (saddle-nodes; B on the branch from A, C and D on the
next), the Hopf points of the steady-state system (a torus bifurcation of the
cycle) and branch points.

The steady states are computed in the regular charts of :mod:`multiscale.steady`
(u = (a_pivot, Re Z, Im Z)); a branch that reaches a_pivot = a_min while the other
amplitude is finite continues in the other chart (same branch number). Output
rows carry (a1, a2, theta-hat) as in Eq. (40).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from . import continuation as ct
from . import dofs
from .continuation import Branch, ContinuationError
from .io import plain
from .multiscale import steady
from .settings import from_section


#: a branch end is at the equilibrium's Hopf point when its larger amplitude is below this many a_min ...
HOPF_END_AMPLITUDE_A_MIN = 3.0
#: ... and its speed within this of the Hopf speed (km/h): the ends stop at a_min, a step or two from the point
HOPF_END_SPEED_KMH = 0.5
#: "inside the flange clearance": amplitudes below this fraction of it (the linear-creep branch is vertical there)
INSIDE_CLEARANCE = 0.8
#: "in flange contact" for the bending side of a vertical branch: amplitudes between 1 and this many clearances
CONTACT_UP_TO = 1.5
#: two special points of one kind on one branch within the location's precision in speed and this in y_max (m)
#: are one point reached by two overlapping pieces
SAME_POINT_Y_M = 1e-6
#: a Hopf start needs dG/du at its seed better conditioned than this (scaled units) for Newton at fixed speed
START_COND_MAX = 1e6
#: a fold at which the speed turns by less than this (km/h) on either side is rounding, not a fold: the wiggles of
#: a vertical segment are ~1e-7 km/h, the bends of such segments in flange contact 1e-4 to 2e-3 km/h (measured)
FOLD_NOISE_KMH = 1e-5


# --------------------------------------------------------------------------- settings
@dataclass
class BranchSettings:
    """The ``branches`` config section (units in the names; see the config schema)."""

    v_range_kmh: tuple = (250.0, 750.0)
    n_phase: int = 64
    a_min_m: float = 1e-4
    a_scale_m: float = 1e-3
    lam_scale_kmh: float = 100.0
    hopf_seed_m: float = 5e-4
    flange_width_m: float = 1e-4
    fine_grid: int = 2048
    seed_speeds_kmh: tuple = (300.0, 450.0, 600.0, 700.0)
    seed_a1_m: tuple = (0.004, 0.012)
    seed_a2_m: tuple = (0.002, 0.008)
    seed_n_theta: int = 4
    seed_max_step_m: float = 0.0
    seed_max_iter: int = 30
    chord_corrector: bool = False
    ds: float = 0.05
    ds_min: float = 1e-5
    ds_max: float = 1.0
    max_steps: int = 600
    tol: float = 1e-7
    xtol: float = 1e-6
    dedup_tol: float = 1e-3
    switch_ratio: float = 3.0
    fold_tol_kmh: float = 0.01
    max_switches: int = 4
    diagnostics_order: int = 3
    y_limit_delta: float = 3.0

    @classmethod
    def from_config(cls, d: dict, expansion: dict | None = None) -> BranchSettings:
        """From the ``branches`` section; the flange width and fine grid of the ``expansion`` section, when
        given, take precedence (the steady problems must regularise the flange as the expansion did)."""
        s = from_section(cls, d, "branches", skip=("orders",))  # the orders are the workflow's
        for k in ("flange_width_m", "fine_grid"):
            if expansion and k in expansion:
                setattr(s, k, expansion[k])
        return s

    def follow_settings(self) -> ct.FollowSettings:
        # branch points (generic only with symmetries) are not located: each location costs
        # dozens of corrector solves
        return ct.FollowSettings(ds=self.ds, ds_min=self.ds_min, ds_max=self.ds_max, max_steps=self.max_steps,
                                 tol=self.tol, xtol=self.xtol, detect=("fold", "hopf"), chord=self.chord_corrector)

    def seed_newton(self) -> dict:
        """The seeds' Newton settings (``ct.newton`` keywords): the step cap in the charts' scaled units
        (u / a_scale), none for full steps (seed_max_step_m = 0)."""
        step = self.seed_max_step_m / self.a_scale_m if self.seed_max_step_m > 0 else None
        return dict(max_iter=self.seed_max_iter, max_step=step)


# --------------------------------------------------------------------------- charts
def convert(u: np.ndarray, pivot_from: int, pivot_to: int) -> np.ndarray:
    """Chart coordinates of the same steady state in another chart."""
    if pivot_from == pivot_to or len(u) == 1:
        return np.array(u, dtype=float)
    a1, a2, th = steady.chart_to_polar(u, pivot_from)
    return steady.polar_to_chart(a1, a2, th, pivot_to)


def other_amplitude(u: np.ndarray) -> float:
    return float(np.hypot(u[1], u[2])) if len(u) > 1 else 0.0


@dataclass
class Piece:
    """A branch followed in one chart; pieces with the same ``id`` form one physical branch."""

    branch: Branch
    pivot: int
    id: int


def view(piece: Piece, pivot: int, a_min: float) -> Branch:
    """The piece's rows in another chart (rows whose pivot amplitude there is <= a_min count as failed)."""
    br = piece.branch
    if pivot == piece.pivot:
        return br
    u = np.array([convert(r, piece.pivot, pivot) for r in br.u])
    pt = br.point_type.copy()
    pt[u[:, 0] <= a_min] = "failed"
    return Branch(lam=br.lam, u=u, stable=br.stable, eigenvalues=br.eigenvalues, monitor=br.monitor, point_type=pt,
                  special=[], failed=[], closed=br.closed, tangent=None, names=br.names, periodic=(), info={})


@dataclass
class Traced:
    """Result of :func:`trace`: pieces, the log of every seed, chart switches."""

    pieces: list = field(default_factory=list)
    seed_log: list = field(default_factory=list)
    switches: list = field(default_factory=list)
    links: list = field(default_factory=list)   # pieces given one number through a shared failed point

    @property
    def n_branches(self) -> int:
        return len({p.id for p in self.pieces})


def renumber(pieces: list, ids, bid: int) -> None:
    """Pieces numbered ``ids`` are one curve: give them the number ``bid``."""
    ids = set(ids)
    for q in pieces:
        if q.id in ids:
            q.id = bid


def _joins(sp_) -> bool:
    """An end where the branch ran onto a known branch (also a start that is at once such an end)."""
    return (sp_.kind == "end" and "joined" in (sp_.info.get("reason"), sp_.info.get("stop"))
            and isinstance(sp_.info.get("branch"), (int, np.integer)))


def trace(problems: dict, seeds, lam_range, settings: BranchSettings, log=None, watch=None) -> Traced:
    """Follow the branches through the seeds, in the charts ``problems[pivot]`` (SteadyProblem).

    Each seed ``(pivot, u_guess, lam, label)`` is corrected by Newton at its lam; a
    solution on a branch found before (in any chart, ``on_branch``) is a duplicate;
    otherwise the branch is followed both ways (``follow_both``), ending where it
    runs onto a known branch. An end on the chart boundary a_pivot = a_min with the
    other amplitude above ``switch_ratio * a_min`` continues in the other chart.
    Every seed's fate is logged; nothing is skipped silently. ``watch``
    (:class:`railhunt.stagelog.Watch`): once its budget is spent, the branch under way ends and the
    remaining seeds are recorded as ``budget``.
    """
    out = Traced()
    seeds = list(seeds)
    n_u = len(seeds[0][1]) if seeds else 3
    cproblems = {k: sp.problem(n_u) for k, sp in problems.items()}
    lo, hi = sorted(float(x) for x in lam_range)
    fkw = dict(settings=settings.follow_settings(), watch=watch)
    next_id = 0

    def known(pivot):
        return [view(p, pivot, settings.a_min_m) for p in out.pieces]

    def duplicate(u, lam, pivot):
        for p in out.pieces:
            v = convert(u, pivot, p.pivot)
            if v[0] <= settings.a_min_m:
                continue
            if ct.on_branch(cproblems[p.pivot], p.branch, v, lam, settings.dedup_tol, settings.tol, settings.xtol):
                return p.id
        return None

    def extend(piece: Piece, end: str, depth: int):
        """Continue a piece that left its chart through a_pivot = a_min into the other chart."""
        br = piece.branch
        ok = np.flatnonzero(br.ok)
        if len(ok) < 2:
            return
        stop = br.info.get("stop")
        reason = stop.get(end) if isinstance(stop, dict) else stop
        if reason != "valid":
            return
        i, j = (ok[0], ok[1]) if end == "backward" else (ok[-1], ok[-2])
        u_end = br.u[i]
        if other_amplitude(u_end) <= settings.switch_ratio * settings.a_min_m:
            return  # both amplitudes small: the equilibrium's Hopf point
        new = 1 - piece.pivot
        if depth >= settings.max_switches:
            out.switches.append(dict(branch=piece.id, lam=float(br.lam[i]), status="max_switches"))
            return
        ue, un = convert(u_end, piece.pivot, new), convert(br.u[j], piece.pivot, new)
        tangent0 = np.append(ue - un, br.lam[i] - br.lam[j])
        try:
            nb = ct.follow(cproblems[new], ue, float(br.lam[i]), (lo, hi), tangent0=tangent0,
                           known=[b for b in known(new)], **fkw)
        except ContinuationError as e:
            out.switches.append(dict(branch=piece.id, lam=float(br.lam[i]), status="failed", message=str(e)))
            return
        p2 = Piece(nb, new, piece.id)
        for sp_ in nb.special:
            if _joins(sp_):
                renumber(out.pieces, [out.pieces[sp_.info["branch"]].id], piece.id)
        out.pieces.append(p2)
        out.switches.append(dict(branch=piece.id, lam=float(br.lam[i]), status="switched", to_chart=new,
                                 n_points=len(nb), stop=nb.info.get("stop")))
        extend(p2, "forward", depth + 1)

    from .stagelog import progress

    def duplicate_of(seed, u, lam):
        return duplicate(u, lam, seed.info["chart"])

    def add(seed, br, entry):
        nonlocal next_id
        # a piece that runs onto known pieces is part of the same curve: take (merge) their numbers
        joined = sorted({out.pieces[sp_.info["branch"]].id for sp_ in br.special if _joins(sp_)})
        if joined:
            bid = joined[0]
            renumber(out.pieces, joined, bid)
        else:
            bid, next_id = next_id, next_id + 1
        piece = Piece(br, seed.info["chart"], bid)
        out.pieces.append(piece)
        if log is not None:
            log.info("seed %d (%s) at %.2f: new branch %d, %d points, stop %s (%.1f s)", entry["seed"],
                     seed.info["label"], seed.lam, bid, len(br), br.info.get("stop"), entry["time_s"])
        for end in ("backward", "forward"):
            extend(piece, end, 0)
        return piece.id

    loop_seeds = [ct.Seed(cproblems[pivot], u_guess, lam,
                          dict(label=label, chart=pivot, u_guess=np.asarray(u_guess).tolist()))
                  for pivot, u_guess, lam, label in seeds]
    out.seed_log = ct.seed_loop(progress(loop_seeds, "branches: seeds"), lam_range, duplicate_of=duplicate_of,
                                known=lambda seed: known(seed.info["chart"]), add=add, tol=settings.tol,
                                xtol=settings.xtol, follow_kw=fkw, watch=watch, newton_kw=settings.seed_newton())
    out.links = link_failed_ends(out.pieces, settings)
    return out


def link_failed_ends(pieces: list, settings: BranchSettings) -> list[dict]:
    """Give one number to pieces that stop at the same failed point, and list those links.

    Where the corrector cannot pass a point of a branch (a kink of the averaged flange terms at grazing contact,
    where the residual does not fall below tol), continuation stops there on the way in from either side. The
    two pieces are one curve, but they are joined only if a seed happens to trace across to the other one; so
    without this, which folds count as on a branch with stable flange-contact cycles (v_nl) would depend on the
    order of the seeds and the corrector's path. Two failed points are the same when their last iterates lie
    within ``dedup_tol`` of each other in the scaled coordinates (u / a_scale, v / lam_scale) of chart 0.
    """
    scale = np.array([settings.a_scale_m] * 3 + [settings.lam_scale_kmh])
    ends = [(p, float(f["lam"]), np.append(convert(np.asarray(f["u"]), p.pivot, 0), f["lam"]) / scale)
            for p in pieces for f in p.branch.failed if len(f["u"]) == 3]
    links = []
    for i, (p1, lam, x1) in enumerate(ends):
        for p2, _, x2 in ends[i + 1:]:
            dist = float(np.linalg.norm(x1 - x2))
            if p1.id != p2.id and dist <= settings.dedup_tol:
                keep, drop = sorted((p1.id, p2.id))
                renumber(pieces, [drop], keep)
                links.append(dict(branch=keep + 1, merged=drop + 1, v_kmh=lam, distance=dist))
    return links


# --------------------------------------------------------------------------- seeds
def hopf_seed(sp: steady.SteadyProblem, v_hopf: float, a_seed: float, tol: float, xtol: float, w0=None):
    """A steady state with a_pivot = a_seed near a Hopf point: solve (Re Z, Im Z, v) at fixed a_pivot.

    The amplitude, not the speed, is fixed, so that a vertical branch (linear creep
    inside the flange clearance) is found as well as a parabolic one.
    """
    aux = _fixed_amplitude(sp, lambda w, a: (np.array([a, w[0], w[1]]), w[2]),
                           [sp.a_scale, sp.a_scale, sp.lam_scale])
    w0 = np.array([0.0, 0.0, v_hopf]) if w0 is None else np.asarray(w0, dtype=float)
    w, _ = ct.newton(aux, w0, a_seed, tol=tol, xtol=xtol)
    return np.array([a_seed, w[0], w[1]]), float(w[2])


def _hopf_seed_one(sp, v_hopf, a_seed, tol, xtol, w0=None):
    """:func:`hopf_seed` for one pair: solve da1/dt = 0 for the parameter at fixed a1."""
    aux = _fixed_amplitude(sp, lambda w, a: (np.array([a]), w[0]), [sp.lam_scale])
    w, _ = ct.newton(aux, np.array([v_hopf]) if w0 is None else np.asarray(w0, float), a_seed, tol=tol, xtol=xtol)
    return np.array([a_seed]), float(w[0])


def _fixed_amplitude(sp: steady.SteadyProblem, pack, w_scale) -> ct.Problem:
    """The steady problem with the pivot amplitude as the parameter: ``pack(w, a)`` gives the (u, lam) of the
    unknowns w at pivot amplitude a, for the residual and the seams alike."""
    return ct.Problem(residual=lambda w, a: sp.residual(*pack(w, a)), u_scale=w_scale, lam_scale=sp.a_scale,
                      seams=lambda w, a: sp.seams(*pack(w, a)))


def hopf_start(problems: dict, pivot: int, v_hopf: float, settings: BranchSettings, flange: float) -> tuple:
    """A start for the branch from a Hopf point of the pair ``pivot`` at which Newton at fixed speed is well posed.

    The seed of :func:`hopf_seed` (amplitude fixed, speed solved for) is tried at
    amplitudes a_seed * 2^k up to 0.8 x the flange clearance, then up to 2.5 x (finely
    around contact), each solve starting from the previous one, until the speed moves
    with the amplitude, dG/du at the seed is well conditioned (condition number below
    START_COND_MAX = 1e6 in scaled units) and Newton at the seed's speed converges. On a
    vertical branch (linear creep inside the flange clearance: the model is linear there, dG/du is singular along the
    branch) that happens only where the branch bends, in flange contact; the
    continuation then runs down the vertical part to the Hopf point as well.
    Where the vertical branch ends at the contact onset with no solution at larger
    amplitude, the start is sought in the other chart (:func:`_onset_start`).
    ``problems``: the steady problems of the two charts (:func:`steady_problems`).
    Returns (pivot of the start's chart, u, v, log).
    """
    sp = problems[pivot]
    log, w0 = [], None
    amps = []
    a = settings.hopf_seed_m
    while a < 0.8 * flange:
        amps.append(a)
        a *= 2.0
    # fine steps where the flange comes into contact: there a vertical branch bends sharply
    amps += list(np.concatenate([np.arange(0.8, 0.99, 0.05), np.arange(0.99, 1.1, 0.005),
                                 np.arange(1.1, 2.5 + 1e-9, 0.05)]) * flange)
    P = sp.systems(v_hopf).n_pairs
    pr = sp.problem(3 if P > 1 else 1)
    v_prev, a_prev = v_hopf, 0.0

    def solve(a, w0):
        return hopf_seed(sp, v_hopf, a, settings.tol, settings.xtol, w0) if P > 1 else \
            _hopf_seed_one(sp, v_hopf, a, settings.tol, settings.xtol, w0)

    for a in amps:
        # entering flange contact the branch bends sharply: halve the amplitude step when a solve fails
        target, fails = a, 0
        while True:
            try:
                u, v = solve(a, w0)
                break
            except ContinuationError as e:
                fails += 1
                if fails > 5:
                    log.append(dict(a=float(a), status="amplitude_seed_failed", message=str(e)[:200]))
                    top = log[-2] if len(log) > 1 else {}
                    if P > 1 and top.get("status") == "vertical" and a_prev >= INSIDE_CLEARANCE * flange:
                        start = _onset_start(problems[1 - pivot], u, v, pivot, settings, log)
                        if start is not None:
                            return (1 - pivot, *start, log)
                    raise ContinuationError(f"no start for the Hopf branch at {v_hopf:.3f} km/h: "
                                            + "; ".join(f"a={x['a']:.4g}: {x['status']}" for x in log)) from None
                a = 0.5 * (a_prev + a)
        if a != target:
            log.append(dict(a=float(a), status="amplitude_step_halved", target=float(target)))
        w0 = np.array([u[1], u[2], v]) if P > 1 else np.array([v])
        # slope of the branch, km/h per mm of amplitude
        dv = abs(v - v_prev) / max((a - a_prev) / 1e-3, 1e-12)
        a_prev, v_prev = a, v
        if dv < settings.fold_tol_kmh:
            # vertical branch (the speed does not change with the amplitude): Newton at fixed speed
            # is ill posed here, it slides along the branch
            log.append(dict(a=float(a), v_kmh=v, status="vertical", dv_kmh=dv))
            continue
        u2, cond, why = _fixed_speed_start(pr, sp.a_scale, u, v, settings)
        if why == "ill_conditioned":
            log.append(dict(a=float(a), v_kmh=v, status=why, cond=cond))
            continue
        if why is not None:
            log.append(dict(a=float(a), v_kmh=v, status="fixed_speed_newton_failed", message=why))
            continue
        log.append(dict(a=float(a), v_kmh=v, status="ok", cond=cond))
        return pivot, u2, v, log
    raise ContinuationError(f"no start for the Hopf branch at {v_hopf:.3f} km/h: "
                            + "; ".join(f"a={x['a']:.3g}: {x['status']}" for x in log))


def _onset_start(other: steady.SteadyProblem, u_top: np.ndarray, v_top: float, pivot: int,
                 settings: BranchSettings, log: list):
    """A start on the branch that leaves a vertical Hopf branch of the pair ``pivot`` at the flange's contact onset,
    in the chart of the other pair (problem ``other``); ``(u, v)`` or ``None``.

    Past the onset the branch keeps the monitored wheelset at the flange: the pivot's amplitude stays at or just
    below the clearance while the other pair's amplitude grows from zero, so in the pivot's chart it turns a corner
    (no solution at larger pivot amplitude) and in the other chart it is a smooth curve in the other amplitude.
    The other amplitude is fixed at hopf_seed_m * 2^k, k = -3..0 (Newton on (Z, v) as in :func:`hopf_seed`), from
    the top's pivot amplitude and speed at the phase of the other pair's small component on the vertical branch, or
    at that phase + pi; once a solve converges the next ones start from it. A phase is given up where the pivot
    amplitude falls below half the top's (onto the other pair's vertical branch, where it is zero). The start is the
    first solve above the chart's a_min with dG/du well conditioned at which Newton at the solved speed converges.
    """
    a1, a2, th = steady.chart_to_polar(u_top, pivot)
    a_top = a1 if pivot == 0 else a2
    pr = other.problem(3)
    for phase in (th, th + np.pi):
        g = steady.polar_to_chart(*((a_top, 0.0) if pivot == 0 else (0.0, a_top)), phase, 1 - pivot)
        w0 = np.array([g[1], g[2], v_top])
        for a_other in settings.hopf_seed_m * 2.0 ** np.arange(-3, 1):
            entry = dict(a=float(a_other), chart=1 - pivot, theta_hat=float(phase))
            try:
                u, v = hopf_seed(other, v_top, a_other, settings.tol, settings.xtol, w0)
            except ContinuationError:
                log.append(dict(entry, status="onset_seed_failed"))
                continue
            a_pivot = abs(complex(u[1], u[2]))
            if not a_pivot > 0.5 * a_top:
                log.append(dict(entry, v_kmh=v, status="onset_seed_elsewhere", a_pivot=a_pivot))
                break
            w0 = np.array([u[1], u[2], v])
            if a_other <= settings.a_min_m:
                continue
            u2, cond, why = _fixed_speed_start(pr, other.a_scale, u, v, settings)
            if why == "ill_conditioned":
                log.append(dict(entry, v_kmh=v, status="onset_ill_conditioned", cond=cond))
                continue
            if why is not None:
                log.append(dict(entry, v_kmh=v, status="onset_fixed_speed_newton_failed"))
                continue
            log.append(dict(entry, v_kmh=v, status="ok_onset", a_pivot=a_pivot, cond=cond))
            return u2, v
    return None


def _fixed_speed_start(pr: ct.Problem, a_scale: float, u: np.ndarray, v: float, settings: BranchSettings):
    """A Hopf start's last test: dG/du at the seed well conditioned (condition number below START_COND_MAX in
    scaled units) and Newton at the seed's speed converging. (u polished, cond, None), or (None, cond, why) with
    why "ill_conditioned" or Newton's message."""
    cond = float(np.linalg.cond(pr.G_u(u, v) * a_scale))
    if not cond < START_COND_MAX:
        return None, cond, "ill_conditioned"
    try:
        u2, _ = ct.newton(pr, u, v, tol=settings.tol, xtol=settings.xtol)
    except ContinuationError as e:
        return None, cond, str(e)[:200]
    return u2, cond, None


def grid_seeds(settings: BranchSettings) -> list:
    """Seeds (pivot, u, v, label) on the grid of a1, a2, theta-hat at the seed speeds."""
    th = np.linspace(-np.pi, np.pi, settings.seed_n_theta, endpoint=False)
    out = []
    for v in settings.seed_speeds_kmh:
        for a1 in settings.seed_a1_m:
            for a2 in settings.seed_a2_m:
                for t in th:
                    pivot = 0 if a1 >= a2 else 1
                    out.append((pivot, steady.polar_to_chart(a1, a2, t, pivot), float(v),
                                f"grid v={v:g} a1={a1:g} a2={a2:g} th={t:.3f}"))
    return out


def equilibrium_hopf_speeds(modes, v_range, pair: int, n: int = 101) -> list[float]:
    """Speeds in v_range where Re lambda of the tracked pair (0: critical, 1: shadow) crosses zero."""
    v = np.linspace(v_range[0], v_range[1], n)
    re = np.array([modes(x).lam[2 * pair].real for x in v])
    out = []
    for k in np.flatnonzero(np.sign(re[:-1]) * np.sign(re[1:]) < 0):
        out.append(float(brentq(lambda x: modes(x).lam[2 * pair].real, v[k], v[k + 1], xtol=1e-6)))
    return out


# --------------------------------------------------------------------------- analysis
def _rows_of(traced: Traced, problems: dict, settings: BranchSettings, flange: float) -> list[dict]:
    rows = []
    for k, p in enumerate(traced.pieces):
        sp = problems[p.pivot]
        br = p.branch
        for i in range(len(br)):
            u, lam = br.u[i], float(br.lam[i])
            a1, a2, th = steady.chart_to_polar(u, p.pivot)
            row = dict(v_kmh=lam, a1=a1, a2=a2, theta=th, y_max_m=float(br.monitor[i]), stable=bool(br.stable[i]),
                       branch=p.id + 1, point_type=str(br.point_type[i]), label="", chart=p.pivot, piece=k + 1,
                       lead_re=float(br.leading_real[i]) if np.isfinite(br.leading_real[i]) else float("nan"))
            if br.point_type[i] == "failed":
                row.update(f_hz=float("nan"), rate1=float("nan"), rate2=float("nan"), rate3=float("nan"),
                           recon1=float("nan"), recon2=float("nan"), y_max_m=float("nan"))
            else:
                pt = sp.point(u, lam)
                row["f_hz"] = pt["f_hz"]
                sz = sp.order_sizes(u, lam, settings.diagnostics_order)
                for j in range(3):
                    row[f"rate{j + 1}"] = sz["rate"][j] if j < len(sz["rate"]) else float("nan")
                for j in range(2):
                    row[f"recon{j + 1}"] = sz["recon"][j] if j < len(sz["recon"]) else float("nan")
            row["_piece"] = p
            row["_index"] = i
            rows.append(row)
    return rows


def turns_there(lam: np.ndarray, ok: np.ndarray, i: int, turn: str, tol: float) -> bool | None:
    """Is row i of a branch (speeds ``lam``, solution rows ``ok``) a turning point of the speed: for ``turn``
    "min" no higher than either neighbouring row, for "max" no lower (within ``tol``)? None without both
    neighbours.

    The fold test (the sign of dlam/ds) also changes at a corner of a non-smooth branch (where the averaged flange
    terms are not smooth) where the branch does not turn; such a located "fold" lies between its neighbours in
    speed.
    """
    if i <= 0 or i + 1 >= len(lam) or not (ok[i - 1] and ok[i + 1]):
        return None
    lo, hi = min(lam[i - 1], lam[i + 1]), max(lam[i - 1], lam[i + 1])
    return bool(lam[i] <= lo + tol) if turn == "min" else bool(lam[i] >= hi - tol)


def begins_stable_segment(kind: str, info: dict, lam: np.ndarray, ok: np.ndarray, i: int) -> bool:
    """Does the special point in row i of a branch (speeds ``lam``, solution rows ``ok``) begin a stable segment of
    the branch toward higher speeds, i.e. is it that segment's lower end in speed?

    A fold: where the speed turns back up (``turn`` "min") with a stable side; a fold where it turns down ("max")
    with a stable side is that segment's upper end. A Hopf point of the modulation equations (a torus bifurcation
    of the cycles): where its stable side, the next solution row that way, lies at a higher speed. Any other
    kind: no.
    """
    if kind == "fold":
        return info.get("turn") == "min" and bool(info.get("stable_before") or info.get("stable_after"))
    if kind != "hopf":
        return False
    for flag, step in (("stable_after", 1), ("stable_before", -1)):
        if info.get(flag):
            j = i + step
            while 0 <= j < len(lam) and not ok[j]:
                j += step
            if 0 <= j < len(lam) and lam[j] > lam[i]:
                return True
    return False


def fold_prominence(lam: np.ndarray, ok: np.ndarray, i: int, turn: str, tol: float) -> float:
    """How far the speed turns at the fold in row i (km/h): the topographic prominence of that extreme of the speed.

    For a "max" fold at speed v: walk from row i along the branch to either side, over the solution rows ``ok``,
    until a row lies above v + ``tol`` (the location's own precision) or the branch ends; the prominence is v
    minus the higher of the two lowest speeds met on the way ("min": mirrored). A turning point where the branch
    returns by at least ``fold_tol`` on both sides has a prominence of at least that much. The sign changes of
    dlam/ds on a vertical segment (linear creep inside the flange clearance, lam constant to rounding) have a
    prominence of the rounding (~1e-7 km/h), and so has the end of such a segment where the branch bends in
    flange contact: their number and places depend on the last bits of the arithmetic (e.g. on whether the CPU's
    complex products use fused multiply-adds), their prominence does not. 0 if row i is not a solution row.
    """
    sign = 1.0 if turn == "max" else -1.0
    z = sign * np.asarray(lam, dtype=float)
    idx = np.flatnonzero(ok)
    if not (0 <= i < len(z)) or not ok[i]:
        return 0.0
    k = int(np.searchsorted(idx, i))
    bases = []
    for side in (idx[:k][::-1], idx[k + 1:]):
        low = z[i]
        for j in side:
            if z[j] > z[i] + tol:
                break
            low = min(low, z[j])
        bases.append(low)
    return float(z[i] - max(bases))


def analyse(traced: Traced, rows: list[dict], v_cr: float, v_shadow: list, flange: float, a_min: float,
            fold_tol: float = 0.01, turn_tol: float = 1e-4) -> dict:
    """Labels (A, B, C, D), v_nl, Hopf criticality, coexisting cycles below v_cr.

    ``turn_tol`` (km/h): how far a located fold may lie past a neighbouring row and still turn there
    (:func:`turns_there`; the location's own precision, the corrector's xtol in speed).
    """
    out: dict = {"hopf_points": [], "special_points": [], "labels": {}}
    pieces = traced.pieces
    branches = [p.branch for p in pieces]
    # --- Hopf points of the equilibrium: the ends of branches at small amplitude near them
    for kind, speeds, chart in (("critical", [v_cr], 0), ("shadow", list(v_shadow), 1)):
        for vh in speeds:
            best = None
            for p in pieces:
                br = p.branch
                ok = np.flatnonzero(br.ok)
                if p.pivot != chart and len(pieces[0].branch.u[0]) > 1:
                    continue  # the critical pair's Hopf branch lives in chart 0, the shadow pair's in chart 1
                for i in (ok[0], ok[-1]) if len(ok) else ():
                    a = max(br.u[i, 0], other_amplitude(br.u[i]))
                    if a <= HOPF_END_AMPLITUDE_A_MIN * a_min and abs(br.lam[i] - vh) < HOPF_END_SPEED_KMH:
                        if best is None or abs(br.lam[i] - vh) < abs(best[2] - vh):
                            best = (p, i, float(br.lam[i]))
            entry = dict(kind=kind, v_kmh=float(vh), branch=None, criticality=None)
            if best is not None:
                p, i, _ = best
                amp = np.array([max(r[0], other_amplitude(r)) for r in p.branch.u])
                try:
                    crit = ct.hopf_criticality(p.branch, vh, amplitude=amp)
                except ContinuationError as e:
                    crit = f"undetermined ({e})"
                entry.update(branch=p.id + 1, criticality=crit, row=int(i))
                # linear creep: the model is linear inside the flange clearance, the branch is vertical
                # there (lam constant to rounding) and bends only in flange contact
                ok = p.branch.ok
                inside = ok & (amp < INSIDE_CLEARANCE * flange)
                if inside.sum() >= 3 and np.abs(p.branch.lam[inside] - vh).max() < fold_tol:
                    contact_rows = ok & (amp > flange) & (amp < CONTACT_UP_TO * flange)
                    side = float(np.median(p.branch.lam[contact_rows] - vh)) if contact_rows.any() else 0.0
                    entry.update(criticality="degenerate", criticality_test=crit,
                                 vertical_up_to_m=float(amp[inside].max()),
                                 bends=("to lower speeds in flange contact (subcritical)" if side < 0 else
                                        "to higher speeds in flange contact (supercritical)" if side > 0 else
                                        "undetermined"))
                for r in rows:
                    if r["_piece"] is p and r["_index"] == i:
                        r["point_type"] = "hopf_eq"
            else:
                entry["note"] = "no branch reaches zero amplitude near this speed"
            out["hopf_points"].append(entry)
    # --- special points of the steady-state branches
    for p in pieces:
        for s in p.branch.special:
            if s.kind == "end":
                continue
            r = next(r for r in rows if r["_piece"] is p and r["_index"] == s.index)
            d = dict(kind=s.kind, branch=p.id + 1, v_kmh=float(s.lam), a1=r["a1"], a2=r["a2"], theta=r["theta"],
                     y_max_m=r["y_max_m"], label="")
            d.update({k: plain(v) for k, v in s.info.items()})
            if s.kind in ("fold", "hopf"):
                d["begins_stable_segment"] = begins_stable_segment(s.kind, s.info, p.branch.lam, p.branch.ok, s.index)
            if s.kind == "fold":
                d["turning"] = turns_there(p.branch.lam, p.branch.ok, s.index, d.get("turn"), turn_tol)
                # a fold the speed does not turn at on both sides beyond rounding is a wiggle of a vertical segment;
                # one that turns by less than fold_tol is a fold (for v_nl) too small to label
                d["prominence_kmh"] = fold_prominence(p.branch.lam, p.branch.ok, s.index, d.get("turn"), turn_tol)
                if d["prominence_kmh"] < FOLD_NOISE_KMH:
                    d["degenerate"] = True
                elif d["prominence_kmh"] < fold_tol:
                    d["minor"] = True
            # where two pieces of one branch overlap (e.g. pieces of different charts given one number), a point
            # on both is listed for each but counts once (labels, v_nl, the folds of branch II)
            first = next((k for k, e in enumerate(out["special_points"])
                          if e["kind"] == d["kind"] and e["branch"] == d["branch"]
                          and abs(e["v_kmh"] - d["v_kmh"]) <= turn_tol
                          and abs(e["y_max_m"] - d["y_max_m"]) <= SAME_POINT_Y_M), None)
            if first is not None:
                d["duplicate_of"] = first
            out["special_points"].append(d)
    for d in out["special_points"]:
        if d.get("degenerate"):
            for r in rows:
                if r["branch"] == d["branch"] and r["v_kmh"] == d["v_kmh"] and r["point_type"] == "fold":
                    r["point_type"] = "fold_degenerate"
    # --- v_nl: the lowest speed where a stable segment of flange-contact cycles begins: a fold turning to higher
    # speeds with a stable side on a branch with stable cycles in flange contact, or a Hopf point of the
    # modulation equations in flange contact whose stable side lies at higher speeds (the stable cycles begin at
    # a torus bifurcation there). A fold that does not turn the speed is a corner of the branch: no v_nl, no
    # label; one turning down with a stable side is the upper end of a stable segment, not v_nl.
    folds = [d for d in out["special_points"] if d["kind"] == "fold" and not d.get("degenerate")
             and d.get("turning") is not False and "duplicate_of" not in d]
    hopfs = [d for d in out["special_points"] if d["kind"] == "hopf" and "duplicate_of" not in d
             and d["y_max_m"] > flange]
    stable_contact = {r["branch"] for r in rows if r["stable"] and r["point_type"] != "failed"
                      and r["y_max_m"] > flange}
    cands = sorted([d for d in folds + hopfs if d["branch"] in stable_contact and d["begins_stable_segment"]],
                   key=lambda d: d["v_kmh"])
    out["v_nl_candidates"] = [dict(v_kmh=d["v_kmh"], branch=d["branch"], y_max_m=d["y_max_m"], kind=d["kind"])
                              for d in cands]
    out["v_nl_kmh"] = cands[0]["v_kmh"] if cands else None
    out["v_nl_branch"] = cands[0]["branch"] if cands else None
    out["v_nl_kind"] = cands[0]["kind"] if cands else None
    # a fold with a stable side that does not begin its segment ends it (the speed turns down there)
    out["stable_segment_upper_ends"] = [
        dict(v_kmh=d["v_kmh"], branch=d["branch"], y_max_m=d["y_max_m"]) for d in folds
        if (d.get("stable_before") or d.get("stable_after")) and not d["begins_stable_segment"]
        and d["branch"] in stable_contact]
    # --- A (Hopf point of branch I), B (its lowest fold that begins a stable segment), C and D (folds of branch II)
    hopf_A = next((h for h in out["hopf_points"] if h["kind"] == "critical" and h["branch"] is not None), None)
    b_I = hopf_A["branch"] if hopf_A is not None else None
    if hopf_A is not None:
        out["labels"]["A"] = dict(v_kmh=hopf_A["v_kmh"], branch=b_I, criticality=hopf_A["criticality"])
        for r in rows:
            if r["branch"] == b_I and r["point_type"] == "hopf_eq" and abs(r["v_kmh"] - v_cr) < 5:
                r["label"] = "A"
        bI = [d for d in cands if d["branch"] == b_I and d["kind"] == "fold"]
        if bI:
            bI[0]["label"] = "B"
            out["labels"]["B"] = dict(v_kmh=bI[0]["v_kmh"], branch=b_I, y_max_m=bI[0]["y_max_m"])
    others: dict = {}
    for d in folds:
        if d["branch"] != b_I and not d.get("minor"):
            others.setdefault(d["branch"], []).append(d)
    if others:
        b2 = max(others, key=lambda b: (len(others[b]), -min(d["v_kmh"] for d in others[b])))
        out["branch_II"] = b2
        for name, d in zip(("C", "D"), sorted(others[b2], key=lambda d: d["v_kmh"])):
            d["label"] = name
            out["labels"][name] = dict(v_kmh=d["v_kmh"], branch=b2, y_max_m=d["y_max_m"])
    for d in out["special_points"]:
        if d["label"]:
            for r in rows:
                if r["branch"] == d["branch"] and r["v_kmh"] == d["v_kmh"] and r["point_type"] == d["kind"]:
                    r["label"] = d["label"]
    # --- coexisting cycles below v_cr, counted from fold_tol below it: inside the flange clearance the model is
    # linear and the branch leaves A vertically, so nearer v_cr a count sees the scatter of that vertical segment's
    # rows about v_cr (~1e-8 km/h), not cycles
    mc = ct.max_coexisting(branches, lam_max=v_cr - fold_tol)
    out["coexisting_below_v_cr"] = dict(total=mc["total"], stable=mc["stable"], unstable=mc["unstable"],
                                        v_kmh=mc["lam"], max_stable=mc["max_stable"],
                                        v_kmh_max_stable=mc["lam_max_stable"])
    return out


def series_summary(rows: list[dict], flange: float) -> dict:
    """Where the series stops being asymptotic: order-k rate larger than order k-1 (measured on the rows)."""
    ok = [r for r in rows if r["point_type"] != "failed" and np.isfinite(r["rate1"])]
    out = {}
    for k in (2, 3):
        key, prev = f"rate{k}", f"rate{k - 1}"
        bad = [r for r in ok if np.isfinite(r[key]) and r[key] >= r[prev]]
        ratio = [r[key] / r[prev] for r in ok if np.isfinite(r[key]) and r[prev] > 0]
        contact = [r[key] / r[prev] for r in ok if np.isfinite(r[key]) and r[prev] > 0 and r["y_max_m"] > flange]
        free = [r[key] / r[prev] for r in ok if np.isfinite(r[key]) and r[prev] > 0 and r["y_max_m"] <= flange]
        out[f"order{k}_over_order{k - 1}"] = dict(
            median=float(np.median(ratio)) if ratio else None,
            max=float(np.max(ratio)) if ratio else None,
            median_in_flange_contact=float(np.median(contact)) if contact else None,
            median_without_contact=float(np.median(free)) if free else None,
            n_rows_not_asymptotic=len(bad), n_rows=len(ok),
            smallest_y_max_not_asymptotic_m=float(min(r["y_max_m"] for r in bad)) if bad else None,
        )
    return out


# --------------------------------------------------------------------------- the vehicle stage
def steady_problems(systems, order: int, settings: BranchSettings, monitor_index: int = dofs.Y_W11) -> dict:
    """The steady-state problems of the k-th approximation in each chart ({pivot: SteadyProblem}).

    The monitor is max |x_monitor| over the phase, equilibrium value included (y_max of the tables).
    """
    v_range = tuple(settings.v_range_kmh)
    P = systems(0.5 * (v_range[0] + v_range[1])).n_pairs

    def offset(v):
        x_eq = systems(v).info.get("x_eq")
        return 0.0 if x_eq is None else x_eq[monitor_index]

    mk = lambda pivot: steady.SteadyProblem(  # noqa: E731
        systems, order, settings.n_phase, pivot, settings.a_scale_m, settings.a_min_m, monitor_index,
        settings.lam_scale_kmh, offset=offset, fine=settings.fine_grid, y_limit_delta=settings.y_limit_delta)
    return {0: mk(0), 1: mk(1)} if P > 1 else {0: mk(0)}


#: what v_nl of an approximation is (the summary's ``v_nl_definition``; docs/multiscale.md)
V_NL_DEFINITION = ("lowest speed where a stable segment of steady states in flange contact (y_max > flange "
                   "clearance) begins toward higher speeds: a fold where the speed turns back up with a stable "
                   "side, on a branch with stable flange-contact cycles, or a Hopf point of the modulation "
                   "equations in flange contact whose stable side lies at higher speeds")


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"


def outcome(an: dict, traced: Traced, v_range, flange: float, watch=None) -> tuple[str, str]:
    """``status`` and ``reason`` of v_nl: ``found``, ``not_found`` or ``budget_exhausted``."""
    if watch is not None and watch.exhausted_at is not None:
        got = f"the lowest so far is {an['v_nl_kmh']:.2f} km/h" if an["v_nl_kmh"] is not None else "none so far"
        return "budget_exhausted", (f"{watch.reason()}; {traced.n_branches} branches traced, lower ends of stable "
                                    f"flange-contact segments: {got}")
    if an["v_nl_kmh"] is None:
        folds = sum(1 for d in an["special_points"] if d["kind"] == "fold")
        upper = an["stable_segment_upper_ends"]
        speeds = ", ".join(f"{d['v_kmh']:.2f}" for d in upper)
        tops = (f"; stable flange-contact cycles end at a fold turning down at {speeds} km/h, their lower end "
                f"not reached") if upper else ""
        return "not_found", (f"no lower end of a stable segment of flange-contact cycles (y_max > "
                             f"{1e3 * flange:.1f} mm; a fold turning to higher speeds or a Hopf point of the "
                             f"modulation equations) in {v_range[0]:g}-{v_range[1]:g} km/h: "
                             f"{_count(traced.n_branches, 'branch', 'branches')}, {_count(folds, 'fold', 'folds')} "
                             f"in all{tops}")
    where = "fold" if an["v_nl_kind"] == "fold" else "Hopf point of the modulation equations (torus bifurcation)"
    return "found", (f"the lowest stable segment of flange-contact cycles begins at a {where} on branch "
                     f"{an['v_nl_branch']}")


def run(systems, modes, order: int, settings: BranchSettings, flange: float, v_cr: float, log=None,
        monitor_index: int = dofs.Y_W11, watch=None) -> tuple[list, dict]:
    """All branches of the k-th approximation for one case and creep law.

    ``systems``: callable v_kmh -> ModalSystem (``multiscale.vehicle.VehicleSystems``);
    ``modes``: callable v_kmh -> object with ``lam`` (the principal eigenvalues, for the
    Hopf speeds of the pairs); ``flange``: the amplitude above which a cycle counts as
    large hunting (the flange clearance); ``monitor_index``: the state whose max |x| is
    y_max. Works for one principal pair as well (u = (a1,)). ``watch``: progress and budget
    (:class:`railhunt.stagelog.Watch`).
    Returns the table rows and the JSON summary (with ``status`` and ``reason`` of v_nl).
    """
    t0 = time.perf_counter()
    v_range = tuple(settings.v_range_kmh)
    P = systems(0.5 * (v_range[0] + v_range[1])).n_pairs
    problems = steady_problems(systems, order, settings, monitor_index)
    v_hopf = equilibrium_hopf_speeds(modes, v_range, 0)
    v_shadow = equilibrium_hopf_speeds(modes, v_range, 1) if P > 1 else []
    seeds, seed_errors, hopf_log = [], [], {}
    for pivot, speeds, kind in ((0, v_hopf, "hopf critical"), (1, v_shadow, "hopf shadow")):
        for vh in speeds:
            try:
                chart, u, v, hl = hopf_start(problems, pivot, vh, settings, flange)
                seeds.append((chart, u, v, f"{kind} {vh:.3f}"))
                hopf_log[f"{kind} {vh:.3f}"] = hl
            except (ContinuationError, ValueError) as e:
                seed_errors.append(dict(label=f"{kind} {vh:.3f}", status="hopf_seed_failed", message=str(e)))
    if P > 1:
        seeds += grid_seeds(settings)
    else:
        seeds += [(0, np.array([a]), float(v), f"grid v={v:g} a1={a:g}")
                  for v in settings.seed_speeds_kmh for a in settings.seed_a1_m]
    traced = trace(problems, seeds, v_range, settings, log, watch)
    t_trace = time.perf_counter() - t0
    rows = _rows_of(traced, problems, settings, flange)
    an = analyse(traced, rows, v_cr, v_shadow, flange, settings.a_min_m, settings.fold_tol_kmh,
                 turn_tol=settings.xtol * settings.lam_scale_kmh)
    failed_points = []
    for p in traced.pieces:
        for f in p.branch.failed:
            failed_points.append(dict(branch=p.id + 1, chart=p.pivot,
                                      **{k: plain(v) for k, v in f.items()}))
    seed_counts = {}
    for e in traced.seed_log:
        seed_counts[e["status"]] = seed_counts.get(e["status"], 0) + 1
    branches = []
    for bid in sorted({p.id for p in traced.pieces}):
        rs = [r for r in rows if r["branch"] == bid + 1 and r["point_type"] != "failed"]
        ps = [p for p in traced.pieces if p.id == bid]
        branches.append(dict(
            branch=bid + 1, n_points=len(rs), charts=[p.pivot for p in ps],
            stop=[p.branch.info.get("stop") for p in ps],
            v_min_kmh=min(r["v_kmh"] for r in rs) if rs else None,
            v_max_kmh=max(r["v_kmh"] for r in rs) if rs else None,
            y_max_min_m=min(r["y_max_m"] for r in rs) if rs else None,
            y_max_max_m=max(r["y_max_m"] for r in rs) if rs else None,
            n_stable=sum(r["stable"] for r in rs),
            n_folds=sum(len(p.branch.specials("fold")) for p in ps),
            kinks=sum(len(p.branch.info.get("kinks", [])) for p in ps),
            unexplained_stability_changes=[x for p in ps
                                           for x in p.branch.info.get("unexplained_stability_changes", [])],
            unlocated_events=[x for p in ps for x in p.branch.info.get("unlocated_events", [])],
        ))
    status, reason = outcome(an, traced, v_range, flange, watch)
    summary = dict(
        order=order, v_cr_kmh=float(v_cr), v_hopf_tracked_kmh=v_hopf, v_hopf_shadow_kmh=v_shadow,
        flange_clearance_m=float(flange),
        v_nl_kmh=an["v_nl_kmh"], status=status, reason=reason,
        v_nl_definition=V_NL_DEFINITION,
        v_nl_branch=an["v_nl_branch"], v_nl_kind=an["v_nl_kind"],
        stable_segment_upper_ends=an["stable_segment_upper_ends"],
        branch_I=an["labels"].get("A", {}).get("branch"),
        branch_II=an.get("branch_II"),
        v_nl_candidates=an["v_nl_candidates"], labels=an["labels"], hopf_points=an["hopf_points"],
        special_points=an["special_points"], n_branches=traced.n_branches, branches=branches,
        coexisting_below_v_cr=an["coexisting_below_v_cr"],
        seeds=dict(n=len(traced.seed_log) + len(seed_errors), counts=seed_counts,
                   not_followed=[{k: e[k] for k in ("seed", "label", "lam", "status", "message") if k in e}
                                 for e in traced.seed_log if e["status"] not in ("new", "duplicate")] + seed_errors),
        chart_switches=traced.switches, failed_points=failed_points, failed_point_links=traced.links,
        hopf_starts=hopf_log,
        series=series_summary(rows, flange),
    )
    # wall times go to the log, not the result (results are deterministic)
    if log is not None:
        log.info("branches traced in %.2f s, %.2f s in all", t_trace, time.perf_counter() - t0)
    for r in rows:
        r.pop("_piece", None)
        r.pop("_index", None)
    return rows, summary
