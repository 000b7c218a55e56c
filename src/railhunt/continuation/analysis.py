"""Reading a set of branches: coexisting solutions, tables, special points, Hopf criticality."""

from __future__ import annotations

import numpy as np

from ..io import plain
from .branch import Branch
from .problem import ContinuationError, wrap_angle

#: point types whose stability flag is the rounding of a zero eigenvalue (a segment ending at one has the
#: stability of its other end)
MARGINAL_POINT_TYPES = ("fold", "hopf", "branch_point")


def _segment_stability(br: Branch, i: int, j: int, lam: float) -> bool:
    """Stability of the solution on segment (i, j) at lam.

    Marginal rows (fold, Hopf and branch points) take the stability of their
    neighbour; otherwise the row nearer in lam decides.
    """
    ti, tj = br.point_type[i], br.point_type[j]
    if ti in MARGINAL_POINT_TYPES and tj not in MARGINAL_POINT_TYPES:
        return bool(br.stable[j])
    if tj in MARGINAL_POINT_TYPES and ti not in MARGINAL_POINT_TYPES:
        return bool(br.stable[i])
    return bool(br.stable[i] if abs(br.lam[i] - lam) <= abs(br.lam[j] - lam) else br.stable[j])


def coexisting_counts(branches, lam: float) -> dict:
    """Number of solutions on the branches at parameter value lam.

    A segment between consecutive solution rows (and the closing segment of a
    loop) holds one solution at lam when lam lies in its half-open lam interval
    [min, max), so a row exactly at lam is counted once and a fold exactly at lam
    is not counted (it is the limit of two solutions that merge there). Failed
    rows are not solutions and are skipped.

    Returns
    -------
    dict with ``stable``, ``unstable`` and ``total``.
    """
    st = un = 0
    for br in branches:
        for i, j in br.segments():
            a, b = br.lam[i], br.lam[j]
            if min(a, b) <= lam < max(a, b):
                if _segment_stability(br, i, j, lam):
                    st += 1
                else:
                    un += 1
    return dict(stable=st, unstable=un, total=st + un)


def max_coexisting(branches, lam_min: float = -np.inf, lam_max: float = np.inf) -> dict:
    """The largest number of coexisting solutions for lam in (lam_min, lam_max).

    The count is piecewise constant between the lam values of the branch rows,
    so evaluating it midway between consecutive distinct values is exact for the
    piecewise-linear branches.

    Returns
    -------
    dict: ``total``, ``stable``, ``unstable`` and ``lam`` where the total is
    largest (ties: most stable), and ``max_stable`` / ``lam_max_stable``, the
    largest number of stable solutions and where.
    """
    vals = [br.lam[br.ok] for br in branches]
    v = np.unique(np.concatenate(vals)) if vals else np.zeros(0)
    v = v[(v > lam_min) & (v < lam_max)]
    edges = np.concatenate([[lam_min] if np.isfinite(lam_min) else [], v, [lam_max] if np.isfinite(lam_max) else []])
    best = dict(total=0, stable=0, unstable=0, lam=None)
    best_st = dict(max_stable=0, lam_max_stable=None)
    for x in 0.5 * (edges[:-1] + edges[1:]):
        c = coexisting_counts(branches, x)
        if (c["total"], c["stable"]) > (best["total"], best["stable"]):
            best = dict(c, lam=float(x))
        if c["stable"] > best_st["max_stable"]:
            best_st = dict(max_stable=c["stable"], lam_max_stable=float(x))
    return {**best, **best_st}


def branches_table(branches, *, lam_name: str = "lam", monitor_name: str = "monitor", wrap_periodic: bool = True,
                   first_index: int = 1, include_failed: bool = True) -> list[dict]:
    """One row dict per branch point: lam, the u components by name, monitor, stable, branch, point_type.

    Parameters
    ----------
    branches : sequence of Branch
    lam_name, monitor_name : str
        Column names (e.g. "v_kmh", "y_max_m").
    wrap_periodic : bool
        Report angle components in [-pi, pi).
    first_index : int
        Number of the first branch in the ``branch`` column.
    include_failed : bool
        Keep failed rows (point_type "failed"); they are flagged, never silent.
    """
    rows = []
    for k, br in enumerate(branches):
        names = br.names or tuple(f"u{j}" for j in range(br.u.shape[1]))
        for i in range(len(br)):
            if br.point_type[i] == "failed" and not include_failed:
                continue
            row = {lam_name: float(br.lam[i])}
            for j, name in enumerate(names):
                x = float(br.u[i, j])
                row[name] = float(wrap_angle(x)) if (wrap_periodic and j in br.periodic) else x
            row[monitor_name] = float(br.monitor[i])
            row["stable"] = bool(br.stable[i])
            row["branch"] = first_index + k
            row["point_type"] = str(br.point_type[i])
            rows.append(row)
    return rows


def special_points_table(branches, *, lam_name: str = "lam", monitor_name: str = "monitor",
                         kinds=("fold", "hopf", "branch_point"), wrap_periodic: bool = True,
                         first_index: int = 1) -> list[dict]:
    """The labelled special points of all branches as JSON-friendly dicts.

    Keys: ``kind``, ``branch``, ``index``, lam_name, the u components, monitor_name,
    ``leading_eig_re`` and the point's info (fold: ``turn``, ``stable_before``,
    ``stable_after``; Hopf: ``omega``, ``to_unstable``; ``located``).
    """
    out = []
    for k, br in enumerate(branches):
        names = br.names or tuple(f"u{j}" for j in range(br.u.shape[1]))
        for sp in br.special:
            if sp.kind not in kinds:
                continue
            d = dict(kind=sp.kind, branch=first_index + k, index=sp.index)
            d[lam_name] = float(sp.lam)
            for j, name in enumerate(names):
                x = float(sp.u[j])
                d[name] = float(wrap_angle(x)) if (wrap_periodic and j in br.periodic) else x
            d[monitor_name] = float(br.monitor[sp.index])
            d["leading_eig_re"] = float(br.leading_real[sp.index])
            d.update({key: plain(val) for key, val in sp.info.items()})
            out.append(d)
    return out


def hopf_criticality(branch: Branch, lam_hopf: float, *, amplitude=None, n_points: int = 3,
                     equilibrium_stable: str = "below", lam_tol: float | None = None) -> str:
    """Criticality of a Hopf bifurcation of the ORIGINAL system at lam_hopf.

    The branch is a branch of steady states of amplitude equations (limit cycles
    of the original system) that emanates from zero amplitude at lam_hopf. With
    the equilibrium of the original system stable for lam < lam_hopf
    (``equilibrium_stable="below"``; for a speed parameter: stable below the
    linear critical speed), the bifurcation is

    * ``"subcritical"`` if the small-amplitude cycles exist at lam < lam_hopf
      (below the critical speed, where they coexist with the stable equilibrium
      and are unstable);
    * ``"supercritical"`` if they exist at lam > lam_hopf (stable small cycles).

    With ``equilibrium_stable="above"`` the sides are exchanged. The decision is
    the majority sign of lam - lam_hopf over the ``n_points`` rows of smallest
    amplitude with |lam - lam_hopf| > lam_tol (default 1e-9 max(1, |lam_hopf|)):
    at amplitudes near zero lam is only determined to rounding.

    Parameters
    ----------
    branch : Branch
    lam_hopf : float
    amplitude : array_like (N,), optional
        Amplitude per row; default ``branch.monitor``.
    n_points : int
    equilibrium_stable : {"below", "above"}
    lam_tol : float, optional

    Raises
    ------
    ContinuationError
        The branch does not come near zero amplitude (smallest amplitude above half
        the largest) or the sides are tied.
    """
    if equilibrium_stable not in ("below", "above"):
        raise ValueError(f"equilibrium_stable must be 'below' or 'above', got {equilibrium_stable!r}")
    m = np.asarray(branch.monitor if amplitude is None else amplitude, dtype=float)
    idx = np.flatnonzero(branch.ok & np.isfinite(m))
    if len(idx) < 2:
        raise ContinuationError(f"hopf_criticality at lam = {lam_hopf}: branch has {len(idx)} usable rows")
    order = idx[np.argsort(m[idx])]
    m_min, m_max = m[order[0]], m[order[-1]]
    if not m_min <= 0.5 * m_max:
        raise ContinuationError(f"hopf_criticality at lam = {lam_hopf}: branch does not approach zero amplitude "
                                f"(smallest {m_min:.3e}, largest {m_max:.3e})")
    d = branch.lam[order] - lam_hopf
    lam_tol = 1e-9 * max(1.0, abs(lam_hopf)) if lam_tol is None else lam_tol
    d = d[np.abs(d) > lam_tol][:n_points]
    vote = int(np.sum(np.sign(d)))
    if vote == 0:
        raise ContinuationError(f"hopf_criticality at lam = {lam_hopf}: undecided, small-amplitude rows at "
                                f"lam - lam_hopf = {d.tolist()}")
    below = vote < 0
    return "subcritical" if below == (equilibrium_stable == "below") else "supercritical"
