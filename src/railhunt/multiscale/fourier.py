"""Fourier coefficients on a uniform phase grid, and the exact ones of a dead-band spring.

Conventions: the fast phase is theta = omega T0 on the grid theta_j = 2 pi j / N; a
periodic g(theta) = sum_m c_m e^{i m theta} has c_m = (1/N) sum_j g(theta_j)
e^{-i m theta_j} (``np.fft.fft(g) / N``, Eqs. 23, 28, 32 by the trapezoid rule); the
harmonic m sits at index ``m mod N`` (FFT order); the Nyquist harmonic -N/2 is
dropped (set to zero) so that real signals stay real.

The flange force (Eq. A.15) is a dead-band spring g(s) = K (s - delta sign s) for
|s| > delta. Its argument at order 0, s(theta) = s0 + Re(Y e^{i theta}), is a pure
sinusoid (each physical state of xi^(0) is), so the contact intervals and the
crossings s = +/- delta are known exactly. Products of the contact window with a
band-limited signal are integrated exactly (:func:`windowed`), and the second
derivative of g, K [delta(s - delta) - delta(s + delta)], acts through exact
crossing sums (:func:`crossing_sum`). docs/multiscale.md justifies this
distributional treatment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernels
from .kernels import toeplitz_apply, window_transform

TWO_PI = 2.0 * np.pi


_HARMONICS: dict = {}
_TOEPLITZ_INDEX: dict = {}


def harmonics(n: int) -> np.ndarray:
    """Harmonic index of each FFT bin: 0, 1, ..., N/2 - 1, -N/2, ..., -1 (integers; cached, read-only)."""
    h = _HARMONICS.get(n)
    if h is None:
        if n < 8 or n % 2:
            raise ValueError(f"phase grid size must be even and >= 8, got {n}")
        h = np.fft.fftfreq(n, 1.0 / n).round().astype(int)
        h.flags.writeable = False
        _HARMONICS[n] = h
    return h


def toeplitz_index(n: int) -> np.ndarray:
    """Index (m - k) + N - 1 into a natural-order array over d = -(N-1)..N-1, for FFT-order m, k."""
    ix = _TOEPLITZ_INDEX.get(n)
    if ix is None:
        m = harmonics(n)
        ix = (m[:, None] - m[None, :]) + n - 1
        ix.flags.writeable = False
        _TOEPLITZ_INDEX[n] = ix
    return ix


def product_matrix(w_nat: np.ndarray, n: int) -> np.ndarray:
    """Matrix T with (T c)_m = sum_k w(m - k) c_k (FFT order): multiplication by a function with
    Fourier coefficients w(d), d = -(N-1)..N-1 (natural order); the Nyquist row is zeroed."""
    T = w_nat[toeplitz_index(n)]
    T[n // 2, :] = 0.0
    return T


def phase_grid(n: int) -> np.ndarray:
    """theta_j = 2 pi j / N, j = 0..N-1."""
    harmonics(n)
    return TWO_PI * np.arange(n) / n


def coefficients(g: np.ndarray) -> np.ndarray:
    """Complex Fourier coefficients along the last axis (FFT order), Nyquist bin zeroed."""
    c = np.fft.fft(g, axis=-1) / g.shape[-1]
    c[..., g.shape[-1] // 2] = 0.0
    return c


def synthesize(c: np.ndarray) -> np.ndarray:
    """g(theta_j) from coefficients in FFT order (inverse of :func:`coefficients`)."""
    return np.fft.ifft(c, axis=-1) * c.shape[-1]


def sinusoid_coefficients(s0: float, Y: complex, n: int) -> np.ndarray:
    """Coefficients of s0 + Re(Y e^{i theta}): c_0 = s0, c_1 = Y/2, c_-1 = conj(Y)/2."""
    c = np.zeros(n, dtype=complex)
    c[0], c[1], c[-1] = s0, Y / 2, np.conj(Y) / 2
    return c


# --------------------------------------------------------------------------- dead band
@dataclass(frozen=True)
class Contact:
    """Contact geometry of s(theta) = s0 + |Y| cos(theta + psi) against a dead band +/- delta.

    ``intervals``: list of (start, end, sign), sign +1 where s > delta, -1 where
    s < -delta (end > start, lengths < 2 pi). ``crossings``: (theta_c, |s'(theta_c)|,
    sign) of every transversal crossing of s = sign * delta.
    """

    intervals: tuple
    crossings: tuple


def _contact_from_rows(iv: np.ndarray, cr: np.ndarray) -> Contact:
    """A Contact from the rows of :func:`kernels.contact_rows` (start or theta, end or |s'|, sign)."""
    return Contact(tuple((float(a), float(b), int(c)) for a, b, c in iv),
                   tuple((float(a), float(b), int(c)) for a, b, c in cr))


def contact(s0: float, Y: complex, delta: float) -> Contact:
    """Exact contact intervals and crossings of the order-0 argument of a dead band (:func:`kernels.contact_rows`,
    which the batched :meth:`Window.batch` calls too)."""
    iv, cr = np.zeros((2, 3)), np.zeros((4, 3))
    k, j = kernels.contact_rows(float(s0), complex(Y), float(delta), iv, cr)
    return _contact_from_rows(iv[:k], cr[:j])


class Window:
    """The contact window 1_I(theta) of a dead band on an N-point harmonic set (transform cached)."""

    def __init__(self, geo: Contact, n: int):
        self._geo, self.n = geo, n
        self.empty = not geo.intervals
        self._T = None
        if not self.empty:
            # the sum of the per-interval transforms is the window; their signed sum (FFT order) serves the offsets
            ivs = geo.intervals
            self.w, self.signed = window_transform(np.array([float(iv[0]) for iv in ivs]),
                                                   np.array([float(iv[1]) for iv in ivs]),
                                                   np.array([iv[2] for iv in ivs], dtype=np.int64), n)

    @classmethod
    def batch(cls, s0: float, Ys: np.ndarray, delta: float, n: int) -> list:
        """``Window(contact(s0, Y, delta), n)`` for each Y of Ys, the geometry and transforms in one compiled call
        (:func:`kernels.contact_windows`; the same values); the Contact of each is built on first use."""
        n_iv, iv, n_cr, cr, W, S = kernels.contact_windows(float(s0), np.asarray(Ys, dtype=complex), float(delta), n)
        out = []
        for b in range(len(n_iv)):
            win = cls.__new__(cls)
            win.n, win._T, win._geo = n, None, None
            win._rows = (iv[b, :n_iv[b]], cr[b, :n_cr[b]])
            win.empty = not n_iv[b]
            if not win.empty:
                win.w, win.signed = W[b], S[b]
            out.append(win)
        return out

    @property
    def geo(self) -> Contact:
        """The contact geometry (:func:`contact`)."""
        if self._geo is None:
            self._geo = _contact_from_rows(*self._rows)
        return self._geo

    @property
    def T(self) -> np.ndarray:
        """Product matrix of the window on the N harmonics (built on first use)."""
        if self._T is None:
            self._T = product_matrix(self.w, self.n)
        return self._T

    def apply(self, c: np.ndarray) -> np.ndarray:
        """Fourier coefficients of 1_I(theta) g(theta) for g = sum_k c_k e^{ik theta} (FFT order, exact)."""
        if self.empty:
            return np.zeros(self.n, dtype=complex)
        if self._T is None and c.dtype == np.complex128:  # T c without building T
            return toeplitz_apply(self.w, toeplitz_index(self.n), c, self.n // 2)
        return np.einsum("mk,k->m", self.T, c)


def windowed(c: np.ndarray, intervals) -> np.ndarray:
    """Fourier coefficients of 1_I(theta) g(theta), g = sum_k c_k e^{ik theta} band-limited.

    Exact for the band-limited g: G_m = sum_k c_k w(m - k) with the closed-form window
    transform w. Input and output in FFT order, length N (Nyquist bin zeroed).
    """
    return Window(Contact(tuple(intervals), ()), c.shape[-1]).apply(c)


def crossing_sum(values: np.ndarray, crossings, n: int) -> np.ndarray:
    """(1/2 pi) sum_c values_c e^{-i m theta_c} / |s'(theta_c)|: Fourier coefficients of
    sum_c values(theta) delta(s(theta) - s_c), in FFT order."""
    m = harmonics(n)
    out = np.zeros(n, dtype=complex)
    for v, (th, slope, _) in zip(values, crossings):
        if slope <= 0:
            raise ValueError(f"grazing contact (|s'| = {slope:.3e} at theta = {th:.6f}): the crossing sum is singular")
        out += v * np.exp(-1j * m * th) / (TWO_PI * slope)
    out[n // 2] = 0.0
    return out


def dead_band_force(s0: float, Y: complex, K: float, delta: float, n: int, window: Window | None = None) -> np.ndarray:
    """Exact Fourier coefficients of K (s - delta sign s) 1{|s| > delta} for s = s0 + Re(Y e^{i theta}).

    On each contact interval the force is the trigonometric polynomial
    K (s0 -/+ delta + Re(Y e^{i theta})), integrated exactly (the describing function
    of the dead band and all its higher harmonics up to N/2).
    """
    window = Window(contact(s0, Y, delta), n) if window is None else window
    if window.empty:
        return np.zeros(n, dtype=complex)
    out = window.apply(sinusoid_coefficients(s0, Y, n)) - delta * window.signed
    out[n // 2] = 0.0
    return K * out


def dead_band_values(s: np.ndarray, K: float, delta: float) -> np.ndarray:
    """Pointwise dead-band force K (s - delta sign s) for |s| > delta, else 0 (Eq. A.15)."""
    return K * (s - np.clip(s, -delta, delta))


def smoothed_dead_band(s: np.ndarray, K: float, delta: float, width: float):
    """The dead band convolved with a Gaussian of standard deviation ``width``, and its two derivatives.

    g = K [R(s - delta) - R(-s - delta)] with the ramp R(x) = max(x, 0); the
    smoothed ramp is R_w(x) = x Phi(x/w) + w phi(x/w), R_w' = Phi(x/w),
    R_w'' = phi(x/w)/w. Returns (g_w, g_w', g_w'').
    """
    from scipy.special import ndtr

    xp, xm = (s - delta) / width, (-s - delta) / width
    g = np.zeros_like(s)
    g1 = np.zeros_like(s)
    g2 = np.zeros_like(s)
    for x, sgn in ((xp, 1.0), (xm, -1.0)):
        # R_w(x) = w (x Phi(x) + phi(x)); beyond 9 widths inside the clearance everything is < 1e-19
        near = x > -9.0
        xn = x[near]
        ph = np.exp(-0.5 * xn * xn) / np.sqrt(TWO_PI)
        P = ndtr(xn)
        g[near] += sgn * K * width * (xn * P + ph)
        g1[near] += K * P
        g2[near] += sgn * K * ph / width
    return g, g1, g2


def _near_flanks(s: np.ndarray, delta: float, width: float):
    """(x, sign, mask) of both flanks of the smoothed dead band: x = (+/-s - delta)/width, and the points
    within 9 widths of the flank (as in :func:`smoothed_dead_band`)."""
    for x, sgn in (((s - delta) / width, 1.0), ((-s - delta) / width, -1.0)):
        yield x, sgn, x > -9.0


def smoothed_slope(s: np.ndarray, K: float, delta: float, width: float) -> np.ndarray:
    """g_w' of :func:`smoothed_dead_band` alone (the same arithmetic, without g_w and g_w''; one compiled pass)."""
    s = np.asarray(s, dtype=float)
    return kernels.smoothed_slope(np.atleast_2d(s), float(K), float(delta), float(width)).reshape(s.shape)


def smoothed_curvature(s: np.ndarray, K: float, delta: float, width: float) -> np.ndarray:
    """g_w'' of :func:`smoothed_dead_band` alone (the same arithmetic, without g_w and g_w')."""
    g2 = np.zeros_like(s)
    for x, sgn, near in _near_flanks(s, delta, width):
        xn = x[near]
        ph = np.exp(-0.5 * xn * xn) / np.sqrt(TWO_PI)
        g2[near] += sgn * K * ph / width
    return g2
