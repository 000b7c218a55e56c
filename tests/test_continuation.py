"""railhunt.continuation on problems with analytic answers (no vehicle model, no stored numbers)."""

from __future__ import annotations

import numpy as np
import pytest

from railhunt.continuation import (
    Branch,
    ContinuationError,
    Problem,
    SpecialPoint,
    branches_table,
    coexisting_counts,
    distance_to_branch,
    find_branches,
    follow,
    hopf_criticality,
    max_coexisting,
    newton,
    on_branch,
    seed_grid,
    special_points_table,
)


# --------------------------------------------------------------------------- problems
def bautin(c: float = 1.0, analytic: bool = True, a_min: float = 0.0) -> Problem:
    """Amplitude equation of the Bautin normal form, da/dt = a (mu + c a^2 - a^4), lam = mu.

    Non-trivial steady states: mu = -c a^2 + a^4, fold at a^2 = c/2, mu = -c^2/4;
    stability eigenvalue 2 a^2 (c - 2 a^2) (unstable below the fold's amplitude).
    """
    G = lambda u, mu: np.array([u[0] * (mu + c * u[0] ** 2 - u[0] ** 4)])  # noqa: E731
    J = lambda u, mu: np.array([[mu + 3 * c * u[0] ** 2 - 5 * u[0] ** 4]])  # noqa: E731
    dl = lambda u, mu: np.array([u[0]])  # noqa: E731
    return Problem(G, J if analytic else None, dl if analytic else None, names=("a",),
                   valid=lambda u, mu: u[0] > a_min)


def small_seed(a: float, c: float = 1.0):
    return np.array([a]), -c * a**2 + a**4


SIGMA, BETA = 10.0, 8.0 / 3.0
RHO_HOPF = SIGMA * (SIGMA + BETA + 3) / (SIGMA - BETA - 1)  # 470/19
OMEGA_HOPF = np.sqrt(BETA * (RHO_HOPF + SIGMA))


def lorenz(analytic: bool = True) -> Problem:
    """Lorenz equations, lam = rho: equilibria C+- (Hopf at rho = 470/19), origin (pitchfork at rho = 1)."""

    def G(u, rho):
        x, y, z = u
        return np.array([SIGMA * (y - x), x * (rho - z) - y, x * y - BETA * z])

    def J(u, rho):
        x, y, z = u
        return np.array([[-SIGMA, SIGMA, 0.0], [rho - z, -1.0, -x], [y, x, -BETA]])

    return Problem(G, J if analytic else None, (lambda u, rho: np.array([0.0, u[0], 0.0])) if analytic else None,
                   names=("x", "y", "z"))


def c_plus(rho):
    r = np.sqrt(BETA * (rho - 1))
    return np.array([r, r, rho - 1])


# --------------------------------------------------------------------------- (1) Bautin
@pytest.mark.parametrize("c", [0.5, 1.0, 2.0])
def test_bautin_fold_stability_and_criticality(c):
    P = bautin(c)
    u0, mu0 = small_seed(0.05 * np.sqrt(c), c)
    br = follow(P, u0, mu0, (-c**2, 0.5), direction=-1, ds=0.01, ds_max=0.05)
    folds = br.specials("fold")
    assert len(folds) == 1
    f = folds[0]
    assert f.lam == pytest.approx(-c**2 / 4, rel=1e-8, abs=0)
    assert f.u[0] ** 2 == pytest.approx(c / 2, rel=1e-8, abs=0)
    assert br.point_type[f.index] == "fold" and f.info["turn"] == "min"
    # small-amplitude side unstable, large-amplitude side stable: the stability changes at the fold
    assert f.info["stable_before"] is False and f.info["stable_after"] is True
    a = br.u[:, 0]
    away = np.abs(a**2 - c / 2) > 1e-6
    np.testing.assert_array_equal(br.stable[away], a[away] ** 2 > c / 2)
    np.testing.assert_allclose(br.eigenvalues[:, 0].real, 2 * a**2 * (c - 2 * a**2), atol=1e-9)
    # every row is a solution of the analytic branch
    np.testing.assert_allclose(br.lam, -c * a**2 + a**4, atol=1e-10)
    assert br.info["stop"] == "lam_range" and br.lam[-1] == 0.5 and br.point_type[-1] == "end"
    assert hopf_criticality(br, 0.0) == "subcritical"


def test_bautin_oscillator_hopf_then_amplitude_branch():
    """The oscillator dz/dt = (mu + i w) z + |z|^2 z - |z|^4 z: Hopf of its equilibrium at mu = 0 (omega = w),
    then the amplitude equation's branch from that Hopf point: subcritical, with its fold at mu = -1/4."""
    w = 2.0

    def osc(u, mu):
        x, y = u
        g = mu + (x * x + y * y) - (x * x + y * y) ** 2
        return np.array([g * x - w * y, w * x + g * y])

    eq = follow(Problem(osc), [0.0, 0.0], -0.5, (-0.5, 0.5), ds=0.05, ds_max=0.2)
    (h,) = eq.specials("hopf")
    assert h.lam == pytest.approx(0.0, abs=1e-9) and h.info["omega"] == pytest.approx(w, rel=1e-9)
    assert h.info["to_unstable"] is True
    assert np.all(eq.stable[eq.lam < -1e-6]) and not np.any(eq.stable[eq.lam > 1e-6])
    (amp,) = find_branches(bautin(), [small_seed(0.1)], (-0.5, 0.5), ds=0.02)
    assert amp.info["stop"] == dict(backward="lam_range", forward="valid")
    assert hopf_criticality(amp, h.lam) == "subcritical"
    (f,) = amp.specials("fold")
    assert f.lam == pytest.approx(-0.25, rel=1e-8) and f.u[0] ** 2 == pytest.approx(0.5, rel=1e-8)
    # the small-amplitude end of the branch is the Hopf point
    i0 = int(np.argmin(amp.monitor))
    assert amp.monitor[i0] < 1e-3 and amp.lam[i0] == pytest.approx(h.lam, abs=1e-6)


def fold_and_pair(x0: float, w: float = 2.0, damping=None) -> Problem:
    """dx/dt = mu - x^2 beside a linear oscillator dy/dt = (alpha(x) + i w) y, alpha = x0 - x unless ``damping``
    gives it: the branch y = 0, mu = x^2 has a fold at mu = 0 (eigenvalue -2x) and a Hopf of the pair where alpha
    = 0 (x = x0, mu = x0^2). For x0 > 0 the pair is unstable at the fold, so neither side of the fold is stable;
    for x0 < 0 the side x > 0 is."""
    alpha = damping or (lambda x: (x0 - x, -1.0))  # (alpha, dalpha/dx)

    def G(u, mu):
        x, y1, y2 = u
        a = alpha(x)[0]
        return np.array([mu - x * x, a * y1 - w * y2, w * y1 + a * y2])

    def J(u, mu):
        x, y1, y2 = u
        a, da = alpha(x)
        return np.array([[-2 * x, 0.0, 0.0], [da * y1, a, -w], [da * y2, w, a]])

    return Problem(G, J, lambda u, mu: np.array([1.0, 0.0, 0.0]), names=("x", "y1", "y2"))


@pytest.mark.parametrize("x0, side", [(0.01, False), (-0.01, True), (0.3, False)])
def test_a_fold_has_a_stable_side_only_where_its_other_eigenvalues_are_stable(x0, side):
    # x0 = +-0.01: one step spans the fold and the Hopf, so its end point past both is stable whether or not the
    # fold's own other eigenvalues are; the fold's stable side must come from those, not from that end point
    br = follow(fold_and_pair(x0), [-0.6, 0.0, 0.0], 0.36, (-0.1, 0.5), direction=-1, ds=0.1, ds_max=0.3)
    (f,) = br.specials("fold")
    (h,) = br.specials("hopf")
    assert f.lam == pytest.approx(0.0, abs=1e-9) and h.lam == pytest.approx(x0**2, rel=1e-6)
    if abs(x0) < 0.1:
        assert abs(h.index - f.index) == 1  # no row between them: one step
    assert f.info["stable_before"] is False and f.info["stable_after"] is side
    assert br.stable[-1] and not br.stable[0]
    assert br.info["unexplained_stability_changes"] == []


def test_a_stable_end_point_beside_a_fold_with_no_stable_side_is_logged():
    # alpha = 1e-4 - x^2: the pair is unstable only between its two Hopf points x = -+0.01, around the fold, and
    # one step spans all three: psi has the same sign at both ends, so neither Hopf is seen
    br = follow(fold_and_pair(0.0, damping=lambda x: (1e-4 - x * x, -2 * x)), [-0.6, 0.0, 0.0], 0.36, (-0.1, 0.5),
                direction=-1, ds=0.1, ds_max=0.3)
    (f,) = br.specials("fold")
    assert br.specials("hopf") == []
    assert f.info["stable_before"] is False and f.info["stable_after"] is False
    (u,) = br.info["unexplained_stability_changes"]
    assert u["lam"][0] > 1e-4 and u["lam"][1] > 1e-4 and u["n_unstable"] == (1, 0)
    assert u["note"] == "a stable end point beside a fold with no stable side"


def test_bautin_finite_difference_derivatives():
    """Without analytic derivatives (central differences) the fold is still found to 1e-8."""
    P = bautin(1.0, analytic=False)
    br = follow(P, *small_seed(0.05), (-1, 0.5), direction=-1, ds=0.01, ds_max=0.05)
    (f,) = br.specials("fold")
    assert f.lam == pytest.approx(-0.25, rel=1e-8, abs=0)
    assert f.u[0] ** 2 == pytest.approx(0.5, rel=1e-8, abs=0)


def test_seam_steps_cut_only_the_steps_that_reach_a_seam():
    from railhunt.continuation.problem import SEAM_STEP_FRACTION, seam_steps

    h, h_min = np.array([1e-5, 1e-5, 1e-5]), np.array([1e-9, 1e-9, 1e-9])
    # one seam m = x0 - 1e-6 + 0 x1 + 1e-3 x2 at the origin: 1e-6 away along x0, 1e-3 along x2, never along x1
    m0 = np.array([-1e-6])
    grad = np.array([1.0, 0.0, 1e-3])
    mp, mm = m0 + (grad * h)[:, None], m0 - (grad * h)[:, None]
    got = seam_steps(h, m0, mp, mm, h_min)
    np.testing.assert_allclose(got, [SEAM_STEP_FRACTION * 1e-6, 1e-5, 1e-5], rtol=1e-9)
    # on the seam itself: the smallest step; no seams: the steps unchanged
    assert seam_steps(h, np.zeros(1), mp + 1e-6, mm + 1e-6, h_min)[0] == 1e-9
    np.testing.assert_array_equal(seam_steps(h, np.zeros(0), np.zeros((3, 0)), np.zeros((3, 0)), h_min), h)


def test_central_differences_keep_clear_of_a_seam():
    """G once differentiable at u0 = lam (a contact force growing as the depth to the power 3/2): 1e-7 before the
    seam the default stencil (step 6e-6) spans it and errs by 0.1; with ``seams`` the derivatives are exact."""
    def G(u, lam):
        return np.array([lam * u[0] + 1e3 * max(u[0] - lam, 0.0) ** 1.5, u[1]])

    def exact(u, lam):  # no contact at the point
        return np.array([[lam, 0.0], [0.0, 1.0]]), np.array([u[0], 0.0])

    u, lam = np.array([1.0 - 1e-7, 0.3]), 1.0
    J, dlam = exact(u, lam)
    plain = Problem(residual=G)
    seamed = Problem(residual=G, seams=lambda u, lam: np.array([u[0] - lam]))
    assert abs(plain.G_u(u, lam)[0, 0] - J[0, 0]) > 0.05
    assert abs(plain.G_lam(u, lam)[0] - dlam[0]) > 0.05
    np.testing.assert_allclose(seamed.G_u(u, lam), J, atol=1e-7)
    np.testing.assert_allclose(seamed.G_lam(u, lam), dlam, atol=1e-7)
    # away from the seam the steps, and so the differences, are the default ones
    far = np.array([0.5, 0.3])
    np.testing.assert_array_equal(seamed.G_u(far, lam), plain.G_u(far, lam))
    np.testing.assert_array_equal(seamed.G_lam(far, lam), plain.G_lam(far, lam))


def test_a_branch_that_turns_within_ds_min_after_a_seam_is_followed_through_it():
    """eps (u - lam) = c (u - 1)_+^{3/2}: the line lam = u meets the seam at u = 1 and turns back at a fold
    (u - 1) = (2 eps / 3 c)^2 = 4.4e-7 past it, lam = 1 + (u - 1) / 3, within ds_min = 1e-5. Without seams the
    default stencil spans the seam and the corrector fails there; with them the step is halved below ds_min near
    the seam, and the branch passes the fold to the end of the range."""
    eps, c = 0.01, 10.0

    def G(u, lam):
        return np.array([eps * (u[0] - lam) - c * max(u[0] - 1.0, 0.0) ** 1.5])

    kw = dict(ds=0.05, ds_min=1e-5, ds_max=0.2, tol=1e-9, xtol=1e-9, max_steps=300)
    plain = follow(Problem(residual=G), [0.5], 0.5, (0.0, 3.0), **kw)
    assert plain.info["stop"] == "newton_failed" and abs(plain.failed[0]["lam"] - 1.0) < 1e-4
    seamed = Problem(residual=G, seams=lambda u, lam: np.array([u[0] - 1.0]))
    br = follow(seamed, [0.5], 0.5, (0.0, 3.0), **kw)
    assert br.info["stop"] == "lam_range" and not br.failed
    (f,) = br.specials("fold")
    d = (2 * eps / (3 * c)) ** 2
    assert f.u[0] - 1.0 == pytest.approx(d, rel=1e-3)
    assert f.lam - 1.0 == pytest.approx(d / 3, rel=1e-3)
    assert br.lam[-1] == pytest.approx(0.0, abs=1e-12)
    assert max(abs(G(u, lam)[0]) for u, lam in zip(br.u, br.lam)) <= 1e-9


def test_a_step_does_not_detour_onto_a_parallel_curve():
    """(u - A tanh(lam / l))^2 = h^2: two curves 2h apart, parallel at both ends of their bend. From the upper one
    at lam = -3 l a step of 1.2 across the bend has the tangent's direction at its end (no turn), and the corrector
    lands on the lower curve, 2 (h - A) = 0.4 from the predictor (less than ds, so the 45-degree test passes it).
    The chord's angle to the tangent, 0.32 rad, exceeds the turn by more than max_detour: the step is halved, and
    the branch stays on its own curve."""
    h, A, ell = 1.0, 0.8, 0.2

    def G(u, lam):
        return np.array([(u[0] - A * np.tanh(lam / ell)) ** 2 - h**2])

    kw = dict(ds=1.2, ds_max=1.2, ds_min=1e-6)
    u0 = [h - A * np.tanh(3.0)]
    for max_detour, side in ((np.inf, -h), (0.05, h)):  # inf: the 45-degree test alone
        br = follow(Problem(residual=G), u0, -3 * ell, (-1.0, 1.0), max_detour=max_detour, **kw)
        assert br.info["stop"] == "lam_range" and br.lam[-1] == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(br.u[-1, 0] - A * np.tanh(1.0 / ell), side, atol=1e-9)
    np.testing.assert_allclose(br.u[:, 0] - A * np.tanh(br.lam / ell), h, atol=1e-9)


def _line_with_a_gap(offset: float) -> Problem:
    """u = lam, undefined (NaN) for 0.5 < lam < 0.51 and shifted by ``offset`` after it; exact derivatives."""
    def G(u, lam):
        return np.array([np.nan if 0.5 < lam < 0.51 else u[0] - lam - (offset if lam >= 0.51 else 0.0)])

    return Problem(G, lambda u, lam: np.array([[1.0]]), lambda u, lam: np.array([-1.0]))


@pytest.mark.parametrize("lam0", [0.5 - 1e-7, 0.45])
def test_a_step_refused_for_its_detour_is_taken_where_shorter_steps_fail(lam0):
    """Past the gap the line is shifted by 0.01: every step across it detours (its chord leaves the tangent at an
    angle, the tangent does not turn), and the shorter steps that replace it creep up to the gap and fail there.
    The branch then goes back to the first refused step's base, drops the points since and takes that step, as
    the 45-degree test alone would have: it goes on along the shifted line, with nothing inside the gap."""
    br = follow(_line_with_a_gap(0.01), [lam0], lam0, (0.0, 1.0), ds=0.1, ds_min=1e-6, ds_max=0.1)
    assert br.info["stop"] == "lam_range" and not br.failed
    (kink,) = br.info["kinks"]
    assert kink["detour"] and kink["lam"] == pytest.approx(br.lam[1], abs=1e-12)
    assert br.lam[0] == lam0 and br.lam[1] > 0.51
    assert (kink["rows_dropped"] > 0) == (lam0 < 0.5 - 1e-6)
    assert not np.any((br.lam > 0.5) & (br.lam < 0.51))
    np.testing.assert_allclose(br.u[1:, 0], br.lam[1:] + 0.01, atol=1e-12)
    # without the offset no step detours, and the branch ends where its steps fail, before the gap
    plain = follow(_line_with_a_gap(0.0), [0.5 - 1e-7], 0.5 - 1e-7, (0.0, 1.0), ds=1e-6, ds_min=1e-6, ds_max=0.1)
    assert plain.info["stop"] == "newton_failed" and plain.failed[0]["lam"] == pytest.approx(0.5, abs=1e-5)


def test_bautin_ends_at_zero_amplitude_and_supercritical_counterpart():
    """Towards a -> 0 the branch ends on the domain boundary near the Hopf point (0, 0)."""
    br = follow(bautin(), *small_seed(0.05), (-1, 0.5), direction=+1, ds=0.01)
    assert br.info["stop"] == "valid" and br.point_type[-1] == "end"
    assert 0 < br.u[-1, 0] < 1e-3 and abs(br.lam[-1]) < 1e-6
    assert hopf_criticality(br, 0.0) == "subcritical"
    assert hopf_criticality(br, 0.0, equilibrium_stable="above") == "supercritical"
    # da/dt = a (mu - a^2): the cycles exist above mu = 0 -> supercritical
    sup = Problem(lambda u, mu: np.array([u[0] * (mu - u[0] ** 2)]), valid=lambda u, mu: u[0] > 0)
    bs = follow(sup, [0.1], 0.01, (-0.5, 0.5), direction=-1, ds=0.01)
    assert np.all(bs.lam[bs.ok] > -1e-10)  # (the end at a ~ 0 is only determined to rounding)
    assert hopf_criticality(bs, 0.0) == "supercritical"
    assert not bs.specials("fold")
    assert np.all(bs.stable[bs.point_type == "regular"])  # supercritical cycles are stable


def test_a_limit_ends_the_branch_on_it_with_its_own_reason():
    """Bautin branch a^2 = (c + sqrt(c^2 + 4 mu))/2 above its fold, followed up in a with the limit a < 1.1:
    it ends there (reason "limit", not the domain's "valid"), on the bound to the location's precision, with
    every point inside; a seed beyond the limit is refused, and says why."""
    c, a_lim = 1.0, 1.1
    P = bautin(c, a_min=1e-3)
    P.limit = lambda u, mu: u[0] < a_lim
    u0, mu0 = np.array([0.9]), -c * 0.9**2 + 0.9**4
    br = follow(P, u0, mu0, (-1, 1), direction=+1, ds=0.02)
    assert br.info["stop"] == "limit" and br.point_type[-1] == "end"
    assert [sp.info["reason"] for sp in br.specials("end")][-1] == "limit"
    assert abs(br.u[-1, 0] - a_lim) < 1e-5 and abs(br.lam[-1] - (-c * a_lim**2 + a_lim**4)) < 1e-4
    assert np.all(br.u[:, 0] < a_lim)
    # the other way it passes the fold and ends at the domain's boundary a = a_min as before
    back = follow(P, u0, mu0, (-1, 1), direction=-1, ds=0.02)
    assert back.info["stop"] == "valid" and back.specials("fold")
    bs = find_branches(P, [([1.2], -c * 1.2**2 + 1.2**4)], (-1, 1))
    assert len(bs) == 0 and bs.seed_log[0]["status"] == "outside_domain"
    assert "beyond the problem's limit" in bs.seed_log[0]["message"]


# --------------------------------------------------------------------------- (2) reversal
def test_fold_passed_and_reversed_returns_to_same_points():
    P = bautin()
    a = follow(P, *small_seed(0.05), (-1, 0.3), direction=-1, ds=0.02, ds_max=0.05)
    assert a.lam[-1] == 0.3 and a.u[-1, 0] ** 2 > 0.5  # through the fold onto the large branch
    b = follow(P, a.u[-1], a.lam[-1], (-1, 0.3), tangent0=-a.tangent[-1], ds=0.013, ds_max=0.04)
    (fa,), (fb,) = a.specials("fold"), b.specials("fold")
    assert fb.lam == pytest.approx(fa.lam, abs=1e-12)
    assert fb.u[0] == pytest.approx(fa.u[0], abs=1e-9)
    assert fb.info["stable_before"] is True and fb.info["stable_after"] is False
    # b runs back over a's points (different steps, same curve) to the small-amplitude end
    assert b.info["stop"] == "valid" and b.u[-1, 0] < 1e-3
    for u, lam in zip(b.u, b.lam):
        if lam > a.lam.min() - 1e-9 and u[0] >= a.u[:, 0].min():
            d, _ = distance_to_branch(P, a, u, lam)
            assert d < 2e-3
    # the same solution at the same lam on the same side of the fold
    for lam, side in [(-0.2, -1), (-0.1, -1), (-0.2, +1), (-0.1, +1), (0.1, +1)]:
        exact = np.sqrt((1 + side * np.sqrt(1 + 4 * lam)) / 2)
        ia, ib = np.interp(lam, *_side(a, side)), np.interp(lam, *_side(b, side))
        assert ia == pytest.approx(exact, abs=2e-3) and ib == pytest.approx(exact, abs=2e-3)


def _side(br: Branch, side: int):
    """(lam, a) of the large (side=+1) or small (side=-1) amplitude part, sorted by lam."""
    m = (br.u[:, 0] ** 2 > 0.5) if side > 0 else (br.u[:, 0] ** 2 < 0.5)
    m &= br.ok
    o = np.argsort(br.lam[m])
    return br.lam[m][o], br.u[m, 0][o]


# --------------------------------------------------------------------------- (3) Hopf of the steady states
@pytest.mark.parametrize("analytic", [True, False])
def test_lorenz_hopf_located(analytic):
    P = lorenz(analytic)
    br = follow(P, c_plus(5.0) * 1.01, 5.0, (2.0, 30.0), ds=0.05, ds_max=0.5)
    np.testing.assert_allclose(br.u, np.array([c_plus(r) for r in br.lam]), atol=1e-8)
    hopf = br.specials("hopf")
    assert len(hopf) == 1 and not br.specials("fold") and not br.specials("branch_point")
    h = hopf[0]
    assert h.lam == pytest.approx(RHO_HOPF, abs=1e-6)
    assert h.info["omega"] == pytest.approx(OMEGA_HOPF, rel=1e-6)
    assert h.info["to_unstable"] is True and br.point_type[h.index] == "hopf"
    assert abs(br.leading_real[h.index]) < 1e-6
    reg = br.point_type == "regular"
    np.testing.assert_array_equal(br.stable[reg], br.lam[reg] < RHO_HOPF)


@pytest.mark.parametrize("A", [1.0, 2.0])
def test_brusselator_hopf(A):
    """x' = A - (B+1) x + x^2 y, y' = B x - x^2 y: equilibrium (A, B/A), Hopf at B = 1 + A^2, omega = A."""
    G = lambda u, B: np.array([A - (B + 1) * u[0] + u[0] ** 2 * u[1], B * u[0] - u[0] ** 2 * u[1]])  # noqa: E731
    br = follow(Problem(G), [A, 0.5], 0.5, (0.5, 8.0), ds=0.1, ds_max=0.5)
    (h,) = br.specials("hopf")
    assert h.lam == pytest.approx(1 + A**2, abs=1e-6)
    assert h.info["omega"] == pytest.approx(A, rel=1e-6)


def test_lorenz_origin_branch_point():
    """The origin loses stability through a real eigenvalue at rho = 1 (pitchfork): a branch point, no fold."""
    br = follow(lorenz(), [0.0, 0.0, 0.0], 0.2, (0.0, 2.0), ds=0.05, ds_max=0.2)
    (bp,) = br.specials("branch_point")
    assert not br.specials("fold") and not br.specials("hopf")
    assert bp.lam == pytest.approx(1.0, abs=1e-8)
    assert bp.info["stable_before"] is True and bp.info["stable_after"] is False
    assert br.point_type[bp.index] == "branch_point"


# --------------------------------------------------------------------------- (4) several branches
def isola_problem():
    """(x^2 + lam^2 - 1)(x - lam - 3) = 0, y = x lam: an isola (folds at lam = +-1) and a line, disjoint."""
    G = lambda u, lam: np.array([(u[0] ** 2 + lam**2 - 1) * (u[0] - lam - 3), u[1] - u[0] * lam])  # noqa: E731
    return Problem(G, names=("x", "y"))


@pytest.mark.slow
def test_find_branches_isola_and_main_branch():
    P = isola_problem()
    seeds = seed_grid([np.linspace(-1.5, 5.5, 15), [0.0]], (-0.6, 0.0, 0.6))
    assert len(seeds) == 45 and seeds[16][0] == pytest.approx([-1.0, 0.0]) and seeds[16][1] == 0.0
    bs = find_branches(P, seeds, (-2.0, 2.0), ds=0.05, ds_max=0.2)
    assert len(bs) == 2
    statuses = [e["status"] for e in bs.seed_log]
    assert len(statuses) == len(seeds) and statuses.count("new") == 2
    assert set(statuses) <= {"new", "duplicate", "newton_failed"}
    assert statuses.count("duplicate") >= 30
    iso = next(b for b in bs if b.closed)
    line = next(b for b in bs if not b.closed)
    np.testing.assert_allclose(iso.u[:, 0] ** 2 + iso.lam**2, 1.0, atol=1e-9)
    np.testing.assert_allclose(line.u[:, 0], line.lam + 3, atol=1e-9)
    folds = sorted(sp.lam for sp in iso.specials("fold"))
    assert folds == pytest.approx([-1.0, 1.0], abs=1e-8)
    assert not iso.specials("end") and "end" not in set(iso.point_type)
    assert sorted([line.lam[0], line.lam[-1]]) == [-2.0, 2.0]
    assert [sp.kind for sp in line.special] == ["end", "end"]
    # one solution on the line and two on the isola at lam = 0 (the loop's closing segment counts)
    assert coexisting_counts(bs, 0.0)["total"] == 3
    assert coexisting_counts(bs, 1.5)["total"] == 1
    # re-running with the found branches' own points as seeds finds nothing new
    again = find_branches(P, [(b.u[i], b.lam[i]) for b in bs for i in range(0, len(b), 3)], (-2, 2), ds=0.05)
    assert len(again) == 2


# --------------------------------------------------------------------------- (5) periodic components
def phase_problem(periodic: bool) -> Problem:
    """u = (a, theta): a = 1 + lam^2, sin(theta - lam) = 0 -> theta = lam + k pi (two branches mod 2 pi)."""
    G = lambda u, lam: np.array([u[0] - 1 - lam**2, np.sin(u[1] - lam)])  # noqa: E731
    return Problem(G, names=("a", "theta"), periodic=(1,) if periodic else ())


@pytest.mark.slow
def test_periodic_components_deduplicated_mod_2pi():
    seeds = [(np.array([1 + lam**2, lam + k * np.pi + 0.1]), lam)
             for lam in (-3.0, 0.0, 2.5) for k in (-2, -1, 0, 1, 2, 3)]
    bs = find_branches(phase_problem(True), seeds, (-4.0, 4.0), ds=0.1, ds_max=0.5)
    assert len(bs) == 2
    # the two branches differ by pi in theta (mod 2 pi)
    d = (bs[0].u[0, 1] - bs[0].lam[0]) - (bs[1].u[0, 1] - bs[1].lam[0])
    assert abs(np.cos(d) + 1) < 1e-9
    rows = branches_table(bs, lam_name="lam")
    assert all(-np.pi <= r["theta"] < np.pi for r in rows)
    # without the periodic declaration each 2 pi image is a separate branch
    assert len(find_branches(phase_problem(False), seeds, (-4.0, 4.0), ds=0.1, ds_max=0.5)) == 6


def test_closed_loop_on_the_angle_cylinder():
    """a = 2 + cos(theta), lam = sin(theta)/2: theta winds once and the branch closes mod 2 pi."""
    G = lambda u, lam: np.array([u[0] - 2 - np.cos(u[1]), lam - 0.5 * np.sin(u[1])])  # noqa: E731
    P = Problem(G, names=("a", "theta"), periodic=(1,))
    br = follow(P, [3.0, 0.0], 0.0, (-1, 1), ds=0.05, ds_max=0.2, max_steps=500)
    assert br.closed and br.info["stop"] == "closed"
    assert np.ptp(br.u[:, 1]) == pytest.approx(2 * np.pi, abs=0.25)
    assert sorted(sp.lam for sp in br.specials("fold")) == pytest.approx([-0.5, 0.5], abs=1e-9)
    # without it the same curve is followed round and round until max_steps
    P2 = Problem(G, names=("a", "theta"))
    br2 = follow(P2, [3.0, 0.0], 0.0, (-1, 1), ds=0.05, ds_max=0.2, max_steps=200)
    assert not br2.closed and br2.info["stop"] == "max_steps"


# --------------------------------------------------------------------------- (6) failures are loud
def test_newton_failure_names_lam_and_residual():
    P = Problem(lambda u, lam: np.array([u[0] ** 2 + 1.0 + lam]))
    with pytest.raises(ContinuationError, match=r"lam = 0\.3.*residual") as e:
        newton(P, [0.5], 0.3)
    assert "history" in str(e.value)
    with pytest.raises(ContinuationError, match="lam = 0.3"):
        follow(P, [0.5], 0.3, (0, 1))


def test_follow_records_failed_point_and_stops():
    """Beyond lam = 1 the residual is NaN: ds halves to ds_min, a failed row is recorded, no endless loop."""
    P = Problem(lambda u, lam: np.array([u[0] - lam if lam <= 1.0 else np.nan]),
                jacobian=lambda u, lam: np.eye(1), dlam=lambda u, lam: -np.ones(1))
    br = follow(P, [0.0], 0.0, (-2, 2), ds=0.1, ds_min=1e-6, ds_max=0.3)
    assert br.info["stop"] == "newton_failed"
    assert br.point_type[-1] == "failed" and not br.stable[-1]
    assert len(br.failed) == 1 and br.failed[0]["lam"] > 1.0 and br.failed[0]["reason"] == "non-finite residual"
    assert np.isnan(br.failed[0]["residual"]) and br.failed[0]["history"]
    assert br.failed[0]["ds"] <= 1e-6
    assert br.point_type[-2] == "end" and 1.0 - 1e-5 < br.lam[-2] <= 1.0
    assert br.specials("end")[-1].info["reason"] == "newton_failed"
    assert branches_table([br])[-1]["point_type"] == "failed"


def test_failed_seeds_are_recorded():
    P = Problem(lambda u, lam: np.array([u[0] ** 2 + 1.0]))
    bs = find_branches(P, [([0.3], 0.0), ([2.0], 0.5), ([1.0], 9.0)], (0, 1))
    assert len(bs) == 0
    assert [e["status"] for e in bs.seed_log] == ["newton_failed", "newton_failed", "outside_lam_range"]
    assert "residual" in bs.seed_log[0]["message"]
    with pytest.raises(ContinuationError):
        find_branches(P, [([0.3], 0.0)], (0, 1), on_seed_failure="raise")


# --------------------------------------------------------------------------- (7) coexisting solutions
def test_coexisting_counts_bautin():
    P = bautin()
    seeds = [(np.array([a]), mu) for mu in (-0.2, 0.2) for a in (0.3, 0.9, 1.1)]
    bs = find_branches(P, seeds, (-0.5, 0.5), ds=0.02, ds_max=0.05)
    assert len(bs) == 1
    for mu in (-0.24, -0.2, -0.1, -0.01):
        assert coexisting_counts(bs, mu) == dict(stable=1, unstable=1, total=2)
    assert coexisting_counts(bs, 0.1) == dict(stable=1, unstable=0, total=1)
    assert coexisting_counts(bs, -0.26)["total"] == 0
    m = max_coexisting(bs, lam_max=0.0)
    assert (m["total"], m["stable"], m["unstable"]) == (2, 1, 1) and -0.25 < m["lam"] < 0


def test_tables():
    P = bautin()
    P.names = ("a1",)
    bs = find_branches(P, [small_seed(0.3)], (-0.5, 0.5), ds=0.02)
    rows = branches_table(bs, lam_name="v_kmh", monitor_name="y_max_m")
    assert list(rows[0]) == ["v_kmh", "a1", "y_max_m", "stable", "branch", "point_type"]
    assert {r["branch"] for r in rows} == {1}
    assert [r["point_type"] for r in rows].count("fold") == 1
    assert all(np.isfinite(r["y_max_m"]) for r in rows)
    sp = special_points_table(bs, lam_name="v_kmh")
    assert [s["kind"] for s in sp] == ["fold"]
    assert sp[0]["v_kmh"] == pytest.approx(-0.25, abs=1e-12) and sp[0]["turn"] == "min"
    assert isinstance(bs[0].special[0], SpecialPoint)


def test_branch_pieces_join_without_gap_or_overlap():
    """A second seed on a branch whose first piece stopped early (max_steps) continues it to its end row."""
    P = bautin()
    seeds = [small_seed(0.3), (np.array([1.1]), 0.2)]
    bs = find_branches(P, seeds, (-0.5, 0.5), ds=0.02, ds_max=0.05, max_steps=20)
    assert len(bs) == 2 and bs[0].info["stop"]["backward"] == "max_steps"
    (joined,) = [sp for sp in bs[1].specials("end") if sp.info["reason"] == "joined"]
    assert joined.info["branch"] == 0
    first_end = bs[0].specials("end")[0]
    assert joined.lam == pytest.approx(first_end.lam, abs=1e-10)
    assert joined.u == pytest.approx(first_end.u, abs=1e-10)
    # the pieces cover the curve once: counts as for one branch
    for mu in (-0.2, -0.05, first_end.lam - 1e-3, first_end.lam + 1e-3, 0.3):
        exact = dict(stable=1, unstable=int(mu < 0), total=1 + int(mu < 0))
        assert coexisting_counts(bs, mu) == exact


def test_scaled_problem_like_the_vehicle():
    """Bautin in vehicle-like units: amplitude a = 1e-3 m * a_hat, speed v = 377 + 100 mu km/h.

    Fold at v = 377 - 25 = 352 km/h, a = 1e-3 / sqrt(2) m; u_scale and lam_scale make the
    arclength dimensionless, so the same steps as in the unit problem suffice.
    """
    A, V0, DV = 1e-3, 377.0, 100.0
    G = lambda u, v: np.array([u[0] * ((v - V0) / DV + (u[0] / A) ** 2 - (u[0] / A) ** 4)])  # noqa: E731
    P = Problem(G, names=("a1",), valid=lambda u, v: u[0] > 0, u_scale=A, lam_scale=DV,
                monitor=lambda u, v: 2.0 * u[0])
    bs = find_branches(P, [(np.array([0.3 * A]), V0 - 0.09 * DV)], (250.0, 450.0))
    (br,) = bs
    (f,) = br.specials("fold")
    assert f.lam == pytest.approx(V0 - DV / 4, rel=1e-8)
    assert f.u[0] == pytest.approx(A / np.sqrt(2), rel=1e-7)
    assert br.monitor == pytest.approx(2 * br.u[:, 0])
    assert 20 < len(br) < 200
    assert hopf_criticality(br, V0) == "subcritical"
    m = max_coexisting(bs, lam_max=V0)
    assert (m["total"], m["stable"], m["unstable"]) == (2, 1, 1)


def two_mode_problem() -> Problem:
    """Two coupled amplitude equations with a phase difference, shaped like Eqs. (39a)-(39c) (1/a terms)."""
    k, d = 0.05, 0.1

    def G(u, mu):
        a1, a2, th = u
        return np.array([a1 * (mu + a1**2 - a1**4) + k * a2 * np.cos(th),
                         a2 * (mu - 0.3 + 2 * a2**2 - a2**4) + k * a1 * np.cos(th),
                         d + a1**2 - a2**2 - k * (a2 / a1 + a1 / a2) * np.sin(th)])

    return Problem(G, names=("a1", "a2", "theta"), periodic=(2,), monitor=lambda u, mu: u[0] + u[1],
                   valid=lambda u, mu: u[0] > 1e-3 and u[1] > 1e-3)


@pytest.mark.slow
def test_branches_agree_with_independent_root_counts():
    """Every steady state found by Newton from random starts lies on a found branch, and the
    counts (total and stable) of coexisting_counts equal the independent counts."""
    P = two_mode_problem()
    rng = np.random.default_rng(1)
    roots = {}
    for mu in (-0.5, -0.2, -0.05, 0.3):
        sols = []
        for _ in range(300):
            u0 = np.array([rng.uniform(0.01, 1.6), rng.uniform(0.01, 1.6), rng.uniform(-np.pi, np.pi)])
            try:
                u, _ = newton(P, u0, mu)
            except ContinuationError:
                continue
            if P.is_valid(u, mu) and all(np.linalg.norm(np.r_[u[:2] - s[:2], np.sin((u[2] - s[2]) / 2)]) > 1e-6
                                         for s in sols):
                sols.append(u)
        roots[mu] = sols
    seeds = [(u, mu) for mu in (-0.2, 0.3) for u in roots[mu]]
    bs = find_branches(P, seeds, (-1.5, 1.0), ds=0.02, ds_max=0.1)
    assert len(bs) == 2
    assert sum(e["status"] == "duplicate" for e in bs.seed_log) == len(seeds) - 2
    for mu, sols in roots.items():
        assert all(any(on_branch(P, b, u, mu) for b in bs) for u in sols)
        n_stable = sum(bool(np.all(np.linalg.eigvals(P.G_u(u, mu)).real < 0)) for u in sols)
        assert coexisting_counts(bs, mu) == dict(stable=n_stable, unstable=len(sols) - n_stable, total=len(sols))
    # each located fold creates two solutions on the side it turns towards
    folds = [sp for b in bs for sp in b.specials("fold")]
    assert len(folds) >= 3
    for f in folds:
        below, above = (coexisting_counts(bs, f.lam + e)["total"] for e in (-1e-5, 1e-5))
        assert above - below == (2 if f.info["turn"] == "min" else -2)


def test_on_branch_of_a_one_point_branch_does_not_raise():
    """A branch of a single point has no segment: a far solution is simply not on it."""
    from railhunt.continuation import Branch, Problem
    from railhunt.continuation.multi import on_branch

    prob = Problem(residual=lambda u, lam: np.array([u[0] - lam]))
    b = Branch(lam=np.array([0.0]), u=np.array([[0.0]]), stable=np.array([True]),
               eigenvalues=np.array([[-1.0 + 0j]]), monitor=np.array([0.0]),
               point_type=np.array(["regular"]), special=[], failed=[])
    assert on_branch(prob, b, [0.0], 0.0)
    assert not on_branch(prob, b, [1.0], 1.0)


def test_a_vertical_segment_scattered_about_lam_counts_only_up_to_lam_itself():
    """A branch leaving a Hopf point vertically (a linear model inside a dead band) has rows that scatter about
    lam* by rounding: counted up to lam* every wiggle is a solution; from a tolerance below lam* only the
    branch's real coverage counts (the vehicle's analysis uses lam_max = v_cr - fold_tol)."""
    from railhunt.continuation import Branch

    wiggle = np.array([0.0, -1e-8, 1e-8, -1e-8, 1e-8, -1e-8, 1e-8])  # vertical: amplitude grows, lam = 0
    lam = np.concatenate([wiggle, [-0.5, -1.0]])  # then the branch bends to lower lam
    n = lam.size
    b = Branch(lam=lam, u=np.linspace(0.0, 1.0, n)[:, None], stable=np.zeros(n, bool),
               eigenvalues=np.full((n, 1), 1.0 + 0j), monitor=np.linspace(0.0, 1.0, n),
               point_type=np.array(["regular"] * n), special=[], failed=[])
    assert max_coexisting([b], lam_max=0.0)["total"] == 7  # just below lam* every segment of the scatter counts
    far = max_coexisting([b], lam_max=-1e-3)
    assert far["total"] == 1 and far["lam"] < -1e-3


def test_local_chart_predicts_from_the_nearest_solved_point_on_the_hyperplane():
    """On the Bautin branch mu = -a^2 + a^4: the predictor at s lies on the hyperplane tau_b . (X - X_b) = s,
    starts nearer the solution from a solved neighbour than from the base, and the chart's solution does not
    depend on where the corrector started."""
    from railhunt.continuation.detect import LocalChart, point_data
    from railhunt.continuation.problem import Scaled

    pr = bautin()
    sc = Scaled(pr, 1)
    u0, lam0 = small_seed(0.5)
    X0 = sc.X(u0, lam0)
    base = point_data(sc, X0, None, 1e-9)
    chart = LocalChart(sc, base, tol=1e-13, xtol=1e-12, max_iter=20, stab_tol=1e-9)
    s1, s2 = 0.3, 0.31
    X_pred, near = chart.predictor(s1)
    assert near is base and np.allclose(X_pred, X0 + s1 * base.tau)  # nothing nearer than the base
    p1 = chart.point(s1)
    X_pred, near = chart.predictor(s2)
    assert near is p1
    assert base.tau @ (X_pred - X0) == pytest.approx(s2, abs=1e-14)
    p2 = chart.point(s2)
    assert np.linalg.norm(X_pred - p2.X) < 0.1 * np.linalg.norm(X0 + s2 * base.tau - p2.X)
    fresh = LocalChart(sc, base, tol=1e-13, xtol=1e-12, max_iter=20, stab_tol=1e-9)
    assert np.allclose(fresh.point(s2).X, p2.X, rtol=0, atol=1e-12)
    a, mu = p1.X[0] * sc.su[0], p1.X[1] * sc.sl
    assert mu == pytest.approx(-a**2 + a**4, abs=1e-12)


def _counting(problem: Problem) -> tuple[Problem, dict]:
    """``problem`` with central-difference derivatives whose Jacobian evaluations are counted."""
    calls = dict(jacobian=0)

    def G_u(u, lam):
        calls["jacobian"] += 1
        return Problem(problem.residual).G_u(u, lam)

    return Problem(problem.residual, G_u, names=problem.names, valid=problem.valid), calls


def test_chord_corrector_refreshes_a_poor_jacobian_and_reaches_newtons_point():
    """On the Bautin branch: from the base point's Jacobian the chord corrector reaches the point Newton reaches
    (to its tolerances) with fewer Jacobians; from a wrong matrix it refreshes and still converges."""
    from railhunt.continuation.detect import point_data
    from railhunt.continuation.newton import correct
    from railhunt.continuation.problem import Scaled

    sc = Scaled(bautin(), 1)
    base = point_data(sc, sc.X(*small_seed(0.5)), None, 1e-9)
    s = 0.05
    args = (base.X + s * base.tau, base.tau, base.X, s, 1e-12, 1e-10, 20)
    Xn, newton_info = correct(sc, *args)
    Xc, chord_info = correct(sc, *args, JX0=base.JX)
    assert np.allclose(Xc, Xn, rtol=0, atol=1e-10)
    assert newton_info["jacobians"] == newton_info["iterations"] >= 2
    assert chord_info["jacobians"] < newton_info["jacobians"]
    Xw, wrong_info = correct(sc, *args, JX0=-3.0 * base.JX)  # a chord that diverges
    assert wrong_info["jacobians"] >= 1 and np.allclose(Xw, Xn, rtol=0, atol=1e-10)


@pytest.mark.parametrize("c", [0.5, 2.0])
def test_chord_continuation_finds_the_same_fold_with_fewer_jacobians(c):
    """follow(chord=True) on the Bautin branch: the same fold and stability as with Newton, every row on the
    analytic branch, and fewer Jacobian evaluations in all (the rows themselves differ: other steps)."""
    runs = {}
    for chord in (False, True):
        P, calls = _counting(bautin(c))
        br = follow(P, *small_seed(0.05 * np.sqrt(c), c), (-c**2, 0.5), direction=-1, ds=0.01, ds_max=0.05,
                    tol=1e-12, xtol=1e-10, chord=chord)
        runs[chord] = br, calls["jacobian"]
    (newton_br, newton_jac), (chord_br, chord_jac) = runs[False], runs[True]
    (fn,), (fc,) = newton_br.specials("fold"), chord_br.specials("fold")
    assert fc.lam == pytest.approx(-c**2 / 4, rel=1e-8, abs=0) and fc.lam == pytest.approx(fn.lam, abs=1e-10)
    assert fc.u[0] ** 2 == pytest.approx(c / 2, rel=1e-8, abs=0)
    assert (fc.info["stable_before"], fc.info["stable_after"]) == (False, True)
    a = chord_br.u[:, 0]
    np.testing.assert_allclose(chord_br.lam, -c * a**2 + a**4, atol=1e-10)
    assert chord_br.info["stop"] == newton_br.info["stop"] == "lam_range"
    assert chord_jac < 0.8 * newton_jac


def test_newton_line_search_measures_the_euclidean_norm():
    """The Newton step is a descent direction of |G|^2, not necessarily of max|G|: from this start the full step
    raises max|G| (1.49 -> 1.76) and lowers |G| (2.06 -> 1.77), and it is taken, not halved."""
    a, b, c, d = -0.5, -0.7, 0.9, -0.7
    calls = []

    def G(u, lam):
        calls.append(np.array(u, dtype=float))
        return np.array([u[0] + a * u[1] ** 2 - b, u[1] + c * u[0] ** 2 - d])

    def J(u, lam):
        return np.array([[1.0, 2 * a * u[1]], [2 * c * u[0], 1.0]])

    u0 = np.array([0.8, 0.15])
    g0 = G(u0, 0.0)
    du = np.linalg.solve(J(u0, 0.0), -g0)
    g1 = G(u0 + du, 0.0)
    assert np.abs(g1).max() > np.abs(g0).max() and np.linalg.norm(g1) < np.linalg.norm(g0)
    calls.clear()
    u, info = newton(Problem(residual=G, jacobian=J), u0, 0.0, tol=1e-12, xtol=1e-12)
    np.testing.assert_allclose(calls[1], u0 + du)  # the first trial is the full step ...
    assert not any(np.allclose(x, u0 + 0.5 * du) for x in calls)  # ... and it is never halved
    assert np.abs(G(u, 0.0)).max() <= 1e-12 and info["iterations"] <= 12


def test_newton_max_step_follows_the_newton_flow_to_the_root_of_its_basin():
    """sin(u) from u0 near pi/2: the full Newton step (-tan u0) jumps past roots, to -pi from 1.39, to -9 pi
    from 1.41, to pi from 1.40: Newton's basins are fractal. Steps of at most 0.5 follow the Newton flow
    du/dt = -tan(u), whose basin of 0 is (-pi/2, pi/2), to 0 from all three."""
    p = Problem(residual=lambda u, lam: np.sin(u), jacobian=lambda u, lam: np.array([[np.cos(u[0])]]))
    for u0, k in ((1.39, -1), (1.40, 1), (1.41, -9)):
        u_full, _ = newton(p, [u0], 0.0, tol=1e-12, xtol=1e-12, line_search=False)
        assert u_full[0] == pytest.approx(k * np.pi, abs=1e-9)
    for u0 in (1.39, 1.40, 1.41, -1.5):
        u, info = newton(p, [u0], 0.0, tol=1e-12, xtol=1e-12, max_step=0.5, line_search=False)
        assert u[0] == pytest.approx(0.0, abs=1e-12)
        assert info["iterations"] >= 3  # at least 1.4 / 0.5 steps
    # the cap is in scaled units (u / u_scale)
    ps = Problem(residual=lambda u, lam: np.sin(u / 1e-3),
                 jacobian=lambda u, lam: np.array([[np.cos(u[0] / 1e-3) / 1e-3]]), u_scale=1e-3)
    u, _ = newton(ps, [1.4e-3], 0.0, tol=1e-12, xtol=1e-12, max_step=0.5, line_search=False)
    assert u[0] == pytest.approx(0.0, abs=1e-15)
    # the flow stops at a local minimum of |G| that is no root (G = u^2 + 1 at u = 0): a stall, not 60 iterations
    pm = Problem(residual=lambda u, lam: u**2 + 1.0, jacobian=lambda u, lam: np.array([[2.0 * u[0]]]))
    with pytest.raises(ContinuationError, match="stalled"):
        newton(pm, [0.3], 0.0, max_iter=60, max_step=0.5)
    with pytest.raises(ContinuationError, match=r"failed after 60 iterations \(no convergence\)"):
        newton(pm, [0.3], 0.0, max_iter=60)

