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
