"""The compiled kernels of the expansion give the numpy expressions they replace bit for bit."""

import numpy as np
import pytest

from railhunt.multiscale import fourier, kernels


@pytest.fixture
def rng():
    return np.random.default_rng(7)


def _complex(rng, *shape):
    # magnitudes over many decades, so that a different summation order would show
    return (rng.normal(size=shape) + 1j * rng.normal(size=shape)) * 10.0 ** rng.integers(-6, 6, size=shape)


def test_physical_is_the_einsum(rng):
    for P in (1, 2):
        phi, xi = _complex(rng, 62, P), _complex(rng, 6, P, 64)
        ref = 2.0 * np.real(np.einsum("kp,bpn->bnk", phi, xi)).reshape(-1, 62)
        assert np.array_equal(kernels.physical(phi, xi), ref)


def test_project_is_the_einsum(rng):
    F = rng.normal(size=(384, 62)) * 10.0 ** rng.integers(-6, 6, size=(384, 62))
    chiT = _complex(rng, 2, 62)
    assert np.array_equal(kernels.project(F, chiT), np.einsum("nk,pk->np", F, chiT))


@pytest.mark.parametrize("nf", [64, 256, 1024])
def test_toeplitz_apply_is_the_product_matrix(rng, nf):
    n = 64
    g, c = _complex(rng, nf), _complex(rng, n)
    index = (np.arange(-(n - 1), n) % nf)[fourier.toeplitz_index(n)]
    T = g[index]
    T[n // 2, :] = 0.0
    assert np.array_equal(kernels.toeplitz_apply(g, index, c, n // 2), np.einsum("mk,k->m", T, c))


def test_window_apply_without_the_matrix(rng):
    n = 64
    win = fourier.Window(fourier.contact(0.001, 0.012 * np.exp(0.4j), 0.0091), n)
    c = _complex(rng, n)
    fast = win.apply(c)
    assert np.array_equal(fast, np.einsum("mk,k->m", win.T, c))
