"""Multi-start least squares on the unit cube, and what the solutions say about identifiability.

Fitting m numbers with n > m free parameters has, generically, an (n - m)-dimensional family of exact solutions.
Each start is therefore driven to a nearby point of that family by scipy's bounded least squares (the ``dogbox``
trust region, valid for fewer residuals than unknowns: its Gauss-Newton step is the minimum-norm one, so on a
linear problem it lands on the point of the family nearest the start in one step, where the interior scaling of
``trf`` creeps towards it), and the set of solutions from many starts samples the family. :func:`distinct` keeps
the solutions that are apart; :func:`identifiability` says, per parameter, how much of its range the solutions
span and how strongly the fitted numbers depend on it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.stats import qmc


@dataclass
class Solution:
    """The end of one start: unit point ``u``, residuals ``r`` (target units), success against ``tol``."""

    start: int
    u0: np.ndarray
    u: np.ndarray
    r: np.ndarray
    nfev: int
    converged: bool
    message: str
    jac: np.ndarray = field(default=None, repr=False)

    @property
    def max_abs_residual(self) -> float:
        return float(np.max(np.abs(self.r)))


def starts(dim: int, n: int, seed: int, first: np.ndarray | None = None) -> np.ndarray:
    """``n`` start points in the unit cube: a scrambled Sobol' sequence (``first`` replaces the first one)."""
    pts = qmc.Sobol(d=dim, scramble=True, seed=seed).random(n)
    if first is not None:
        pts[0] = np.clip(first, 0.0, 1.0)
    return pts


def solve(residual: Callable[[np.ndarray], np.ndarray], u0: np.ndarray, tol: float, max_nfev: int,
          jacobian: Callable[[np.ndarray], np.ndarray] | None = None, fd_step: float = 1e-3,
          start: int = 0) -> Solution:
    """Drive ``residual(u)`` to zero from ``u0`` inside the unit cube.

    ``jacobian(u)`` gives d residual / d u; without it, forward differences of step ``fd_step``.

    ``residual`` raises ``ValueError`` (or a subclass) where it cannot be evaluated; the optimiser treats that
    point as far off (a large residual) and steps back. Converged means ``max |r| <= tol``.
    """
    big = [None]

    def fun(u):
        try:
            r = np.asarray(residual(u), dtype=float)
        except (ValueError, RuntimeError, ArithmeticError):
            r = np.full(big[0].shape, 1e3) if big[0] is not None else None
            if r is None:
                raise
            return r
        if big[0] is None:
            big[0] = r
        return r

    def jac(u):
        if jacobian is not None:
            try:
                return np.asarray(jacobian(u), dtype=float)
            except (ValueError, RuntimeError, ArithmeticError):
                pass  # fall back to differences, which see the failure as a large residual
        r0 = fun(u)
        J = np.empty((r0.size, u.size))
        for i in range(u.size):
            h = fd_step if u[i] + fd_step <= 1.0 else -fd_step  # stay inside the cube
            du = u.copy()
            du[i] += h
            J[:, i] = (fun(du) - r0) / h
        return J

    res = least_squares(fun, np.clip(u0, 0.0, 1.0), jac=jac, bounds=(0.0, 1.0), method="dogbox", x_scale=1.0,
                        ftol=1e-12, xtol=1e-10, gtol=1e-12, max_nfev=max_nfev)
    r = fun(res.x)
    return Solution(start=start, u0=np.asarray(u0, float), u=res.x, r=r, nfev=int(res.nfev),
                    converged=bool(np.max(np.abs(r)) <= tol), message=str(res.message), jac=res.jac)


def distinct(solutions: list[Solution], min_distance: float) -> list[Solution]:
    """Converged solutions at least ``min_distance`` apart (RMS over the unit coordinates), best first."""
    kept: list[Solution] = []
    for s in sorted((s for s in solutions if s.converged), key=lambda s: s.max_abs_residual):
        if all(rms_distance(s.u, k.u) >= min_distance for k in kept):
            kept.append(s)
    return kept


def rms_distance(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def spread_order(solutions: list[Solution], first: int = 0) -> list[int]:
    """Indices of ``solutions`` in max-min distance order starting from ``first``: each next one is the solution
    farthest from all chosen so far (a diverse subset is any prefix)."""
    if not solutions:
        return []
    chosen = [first]
    while len(chosen) < len(solutions):
        rest = [i for i in range(len(solutions)) if i not in chosen]
        far = max(rest, key=lambda i: min(rms_distance(solutions[i].u, solutions[j].u) for j in chosen))
        chosen.append(far)
    return chosen


def identifiability(solutions: list[Solution], names: tuple[str, ...]) -> list[dict]:
    """Per free parameter: the span of the solutions over its range and the fitted numbers' sensitivity to it.

    ``span`` is ``max(u) - min(u)`` over the converged solutions (1: the solutions cover the whole range; 0: every
    solution has the same value). ``sensitivity`` is the median over solutions of the largest |dr/du| of the
    fitted numbers (target units per whole range).
    """
    ok = [s for s in solutions if s.converged]
    if not ok:
        return []
    U = np.array([s.u for s in ok])
    S = np.array([np.max(np.abs(s.jac), axis=0) for s in ok if s.jac is not None])
    out = []
    for i, n in enumerate(names):
        out.append({"parameter": n, "u_min": float(U[:, i].min()), "u_max": float(U[:, i].max()),
                    "span": float(np.ptp(U[:, i])),
                    "sensitivity": float(np.median(S[:, i])) if S.size else float("nan")})
    return out
