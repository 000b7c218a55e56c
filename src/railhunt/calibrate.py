"""The one calibrated parameter: the creep factor ``k_creep`` (docs/parameters.md).

``k_creep`` scales the four Kalker coefficients together. It is chosen so that
the linear critical speed of the calibration case (Case I, linear creep) equals
the paper's 377 km/h. Every other published number is a prediction.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import linear
from .params import P_INDEX, ConfigError, case_vector, speed_grid


@dataclass
class Calibration:
    k_creep: float
    v_cr_kmh: float
    f_hopf_hz: float
    target_kmh: float
    evaluations: int


def critical_speed(model, p, grid_kmh, tol_kmh=0.01, eq_kw=None) -> linear.HopfResult:
    """Hunting speed of one parameter vector (root locus on ``grid_kmh``, then root finding)."""
    rl = linear.root_locus(model, p, grid_kmh, eq_kw=eq_kw)
    return linear.hunting_speed(model, p, rl, tol_kmh=tol_kmh, eq_kw=eq_kw)


def calibrate(model, cfg: dict, grid_kmh=None) -> Calibration:
    """Find ``k_creep`` in ``calibration.k_bracket`` so that v_cr equals ``calibration.target_kmh``."""
    cal = cfg["calibration"]
    p0 = case_vector(cfg, cal["case"])
    target = float(cal["target_kmh"])
    lo, hi = map(float, cal["k_bracket"])
    if grid_kmh is None:
        grid_kmh = speed_grid(cfg["linear"]["rootlocus_kmh"])
    tol_v = cfg["linear"].get("tol_kmh", 0.01)
    count = [0]

    def miss(k):
        p = p0.copy()
        p[P_INDEX["k_creep"]] = k
        count[0] += 1
        rl = linear.root_locus(model, p, grid_kmh)
        try:
            return linear.hunting_speed(model, p, rl, tol_kmh=tol_v).v_cr_kmh - target
        except linear.ConvergenceError:
            # no crossing on the grid: the critical speed lies below it (unstable at the first speed) or above
            below = np.nanmax(rl.lam.real[0]) > 0
            return float(grid_kmh[0] if below else grid_kmh[-1]) - target

    f_lo, f_hi = miss(lo), miss(hi)
    if np.sign(f_lo) == np.sign(f_hi):
        raise ConfigError(
            f"calibration.k_bracket = {[lo, hi]}: v_cr - target is {f_lo:+.1f} and {f_hi:+.1f} km/h at the ends; "
            f"the target {target} km/h is not bracketed"
        )
    k = brentq(miss, lo, hi, xtol=cal.get("tol", 1e-6))
    p = p0.copy()
    p[P_INDEX["k_creep"]] = k
    h = critical_speed(model, p, grid_kmh, tol_v)
    return Calibration(k_creep=float(k), v_cr_kmh=h.v_cr_kmh, f_hopf_hz=h.f_hopf_hz, target_kmh=target,
                       evaluations=count[0])
