"""The generic multiple-scales machinery on problems with known answers."""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from railhunt.linear import eigen, fix_phase
from railhunt.multiscale import fourier, integrate, steady
from railhunt.multiscale.expansion import Expansion
from railhunt.multiscale.system import DeadBand, ModalSystem


def modal_system(A, f, deadbands=(), pairs=None):
    """Principal pairs of A (by increasing frequency), each normalised by its x_0 entry."""
    e = eigen(np.asarray(A, float))
    up = np.where(e.lam.imag > 0)[0]
    up = up[np.argsort(e.lam[up].imag)][: pairs]
    lam, phi, chi = [], [], []
    for j in up:
        ph, ch = fix_phase(e.phi[:, j], e.chi[:, j], 0)
        lam += [e.lam[j], np.conj(e.lam[j])]
        phi += [ph, ph.conj()]
        chi += [ch, ch.conj()]
    return ModalSystem(np.array(lam), np.array(phi).T, np.array(chi).T, omega=float(e.lam[up[0]].imag),
                       f_smooth=f, deadbands=tuple(deadbands))


def van_der_pol(mu):
    """x'' - mu (1 - x^2) x' + x = 0 as dx/dt = A x + f(x)."""
    return modal_system([[0, 1], [-1, mu]], lambda X: np.column_stack([0 * X[:, 0], -mu * X[:, 0] ** 2 * X[:, 1]]))


def limit_cycle(ex):
    """Steady amplitude and frequency of a one-pair expansion."""
    a = brentq(lambda a: ex.rates([a], [0.0])[0][0], 1.0, 3.0, xtol=1e-14)
    return a, ex.sys.omega + ex.rates([a], [0.0])[1][0]


# --------------------------------------------------------------------------- van der Pol
def test_van_der_pol_amplitude_and_frequency():
    err1, err2, amp = [], [], []
    for mu in (0.05, 0.1):
        s = van_der_pol(mu)
        a1, w1 = limit_cycle(Expansion(s, 1, 64))
        a2, w2 = limit_cycle(Expansion(s, 2, 64))
        assert abs(a1 - 2.0) < 1e-12  # first order: the classical amplitude 2
        amp.append(abs(a2 - 2.0))
        err1.append(w1 - (1 - mu**2 / 16))
        err2.append(w2 - (1 - mu**2 / 16))
    # amplitude 2 + O(mu^2) at second order
    assert amp[0] < 0.6 * 0.05**2 and amp[1] < 0.6 * 0.1**2
    # frequency: first order is off by O(mu^2), second order gives 1 - mu^2/16 up to O(mu^4)
    assert abs(err1[1]) > 0.5 * 0.1**2
    assert abs(err2[1]) < 2.0 * 0.1**4 and abs(err2[0]) < 2.0 * 0.05**4
    assert 12 < err2[1] / err2[0] < 20  # error ratio 16: the O(mu^4) scaling


@pytest.mark.slow
def test_van_der_pol_against_direct_integration():
    mu = 0.1
    sol = solve_ivp(lambda t, x: [x[1], mu * (1 - x[0] ** 2) * x[1] - x[0]], [0, 300], [2.0, 0.0],
                    rtol=1e-11, atol=1e-11, dense_output=True)
    t = np.linspace(250, 300, 50001)
    x = sol.sol(t)[0]
    up = t[1:][(x[:-1] < 0) & (x[1:] >= 0)]
    w_true = 2 * np.pi / np.diff(up).mean()
    _, w2 = limit_cycle(Expansion(van_der_pol(mu), 2, 64))
    assert abs(w2 - w_true) < 2e-4
    assert abs(w_true - (1 - mu**2 / 16)) < 1e-5


# --------------------------------------------------------------------------- Bautin normal form
def bautin(mu):
    """dr/dt = r (mu + r^2 - r^4), dtheta/dt = 1 in Cartesian form."""
    def f(X):
        r2 = X[:, 0] ** 2 + X[:, 1] ** 2
        return (r2 - r2**2)[:, None] * X

    return modal_system([[mu, -1.0], [1.0, mu]], f)


@pytest.mark.parametrize("order", [1, 2, 3])
def test_bautin_modulation_equation_is_exact(order):
    ex = Expansion(bautin(-0.1), order, 32)
    for a in (0.3, 0.7, 1.1):
        da, dth = ex.rates([a], [0.4])
        assert abs(da[0] - a * (-0.1 + a**2 - a**4)) < 1e-13
        assert abs(dth[0]) < 1e-13


# --------------------------------------------------------------------------- dead band
def dead_band_oscillator(K, s0=0.3, delta=1.0, width=0.0):
    """x'' + x + K g(x + s0) = 0, g the dead band of clearance delta (the flange of Eq. A.15)."""
    db = DeadBand(np.array([1.0, 0.0]), s0, np.array([0.0, -1.0]), K, delta, width=width)
    return modal_system([[0, 1], [-1, 0]], lambda X: np.zeros_like(X), deadbands=(db,))


def exact_frequency(K, X, s0=0.3, delta=1.0):
    """Frequency of the free piecewise-linear oscillator with maximum displacement X (quadrature-free, events)."""
    def rhs(t, y):
        return [y[1], -y[0] - fourier.dead_band_values(y[0] + s0, K, delta)]

    ev = lambda t, y: y[1]  # noqa: E731
    ev.direction = -1
    sol = solve_ivp(rhs, [0, 20], [X, 0.0], events=ev, rtol=1e-12, atol=1e-12)
    return 2 * np.pi / [t for t in sol.t_events[0] if t > 1.0][0]


def test_dead_band_coefficients_exact():
    s0, Y, K, d = 0.001, 0.012 * np.exp(0.7j), 2.0, 0.009
    n = 16
    ex = fourier.dead_band_force(s0, Y, K, d, n)
    g = lambda t: fourier.dead_band_values(s0 + np.real(Y * np.exp(1j * t)), K, d)  # noqa: E731
    geo = fourier.contact(s0, Y, d)
    pts = [iv[0] % (2 * np.pi) for iv in geo.intervals] + [iv[1] % (2 * np.pi) for iv in geo.intervals]
    for m in range(-7, 8):
        re = quad(lambda t, m=m: g(t) * np.cos(m * t), 0, 2 * np.pi, points=pts, limit=200)[0] / (2 * np.pi)
        im = -quad(lambda t, m=m: g(t) * np.sin(m * t), 0, 2 * np.pi, points=pts, limit=200)[0] / (2 * np.pi)
        assert abs(ex[m % n] - (re + 1j * im)) < 1e-9
    # the describing function of a symmetric dead band
    a = 0.02
    N = K * (1 - 2 / np.pi * (np.arcsin(d / a) + d / a * np.sqrt(1 - (d / a) ** 2)))
    assert abs(2 * fourier.dead_band_force(0.0, a, K, d, 64)[1] / a - N) < 1e-13


def test_windowed_product_and_crossing_sum_exact():
    n = 32
    rng = np.random.default_rng(1)
    c = np.zeros(n, complex)
    c[1:4] = rng.normal(size=3) + 1j * rng.normal(size=3)
    c[-3:] = np.conj(c[1:4][::-1])
    c[0] = 0.4
    y = lambda t: np.real(sum(c[k % n] * np.exp(1j * k * t) for k in range(-3, 4)))  # noqa: E731
    s0, Y, d = 0.2, 1.3 * np.exp(-0.4j), 1.0
    geo = fourier.contact(s0, Y, d)
    got = fourier.Window(geo, n).apply(c)
    for m in (0, 1, -2, 5):
        ref = sum(quad(lambda t, m=m: y(t) * np.cos(m * t), a, b)[0]
                  - 1j * quad(lambda t, m=m: y(t) * np.sin(m * t), a, b)[0]
                  for a, b, _ in geo.intervals) / (2 * np.pi)
        assert abs(got[m % n] - ref) < 1e-10
    # int delta(s(t) - d) h(t) dt over a period = sum_c h(t_c) / |s'(t_c)| at the +delta crossings
    plus = [x for x in geo.crossings if x[2] > 0]
    vals = np.array([1.0 for _ in plus])
    cs = fourier.crossing_sum(vals, plus, n)
    s = lambda t: s0 + np.real(Y * np.exp(1j * t))  # noqa: E731
    w = 1e-3  # a narrow Gaussian as the delta function (error O(w^2))
    tt = np.linspace(0, 2 * np.pi, 400001)
    ref = np.trapezoid(np.exp(-0.5 * ((s(tt) - d) / w) ** 2) / (np.sqrt(2 * np.pi) * w), tt) / (2 * np.pi)
    assert abs(cs[0] - ref) < 1e-5


@pytest.mark.slow
def test_dead_band_oscillator_orders_converge():
    """Frequency-amplitude law of the piecewise-linear oscillator: error O(K^2), O(K^3), O(K^4) by order."""
    errs = {}
    for K in (0.05, 0.1):
        s = dead_band_oscillator(K)
        for order in (1, 2, 3):
            ex = Expansion(s, order, 128)
            t = ex.terms(np.array([1.0]))
            w = 1 + ex.rates([2.0], [0.0], order)[1][0]
            X = ex.component(t, 0, order, refine=8).max()
            errs[K, order] = abs(w - exact_frequency(K, X))
    for order, p in ((1, 2), (2, 3), (3, 4)):
        ratio = errs[0.1, order] / errs[0.05, order]
        assert 0.6 * 2**p < ratio < 1.6 * 2**p, (order, ratio)
    assert errs[0.05, 3] < errs[0.05, 2] < errs[0.05, 1]


def test_smoothed_dead_band_converges_to_distributional():
    exact = Expansion(dead_band_oscillator(0.2), 3, 128).terms(np.array([1.0])).S
    diffs = []
    for w in (0.04, 0.02, 0.01):
        S = Expansion(dead_band_oscillator(0.2, width=w), 3, 128, fine=8192).terms(np.array([1.0])).S
        assert np.abs(S[0] - exact[0]).max() == 0.0  # first order is always exact
        diffs.append(np.abs(S[1:] - exact[1:]).max())
    assert diffs[0] / diffs[1] > 3.5 and diffs[1] / diffs[2] > 3.5  # O(width^2)


# --------------------------------------------------------------------------- two coupled oscillators (kappa)
def coupled(mu, detuning=0.02, k=0.03):
    """Two van der Pol oscillators, frequencies 1 and 1 + detuning, weakly coupled by a spring k."""
    W2 = (1 + detuning) ** 2
    A = [[0, 1, 0, 0], [-1 - k, mu, k, 0], [0, 0, 0, 1], [k, 0, -W2 - k, mu]]

    def f(X):
        z = 0 * X[:, 0]
        return np.column_stack([z, -mu * X[:, 0] ** 2 * X[:, 1], z, -mu * X[:, 2] ** 2 * X[:, 3]])

    return modal_system(A, f)


def test_kappa_scaling_of_close_pairs():
    s = coupled(0.0)
    lam1, lam3 = s.lam[0], s.lam[2]
    assert abs(lam1.real) < 1e-12  # mu = 0: both pairs on the imaginary axis
    assert abs(s.kappa[1] - (lam3 / lam1 - 1)) < 1e-15
    # lambda^kappa = (0, 0, i omega kappa, -i omega kappa*) (Eq. 14)
    ref = np.array([0, 0, 1j * s.omega * s.kappa[1], -1j * s.omega * np.conj(s.kappa[1])])
    np.testing.assert_allclose(s.lam_kappa, ref, atol=1e-14)
    # linear regime: the modulation equations carry the shadow pair's frequency through lambda^kappa
    ex = Expansion(coupled(0.0), 1, 32)
    _, dth = ex.rates([1e-6, 1e-6], [0.0, 0.3])
    assert abs(s.omega + dth[1] - lam3.imag) < 1e-12 and abs(dth[0]) < 1e-12


@pytest.mark.slow
def test_coupled_oscillators_modulation_against_direct_integration():
    """Order-k reconstruction vs RK4 of the (here exact) 4-mode system over t = 1/mu: errors fall by order."""
    mu = 0.05
    s = coupled(mu)
    a0, th0, T = np.array([0.6, 0.4]), np.array([0.3, 0.0]), 1.0 / mu
    errs = []
    for order in (1, 2, 3):
        ex = Expansion(s, order, 64)
        t, a, th = integrate.integrate_modulation(ex, a0, th0, T, 0.02, order, every=5)
        xi_app = integrate.reconstruct(ex, t, a, th, order)
        _, xi = integrate.integrate_reduced(s, xi_app[0], T, 0.01, every=10)
        x_ref = 2 * np.real(xi @ s.phi[0, s.sel])
        errs.append(np.abs(2 * np.real(xi_app @ s.phi[0, s.sel]) - x_ref[: len(t)]).max())
    assert errs[0] < 0.05
    assert errs[1] < 0.1 * errs[0] and errs[2] < 0.1 * errs[1]


def test_polar_and_chart_forms_agree():
    """Eqs. (39a)-(39c) in (a1, a2, theta-hat) and the regular chart: same zeros, same stability eigenvalues."""
    s = coupled(0.05, detuning=0.0, k=0.02)
    ex = Expansion(s, 2, 32)
    y = np.array([1.7, 0.4, 0.8])
    for pivot in (0, 1):
        u = steady.polar_to_chart(*y, pivot)
        np.testing.assert_allclose(steady.chart_to_polar(u, pivot), y, atol=1e-14)
        r = steady.chart_rates(ex, u, pivot)
        p = steady.polar_rates(ex, y)
        # da_pivot/dt is the same number; |dZ/dt| relation: dZ = (da_o - i a_o dthat) e^{-i that} (pivot 0)
        assert abs(r[0] - p[pivot]) < 1e-12
    # a phase-locked steady state (in-phase mode, a2 small): find it and compare eigenvalues
    from scipy.optimize import fsolve

    u0 = fsolve(lambda u: steady.chart_rates(ex, u, 0), [2.0, 0.01, 0.0], xtol=1e-13)
    assert np.abs(steady.chart_rates(ex, u0, 0)).max() < 1e-10
    yp = np.array(steady.chart_to_polar(u0, 0))
    if yp[1] > 1e-6:
        ev_c = np.sort_complex(steady.stability_eigenvalues(ex, u0, 0))
        J = steady.jacobian_fd(lambda y: steady.polar_rates(ex, y), yp)
        ev_p = np.sort_complex(np.linalg.eigvals(J))
        np.testing.assert_allclose(ev_c, ev_p, atol=1e-5)


def test_second_difference_is_exact_for_a_quintic_and_small_against_rounding():
    """D^2 f[y, y] of the Bautin forcing f = (r^2 - r^4) x, a quintic: the five-point stencil is exact to
    rounding at the shipped step, where the three-point difference is off by its O(h^2) truncation."""
    def f(X):
        r2 = X[:, 0] ** 2 + X[:, 1] ** 2
        return (r2 - r2**2)[:, None] * X

    rng = np.random.default_rng(3)
    X, Y = rng.uniform(-0.6, 0.6, (16, 2)), rng.uniform(-0.4, 0.4, (16, 2))
    # along x + t y: r^2 = a + 2 b t + c t^2 and s = r^2 - r^4, so f'' = s''(0) x + 2 s'(0) y
    a, b, c = (X * X).sum(1), (X * Y).sum(1), (Y * Y).sum(1)
    d1, d2 = 2 * b * (1 - 2 * a), 2 * c - 8 * b**2 - 4 * a * c
    exact = d2[:, None] * X + 2 * d1[:, None] * Y
    phi, chi = np.array([1.0, -1j]), np.array([0.5, 0.5j])
    sysm = ModalSystem(np.array([1j, -1j]), np.c_[phi, phi.conj()], np.c_[chi, chi.conj()], 1.0, f, fd_step=1e-2)
    want = exact @ chi  # chi_p^T D^2 f[y, y] for the b = +1 mode
    got = sysm.second_difference(X, Y)[:, 0]
    scale = np.abs(want).max()
    assert np.abs(got - want).max() < 1e-11 * scale
    h = 1e-2 * max(np.abs(X).max(), np.abs(Y).max()) / np.abs(Y).max()
    three = ((f(X + h * Y) - 2 * f(X) + f(X - h * Y)) / h**2) @ chi
    assert np.abs(three - want).max() > 1e-6 * scale  # the O(h^2) truncation the stencil removes


def test_a_modal_system_refuses_modes_that_are_not_conjugate_pairs():
    # two pairs; the second pair's partner (mode 3) is off by 1e-6 in one entry, then in its eigenvalue
    phi = np.array([[1.0, 0.0], [-1j, 0.0], [0.0, 1.0], [0.0, 2j]])
    P = np.c_[phi[:, 0], phi[:, 0].conj(), phi[:, 1], phi[:, 1].conj()]
    chi = np.linalg.inv(P).T
    lam = np.array([1j, -1j, -0.1 + 3j, -0.1 - 3j])
    ModalSystem(lam, P, chi, 1.0, lambda X: 0 * X)
    bad = P.copy()
    bad[3, 3] += 1e-6
    with pytest.raises(ValueError, match="mode 3 is not the conjugate of mode 2"):
        ModalSystem(lam, bad, chi, 1.0, lambda X: 0 * X)
    with pytest.raises(ValueError, match="mode 3 is not the conjugate of mode 2"):
        ModalSystem(lam + np.array([0, 0, 0, 1e-6]), P, chi, 1.0, lambda X: 0 * X)
