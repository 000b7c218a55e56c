"""Compiled loops for the small products of the expansion, in the arithmetic of the numpy calls they replace.

The expansion is evaluated tens of thousands of times per branch job on arrays of a
few thousand entries, where numpy's per-call overhead and temporaries cost more than
the arithmetic. Each kernel performs the same floating-point operations in the same
order as the numpy expression named in its docstring (``np.einsum`` sums its complex
products sequentially, without fused multiply-adds), so the results are bit-identical;
``tests/test_multiscale_kernels.py`` checks that against numpy.
"""

from __future__ import annotations

import math

import llvmlite.binding as _llvm
import numpy as np
from numba import njit, types
from numba.extending import get_cython_function_address

# scipy's own ndtr (the function behind ``scipy.special.ndtr``), called by symbol name so that the kernels
# that use it stay cacheable on disk (a ctypes pointer would be a per-process constant)
_llvm.add_symbol("railhunt_scipy_ndtr", get_cython_function_address("scipy.special.cython_special",
                                                                    "__pyx_fuse_1ndtr"))
_ndtr = types.ExternalFunction("railhunt_scipy_ndtr", types.float64(types.float64))


@njit(cache=True)
def physical(phi_sel, xi):
    """``2 Re(einsum("kp,bpn->bnk", phi_sel, xi))`` reshaped to rows (B*N, n): phi_sel (n, P), xi (B, P, N)."""
    n, P = phi_sel.shape
    B, _, N = xi.shape
    out = np.empty((B * N, n))
    for b in range(B):
        for j in range(N):
            row = b * N + j
            for k in range(n):
                acc = 0.0
                for p in range(P):
                    f, x = phi_sel[k, p], xi[b, p, j]
                    acc += f.real * x.real - f.imag * x.imag
                out[row, k] = 2.0 * acc
    return out


@njit(cache=True)
def project(F, chiT):
    """``einsum("nk,pk->np", F, chiT)`` for real rows F (N, n) and complex chiT (P, n)."""
    N, n = F.shape
    P = chiT.shape[0]
    out = np.empty((N, P), dtype=np.complex128)
    for i in range(N):
        for p in range(P):
            re = 0.0
            im = 0.0
            for k in range(n):
                re += F[i, k] * chiT[p, k].real
                im += F[i, k] * chiT[p, k].imag
            out[i, p] = complex(re, im)
    return out


@njit(cache=True)
def toeplitz_apply(g, index, c, zero_row):
    """``einsum("mk,k->m", T, c)`` for the product matrix T = g[index] with row ``zero_row`` zeroed
    (``fourier.product_matrix``), without building T."""
    M, K = index.shape
    out = np.empty(M, dtype=np.complex128)
    for m in range(M):
        if m == zero_row:
            out[m] = 0.0
            continue
        re = 0.0
        im = 0.0
        for k in range(K):
            t = g[index[m, k]]
            x = c[k]
            re += t.real * x.real - t.imag * x.imag
            im += t.real * x.imag + t.imag * x.real
        out[m] = complex(re, im)
    return out


@njit(cache=True)
def _bin_harmonics(n):
    """The harmonic of each of N FFT bins: j for j < N/2, j - N otherwise."""
    h = np.empty(n, dtype=np.int64)
    for j in range(n):
        h[j] = j if j < n // 2 else j - n
    return h


@njit(cache=True)
def _signal_into(X, b, cphi, neg, s, y):
    """y = harmonics of c . x for batch member b: ``s = einsum("p,pn->n", cphi, X[b])``, y = s + conj(s[neg])
    (``Expansion._signal``); s is scratch."""
    P, n = X.shape[1], X.shape[2]
    for j in range(n):
        re = 0.0
        im = 0.0
        for p in range(P):
            a, x = cphi[p], X[b, p, j]
            re += a.real * x.real - a.imag * x.imag
            im += a.real * x.imag + a.imag * x.real
        s[j] = complex(re, im)
    for j in range(n):
        z = s[neg[j]]
        y[j] = s[j] + complex(z.real, -z.imag)


@njit(cache=True)
def signals(X, b_rows, cphi, neg):
    """``Expansion._signal(cphi, X[b])`` for each b of b_rows: (R, N)."""
    n = X.shape[2]
    out = np.empty((b_rows.size, n), dtype=np.complex128)
    s = np.empty(n, dtype=np.complex128)
    for r in range(b_rows.size):
        _signal_into(X, b_rows[r], cphi, neg, s, out[r])
    return out


@njit(cache=True)
def deadband_jvps(G1, g_rows, X, b_rows, cphi, neg):
    """g'(s) y for one smoothed dead band at several batch members: row r is
    ``toeplitz_apply(G1[g_rows[r]], (d % nf)[toeplitz_index(N)], y, N/2)`` with y the harmonics of c . x
    at X[b_rows[r]] (:func:`signals`), each in the arithmetic of the call it replaces. G1 (R', nf) coefficients
    of g_w' on the fine grid, X (B, P, N).

    The product's loops are interchanged (k outside, m inside, over the natural-order coefficients w(d),
    d = -(N-1)..N-1, split into real and imaginary parts) so that the inner loop vectorises; each entry still
    sums its products over k in order, so the result is toeplitz_apply's to the last bit."""
    R = g_rows.size
    n = X.shape[2]
    nf = G1.shape[1]
    h = _bin_harmonics(n)
    out = np.empty((R, n), dtype=np.complex128)
    s = np.empty(n, dtype=np.complex128)
    y = np.empty(n, dtype=np.complex128)
    wr = np.empty(2 * n - 1)
    wi = np.empty(2 * n - 1)
    are = np.empty(n)
    aim = np.empty(n)
    for r in range(R):
        gr = g_rows[r]
        _signal_into(X, b_rows[r], cphi, neg, s, y)
        for d in range(-(n - 1), n):
            t = G1[gr, d % nf]
            wr[d + n - 1] = t.real
            wi[d + n - 1] = t.imag
        are[:] = 0.0
        aim[:] = 0.0
        for k in range(n):
            xr, xi = y[k].real, y[k].imag
            base = n - 1 - h[k]  # w index of d = h[m] - h[k] is base + h[m]
            for m in range(n // 2):  # h[m] = m
                tr, ti = wr[base + m], wi[base + m]
                are[m] += tr * xr - ti * xi
                aim[m] += tr * xi + ti * xr
            for m in range(n // 2, n):  # h[m] = m - N
                tr, ti = wr[base + m - n], wi[base + m - n]
                are[m] += tr * xr - ti * xi
                aim[m] += tr * xi + ti * xr
        for m in range(n):
            out[r, m] = complex(are[m], aim[m])
        out[r, n // 2] = 0.0
    return out


@njit(cache=True)
def deadband_forces(W, signed, C, delta, K):
    """``fourier.dead_band_force`` for rows of windows: row r is K (T_r c_r - delta signed_r) with the Nyquist bin
    zeroed, T_r c_r = ``toeplitz_apply(W[r], toeplitz_index(N), c_r, N/2)`` for the sinusoid c_r whose harmonics
    0, 1 and -1 are C[r] (``fourier.sinusoid_coefficients``); the products with the real delta and K are numpy's
    complex products with (delta + 0j) and (K + 0j), signed zeros included.

    Only the three nonzero harmonics of c_r are summed, in the order of the full sum: every other product is an
    exact zero, and adding zeros to a sum that starts at +0 never changes it (in round-to-nearest x + (-x) is +0,
    so the sum is never -0)."""
    R = C.shape[0]
    n = signed.shape[1]
    h = _bin_harmonics(n)
    out = np.empty((R, n), dtype=np.complex128)
    for r in range(R):
        for m in range(n):
            if m == n // 2:
                o = 0.0 + 0.0j
            else:
                re = 0.0
                im = 0.0
                for q, hk in enumerate((0, 1, -1)):  # FFT bins 0, 1, N - 1
                    t = W[r, h[m] - hk + n - 1]
                    x = C[r, q]
                    re += t.real * x.real - t.imag * x.imag
                    im += t.real * x.imag + t.imag * x.real
                z = signed[r, m]
                o = complex(re - (delta * z.real - 0.0 * z.imag), im - (delta * z.imag + 0.0 * z.real))
            out[r, m] = complex(K * o.real - 0.0 * o.imag, K * o.imag + 0.0 * o.real)
    return out


@njit(cache=True)
def smoothed_slope(s, K, delta, width):
    """``fourier.smoothed_slope``'s numpy arithmetic in one pass: g_w'(s) = K [Phi(x+) + Phi(x-)],
    x+ = (s - delta)/width, x- = (-s - delta)/width, each flank only where x > -9 (else exactly 0), for s (M, L).

    Phi(x) is exactly 1.0 in double precision for x >= 8.3 (scipy's ndtr: 1 - erfc(x/sqrt 2)/2 rounds to 1), so
    beyond 9 widths in contact the product K Phi(x) is K itself and the call is skipped (about half the points
    of a cycle in flange contact); tests/test_multiscale_kernels.py checks Phi = 1 there.
    """
    M, L = s.shape
    out = np.empty((M, L))
    for i in range(M):
        for j in range(L):
            g = 0.0
            for x in ((s[i, j] - delta) / width, (-s[i, j] - delta) / width):
                if x >= 9.0:
                    g += K
                elif x > -9.0:
                    g += K * _ndtr(x)
            out[i, j] = g
    return out


@njit(cache=True)
def contact_rows(s0, Y, delta, iv, cr):
    """The contact geometry of ``fourier.contact`` for s(theta) = s0 + Re(Y e^{i theta}) against +/- delta, in
    rows: the intervals (start, end, sign) into ``iv`` (2, 3), the crossings (theta, |s'|, sign) into ``cr``
    (4, 3); returns their numbers. Scalar libm arithmetic (atan2, acos, sqrt; |Y| as a hypot, as Python's complex
    abs), not numpy's SIMD versions, whose last bit can differ on AVX-512 machines."""
    r = math.hypot(Y.real, Y.imag)
    if r == 0.0:
        return 0, 0
    psi = math.atan2(Y.imag, Y.real)
    k, j = 0, 0
    for sign in (1, -1):
        # s > delta  <=>  cos(theta + psi) > (delta - s0)/r;  s < -delta  <=>  cos(..) < (-delta - s0)/r
        c = (sign * delta - s0) / r
        if sign * c >= 1.0:  # never reaches the flange on this side
            continue
        if sign * c <= -1.0:  # in contact over the whole cycle
            iv[k, 0], iv[k, 1], iv[k, 2] = 0.0, 2.0 * np.pi, sign
            k += 1
            continue
        half = math.acos(c)  # in (0, pi)
        if sign > 0:
            start, end = -psi - half, -psi + half
        else:
            start, end = -psi + half, -psi + 2.0 * np.pi - half
        iv[k, 0], iv[k, 1], iv[k, 2] = start, end, sign
        k += 1
        slope = r * math.sqrt(max(1.0 - c * c, 0.0))
        cr[j, 0], cr[j, 1], cr[j, 2] = start, slope, sign
        cr[j + 1, 0], cr[j + 1, 1], cr[j + 1, 2] = end, slope, sign
        j += 2
    return k, j


@njit(cache=True)
def contact_windows(s0, Y, delta, n):
    """:func:`contact_rows` and the ``fourier.Window`` transforms for each Y_b of Y.

    Returns per b the number of contact intervals and their rows in ``iv`` (B, 2, 3), the number of crossings and
    their rows in ``cr`` (B, 4, 3), and the window's transform ``W`` (B, 2N-1) and signed part ``S`` (B, N)
    (:func:`window_transform`; zero rows without contact).
    """
    B = Y.size
    n_iv = np.zeros(B, dtype=np.int64)
    n_cr = np.zeros(B, dtype=np.int64)
    iv = np.zeros((B, 2, 3))
    cr = np.zeros((B, 4, 3))
    W = np.zeros((B, 2 * n - 1), dtype=np.complex128)
    S = np.zeros((B, n), dtype=np.complex128)
    for b in range(B):
        k, j = contact_rows(s0, Y[b], delta, iv[b], cr[b])
        n_iv[b], n_cr[b] = k, j
        if k > 0:
            sg = np.empty(k, dtype=np.int64)
            for i in range(k):
                sg[i] = int(iv[b, i, 2])
            w, signed = window_transform(iv[b, :k, 0].copy(), iv[b, :k, 1].copy(), sg, n)
            W[b] = w
            S[b] = signed
    return n_iv, iv, n_cr, cr, W, S


@njit(cache=True)
def window_transform(st, en, sign, n):
    """The contact window's transform w (natural order, d = -(N-1)..N-1) and its signed part in FFT order
    (``fourier.Window``): ``parts.sum(axis=0)`` and ``(sign[:, None] * parts).sum(axis=0)[N/2 - 1 + ifftshift]``
    of the per-interval ``window_weights``, summed interval by interval as numpy's reduction does; the product
    with the sign is numpy's complex product with (sign + 0j), signed zeros included."""
    parts = window_weights(st, en, n)
    K, L = parts.shape
    w = parts[0].copy()
    ws = np.empty(L, dtype=np.complex128)
    for k in range(K):
        sg = float(sign[k])
        for j in range(L):
            z = parts[k, j]
            t = complex(sg * z.real - 0.0 * z.imag, sg * z.imag + 0.0 * z.real)
            if k == 0:
                ws[j] = t
            else:
                w[j] += z
                ws[j] += t
    signed = np.empty(n, dtype=np.complex128)
    h = _bin_harmonics(n)  # ifftshift: FFT index j holds d = h[j]
    for j in range(n):
        signed[j] = ws[n - 1 + h[j]]
    return w, signed


@njit(cache=True)
def window_weights(st, en, n):
    """The contact window's transform per interval, without numpy's complex temporaries:
    w(d) = (e^{-i d en} - e^{-i d st}) / (-i d 2 pi).

    numpy evaluates e^{z} of the purely imaginary z = -i d en as (cos, sin) of d en (glibc cexp at a zero real
    part), and the quotient by the purely imaginary -i 2 pi d as the product with 1 / (-2 pi d) (its complex
    division, |imag| > |real| branch); this is that arithmetic, term by term. Each w(-d) is conj(w(d)) bit for
    bit (the arguments are negated exactly, glibc's sin is odd and cos even to the last bit, the quotient's sign
    flips exactly), so only d > 0 is evaluated: half the sines and cosines.
    """
    L = 2 * n - 1
    out = np.empty((st.size, L), dtype=np.complex128)
    two_pi = 2.0 * np.pi
    for i in range(st.size):
        out[i, n - 1] = (en[i] - st[i]) / two_pi
        for d in range(1, n):
            md = -float(d)
            ye, ys = md * en[i], md * st[i]
            re = np.cos(ye) - np.cos(ys)
            im = np.sin(ye) - np.sin(ys)
            scl = 1.0 / (md * two_pi)
            out[i, n - 1 + d] = complex(im * scl, -re * scl)
            out[i, n - 1 - d] = complex(im * scl, re * scl)
    return out
