"""Newton-Raphson at fixed lam and the bordered (pseudo-arclength) corrector.

Convergence test (both): max|G| <= tol *and* the last Newton step, measured in
scaled units (u / u_scale), is <= xtol. At least one step is always taken, so an
initial guess that happens to have a small residual (e.g. amplitudes near zero
when G carries a factor of the amplitude) is still corrected.
"""

from __future__ import annotations

import numpy as np

from .problem import ContinuationError, Problem, Scaled

# Errors a user residual may raise outside its domain; treated as a failed iteration.
NUMERIC_ERRORS = (ArithmeticError, ValueError, np.linalg.LinAlgError, RuntimeError)
#: with ``max_step``: the iteration has stalled (a local minimum of |G|, not a root) when max|G| fell by less
#: than STALL_DROP in the last STALL_ITERATIONS iterations
STALL_ITERATIONS = 10
STALL_DROP = 0.01


def _fmt_hist(hist) -> str:
    return "[" + ", ".join(f"{r:.3e}" for r in hist) + "]"


def newton(problem: Problem, u0, lam: float, tol: float = 1e-10, max_iter: int = 30, *,
           xtol: float = 1e-9, line_search: bool = True, max_step: float | None = None) -> tuple[np.ndarray, dict]:
    """Solve G(u, lam) = 0 for u at fixed lam by Newton-Raphson.

    The multivariable Newton-Raphson method the paper applies to the steady-state
    system, Eqs. (39a)-(39c). With ``line_search`` a step that increases |G| (the
    Euclidean norm) is halved (up to 10 times), which makes starting guesses from a
    coarse grid converge more often. The Newton step is a descent direction of |G|^2
    wherever dG/du is regular; it need not be one of max|G|, a merit function with kinks
    where its largest component changes, at which a search on it halves ten times in a
    row and stalls for tens of iterations. Convergence is still judged on max|G|.

    Parameters
    ----------
    problem : Problem
    u0 : array_like (n,)
        Starting guess.
    lam : float
        The fixed parameter.
    tol : float
        Residual tolerance on max|G| (units of the residual).
    max_iter : int
        Maximum number of Newton steps.
    xtol : float
        Tolerance on the last step in scaled units (u / problem.u_scale).
    line_search : bool
        Backtrack steps that increase the residual.
    max_step : float, optional
        Largest step in scaled units (max |du / u_scale|); a longer Newton step is shortened to it along its
        direction. From a coarse guess a full Newton step can jump far, and where it lands (which root it
        converges to) then changes with the last bits of the residual: Newton's basins are fractal. Short
        steps follow the Newton flow du/dt = -G_u^-1 G, whose basins are not, to the root whose flow basin
        holds the guess; a few more iterations are the price. The flow stops at local minima of |G| that are
        not roots, so with ``max_step`` an iteration whose max|G| fell by less than ``STALL_DROP`` (1 %) in
        ``STALL_ITERATIONS`` (10) iterations fails as stalled.

    Returns
    -------
    u : ndarray (n,)
    info : dict
        ``iterations``, ``residual`` (final max|G|), ``history`` (max|G| per iterate),
        ``step`` (last scaled step).

    Raises
    ------
    ContinuationError
        Non-convergence, a non-finite residual or a singular Jacobian; the message
        names lam, the iterations and the residual history.
    """
    u = np.array(u0, dtype=float).reshape(-1)
    su = problem.scales(len(u))
    hist: list[float] = []
    step = np.inf
    why = "no convergence"
    with np.errstate(all="ignore"):
        try:
            g = problem.G(u, lam)
        except NUMERIC_ERRORS as e:
            raise ContinuationError(f"Newton at lam = {lam!r}: residual failed at the starting guess ({e})") from None
        for it in range(max_iter + 1):
            r = float(np.max(np.abs(g))) if g.size else 0.0
            hist.append(r)
            if not np.isfinite(r):
                why = "non-finite residual"
                break
            if r <= tol and step <= xtol:
                return u, dict(iterations=it, residual=r, history=hist, step=step)
            if it == max_iter:
                break
            if max_step is not None and it >= STALL_ITERATIONS and r > (1.0 - STALL_DROP) * hist[-1 - STALL_ITERATIONS]:
                why = f"stalled: max|G| fell by less than {STALL_DROP:.0%} in {STALL_ITERATIONS} iterations"
                break
            try:
                du = np.linalg.solve(problem.G_u(u, lam), -g)
            except np.linalg.LinAlgError:
                why = "singular Jacobian dG/du"
                break
            if not np.all(np.isfinite(du)):
                why = "non-finite Newton step"
                break
            t, m = 1.0, float(np.linalg.norm(g))
            if max_step is not None:
                longest = float(np.max(np.abs(du / su)))
                if longest > max_step:
                    t = max_step / longest
            for _ in range(11 if line_search else 1):
                u_try = u + t * du
                try:
                    g_try = problem.G(u_try, lam)
                    m_try = float(np.linalg.norm(g_try))
                except NUMERIC_ERRORS:
                    m_try = np.inf
                if np.isfinite(m_try) and (m_try <= m or r <= tol or not line_search):
                    break
                t *= 0.5
            if not np.isfinite(m_try):
                why = "non-finite residual along the Newton step"
                hist.append(m_try)
                break
            u, g = u_try, g_try
            step = float(np.max(np.abs(t * du / su)))
    hint = ""
    if len(hist) > 3 and np.isfinite(hist[-1]) and hist[-1] >= 0.3 * hist[-3]:
        hint = (" (the residual stagnates near tol: is tol below its rounding floor?)" if hist[-1] <= 1e4 * tol
                else " (the residual stagnates far from zero: no root near the guess?)")
    raise ContinuationError(
        f"Newton at lam = {lam!r} failed after {len(hist) - 1} iterations ({why}); "
        f"residual max|G| history {_fmt_hist(hist)}, tol {tol:.1e}{hint}"
    )


#: the chord corrector keeps its Jacobian while the residual falls at least by this factor per iteration
CHORD_CONTRACTION = 0.1


def correct(sc: Scaled, X_pred: np.ndarray, tau: np.ndarray, X_base: np.ndarray, s: float,
            tol: float, xtol: float, max_iter: int, JX0: np.ndarray | None = None,
            contraction: float = CHORD_CONTRACTION):
    """Pseudo-arclength corrector: Newton on the bordered system (Keller).

    Solves G(X) = 0 together with tau . (X - X_base) = s, starting from the
    predictor X_pred = X_base + s tau, all in scaled coordinates.

    With ``JX0`` (the scaled Jacobian n x (n+1) at a solution near the predictor, e.g. the step's base point)
    the iteration is a chord one: it solves with that matrix and refreshes it at the current iterate only when
    an iteration reduced max|G| by less than ``contraction``. A Jacobian costs 2n + 2 residuals by central
    differences (about five times one batched residual for n = 3), so a correction near the curve then costs
    residuals only. Without it (the default), the Jacobian is evaluated at every iterate (Newton).

    Returns
    -------
    (X, info) on success, (None, info) on failure; info holds ``iterations``, ``jacobians`` (evaluated),
    ``history``, ``reason`` and the last iterate ``X_last``.
    """
    X = X_pred.copy()
    hist: list[float] = []
    step = np.inf
    reason = f"no convergence in {max_iter} iterations"
    chord = JX0 is not None
    JX = JX0
    n_jac = 0
    with np.errstate(all="ignore"):
        for it in range(max_iter + 1):
            try:
                g = sc.G(X)
            except NUMERIC_ERRORS as e:
                reason = f"residual raised {type(e).__name__}: {e}"
                break
            r = float(np.max(np.abs(g)))
            hist.append(r)
            if not np.isfinite(r):
                reason = "non-finite residual"
                break
            if r <= tol and step <= xtol:
                return X, dict(iterations=it, jacobians=n_jac, history=hist, residual=r, reason="converged",
                               X_last=X)
            if it == max_iter:
                break
            try:
                if not chord or (it >= 1 and r > contraction * hist[-2]):
                    JX, _ = sc.J(X)
                    n_jac += 1
                M = np.vstack([JX, tau])
                rhs = np.append(-g, s - tau @ (X - X_base))
                try:
                    dX = np.linalg.solve(M, rhs)
                except np.linalg.LinAlgError:
                    # exactly singular (e.g. exactly at a branch point): minimum-norm step
                    dX = np.linalg.lstsq(M, rhs, rcond=None)[0]
            except NUMERIC_ERRORS as e:
                reason = f"singular bordered system ({type(e).__name__}: {e})"
                break
            if not np.all(np.isfinite(dX)):
                reason = "non-finite Newton step"
                break
            X = X + dX
            step = float(np.max(np.abs(dX)))
    return None, dict(iterations=len(hist) - 1, jacobians=n_jac, history=hist,
                      residual=hist[-1] if hist else np.nan, reason=reason, X_last=X)
