"""Cycle detection and spectra on synthetic signals with known answers (no model needed)."""

import numpy as np
import pytest

from railhunt.simulate.cycles import find_cycles, upward_crossings
from railhunt.simulate.spectrum import spectrum_db


def _sine(T=0.7, A=0.009, n_cycles=20, dt=2e-3, phase=0.3):
    t = np.arange(0, n_cycles * T, dt)
    w = 2 * np.pi / T
    return t, A * np.sin(w * t + phase), A * w * np.cos(w * t + phase)


def test_crossings_of_a_sine_are_exact():
    T, phase = 0.7, 0.3
    t, y, dy = _sine(T=T, phase=phase)
    tc = upward_crossings(t, y, dy)
    # upward zero crossings of sin(w t + phase): w t + phase = 2 pi k
    k = np.arange(1, tc.size + 1)
    expected = (2 * np.pi * k - phase) / (2 * np.pi / T)
    assert tc.size == 20
    assert np.max(np.abs(tc - expected)) < 1e-9


def test_cycle_periods_and_amplitudes():
    t, y, dy = _sine(T=0.65, A=0.0093)
    cyc = find_cycles(t, y, dy)
    assert cyc.n == 19
    assert np.allclose(cyc.period, 0.65, rtol=1e-8)
    # the parabola through the largest sample recovers the peak to O(h^4)
    assert np.allclose(cyc.amplitude, 0.0093, rtol=1e-5)
    da, dT = cyc.rel_changes(3)
    assert da < 1e-5 and dT < 1e-8


def test_one_cycle_has_no_relative_change():
    """A tail with one complete cycle (a hold that ends on its first cycle) has no change to report, and too few
    cycles for the window give inf: neither raises."""
    t, y, dy = _sine(T=0.7, n_cycles=2)
    cyc = find_cycles(t, y, dy)
    assert cyc.n == 1
    assert all(np.isnan(cyc.rel_changes(0)))
    assert cyc.rel_changes(1) == (np.inf, np.inf)


def test_hysteresis_ignores_ripple_at_the_crossing():
    """A fast ripple near the crossing would give spurious crossings without the trigger's hysteresis."""
    t, y, dy = _sine(T=0.7, A=0.01, dt=1e-4)
    ripple = 4e-4 * np.sin(2 * np.pi * 60 * t)
    yr, dyr = y + ripple, dy + 4e-4 * 2 * np.pi * 60 * np.cos(2 * np.pi * 60 * t)
    naive = np.count_nonzero((yr[:-1] < 0) & (yr[1:] >= 0))
    assert naive > 19  # the ripple does create extra sign changes
    cyc = find_cycles(t, yr, dyr, hyst_frac=0.1, window=20000)
    assert cyc.n == 19
    assert np.allclose(cyc.period, 0.7, rtol=2e-3)


def test_growth_rate_of_an_exponential_envelope():
    sigma, T = -0.05, 0.7
    t = np.arange(0, 40, 2e-3)
    w = 2 * np.pi / T
    y = 1e-3 * np.exp(sigma * t) * np.sin(w * t)
    dy = 1e-3 * np.exp(sigma * t) * (sigma * np.sin(w * t) + w * np.cos(w * t))
    cyc = find_cycles(t, y, dy)
    assert cyc.growth_rate(20) == pytest.approx(sigma, rel=1e-3)


@pytest.mark.parametrize("window", ["hann", "rect"])
def test_spectrum_peak_and_level(window):
    f0, A = 1.5, 0.009
    t = np.arange(0, 16 / f0, 2e-3)
    y = A * np.sin(2 * np.pi * f0 * t) + 0.01 * A * np.sin(2 * np.pi * 3 * f0 * t)
    s = spectrum_db(t, y, window=window)
    assert s.f_peak_hz == pytest.approx(f0, rel=2e-3)
    assert 20 * np.log10(s.amp_peak_m) == pytest.approx(20 * np.log10(A), abs=0.3)
    if window == "rect":
        return  # leakage of the rectangular window hides the harmonic level unless the stretch is whole cycles
    # the third harmonic sits 40 dB below the fundamental
    k3 = np.argmin(np.abs(s.f_hz - 3 * f0))
    level3 = s.db[max(0, k3 - 3): k3 + 4].max()
    assert level3 - 20 * np.log10(A) == pytest.approx(-40.0, abs=1.0)


def test_spectrum_rejects_nonuniform_samples():
    t = np.sort(np.random.default_rng(1).uniform(0, 10, 200))
    with pytest.raises(ValueError, match="uniformly"):
        spectrum_db(t, np.sin(t))
