"""Compiled loops for the small products of the expansion, in the arithmetic of the numpy calls they replace.

The expansion is evaluated tens of thousands of times per branch job on arrays of a
few thousand entries, where numpy's per-call overhead and temporaries cost more than
the arithmetic. Each kernel performs the same floating-point operations in the same
order as the numpy expression named in its docstring (``np.einsum`` sums its complex
products sequentially, without fused multiply-adds), so the results are bit-identical;
``tests/test_multiscale_kernels.py`` checks that against numpy.
"""

from __future__ import annotations

import numpy as np
from numba import njit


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
def window_weights(st, en, n):
    """``fourier._window_weights`` without its complex temporaries: w(d) = (e^{-i d en} - e^{-i d st}) / (-i d 2 pi).

    numpy evaluates e^{z} of the purely imaginary z = -i d en as (cos, sin) of d en (glibc cexp at a zero real
    part), and the quotient by the purely imaginary -i 2 pi d as the product with 1 / (-2 pi d) (its complex
    division, |imag| > |real| branch); this is that arithmetic, term by term.
    """
    L = 2 * n - 1
    out = np.empty((st.size, L), dtype=np.complex128)
    two_pi = 2.0 * np.pi
    for i in range(st.size):
        for j in range(L):
            d = j - (n - 1)
            if d == 0:
                out[i, j] = (en[i] - st[i]) / two_pi
                continue
            md = -float(d)
            ye, ys = md * en[i], md * st[i]
            re = np.cos(ye) - np.cos(ys)
            im = np.sin(ye) - np.sin(ys)
            scl = 1.0 / (md * two_pi)
            out[i, j] = complex(im * scl, -re * scl)
    return out

