"""Single shooting for periodic orbits: the bordered Newton system and the Floquet multipliers.

Unknowns are the scaled ``u = (x0 / x_scale, T / T_scale, V / V_scale)`` (n + 2). The
equations are

* periodicity ``x(T; x0, V) - x0 = 0`` (n rows, scaled by ``x_scale``),
* the phase condition ``x0[k] = phase_value`` (for the vehicle: the lateral rate of the
  leading wheelset vanishes, so every cycle starts at a turning point of ``y_w11``),
* one constraint ``r . u = sigma``: ``r = e_V`` fixes the speed, ``r = e_amp`` the
  amplitude, ``r = tau`` is Keller's pseudo-arclength condition.

The Jacobian ``[[Phi - I, x_T, x_V], [e_k^T, 0, 0], [r^T]]`` is the monodromy matrix
bordered by the phase row and the constraint row: the trivial multiplier 1 of ``Phi``
(eigenvector F(x0)) is removed by the phase row since ``e_k . F(x0) != 0``, and the
bordered matrix stays regular through folds of cycles.

The corrector is Newton's method with the chord variant: the bordered Jacobian is
reused (one monodromy costs ~25 plain periods) while the residual contracts by at least
``contraction`` per iteration, and refreshed at the current iterate otherwise. With
``stall_iter`` it also stops when the residual makes no progress (:func:`stalled`): at
grazing contact the discrete map is not smooth and Newton sits near 1e-6, refreshing the
monodromy at every iteration to no effect until ``max_iter`` (docs/orbits.md, "Cost at
grazing contact").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .system import OrbitSystem


def stalled(hist: list, n: int) -> bool:
    """No progress: the best of the last ``n`` residuals is not half the best before them (``n = 0``: never)."""
    return n > 0 and len(hist) > n + 1 and min(hist[-n:]) > 0.5 * min(hist[:-n])


def unit_row(system: OrbitSystem, index: int) -> np.ndarray:
    """The chart row that picks component ``index`` of u = (x0, T, V) (negative indices count from the end)."""
    r = np.zeros(system.n + 2)
    r[index] = 1.0
    return r


class ShootingError(RuntimeError):
    """A shooting Newton iteration that did not converge; the message names speed, period and residuals."""


@dataclass
class Cycle:
    """A converged periodic orbit with its sensitivities.

    Attributes
    ----------
    u : ndarray (n + 2)
        Scaled unknowns.
    x0 : ndarray (n)
        State at the start (the phase condition holds there).
    T, V : float
        Period (s) and parameter (m/s).
    N : int
        RK4 steps of the period.
    traj : ndarray (N + 1, n)
        State at ``t = k T / N``.
    G : ndarray (n + 1)
        Scaled periodicity and phase residuals at ``u``.
    Ju : ndarray (n + 1, n + 2)
        Their derivative in ``u``.
    Z : ndarray (n, n + 2)
        ``[Phi | dx(T)/dT | dx(T)/dV]`` unscaled; ``Phi`` is the monodromy matrix.
    history : list of float
        ``max |G|`` over the Newton iterations (the last is the converged residual).
    iterations, jac_evals : int
        Newton iterations and monodromy evaluations used.
    converged : bool
        False when accepted under ``accept_tol`` only (see :func:`correct`).
    """

    u: np.ndarray
    x0: np.ndarray
    T: float
    V: float
    N: int
    traj: np.ndarray
    G: np.ndarray
    Ju: np.ndarray
    Z: np.ndarray
    history: list = field(default_factory=list)
    iterations: int = 0
    jac_evals: int = 0
    converged: bool = True

    @property
    def residual(self) -> float:
        return float(np.max(np.abs(self.G)))

    @property
    def monodromy(self) -> np.ndarray:
        return self.Z[:, : self.x0.size]


# --------------------------------------------------------------------------- evaluation
def _residual(system: OrbitSystem, xT, x0) -> np.ndarray:
    G = np.empty(system.n + 1)
    G[: system.n] = (xT - x0) / system.x_scale
    G[system.n] = (x0[system.phase_index] - system.phase_value) / system.x_scale[system.phase_index]
    return G


def residual(system: OrbitSystem, u: np.ndarray, N: int) -> np.ndarray:
    """Scaled periodicity and phase residuals (n + 1) by one plain RK4 period (no sensitivities)."""
    x0, T, V = system.unpack(u)
    if not (T > 0):
        return np.full(system.n + 1, np.inf)
    rec = np.empty((N + 1, system.n))
    xT, _ = system.kern.flow_period(np.ascontiguousarray(x0), T, V, system.c, N, system.rowptr, system.col, rec,
                                    system.events, system.contact_substeps)
    return _residual(system, xT, x0)


def evaluate(system: OrbitSystem, u: np.ndarray, N: int):
    """Residuals, their scaled Jacobian (n + 1, n + 2), ``Z`` and the trajectory, by one variational period."""
    x0, T, V = system.unpack(u)
    n = system.n
    rec = np.empty((N + 1, n))
    xT, Z, _ = system.kern.flow_variational(np.ascontiguousarray(x0), T, V, system.c, N, system.dV, system.rowptr,
                                            system.col, rec, system.events, system.contact_substeps)
    G = _residual(system, xT, x0)
    Ju = np.zeros((n + 1, n + 2))
    inv = 1.0 / system.x_scale
    Ju[:n, :n] = (Z[:, :n] - np.eye(n)) * inv[:, None] * system.x_scale[None, :]
    Ju[:n, n] = Z[:, n] * inv * system.T_scale
    Ju[:n, n + 1] = Z[:, n + 1] * inv * system.V_scale
    Ju[n, system.phase_index] = 1.0
    return G, Ju, Z, rec


# --------------------------------------------------------------------------- Newton
def correct(system: OrbitSystem, u0: np.ndarray, r: np.ndarray, sigma: float, *, N: int | None = None,
            Ju0: np.ndarray | None = None, tol: float = 1e-9, max_iter: int = 12,
            contraction: float = 0.25, max_step: float | None = None, accept_tol: float | None = None,
            stall_iter: int = 0) -> Cycle:
    """Newton (chord) solution of periodicity + phase + ``r . u = sigma`` from ``u0``.

    Parameters
    ----------
    system : OrbitSystem
    u0 : ndarray (n + 2)
        Initial guess (scaled).
    r, sigma :
        The constraint row and its value (scaled units).
    N : int, optional
        RK4 steps per period; default ``system.steps(T0)``. Fixed during the iteration.
    Ju0 : ndarray, optional
        A Jacobian of the periodicity/phase rows to start the chord iteration with
        (e.g. the previous point's); default: computed at ``u0``.
    tol : float
        Convergence when ``max |G| <= tol`` (scaled units: 1e-9 is 1e-12 m) and the
        constraint holds to the same.
    contraction : float
        The chord Jacobian is kept while the residual falls at least by this factor per
        iteration, and refreshed at the current iterate otherwise.
    max_step : float, optional
        Largest accepted scaled Newton step (guards against a jump to another branch).
    accept_tol : float, optional
        After ``max_iter`` iterations (or once stalled), accept an iterate with residual
        below this (``Cycle.converged`` False) instead of raising: for cycles exactly at
        grazing contact, where the discrete map is not smooth and Newton stalls near 1e-6.
    stall_iter : int
        Stop after this many iterations without halving the best residual (:func:`stalled`);
        0: iterate to ``max_iter``.

    Raises
    ------
    ShootingError
        No convergence in ``max_iter`` iterations, a stalled iteration, a non-finite
        residual, or a step larger than ``max_step``; the message gives V (km/h), T and
        the residual history.
    """
    u = np.array(u0, dtype=float)
    _, T0, _ = system.unpack(u)
    N = system.steps(T0) if N is None else int(N)
    r = np.asarray(r, dtype=float)
    hist: list[float] = []
    jac_evals = 0

    def full(uu):
        nonlocal jac_evals
        jac_evals += 1
        G, Ju, Z, rec = evaluate(system, uu, N)
        return G, Ju, Z, rec

    def factor(Ju):
        A = np.vstack([Ju, r[None, :]])
        return scipy.linalg.lu_factor(A, check_finite=False)

    if Ju0 is None:
        G, Ju, Z, rec = full(u)
        fresh = True
    else:
        Ju, fresh = Ju0, False
        G = residual(system, u, N)
    lu = factor(Ju)

    def fail(msg):
        _, T, V = system.unpack(u)
        h = ", ".join(f"{v:.2e}" for v in hist)
        return ShootingError(f"{system.label}: shooting at V = {V * 3.6:.3f} km/h, T = {T:.5f} s (N = {N}): {msg}; "
                             f"residual history [{h}]")

    for it in range(max_iter + 1):
        c_res = float(r @ u - sigma)
        res = max(float(np.max(np.abs(G))), abs(c_res))
        hist.append(res)
        if not np.isfinite(res):
            raise fail("non-finite residual (the integration blew up)")
        if res <= tol:
            break
        if it == max_iter or stalled(hist, stall_iter):
            if accept_tol is not None and res <= accept_tol:
                break
            raise fail(f"no convergence in {max_iter} iterations" if it == max_iter else
                       f"no progress in the last {stall_iter} iterations")
        if len(hist) >= 2 and res > contraction * hist[-2] and not fresh:
            # the chord Jacobian is too old for this iterate: refresh it here
            G, Ju, Z, rec = full(u)
            lu = factor(Ju)
            fresh = True
        du = scipy.linalg.lu_solve(lu, -np.concatenate([G, [c_res]]), check_finite=False)
        if max_step is not None and np.max(np.abs(du)) > max_step:
            raise fail(f"Newton step {np.max(np.abs(du)):.3g} exceeds the limit {max_step:.3g}")
        # damping: halve the step while the residual does not decrease (a stale chord Jacobian is refreshed
        # first). Close to a solution (max|G| < 0.1, i.e. 0.1 mm) a growth up to 4-fold is allowed: the
        # max-norm often rises once on the way in. The last halving is taken regardless.
        grow = 4.0 if res < 0.1 else 1.0
        lam = 1.0
        while True:
            u_try = u + lam * du
            G_try = residual(system, u_try, N)
            res_try = max(float(np.max(np.abs(G_try))), abs(float(r @ u_try - sigma)))
            if (np.isfinite(res_try) and res_try < grow * res) or lam <= 1.0 / 64:
                break
            if not fresh:
                G, Ju, Z, rec = full(u)
                lu = factor(Ju)
                fresh = True
                du = scipy.linalg.lu_solve(lu, -np.concatenate([G, [c_res]]), check_finite=False)
                lam = 1.0
                continue
            lam *= 0.5
        u, G = u_try, G_try
        fresh = False
    # sensitivities and trajectory at the solution
    G, Ju, Z, rec = full(u)
    x0, T, V = system.unpack(u)
    final = max(float(np.max(np.abs(G))), abs(float(r @ u - sigma)))
    limit = 10 * max(tol, accept_tol or 0.0)
    if final > limit:
        raise fail(f"residual {final:.2e} at the variational re-evaluation exceeds {limit:.1e}")
    hist[-1] = final
    return Cycle(u=u, x0=x0, T=T, V=V, N=N, traj=rec, G=G, Ju=Ju, Z=Z, history=hist,
                 iterations=len(hist) - 1, jac_evals=jac_evals, converged=final <= tol)


def tangent(Ju: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Unit null vector of ``Ju`` (n + 1, n + 2) with ``r . tau > 0`` (Keller's bordered solve)."""
    A = np.vstack([Ju, r[None, :]])
    e = np.zeros(A.shape[0])
    e[-1] = 1.0
    t = np.linalg.solve(A, e)
    return t / np.linalg.norm(t)


# --------------------------------------------------------------------------- Floquet
@dataclass
class Floquet:
    """Floquet multipliers of a cycle.

    ``trivial`` is the eigenvalue of the monodromy matrix nearest 1 (1 exactly for the
    exact flow; its distance from 1 measures the discretisation and convergence error;
    at a fold of cycles a second multiplier meets it and the pair splits by ~sqrt(error)).
    ``invariance`` is ``max |Phi F(x0) - F(x0)| / max |F(x0)|`` (scaled): how well the
    flow direction is an eigenvector with multiplier 1, unaffected by that splitting.
    ``mu`` are the n - 1 non-trivial multipliers, sorted by decreasing modulus: the
    eigenvalues of the monodromy projected along F(x0) onto the phase section
    ``(I - F e_k^T / F_k) Phi``, without the zero that the projection puts on F(x0).
    """

    trivial: complex
    mu: np.ndarray
    vectors: np.ndarray
    invariance: float = 0.0

    @property
    def max_abs(self) -> float:
        return float(np.abs(self.mu[0])) if self.mu.size else 0.0


def floquet(system: OrbitSystem, cyc: Cycle) -> Floquet:
    """Floquet multipliers of ``cyc`` (see :class:`Floquet`)."""
    n = system.n
    Phi = cyc.monodromy
    lam = np.linalg.eigvals(Phi)
    trivial = complex(lam[np.argmin(np.abs(lam - 1.0))])
    f = np.empty(n)
    system.rhs(np.ascontiguousarray(cyc.x0), system.c, cyc.V, f)
    k = system.phase_index
    if abs(f[k]) == 0.0:
        raise ShootingError(f"{system.label}: the flow is tangent to the phase section at V = {cyc.V * 3.6:.3f} km/h")
    w = 1.0 / system.x_scale
    invariance = float(np.max(np.abs(w * (Phi @ f - f))) / np.max(np.abs(w * f)))
    P = Phi - np.outer(f, Phi[k]) / f[k]
    mu, vec = np.linalg.eig(P)
    drop = int(np.argmin(np.abs(mu)))
    keep = np.arange(n) != drop
    mu, vec = mu[keep], vec[:, keep]
    order = np.argsort(-np.abs(mu), kind="stable")
    return Floquet(trivial=trivial, mu=mu[order], vectors=vec[:, order], invariance=invariance)


# --------------------------------------------------------------------------- monitors
def refined_max(y: np.ndarray) -> float:
    """Largest value of a periodic sampled signal, refined by a parabola through the top sample and its neighbours."""
    m = y.size - 1  # the last sample repeats the first
    yy = y[:m]
    j = int(np.argmax(yy))
    a, b, c = yy[(j - 1) % m], yy[j], yy[(j + 1) % m]
    den = a - 2 * b + c
    if den >= 0:
        return float(b)
    d = 0.5 * (a - c) / den
    return float(b - 0.25 * (a - c) * d)


def amplitude(system: OrbitSystem, cyc: Cycle) -> float:
    """``y_max``: the largest deviation of state ``amp_index`` from the reference over the cycle."""
    ref = system.reference(cyc.V)[system.amp_index]
    return refined_max(cyc.traj[:, system.amp_index] - ref)


def contact_max(system: OrbitSystem, cyc: Cycle) -> np.ndarray:
    """Largest ``|deviation|`` of each contact state over the cycle (each wheelset's max |y|)."""
    ref = system.reference(cyc.V)
    return np.array([refined_max(np.abs(cyc.traj[:, i] - ref[i])) for i in system.contact_index])


def relative_periodicity(system: OrbitSystem, x0, xT, V) -> float:
    """``max |x(T) - x0| / max |x0 - x_eq|`` in the scaled norm."""
    ref = system.reference(V)
    return float(np.max(np.abs((xT - x0) / system.x_scale)) / np.max(np.abs((x0 - ref) / system.x_scale)))
