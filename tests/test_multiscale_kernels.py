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
    """fourier.contact's formulas with numpy's scalar functions: an independent evaluation of the same geometry."""
    r = abs(Y)
    psi = float(np.angle(Y)) if r > 0 else 0.0
    out = []
    for sign in (1, -1):
        c = (sign * delta - s0) / r
        if -1.0 < sign * c < 1.0:
            half = np.arccos(c)
            se = (-psi - half, -psi + half) if sign > 0 else (-psi + half, -psi + 2 * np.pi - half)
            out.append((*se, r * np.sqrt(max(1.0 - c * c, 0.0)), sign))
    return out


def test_contact_geometry_is_where_the_argument_meets_the_flanges(rng):
    delta = 0.0091
    n_partial = 0
    for _ in range(2000):
        Y = complex(*rng.normal(size=2) * 0.01)
        s0 = float(rng.normal() * 1e-3)
        geo = fourier.contact(s0, Y, delta)
        partial = [iv for iv in geo.intervals if iv[:2] != (0.0, 2 * np.pi)]  # full contact has no crossings
        got = [(iv[0], iv[1], cr[1], iv[2]) for iv, cr in zip(partial, geo.crossings[::2])]
        ref = _contact_numpy(s0, Y, delta)
        # numpy's arccos and angle may take SIMD code (AVX-512) an ulp away from libm's, hence a few ulp of 2 pi
        assert [g[3] for g in got] == [f[3] for f in ref]
        if got:
            np.testing.assert_allclose(np.array(got)[:, :3], np.array(ref)[:, :3], rtol=0,
                                       atol=8 * np.spacing(2 * np.pi))
        for start, end, slope, sign in got:
            n_partial += 1
            th = np.array([start, end, 0.5 * (start + end)])
            s = s0 + (Y * np.exp(1j * th)).real
            np.testing.assert_allclose(s[:2], sign * delta, rtol=0, atol=1e-16)  # crossings of the flange
            np.testing.assert_allclose(np.abs((1j * Y * np.exp(1j * th[:2])).real), slope, rtol=0,
                                       atol=1e-16)  # |s'(theta)| there
            assert sign * (s[2] - sign * delta) > 0  # the interval is the contact side
            assert 0.0 < end - start < 2 * np.pi
    assert n_partial > 500  # the draws reach partial contact on both flanks often enough to test


def _bits_equal(a, b):
    """Equal values and equal signs of zero."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a, b) and np.array_equal(np.signbit(a.view(float)),
                                                                         np.signbit(b.view(float)))


def _smoothed_slope_numpy(s, K, delta, width):
    """g_w' of the smoothed dead band in numpy arithmetic (the reference of the kernel)."""
    from scipy.special import ndtr

    g1 = np.zeros_like(s)
    for x in ((s - delta) / width, (-s - delta) / width):
        near = x > -9.0
        g1[near] += K * ndtr(x[near])
    return g1


def test_smoothed_slope_is_the_numpy_arithmetic(rng):
    delta, width, K = 0.0091, 1.0e-4, 1.2e7
    # both flanks, the clearance, deep contact and the 9-width cut-offs
    s = np.concatenate([rng.uniform(-0.02, 0.02, 4000), delta + width * rng.uniform(-12, 12, 4000),
                        -delta + width * np.array([-9.0, 9.0, -8.999999, 8.999999])]).reshape(4, -1)
    assert _bits_equal(fourier.smoothed_slope(s, K, delta, width), _smoothed_slope_numpy(s, K, delta, width))
    assert _bits_equal(fourier.smoothed_slope(s[0], K, delta, width), _smoothed_slope_numpy(s[0], K, delta, width))


def test_the_normal_cdf_is_one_beyond_nine_standard_deviations():
    # the slope kernel takes K Phi(x) = K there without calling ndtr
    from scipy.special import ndtr

    x = np.concatenate([np.linspace(9.0, 40.0, 2_000_001), np.geomspace(40.0, 1e308, 10_000), [np.inf]])
    assert np.all(ndtr(x) == 1.0)


def _window_transform_numpy(intervals, n):
    parts = _window_weights_numpy(intervals, n)
    ws = (np.array([iv[2] for iv in intervals])[:, None] * parts).sum(axis=0)
    return parts.sum(axis=0), ws[n // 2 - 1 + np.fft.ifftshift(np.arange(n))]


def test_window_transform_is_the_numpy_sum(rng):
    for _ in range(500):
        Y = complex(*rng.normal(size=2) * 0.01)
        geo = fourier.contact(float(rng.normal() * 1e-3), Y, 0.0091)
        if not geo.intervals:
            continue
        win = fourier.Window(geo, 64)
        w, signed = _window_transform_numpy(geo.intervals, 64)
        assert _bits_equal(win.w, w) and _bits_equal(win.signed, signed)


@pytest.mark.parametrize("nf", [128, 1024])
def test_deadband_jvps_are_the_signal_times_the_product_matrix(rng, nf):
    n, B, P = 64, 6, 2
    X, cphi, G1 = _complex(rng, B, P, n), _complex(rng, P), _complex(rng, 4, nf)
    neg = (-np.arange(n)) % n
    b_rows, g_rows = np.array([0, 2, 3, 5]), np.array([1, 0, 3, 2])
    index = (np.arange(-(n - 1), n) % nf)[fourier.toeplitz_index(n)]
    got = kernels.deadband_jvps(G1, g_rows, X, b_rows, cphi, neg)
    for r, (b, g) in enumerate(zip(b_rows, g_rows)):
        s = np.einsum("p,pn->n", cphi, X[b])
        T = G1[g][index]
        T[n // 2, :] = 0.0
        assert _bits_equal(got[r], np.einsum("mk,k->m", T, s + np.conj(s[neg])))


def test_the_broadcast_product_is_numpys_outer_row_by_row(rng):
    # Expansion._jac_product forms np.outer(proj, v_b) for a batch of rows in one broadcast product
    for R in (1, 3, 6, 24):
        proj, V = _complex(rng, 2), _complex(rng, R, 64)
        batch = proj[None, :, None] * V[:, None, :]
        assert all(_bits_equal(batch[r], np.outer(proj, V[r])) for r in range(R))


def test_deadband_forces_are_the_exact_force_row_by_row(rng):
    n, delta, K = 64, 0.0091, 1.2e7
    rows = []
    while len(rows) < 200:
        s0, Y = float(rng.normal() * 1e-3) if len(rows) % 4 else 0.0, complex(*rng.normal(size=2) * 0.01)
        win = fourier.Window(fourier.contact(s0, Y, delta), n)
        if not win.empty:
            rows.append((s0, Y, win))
    C = np.array([fourier.sinusoid_coefficients(s0, Y, n)[[0, 1, -1]] for s0, Y, _ in rows])
    got = kernels.deadband_forces(np.array([w.w for *_, w in rows]), np.array([w.signed for *_, w in rows]), C,
                                  delta, K)
    for g, (s0, Y, win) in zip(got, rows):
        assert _bits_equal(g, fourier.dead_band_force(s0, Y, K, delta, n, win))


def test_signals_are_the_expansions_signal(rng):
    from railhunt.multiscale.expansion import Expansion

    n, B, P = 64, 6, 2
    X, cphi = _complex(rng, B, P, n), _complex(rng, P)
    ex = Expansion.__new__(Expansion)  # _signal needs only the index of -k
    ex._neg = (-np.arange(n)) % n
    rows = np.array([5, 0, 3])
    got = kernels.signals(X, rows, cphi, ex._neg)
    assert all(_bits_equal(got[r], ex._signal(cphi, X[b])) for r, b in enumerate(rows))


def test_batched_windows_are_the_windows_one_by_one(rng):
    delta, n = 0.0091, 64
    for s0 in (0.0, 1.3e-3, -2.0e-3, 0.0095):  # 0.0095: past the flange at rest, in contact over whole cycles
        Ys = (rng.normal(size=400) + 1j * rng.normal(size=400)) * 10.0 ** rng.uniform(-4.0, -1.5, size=400)
        Ys[:2] = 0.0, 1e-3j
        for Y, win in zip(Ys, fourier.Window.batch(s0, Ys, delta, n)):
            ref = fourier.Window(fourier.contact(s0, complex(Y), delta), n)
            assert win.geo == ref.geo and win.empty == ref.empty
            if not ref.empty:
                assert _bits_equal(win.w, ref.w) and _bits_equal(win.signed, ref.signed)
