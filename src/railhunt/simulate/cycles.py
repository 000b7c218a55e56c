"""Cycle detection on a recorded lateral displacement: crossings, periods, amplitudes, convergence.

A cycle of ``y_w11`` (the paper's "lateral displacement") runs from one upward
crossing of the equilibrium value ``y_ref`` to the next. Crossings are counted with
hysteresis (a Schmitt trigger): after one upward crossing the next counts only once
``y - y_ref`` has dropped below ``-h``, with ``h`` a fraction of the local amplitude,
so small wiggles near the crossing (flange impacts) never split a cycle. The
crossing time is refined on the cubic Hermite interpolant of (y, dy/dt) on the
sampling interval.

The amplitude of a cycle is ``max |y - y_ref|`` over it, refined by a parabola
through the largest sample and its neighbours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d


@dataclass
class Cycles:
    """Cycles found in a record: start time, period (s), amplitude (m) of each complete cycle."""

    t_start: np.ndarray
    period: np.ndarray
    amplitude: np.ndarray

    @property
    def n(self) -> int:
        return int(self.period.size)

    def rel_changes(self, k: int) -> tuple[float, float]:
        """Largest relative change of amplitude and of period between successive cycles among the last ``k + 1``.

        ``inf`` when there are fewer than ``k + 1`` cycles; ``nan`` for ``k = 0`` (one cycle has no change).
        """
        if self.n < k + 1:
            return np.inf, np.inf
        if k < 1:
            return np.nan, np.nan
        a, T = self.amplitude[-(k + 1):], self.period[-(k + 1):]
        da = np.max(np.abs(np.diff(a)) / a[1:])
        dT = np.max(np.abs(np.diff(T)) / T[1:])
        return float(da), float(dT)

    def growth_rate(self, k: int) -> float:
        """Mean exponential growth rate of the amplitude over the last ``k`` cycles (1/s)."""
        if self.n < k + 1:
            return np.nan
        a, t = self.amplitude[-(k + 1):], self.t_start[-(k + 1):] + 0.5 * self.period[-(k + 1):]
        return float(np.log(a[-1] / a[0]) / (t[-1] - t[0]))


def _hermite_root(t0, t1, y0, y1, d0, d1, iters: int = 6):
    """Root in [t0, t1] of the cubic Hermite interpolant of (y, dy/dt), from the secant guess (vectorised)."""
    h = t1 - t0
    m0, m1 = d0 * h, d1 * h
    s = np.clip(-y0 / (y1 - y0), 0.0, 1.0)
    for _ in range(iters):
        s2, s3 = s * s, s * s * s
        p = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * m1
        dp = (6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * y1 + (3 * s2 - 2 * s) * m1
        step = np.where(np.abs(dp) > 0, p / np.where(dp == 0, 1.0, dp), 0.0)
        s = np.clip(s - step, 0.0, 1.0)
    return t0 + s * h


def upward_crossings(t, y, dy, y_ref: float = 0.0, hyst_frac: float = 0.1, window: int = 1000) -> np.ndarray:
    """Times of upward crossings of ``y_ref`` by ``y``, with hysteresis.

    Parameters
    ----------
    t, y, dy : ndarray
        Uniformly or non-uniformly sampled time, signal and its time derivative.
    hyst_frac : float
        The trigger re-arms once ``y - y_ref < -h`` with ``h = hyst_frac`` times the
        local amplitude (the largest ``|y - y_ref|`` within ``window`` samples).
    """
    u = np.asarray(y, dtype=float) - y_ref
    if u.size < 2:
        return np.empty(0)
    h = hyst_frac * maximum_filter1d(np.abs(u), size=max(3, int(window)), mode="nearest")
    below = u < -h
    # candidate crossings: u[i] < 0 <= u[i+1]
    cand = np.nonzero((u[:-1] < 0) & (u[1:] >= 0))[0]
    if cand.size == 0:
        return np.empty(0)
    # armed at a candidate if a "below" sample occurred since the previous accepted crossing
    last_below = np.maximum.accumulate(np.where(below, np.arange(u.size), -1))
    keep = []
    prev = -1
    for i in cand:
        if last_below[i] > prev:
            keep.append(i)
            prev = i
    idx = np.asarray(keep, dtype=np.int64)
    return _hermite_root(t[idx], t[idx + 1], u[idx], u[idx + 1], dy[idx], dy[idx + 1])


def _peak(t, u, i0: int, i1: int) -> float:
    """Largest |u| on samples [i0, i1), refined by a parabola through the peak sample and its neighbours."""
    seg = np.abs(u[i0:i1])
    if seg.size == 0:
        return np.nan
    k = i0 + int(np.argmax(seg))
    a = abs(u[k])
    if 0 < k < u.size - 1:
        s = np.sign(u[k])
        ym, y0, yp = s * u[k - 1], s * u[k], s * u[k + 1]
        den = ym - 2 * y0 + yp
        if den < 0:
            a = y0 - 0.125 * (yp - ym) ** 2 / den
    return float(a)


def find_cycles(t, y, dy, y_ref: float = 0.0, hyst_frac: float = 0.1, window: int = 1000) -> Cycles:
    """Complete cycles of ``y`` between successive upward crossings of ``y_ref``."""
    t = np.asarray(t, dtype=float)
    tc = upward_crossings(t, y, dy, y_ref, hyst_frac, window)
    if tc.size < 2:
        return Cycles(np.empty(0), np.empty(0), np.empty(0))
    u = np.asarray(y, dtype=float) - y_ref
    idx = np.searchsorted(t, tc)
    amp = np.array([_peak(t, u, idx[k], idx[k + 1]) for k in range(tc.size - 1)])
    return Cycles(t_start=tc[:-1], period=np.diff(tc), amplitude=amp)
