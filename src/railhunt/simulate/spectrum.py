"""Amplitude spectrum of the lateral displacement in dB (the form of the paper's Fig. 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Spectrum:
    """Single-sided amplitude spectrum: ``f_hz``, ``amp_m`` (m), ``db`` (dB re 1 m), and the refined peak."""

    f_hz: np.ndarray
    amp_m: np.ndarray
    db: np.ndarray
    f_peak_hz: float
    amp_peak_m: float


def spectrum_db(t, y, window: str = "hann", pad: int = 4, floor_db: float = -300.0) -> Spectrum:
    """FFT amplitude spectrum of uniformly sampled ``y(t)``, in dB re 1 m.

    The mean is removed, a Hann window applied (``window="hann"``, or ``"rect"`` for
    a stretch of whole cycles) and the amplitudes corrected by the window's coherent
    gain, so a sinusoid of amplitude ``A`` shows ``20 log10(A)`` at its peak. The
    peak frequency is refined by a parabola through the log-magnitudes of the
    largest bin and its neighbours (zero padding by ``pad`` narrows the bins).

    Parameters
    ----------
    t, y : ndarray
        Sample times (uniform spacing) and signal (m).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size < 8:
        raise ValueError(f"spectrum_db: need at least 8 samples, got {t.size}")
    dt = np.diff(t)
    if np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise ValueError("spectrum_db: samples must be uniformly spaced")
    n = y.size
    w = np.hanning(n) if window == "hann" else np.ones(n)
    if window not in ("hann", "rect"):
        raise ValueError(f"spectrum_db: window {window!r}: expected 'hann' or 'rect'")
    nfft = int(2 ** np.ceil(np.log2(n * max(1, pad))))
    Y = np.fft.rfft((y - y.mean()) * w, nfft)
    amp = 2.0 * np.abs(Y) / w.sum()
    f = np.fft.rfftfreq(nfft, dt.mean())
    with np.errstate(divide="ignore"):
        db = np.maximum(20.0 * np.log10(amp), floor_db)
    k = int(np.argmax(amp[1:])) + 1
    f_pk, a_pk = f[k], amp[k]
    if 1 <= k < amp.size - 1 and amp[k - 1] > 0 and amp[k + 1] > 0:
        lm, l0, lp = np.log(amp[k - 1]), np.log(amp[k]), np.log(amp[k + 1])
        den = lm - 2 * l0 + lp
        if den < 0:
            d = 0.5 * (lm - lp) / den
            f_pk = f[k] + d * (f[1] - f[0])
            a_pk = float(np.exp(l0 - 0.25 * (lm - lp) * d))
    return Spectrum(f_hz=f, amp_m=amp, db=db, f_peak_hz=float(f_pk), amp_peak_m=float(a_pk))
