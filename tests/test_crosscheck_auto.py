"""The AUTO-07p driver on problems with exact answers (skipped where AUTO-07p is not installed).

* the Bautin normal form (``railhunt.orbits.bautin``): its Hopf point at mu = 0 and the fold of
  cycles at mu = -beta^2 / 4 with period 2 pi / omega;
* a Hopf normal form whose frequency grows with the amplitude: cycles r^2 = mu of period
  2 pi / (1 + mu), stable with the multiplier exp(-2 mu T);
* a dat start from a tabulated orbit (the route the vehicle takes past a corner).
"""

from __future__ import annotations

import numpy as np
import pytest

from railhunt.crosscheck import auto as ax
from railhunt.crosscheck import driver
from railhunt.orbits import bautin

pytestmark = pytest.mark.skipif(ax.missing_tools() is not None, reason=str(ax.missing_tools()))

_HEADER = '#include "auto_f2c.h"\n'
_UNUSED = """
int bcnd(integer ndim, const doublereal *par, const integer *icp, integer nbc, const doublereal *u0,
         const doublereal *u1, integer ijac, doublereal *fb, doublereal *dbc) { return 0; }
int icnd(integer ndim, const doublereal *par, const integer *icp, integer nint, const doublereal *u,
         const doublereal *uold, const doublereal *udot, const doublereal *upold, integer ijac,
         doublereal *fi, doublereal *dint) { return 0; }
int fopt(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac,
         doublereal *fs, doublereal *dfdu, doublereal *dfdp) { return 0; }
int pvls(integer ndim, const doublereal *u, doublereal *par) { par[2] = getp("MAX", 1, u); return 0; }
"""

BETA, OMEGA = 1.0, 1.0
#: g = mu + beta r^2 - r^4 (Bautin) with the rotation omega; PAR(1) = mu, PAR(2) = beta, PAR(4) = omega
BAUTIN_C = _HEADER + """
int func(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac,
         doublereal *f, doublereal *dfdu, doublereal *dfdp)
{
    double r2 = u[0] * u[0] + u[1] * u[1], g = par[0] + par[1] * r2 - r2 * r2, dg = par[1] - 2.0 * r2;
    f[0] = u[0] * g - par[3] * u[1];
    f[1] = par[3] * u[0] + u[1] * g;
    if (ijac == 0) return 0;
    dfdu[0] = g + 2.0 * u[0] * u[0] * dg;     dfdu[0 + 2] = 2.0 * u[0] * u[1] * dg - par[3];
    dfdu[1] = par[3] + 2.0 * u[1] * u[0] * dg; dfdu[1 + 2] = g + 2.0 * u[1] * u[1] * dg;
    if (ijac == 1) return 0;
    dfdp[0] = u[0]; dfdp[1] = u[1];
    return 0;
}
int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par)
""" + f"{{ u[0] = 0.0; u[1] = 0.0; par[0] = -0.5; par[1] = {BETA!r}; par[3] = {OMEGA!r}; return 0; }}\n" + _UNUSED

#: dx/dt = mu x - (1 + r^2) y - x r^2: cycles r^2 = mu, frequency 1 + mu
PERIOD_C = _HEADER + """
int func(integer ndim, const doublereal *u, const integer *icp, const doublereal *par, integer ijac,
         doublereal *f, doublereal *dfdu, doublereal *dfdp)
{
    double r2 = u[0] * u[0] + u[1] * u[1], w = 1.0 + r2;
    f[0] = par[0] * u[0] - w * u[1] - u[0] * r2;
    f[1] = w * u[0] + par[0] * u[1] - u[1] * r2;
    if (ijac == 0) return 0;
    dfdu[0] = par[0] - r2 - 2.0 * u[0] * u[0] - 2.0 * u[0] * u[1];
    dfdu[1] = w + 2.0 * u[0] * u[0] - 2.0 * u[1] * u[0];
    dfdu[2] = -w - 2.0 * u[1] * u[1] - 2.0 * u[0] * u[1];
    dfdu[3] = par[0] - r2 + 2.0 * u[1] * u[0] - 2.0 * u[1] * u[1];
    if (ijac == 1) return 0;
    dfdp[0] = u[0]; dfdp[1] = u[1];
    return 0;
}
int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par)
{ u[0] = 0.0; u[1] = 0.0; par[0] = -0.5; return 0; }
""" + _UNUSED

NAMES = {1: "mu", 3: "r_max", 11: "period"}
SETTINGS = driver.AutoSettings(ntst=20, ncol=4, epsl=1e-10, epsu=1e-10, epss=1e-9, ds=0.01, dsmin=1e-6, dsmax=0.05,
                               nmx=300)


@pytest.mark.slow
def test_bautin_hopf_point_and_fold_of_cycles(tmp_path):
    with ax.Session(tmp_path) as s:
        s.write("bt.c", BAUTIN_C)
        eq, hbs = driver.hopf_points(s, "bt", 2, 1, (-0.6, 0.5), parnames=NAMES)
        assert len(hbs) == 1
        assert hbs[0]["par"] == pytest.approx(0.0, abs=1e-8)
        assert hbs[0]["period"] == pytest.approx(2 * np.pi / OMEGA, rel=1e-8)
        br = driver.cycles(s, eq.diagram("HB1"), [1, 11, 3], (-1.0, 0.5), SETTINGS, parnames=NAMES, uzstop={3: 1.1})
    folds = br.rows("LP")
    assert len(folds) == 1
    i = folds[0]
    assert br.table["mu"][i] == pytest.approx(-BETA**2 / 4, abs=1e-8)
    assert br.table["period"][i] == pytest.approx(2 * np.pi / OMEGA, rel=1e-8)
    # the max over the mesh is close to the fold radius sqrt(beta/2)
    assert br.table["r_max"][i] == pytest.approx(np.sqrt(BETA / 2), rel=1e-3)
    # unstable small cycles below the fold, stable large ones above it: AUTO's sign of PT
    r = br.table["r_max"]
    inner = (r > 0.1) & (r < 0.6)
    outer = r > 0.8
    assert inner.any() and outer.any()
    assert not br.table["stable"][inner].any() and br.table["stable"][outer].all()
    # the non-trivial multiplier against the exact one on a few points
    for k in np.nonzero(outer)[0][:3]:
        rr = np.sqrt(br.table["L2-NORM"][k] ** 2 / 1.0)  # the L2 norm of a circle of radius r over [0, 1] is r
        assert br.max_abs_multiplier(k) == pytest.approx(bautin.exact_multiplier(rr, BETA, OMEGA), rel=1e-5)
    assert br.end == "UZ" and br.cpu_s > 0


@pytest.mark.slow
def test_known_period_along_the_branch(tmp_path):
    with ax.Session(tmp_path) as s:
        s.write("per.c", PERIOD_C)
        eq, hbs = driver.hopf_points(s, "per", 2, 1, (-0.6, 0.5), parnames=NAMES)
        assert hbs[0]["par"] == pytest.approx(0.0, abs=1e-8)
        br = driver.cycles(s, eq.diagram("HB1"), [1, 11, 3], (-0.5, 0.8), SETTINGS, parnames=NAMES)
    mu, T = br.table["mu"], br.table["period"]
    on = mu > 1e-3
    assert on.sum() > 10 and mu.max() >= 0.8  # ends at the first point past the window: an EP
    np.testing.assert_allclose(T[on], 2 * np.pi / (1 + mu[on]), rtol=1e-8)
    np.testing.assert_allclose(br.table["L2-NORM"][on], np.sqrt(mu[on]), rtol=1e-8)
    assert br.table["stable"][on].all()
    for k in np.nonzero(on)[0][::10]:
        assert br.max_abs_multiplier(k) == pytest.approx(np.exp(-2 * mu[k] * T[k]), rel=1e-4, abs=1e-9)
    assert br.end == "EP"


@pytest.mark.slow
def test_dat_start_from_a_tabulated_orbit(tmp_path):
    """An orbit given as a table (with an unequal time grid) restarts the branch: the vehicle's route past a corner."""
    mu0 = 0.3
    t = np.sort(np.r_[0.0, np.random.default_rng(0).uniform(0, 1, 60), 1.0])
    th = 2 * np.pi * t
    u = np.sqrt(mu0) * np.column_stack([np.cos(th), np.sin(th)])
    with ax.Session(tmp_path) as s:
        s.write("per.c", PERIOD_C)
        name = driver.write_dat(s, "orbit", t * 2 * np.pi / (1 + mu0), u)
        br = driver.cycles(s, name, [1, 11, 3], (0.1, 0.5), SETTINGS, parnames=NAMES, e="per", NDIM=2,
                           PAR={1: mu0}, ds_sign=1.0)
    mu, T = br.table["mu"], br.table["period"]
    assert mu[0] == pytest.approx(mu0, abs=1e-12) and mu[-1] >= 0.5 and br.end == "EP"
    np.testing.assert_allclose(T, 2 * np.pi / (1 + mu), rtol=1e-8)
