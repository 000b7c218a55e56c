"""Several branches from many seeds: Newton each seed, follow both ways, merge, deduplicate."""

from __future__ import annotations

import itertools
import logging
import time
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .branch import Branch, SpecialPoint
from .follow import FollowSettings, follow
from .geometry import same_curve, segment_distance
from .newton import newton
from .problem import ContinuationError, Problem, Scaled

log = logging.getLogger("railhunt.continuation")


class BranchList(list):
    """A list of Branch with ``seed_log``: what happened to every seed (nothing silently dropped).

    Each log entry: ``seed`` (index), ``lam``, ``status`` ("new", "duplicate",
    "newton_failed", "outside_domain", "outside_lam_range", "follow_failed"),
    ``branch`` (index in the list, for new/duplicate) and ``message``.
    """

    seed_log: list[dict]

    def __init__(self, *a):
        super().__init__(*a)
        self.seed_log = []


def distance_to_branch(problem: Problem, branch: Branch, u, lam: float) -> tuple[float, int]:
    """Scaled distance from (u, lam) to the polyline of a branch (angles mod 2 pi).

    Returns (distance, index of the nearest segment's first row); for a branch without
    segments, the distance to its first valid point and that point's index; (inf, -1)
    if it has none.
    """
    u = np.asarray(u, dtype=float).reshape(-1)
    sc = Scaled(problem, len(u))
    X = sc.X(u, lam)
    pairs = branch.segments()
    Xb = np.column_stack([branch.u / sc.su, branch.lam / sc.sl])
    if not pairs:
        ok = np.flatnonzero(branch.ok)
        if ok.size:
            return float(np.linalg.norm(sc.diff(X, Xb[ok[0]]))), int(ok[0])
        return np.inf, -1
    ia, ib = np.array(pairs).T
    dist, _, _ = segment_distance(sc, X, Xb[ia], Xb[ib])
    k = int(np.argmin(dist))
    return float(dist[k]), int(ia[k])


def on_branch(problem: Problem, branch: Branch, u, lam: float, tol: float = 1e-5,
              newton_tol: float = 1e-10, xtol: float = 1e-9) -> bool:
    """Whether the solution (u, lam) lies on ``branch`` (to ``tol`` in scaled units).

    A chord of the polyline can be farther from the curve than ``tol``, so a
    solution within one segment length of the polyline is compared with the
    branch point on the hyperplane through it normal to the nearest chord (one
    corrector solve), not with the chord.
    """
    u = np.asarray(u, dtype=float).reshape(-1)
    d, i = distance_to_branch(problem, branch, u, lam)
    if d <= tol:
        return True
    pairs = dict(branch.segments())
    if i < 0 or i not in pairs:  # no segment to compare with (e.g. a one-point branch): the distance decides
        return False
    sc = Scaled(problem, len(u))
    j = pairs[i]
    Xa = sc.X(branch.u[i], branch.lam[i])
    Xb = sc.X(branch.u[j], branch.lam[j])
    if not d <= float(np.linalg.norm(sc.diff(Xb, Xa))):
        return False
    return same_curve(sc, Xa, Xb, sc.X(u, lam), tol, newton_tol, xtol)


def merge_halves(backward: Branch, forward: Branch) -> Branch:
    """One branch from two halves followed in opposite directions from the same seed.

    The seed (row 0 of both) becomes an interior "regular" row, unless a half
    made no step, in which case the seed keeps that half's "end" label.
    """
    rb = backward.reversed()
    Nb = len(rb)
    nb_ok, nf_ok = int(np.sum(backward.ok)), int(np.sum(forward.ok))
    cat = lambda a, b: np.concatenate([a, b[1:]], axis=0)  # noqa: E731
    special: list[SpecialPoint] = []
    for sp in rb.special:
        if sp.index == Nb - 1 and sp.kind == "end" and nb_ok > 1:
            continue
        special.append(sp)
    for sp in forward.special:
        if sp.index == 0 and sp.kind == "end" and (nf_ok > 1 or nb_ok == 1):
            continue
        special.append(SpecialPoint(sp.kind, sp.index + Nb - 1, sp.lam, sp.u, sp.info))
    ptype = cat(rb.point_type, forward.point_type)
    seed_is_end = nb_ok == 1 or nf_ok == 1
    ptype[Nb - 1] = "end" if seed_is_end else "regular"
    if seed_is_end and not any(sp.index == Nb - 1 and sp.kind == "end" for sp in special):
        half = backward if nb_ok == 1 else forward
        special.append(SpecialPoint("end", Nb - 1, float(forward.lam[0]), forward.u[0].copy(),
                                    dict(reason=half.info.get("stop"))))
    special.sort(key=lambda sp: sp.index)
    info = dict(stop=dict(backward=backward.info.get("stop"), forward=forward.info.get("stop")))
    for key in ("kinks", "neutral_saddles", "unexplained_stability_changes", "unlocated_events"):
        info[key] = list(backward.info.get(key, [])) + list(forward.info.get(key, []))
    return Branch(lam=cat(rb.lam, forward.lam), u=cat(rb.u, forward.u), stable=cat(rb.stable, forward.stable),
                  eigenvalues=cat(rb.eigenvalues, forward.eigenvalues), monitor=cat(rb.monitor, forward.monitor),
                  point_type=ptype, special=special, failed=list(backward.failed) + list(forward.failed),
                  closed=False, tangent=cat(rb.tangent, forward.tangent), names=forward.names,
                  periodic=forward.periodic, info=info)


def follow_both(problem: Problem, u0, lam0: float, lam_range, known=(), **follow_kw) -> Branch:
    """Follow from (u0, lam0) with dlam/ds > 0 and < 0 and merge (a loop is followed once)."""
    fwd = follow(problem, u0, lam0, lam_range, direction=+1, known=known, **follow_kw)
    if fwd.closed:
        return fwd
    bwd = follow(problem, fwd.u[0], fwd.lam[0], lam_range, direction=-1, known=known, **follow_kw)
    return merge_halves(bwd, fwd)


def seed_grid(axes, lams) -> list[tuple[np.ndarray, float]]:
    """Seeds (u, lam) on the product grid of ``axes`` (one 1-D array per component of u) at each lam."""
    return [(np.array(u, dtype=float), float(lam)) for lam in lams for u in itertools.product(*axes)]


@dataclass
class Seed:
    """One starting guess of :func:`seed_loop`: ``u_guess`` at ``lam`` for ``problem``; ``info`` is copied into the
    seed's log entry (a label, a chart, ...)."""

    problem: Problem
    u_guess: np.ndarray
    lam: float
    info: dict = field(default_factory=dict)


# a seed whose Newton iteration fails for one of these is recorded, not fatal
SEED_ERRORS = (ContinuationError, ValueError, FloatingPointError, np.linalg.LinAlgError)


def follow_settings(follow_kw: dict) -> FollowSettings:
    """The FollowSettings of ``follow`` keyword arguments (``settings`` with single fields replaced); the fields
    are removed from ``follow_kw``."""
    names = {f.name for f in fields(FollowSettings)}
    return replace(follow_kw.pop("settings", None) or FollowSettings(),
                   **{k: follow_kw.pop(k) for k in list(follow_kw) if k in names})


def seed_loop(seeds, lam_range, *, duplicate_of, known, add, tol: float, xtol: float, follow_kw: dict,
              newton_kw: dict | None = None, on_seed_failure: str = "record", watch=None) -> list[dict]:
    """The seed loop of every branch set: correct each seed, drop duplicates, follow the new ones both ways.

    For each :class:`Seed`, in order: stop if ``watch`` (:class:`railhunt.stagelog.Watch`) has spent its budget
    (``budget``); skip it if its lam is outside ``lam_range`` (``outside_lam_range``); correct it by ``newton``
    at its lam (``newton_failed``; ``newton_kw``, e.g. ``max_step`` and ``max_iter``, go to it); skip a solution
    outside the problem's domain (``outside_domain``) or one for which ``duplicate_of(seed, u, lam)`` names a
    branch found before (``duplicate``); otherwise follow the branch
    through it in both directions (:func:`follow_both` with ``known=known(seed)``, ``follow_failed``) and hand
    it to ``add(seed, branch, entry)``, which stores it and returns its number (``new``). With
    ``on_seed_failure="raise"`` a failed Newton or follow raises instead of being recorded.

    Returns the log: one dict per seed (``seed``, the seed's ``info``, ``lam``, ``status``, ``branch``,
    ``message``; for a new branch also ``n_points``, ``stop`` and the wall time ``time_s``); nothing is skipped
    silently.
    """
    if on_seed_failure not in ("record", "raise"):
        raise ValueError(f"on_seed_failure must be 'record' or 'raise', got {on_seed_failure!r}")
    lo, hi = sorted(float(x) for x in lam_range)
    seed_log: list[dict] = []
    for k, seed in enumerate(seeds):
        lam = float(seed.lam)
        entry = dict(seed=k, **seed.info, lam=lam, status=None, branch=None, message="")
        seed_log.append(entry)
        if watch is not None:
            watch.note(f"seed {k + 1} ({seed.info.get('label', '')}) at {lam:.2f}")
            if watch.over():
                entry.update(status="budget", message=watch.reason())
                continue
        if not lo <= lam <= hi:
            entry.update(status="outside_lam_range", message=f"lam = {lam} outside [{lo}, {hi}]")
            continue
        try:
            u, _ = newton(seed.problem, seed.u_guess, lam, tol=tol, xtol=xtol, **(newton_kw or {}))
        except SEED_ERRORS as e:
            if on_seed_failure == "raise":
                raise
            msg = str(e) if isinstance(e, ContinuationError) else f"{type(e).__name__}: {e}"
            entry.update(status="newton_failed", message=msg)
            log.info("seed %d: %s", k, msg)
            continue
        if not seed.problem.is_valid(u, lam):
            why = "beyond the problem's limit" if seed.problem.exit_reason(u, lam) == "limit" else "not valid"
            entry.update(status="outside_domain", message=f"solution u = {u.tolist()} at lam = {lam} is {why}")
            continue
        dup = duplicate_of(seed, u, lam)
        if dup is not None:
            entry.update(status="duplicate", branch=dup)
            continue
        t0 = time.perf_counter()
        try:
            br = follow_both(seed.problem, u, lam, (lo, hi), known=known(seed), **follow_kw)
        except ContinuationError as e:
            if on_seed_failure == "raise":
                raise
            entry.update(status="follow_failed", message=str(e))
            continue
        entry.update(n_points=len(br), stop=br.info.get("stop"), time_s=round(time.perf_counter() - t0, 3))
        entry.update(status="new", branch=add(seed, br, entry))
        log.info("seed %d at lam = %g: new branch %s with %d points (%s)", k, lam, entry["branch"], len(br),
                 br.info.get("stop"))
    return seed_log


def find_branches(problem: Problem, seeds, lam_range, dedup_tol: float = 1e-5, *,
                  on_seed_failure: str = "record", **follow_kw) -> BranchList:
    """All branches reached from a set of seeds, without duplicates (:func:`seed_loop` on one problem).

    Each seed (u_guess, lam) is corrected by ``newton`` at its lam; a solution that
    already lies on a found branch (``on_branch``, periodic components mod 2 pi)
    is a duplicate; otherwise the branch through it is followed in both
    directions (``follow_both``), stopping where it runs onto a branch already
    found. Seeds are processed in order, so put the most important (e.g. the
    one from the Hopf point) first.

    Parameters
    ----------
    problem : Problem
    seeds : iterable of (u_guess, lam)
    lam_range : (float, float)
    dedup_tol : float
        Scaled distance below which a seed's solution counts as on a branch.
    on_seed_failure : {"record", "raise"}
        A seed whose Newton iteration fails is logged in ``seed_log`` (default)
        or raises its error.
    **follow_kw
        Passed to ``follow``: ``settings`` (a FollowSettings) and/or single fields (ds, ds_max, tol, ...).

    Returns
    -------
    BranchList
        The branches in order of discovery, with ``seed_log``.
    """
    fs = follow_settings(follow_kw)
    tol, xtol = fs.tol, fs.xtol
    follow_kw = {**follow_kw, "settings": fs}
    out = BranchList()

    def duplicate_of(seed, u, lam):
        return next((j for j, br in enumerate(out) if on_branch(problem, br, u, lam, dedup_tol, tol, xtol)), None)

    def add(seed, br, entry):
        out.append(br)
        return len(out) - 1

    out.seed_log = seed_loop((Seed(problem, u, lam) for u, lam in seeds), lam_range, duplicate_of=duplicate_of,
                             known=lambda seed: list(out), add=add, tol=tol, xtol=xtol, follow_kw=follow_kw,
                             on_seed_failure=on_seed_failure)
    return out
