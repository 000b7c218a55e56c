"""The `expansion` stage (tracked principal modes, numerical checks of the expansion) and the Fig. 3 series.

* :func:`modes_table` - the principal pairs on a speed grid (tracked from the Hopf
  modes of the linear stage, y_w11 = 1 normalisation), saved as ``modes.npz`` and
  read back by :func:`systems_from_table` (the branches stage).
* :func:`convergence_study` - the secular amplitudes D_k A at states in flange contact
  for several phase-grid sizes, flange smoothing widths and finite-difference steps,
  relative to the finest: the evidence that the numerical treatment is converged.
* :func:`growth_rate_check` - near the Hopf point the first-order growth rate of a
  small amplitude is Re(lambda_1).
* :func:`approximation_series` - y_w11(t) of the first, second and third approximations
  at the hunting speed (Fig. 3), from a given initial amplitude; :func:`fig3_series` is that
  stage (rule ``fig3_series``), from ``modes.npz``.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np

from .. import dofs
from . import integrate, symbolic
from .expansion import Expansion
from .system import ModalSystem
from .vehicle import ModeInterpolator, Modes, VehicleSystems, track_modes


def modes_table(model, p, v_hopf_kmh: float, phi_hopf: np.ndarray, grid_kmh, track_step_kmh: float, eq_kw=None) -> dict:
    """Tracked principal pairs on the grid as arrays for ``modes.npz``."""
    ml = track_modes(model, p, v_hopf_kmh, phi_hopf, np.asarray(grid_kmh, float), track_step_kmh, eq_kw)
    return dict(
        v_kmh=np.array([m.v_kmh for m in ml]), lam=np.array([m.lam for m in ml]), phi=np.array([m.phi for m in ml]),
        chi=np.array([m.chi for m in ml]), x_eq=np.array([m.x_eq for m in ml]), mac=np.array([m.mac for m in ml]),
        v_hopf_kmh=float(v_hopf_kmh),
    )


def modes_from_table(model, p, table, eq_kw=None) -> ModeInterpolator:
    """The fast mode provider (cubic interpolation of the tracked pairs) from a ``modes.npz`` table."""
    ml = [Modes(float(v), lam, phi, chi, x, None, float(mac))
          for v, lam, phi, chi, x, mac in zip(table["v_kmh"], table["lam"], table["phi"], table["chi"],
                                              table["x_eq"], table["mac"])]
    return ModeInterpolator(model, p, ml, eq_kw)


def systems_from_table(model, p, table, settings: dict, eq_kw=None) -> tuple[VehicleSystems, ModeInterpolator]:
    """VehicleSystems (and its mode provider) configured by the ``expansion`` config section."""
    mi = modes_from_table(model, p, table, eq_kw)
    vs = VehicleSystems(model, p, mi, fd_step=settings.get("fd_step", ModalSystem.fd_step),
                        jvp_step=settings.get("jvp_step", ModalSystem.jvp_step),
                        flange_width=settings.get("flange_width_m", 1e-4))
    return vs, mi


def contact_state(sysm, depth: float, a2_ratio: float = 0.3, theta_hat: float = 0.5) -> np.ndarray:
    """Amplitudes A (b = +1 modes) whose largest flange argument amplitude is ``depth`` x clearance."""
    A = np.array([0.5 * np.exp(1j * theta_hat), 0.5 * a2_ratio])
    Ymax = max(abs(Y) for _, Y in sysm.deadband_arguments(A))
    return A * depth * sysm.deadbands[0].delta / Ymax


def convergence_study(model, p, modes, v_kmh: float, cfg: dict, settings: dict) -> dict:
    """Relative change of D_k A (k = 1..3) with the phase grid, the flange width and the FD steps.

    Each entry is max_k |S_k - S_k,ref| / |S_k,ref| per order against the finest
    setting (reference: N = max, the listed smallest width and steps).
    """
    out = {"v_kmh": float(v_kmh), "states": []}
    Ns = sorted(cfg.get("n_phase", [32, 64, 128, 256]))
    widths = cfg.get("widths_m", [4e-4, 2e-4, 1e-4, 5e-5])
    jvps = cfg.get("jvp_steps", [1e-3, 1e-4, 1e-5])
    fds = cfg.get("fd_steps", [3e-2, 1e-2, 3e-3])
    w0 = settings.get("flange_width_m", 1e-4)
    base = dict(fd_step=settings.get("fd_step", ModalSystem.fd_step),
                jvp_step=settings.get("jvp_step", ModalSystem.jvp_step))

    def S(n, **kw):
        k = {**base, "flange_width": w0, **kw}
        sysm = VehicleSystems(model, p, modes, **k)(v_kmh)
        return Expansion(sysm, 3, n, settings.get("fine_grid", 4096)).terms(A).S

    def rel(a, b):
        return [float(np.abs(a[k] - b[k]).max() / max(np.abs(b[k]).max(), 1e-300)) for k in range(a.shape[0])]

    for depth in cfg.get("depths", [1.02, 1.2]):
        A = contact_state(VehicleSystems(model, p, modes)(v_kmh), depth)
        entry = {"depth_over_clearance": float(depth), "A": [A.real.tolist(), A.imag.tolist()]}
        ref = S(Ns[-1])
        entry["n_phase"] = {int(n): rel(S(n), ref) for n in Ns[:-1]}
        wref = S(Ns[-1], flange_width=min(widths))
        entry["flange_width_m"] = {float(w): rel(S(Ns[-1], flange_width=w), wref) for w in widths if w != min(widths)}
        entry["exact_vs_smallest_width"] = rel(S(Ns[-1], flange_width=0.0), wref)
        jref = S(Ns[-1], jvp_step=min(jvps))
        entry["jvp_step"] = {float(h): rel(S(Ns[-1], jvp_step=h), jref) for h in jvps if h != min(jvps)}
        fref = S(Ns[-1], fd_step=min(fds))
        entry["fd_step"] = {float(h): rel(S(Ns[-1], fd_step=h), fref) for h in fds if h != min(fds)}
        sizes = np.abs(ref).max(axis=1) / np.abs(A).max()
        entry["order_rates_per_s"] = sizes.tolist()
        out["states"].append(entry)
    return out


def growth_rate_check(systems, v_kmh: float, a: float = 1e-5, n_phase: int = 32) -> dict:
    """First-order growth rate of a small amplitude (a1 = a, a2 = 0) against Re(lambda_1(v))."""
    sysm = systems(v_kmh)
    ex = Expansion(sysm, 1, n_phase)
    da, _ = ex.rates([a, 0.0], [0.0, 0.0])
    return dict(v_kmh=float(v_kmh), rate=float(da[0] / a), re_lambda1=float(sysm.lam[0].real),
                difference=float(da[0] / a - sysm.lam[0].real))


def approximation_series(systems, v_kmh: float, a1: float, t_end: float, dt: float, n_phase: int,
                         orders=(1, 2, 3), dt_slow: float = 0.1) -> dict:
    """y_w11(t) of the k-th approximations at v from a1, a2 = 0 (modulation equations + Eq. 36a).

    The modulation equations are integrated by LSODA (stiff in flange contact), the harmonics
    of the reconstruction are sampled every ``dt_slow`` and interpolated to the output step ``dt``.

    The initial physical state of each approximation (``x0_order<k>``, the equilibrium plus the
    reconstruction at t = 0) is returned so that a direct integration can start from it;
    ``y_reduced`` is the reduced system (9) integrated by RK4 from the first approximation's start.
    """
    sysm = systems(v_kmh)
    out = {"v_kmh": float(v_kmh), "a1_m": float(a1), "omega_rad_s": float(sysm.omega), "dt_slow_s": float(dt_slow)}
    x_eq = sysm.info["x_eq"]
    t_out = np.arange(int(round(t_end / dt)) + 1) * dt
    for k in orders:
        ex = Expansion(sysm, k, n_phase)
        t, a, th = integrate.integrate_amplitudes(ex, [a1 / 2, 0.0], t_end, dt_slow, k, method="lsoda",
                                                  rtol=1e-6, atol=1e-10)
        xi = integrate.reconstruct_fine(ex, t, a, th, k, t_out)
        out[f"y_order{k}"] = 2 * np.real(xi @ sysm.phi[dofs.Y_W11, sysm.sel]) + x_eq[dofs.Y_W11]
        out[f"t_slow_order{k}"] = t
        out[f"a_order{k}"] = a
        out[f"theta_order{k}"] = th
        out[f"x0_order{k}"] = x_eq + sysm.physical(xi[0][:, None])[0]
    # the reduced 4-mode system (9) by RK4 from the first approximation's initial state (reference curve)
    dt_red = min(dt, 0.005)
    every = max(1, int(round(dt / dt_red)))
    _, xi = integrate.integrate_reduced(sysm, np.array([a1 / 2, 0.0], dtype=complex), t_end, dt / every, every)
    out["y_reduced"] = 2 * np.real(xi @ sysm.phi[dofs.Y_W11, sysm.sel])[: t_out.size] + x_eq[dofs.Y_W11]
    out["t"] = t_out
    return out


def symbolic_report(order: int = 3) -> str:
    """The derived equations as text (stage log and docs)."""
    return symbolic.report(order)


@dataclass
class ExpansionStage:
    """Result of :func:`run`: ``summary`` (expansion.json, :meth:`to_json`) and ``modes`` (the tracked principal
    pairs, modes.npz)."""

    summary: dict
    modes: dict

    def to_json(self) -> dict:
        return dict(self.summary)


def run(model, p, linear_modes: dict, v_cr_linear_kmh: float, settings: dict, v_range_kmh, diagnostics: bool,
        watch, log, clock=None) -> ExpansionStage:
    """The expansion stage for one case and creep law.

    Tracks the principal pairs from the linear stage's Hopf pair (``linear_modes``: ``v_cr_kmh``, ``phi``) over
    ``settings["modes_kmh"]`` (what the branches need; ``clock`` times it as phase ``"modes"``) and checks their
    interpolation. With ``diagnostics`` also the convergence study and the growth-rate check (skipped, and said
    so, once ``watch``'s budget is spent); without (an identified vehicle's run) only the tracking. The Fig. 3
    series are :func:`fig3_series`, a stage of their own, so that the branches do not wait for them.
    """
    from ..params import speed_grid

    grid = speed_grid(settings["modes_kmh"])  # covers branches.v_range_kmh (railhunt.config checks it)
    lo, hi = v_range_kmh
    v_cr = float(linear_modes["v_cr_kmh"])
    watch.note("deriving the equations of the expansion (sympy)")
    log.info("derived equations:\n%s", symbolic_report(3))
    watch.note(f"tracking the principal pairs from {v_cr:.2f} km/h over {grid.size} speeds "
               f"({grid[0]:g}-{grid[-1]:g} km/h)")
    with clock.phase("modes") if clock is not None else contextlib.nullcontext():  # the rest is diagnostics
        table = modes_table(model, p, v_cr, linear_modes["phi"], grid, settings["track_step_kmh"])
    log.info("tracked principal pairs on %d speeds, smallest MAC between steps %.4f", grid.size, table["mac"].min())
    systems, modes = systems_from_table(model, p, table, settings)
    mid = 0.5 * (grid[1:] + grid[:-1])
    interp = modes.check(mid[:: max(1, mid.size // 12)])
    log.info("mode interpolation check: %s", interp)
    common = {"v_cr_kmh": v_cr, "n_speeds": int(grid.size)}
    tail = {"v_range_kmh": [float(grid[0]), float(grid[-1])], "mac_min": float(table["mac"].min()),
            "interpolation_check": interp}
    if not diagnostics:
        # an identified vehicle's run needs only the tracked modes (its branches); the diagnostics belong to the
        # configured run
        summary = {**common, "status": "tracking_only",
                   "reason": "identified vehicle's run: the principal modes are tracked for its branches; the "
                             "convergence study and the growth-rate check are the configured run's only",
                   **tail, "linear_v_cr_kmh": v_cr_linear_kmh}
        return ExpansionStage(summary, table)
    over = watch.over()  # the checks are diagnostics: skipped (and said so) once the budget is spent
    conv = growth = None
    if not over:
        watch.note(f"convergence study of the expansion at {v_cr:.2f} km/h (phase grids, flange widths, steps)")
        conv = convergence_study(model, p, modes, v_cr, settings.get("convergence", {}), settings)
        log.info("convergence study done (%d states)", len(conv["states"]))
        growth = [growth_rate_check(systems, v) for v in (v_cr, min(v_cr + 20.0, hi), max(v_cr - 20.0, lo))]
    summary = {**common, "status": "budget_exhausted" if over else "complete",
               "reason": f"{watch.reason()}: skipped convergence, growth_rate_check" if over else "every check done",
               **tail, "growth_rate_check": growth, "convergence": conv, "linear_v_cr_kmh": v_cr_linear_kmh}
    return ExpansionStage(summary, table)


def fig3_series(model, p, table: dict, settings: dict, watch) -> dict:
    """The Fig. 3 series (approx_vcr.npz) at the hunting speed of the tracked modes ``table`` (modes.npz):
    :func:`approximation_series` from ``settings["fig3"]``, with ``max_abs_y_m_order<k>`` of each order."""
    systems, _ = systems_from_table(model, p, table, settings)
    v_cr = float(table["v_hopf_kmh"])
    f3 = settings["fig3"]
    watch.note(f"Fig. 3 series: modulation equations of orders 1-3 over {f3['t_end_s']:g} s at {v_cr:.2f} km/h")
    ser = approximation_series(systems, v_cr, f3["a1_m"], f3["t_end_s"], f3["dt_s"], f3["n_phase"],
                               dt_slow=f3["dt_slow_s"])
    ser.update({f"max_abs_y_m_order{k}": float(np.abs(ser[f"y_order{k}"]).max()) for k in (1, 2, 3)})
    return {k: np.asarray(v) for k, v in ser.items()}
