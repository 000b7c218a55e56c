"""Starting cycles: a small cycle at the Hopf point, and a cycle the simulation settles to.

* :func:`hopf_start`: at the linear critical speed the critical eigenpair
  ``lambda_1 = i omega``, ``phi_1`` (Kim & Seok 2010, Eq. 6; ``phi_1`` scaled so its
  y_w11 entry is 1) gives the small cycle ``x_eq + A Re(phi_1 e^{i omega t})``, of
  period ``2 pi / omega``, which starts at the maximum of y_w11 (the rate entry of
  ``Re(phi_1)`` is ``Re(i omega) = 0``). It is corrected with the amplitude fixed,
  ``x0[y_w11] = A``, and (x0, T, V) free: this system stays regular where the branch
  in speed is vertical (the linear-creep model is linear inside the flange clearance,
  so its cycles form a vertical family at v_cr up to flange contact).
* :func:`simulate_cycle`: fixed-step RK4 at constant speed until the maxima of y_w11
  repeat to a relative tolerance; the state at the last maximum and the time between
  maxima are the guess for a shooting solve at fixed speed (:func:`shoot_at_speed`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import shooting as sh
from .branch import OrbitPoint, make_point
from .system import OrbitSystem


class NoCycle(RuntimeError):
    """The simulation settled to the equilibrium, or did not settle, or left the physical range."""


def hopf_start(system: OrbitSystem, V_cr: float, omega: float, phi1: np.ndarray, x_eq: np.ndarray,
               amplitude: float, tol: float = 1e-9, max_iter: int = 20) -> OrbitPoint:
    """The cycle of amplitude ``amplitude`` (of state ``amp_index``) on the branch from the Hopf point.

    ``V_cr`` is the Hopf value of the parameter (m/s for the vehicle), ``omega`` the
    frequency there, ``phi1`` the critical eigenvector scaled so that its ``amp_index``
    entry is 1. The returned point's tangent points to increasing amplitude.
    """
    x0 = x_eq + amplitude * np.real(phi1)
    u0 = system.pack(x0, 2 * np.pi / omega, V_cr)
    r = sh.unit_row(system, system.amp_index)
    sigma = (x_eq[system.amp_index] + amplitude) / system.x_scale[system.amp_index]
    cyc = sh.correct(system, u0, r, sigma, tol=tol, max_iter=max_iter)
    _check_cycle(system, cyc)
    return make_point(system, cyc, r, kind="start", start="hopf", amplitude_m=amplitude)


def shoot_at_speed(system: OrbitSystem, x0, T, V, tol: float = 1e-9, max_iter: int = 20, kind="start", **info):
    """Shooting at fixed speed V from the guess (x0, T); the tangent points to increasing V."""
    r = sh.unit_row(system, system.n + 1)
    cyc = sh.correct(system, system.pack(x0, T, V), r, V / system.V_scale, tol=tol, max_iter=max_iter)
    _check_cycle(system, cyc)
    return make_point(system, cyc, r, kind=kind, **info)


def _check_cycle(system: OrbitSystem, cyc: sh.Cycle) -> None:
    """Refuse the equilibrium (a trivial solution of the shooting equations) and a start at a minimum."""
    ref = system.reference(cyc.V)
    dev = float(np.max(np.abs((cyc.traj - ref) / system.x_scale)))
    if dev < 1e-6:
        raise sh.ShootingError(f"{system.label}: shooting at {cyc.V * 3.6:.3f} km/h converged to the equilibrium "
                               f"(largest scaled deviation {dev:.1e})")
    if cyc.x0[system.phase_sign_index] < ref[system.phase_sign_index]:
        raise sh.ShootingError(f"{system.label}: shooting at {cyc.V * 3.6:.3f} km/h converged to a minimum of the "
                               "phase variable, not a maximum")


def _hermite_max(y0, y1, d0, d1):
    """(fraction, value) of the largest value of the cubic Hermite interpolant on [0, 1]."""
    qa = 6 * y0 + 3 * d0 - 6 * y1 + 3 * d1
    qb = -6 * y0 - 4 * d0 + 6 * y1 - 2 * d1
    qc = d0
    cand = [0.0, 1.0]
    if abs(qa) > 1e-300:
        disc = qb * qb - 4 * qa * qc
        if disc >= 0:
            r = np.sqrt(disc)
            cand += [(-qb - r) / (2 * qa), (-qb + r) / (2 * qa)]
    elif qb != 0:
        cand.append(-qc / qb)

    def h(s):
        s2, s3 = s * s, s * s * s
        return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * d1

    best = max((c for c in cand if 0.0 <= c <= 1.0), key=h)
    return float(best), float(h(best))


@dataclass
class SimulatedCycle:
    """A cycle reached by direct simulation: guess for shooting and what the simulation measured."""

    x0: np.ndarray
    T: float
    V: float
    amplitude: float
    t_settle: float
    n_periods: int
    rel_change: float


def simulate_cycle(system: OrbitSystem, x_start: np.ndarray, V: float, *, t_max: float = 120.0, chunk: float = 5.0,
                   tol_rel: float = 1e-4, n_confirm: int = 5, amp_min: float = 1e-5, amp_limit: float = np.inf,
                   dt: float | None = None) -> SimulatedCycle:
    """Integrate at constant speed V from ``x_start`` until the y_w11 maxima repeat.

    Maxima are the + to - sign changes of the phase variable (the rate of y_w11) with
    y_w11 above its equilibrium, refined by a parabola. Convergence: ``n_confirm``
    successive maxima (and periods) agree to ``tol_rel``.

    Raises
    ------
    NoCycle
        The amplitude fell below ``amp_min`` (the equilibrium attracts), exceeded
        ``amp_limit``, the state became non-finite, or ``t_max`` passed unsettled.
    """
    dt = system.dt_max if dt is None else dt
    n = system.n
    ref = system.reference(V)
    k_amp, k_ph = system.amp_index, system.phase_index
    steps = int(round(chunk / dt))
    x = np.ascontiguousarray(x_start, dtype=float)
    t0 = 0.0
    peaks_t: list[float] = []
    peaks_a: list[float] = []
    last = None
    rel = np.inf
    while t0 < t_max:
        rec = np.empty((steps + 1, n))
        # the shooting's own discrete flow (split at the flange kinks), in physical time: T = chunk
        x, _ = system.kern.flow_period(x, steps * dt, V, system.c, steps, system.rowptr, system.col, rec, system.events,
                                    system.contact_substeps)
        if not np.all(np.isfinite(x)):
            raise NoCycle(f"{system.label}: simulation at {V * 3.6:.3f} km/h blew up before t = {t0 + chunk:.1f} s")
        excursion = np.max(np.abs(rec[:, system.contact_index] - ref[system.contact_index]))
        if np.isfinite(amp_limit) and excursion > amp_limit:
            raise NoCycle(f"{system.label}: simulation at {V * 3.6:.3f} km/h exceeded the amplitude limit "
                          f"{amp_limit:.4g} m before t = {t0 + chunk:.1f} s")
        y = rec[:, k_amp] - ref[k_amp]
        d = rec[:, k_ph]
        idx = np.nonzero((d[:-1] > 0) & (d[1:] <= 0) & (y[:-1] > 0))[0]
        f0, f1 = np.empty(n), np.empty(n)
        for i in idx:
            # the maximum of the cubic Hermite interpolant of y on [t_i, t_i+1] (slopes from F)
            system.rhs(np.ascontiguousarray(rec[i]), system.c, V, f0)
            system.rhs(np.ascontiguousarray(rec[i + 1]), system.c, V, f1)
            s_, val = _hermite_max(y[i], y[i + 1], dt * f0[k_amp], dt * f1[k_amp])
            peaks_t.append(t0 + (i + s_) * dt)
            peaks_a.append(val)
            last = (rec[i].copy() if s_ < 0.5 else rec[i + 1].copy(), t0 + i * dt)
        amax = np.max(np.abs(y[steps // 2:]))
        if amax < amp_min:
            raise NoCycle(f"{system.label}: simulation at {V * 3.6:.3f} km/h settled to the equilibrium "
                          f"(|y_w11| < {amp_min:.1e} m at t = {t0 + chunk:.1f} s)")
        t0 += chunk
        if len(peaks_a) > n_confirm + 1:
            A = np.array(peaks_a[-(n_confirm + 1):])
            P = np.diff(np.array(peaks_t[-(n_confirm + 2):]))
            rel = max(np.max(np.abs(np.diff(A))) / A[-1], np.max(np.abs(np.diff(P))) / P[-1])
            if rel < tol_rel:
                T = float(P[-1])
                return SimulatedCycle(x0=last[0], T=T, V=V, amplitude=float(A[-1]), t_settle=t0,
                                      n_periods=len(peaks_a), rel_change=float(rel))
    raise NoCycle(f"{system.label}: simulation at {V * 3.6:.3f} km/h did not settle in {t_max:.0f} s "
                  f"(last relative change of the maxima {rel:.2e}, tolerance {tol_rel:.1e})")
