"""railhunt.orbits on problems with exact answers: the Bautin normal form, the crossing finder, tables, figure."""

from __future__ import annotations

import numpy as np
import pytest

from railhunt.orbits import bautin, branch, shooting, start
from railhunt.orbits.table import read_csv, write_csv


def _branch(beta, omega, steps=200):
    sys = bautin.system(beta, omega, steps)
    pt = start.hopf_start(sys, 0.0, omega, np.array([1.0, -1.0j]), np.zeros(2), 0.1 * np.sqrt(beta))
    st = branch.OrbitSettings(ds=0.05, ds_max=0.2, v_min_kmh=-10.0, v_max_kmh=0.3 * beta**2 * 3.6,
                         amp_max_m=1.2 * np.sqrt(beta), max_points=200)
    return sys, branch.follow(sys, pt, st, "bautin")


@pytest.mark.parametrize("beta, omega", [(1.0, 1.0), (0.6, 2.5)])
def test_shooting_reproduces_the_exact_fold_of_the_bautin_oscillator(beta, omega):
    sys, br = _branch(beta, omega)
    folds = [q for q in br.special() if q.kind == "fold"]
    assert len(folds) == 1
    f = folds[0]
    assert f.info["located"] and f.info["turn"] == "min"
    assert f.cycle.V == pytest.approx(-beta**2 / 4, abs=1e-7)
    assert f.y_max**2 == pytest.approx(beta / 2, abs=1e-6)
    assert f.cycle.T == pytest.approx(2 * np.pi / omega, rel=1e-7)  # RK4 phase error N (omega h)^5 / 120
    # the non-trivial multiplier passes +1 there: unstable small cycles, stable large ones
    assert abs(f.floquet.mu[0] - 1.0) < 1e-5
    assert (f.info["stable_before"], f.info["stable_after"]) == ("unstable", "stable")
    # the branch went through the fold: speeds on both sides of it, above it
    v = np.array([q.cycle.V for q in br.points])
    i = br.points.index(f) if f in br.points else int(np.argmin(v))
    assert v[:i].min() > f.cycle.V - 1e-12 and v[i + 1:].min() > f.cycle.V - 1e-12
    assert v[-1] > 0.2 * beta**2


def test_bautin_multipliers_periods_and_radii_are_exact():
    beta, omega = 1.0, 1.0
    sys, br = _branch(beta, omega, steps=400)
    pts = [q for q in br.points if q.kind == "regular"]
    assert len(pts) > 10
    for q in pts:
        r = q.y_max
        assert q.cycle.V == pytest.approx(bautin.exact_mu(r, beta), abs=1e-7)
        assert q.floquet.mu[0].real == pytest.approx(bautin.exact_multiplier(r, beta, omega), rel=1e-5, abs=1e-9)
        assert abs(q.floquet.trivial - 1.0) < 1e-8
        assert q.cycle.T == pytest.approx(2 * np.pi / omega, rel=1e-7)
        assert q.stability(1e-6) == ("unstable" if r**2 < beta / 2 else "stable")


def test_monodromy_and_sensitivities_match_finite_differences():
    sys = bautin.system(1.0, 1.3, 150)
    u = sys.pack(np.array([0.8, 0.1]), 2 * np.pi / 1.3 * 1.01, -0.1)
    N = 150
    G, Ju, Z, _ = shooting.evaluate(sys, u, N)
    for j in range(sys.n + 2):
        h = 1e-6
        up, um = u.copy(), u.copy()
        up[j] += h
        um[j] -= h
        fd = (shooting.residual(sys, up, N) - shooting.residual(sys, um, N)) / (2 * h)
        assert np.allclose(fd, Ju[:, j], atol=1e-7, rtol=1e-6), j


def test_crossing_finder_on_cubics():
    from railhunt.orbits.integrator import kernels

    k = kernels(bautin.rhs, bautin.jac)
    # straight crossing: y(s) = 1 - 2 s (Hermite data exact for a line)
    assert k._crossing(1.0, -1.0, -2.0, -2.0) == pytest.approx(0.5, abs=1e-12)
    # touch and leave within the step: y(s) = s (1 - s) - 0.2 crosses 0 at (1 -+ sqrt(0.2)) / 2
    a0, a1, d0, d1 = -0.2, -0.2, 1.0, -1.0
    assert k._crossing(a0, a1, d0, d1) == pytest.approx((1 - np.sqrt(0.2)) / 2, abs=1e-12)
    # an extremum that stays below the level: no crossing
    assert k._crossing(-0.3, -0.3, 1.0, -1.0) == 2.0


def test_orbits_table_round_trip_and_refuses_nan(tmp_path):
    cols = ("v_kmh", "period_s", "y_max_m", "stable", "max_abs_multiplier", "point_type", "branch")
    rows = [{"v_kmh": 300.5, "period_s": 0.7, "y_max_m": 9.3e-3, "stable": True, "max_abs_multiplier": 0.61,
             "point_type": "regular", "branch": "hopf"},
            {"v_kmh": 312.1, "period_s": 0.73, "y_max_m": 9.36e-3, "stable": False, "max_abs_multiplier": 1.0,
             "point_type": "fold", "branch": "hopf"}]
    write_csv(tmp_path / "o.csv", rows, cols, param_hash="abc")
    t = read_csv(tmp_path / "o.csv")
    assert t["meta"]["param_hash"] == "abc"
    assert t["v_kmh"].tolist() == [300.5, 312.1] and t["stable"].tolist() == [True, False]
    assert t["point_type"].tolist() == ["regular", "fold"]
    rows[0]["y_max_m"] = float("nan")
    with pytest.raises(ValueError, match="y_max_m = nan"):
        write_csv(tmp_path / "bad.csv", rows, cols)


def test_orbit_figure_draws_stable_solid_and_unstable_dashed_with_overlays():
    from railhunt.figures.orbits import orbit_branches

    t = {"v_kmh": np.array([377.0, 370.0, 330.0, 312.0, 340.0, 400.0]),
         "y_max_m": np.array([0.0, 9.2e-3, 9.3e-3, 9.36e-3, 9.35e-3, 9.34e-3]),
         "period_s": np.full(6, 0.7), "stable": np.array([False, False, False, False, True, True]),
         "point_type": np.array(["hopf", "regular", "regular", "fold", "regular", "end"]),
         "branch": np.array(["hopf"] * 6)}
    other = [{"v_kmh": 300.0, "y_max_m": 9e-3, "stable": True, "branch": "order2"},
             {"v_kmh": 350.0, "y_max_m": 9.5e-3, "stable": True, "branch": "order2"}]
    fig = orbit_branches(t, overlays=[("second order", other)], v_nl_kmh=312.0, v_cr_kmh=377.0)
    ax = fig.axes[0]
    styles = [(ln.get_linestyle(), ln.get_color()) for ln in ax.get_lines() if len(ln.get_xdata()) > 1]
    assert ("-", "k") in styles and ("--", "k") in styles and ("-", "tab:blue") in styles
    assert "312.00" in ax.get_title()
