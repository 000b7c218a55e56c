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


def _window_weights_numpy(intervals, n):
    """The transform of the contact window in numpy complex arithmetic (the reference of the kernel)."""
    d = np.arange(-(n - 1), n)
    st = np.array([iv[0] for iv in intervals])[:, None]
    en = np.array([iv[1] for iv in intervals])[:, None]
    dd = np.where(d == 0, 1, d)[None, :]
    w = (np.exp(-1j * dd * en) - np.exp(-1j * dd * st)) / (-1j * dd * 2 * np.pi)
    w[:, n - 1] = ((en - st) / (2 * np.pi))[:, 0]
    return w


def test_window_weights_are_the_complex_arithmetic(rng):
    for _ in range(300):
        k = int(rng.integers(1, 3))
        st = rng.uniform(-4.0, 4.0, size=k)
        en = st + rng.uniform(0.0, 2 * np.pi, size=k)
        ivs = [(a, b, 1) for a, b in zip(st, en)]
        assert np.array_equal(kernels.window_weights(st, en, 64), _window_weights_numpy(ivs, 64))
    ivs = [(0.0, 2 * np.pi, 1)]
    assert np.array_equal(kernels.window_weights(np.array([0.0]), np.array([2 * np.pi]), 64),
                          _window_weights_numpy(ivs, 64))


def _contact_numpy(s0, Y, delta):
    """fourier.contact with numpy scalar functions (the reference of its math-module version)."""
    r = abs(Y)
    psi = float(np.angle(Y)) if r > 0 else 0.0
    out = []
    for sign in (1, -1):
        c = (sign * delta - s0) / r
        if -1.0 < sign * c < 1.0:
            half = np.arccos(c)
            se = (-psi - half, -psi + half) if sign > 0 else (-psi + half, -psi + 2 * np.pi - half)
            out.append((*se, r * np.sqrt(max(1.0 - c * c, 0.0))))
    return out


def test_contact_geometry_is_numpys(rng):
    for _ in range(2000):
        Y = complex(*rng.normal(size=2) * 0.01)
        s0 = float(rng.normal() * 1e-3)
        geo = fourier.contact(s0, Y, 0.0091)
        partial = [iv for iv in geo.intervals if iv[:2] != (0.0, 2 * np.pi)]  # full contact has no crossings
        got = [(iv[0], iv[1], cr[1]) for iv, cr in zip(partial, geo.crossings[::2])]
        assert got == _contact_numpy(s0, Y, 0.0091)
