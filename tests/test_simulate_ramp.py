"""Speed ramp and bisection for the nonlinear critical speed (Case I, linear creep)."""

import numpy as np
import pytest

from railhunt.io import read_json, write_json
from railhunt.simulate import CycleSettings, start_on_cycle
from railhunt.simulate.ramp import RampSettings, bisect_nl, run_ramp, speed_ramp

V_START = 330.0  # above the fold (~312 km/h) and below v_cr (377 km/h): start close to keep the test short


@pytest.fixture(scope="module")
def on_cycle(model_linear, p_I):
    res, _ = start_on_cycle(model_linear, p_I, V_START, 427.0, 10.0, CycleSettings())
    assert res.status == "cycle"
    return res


@pytest.fixture(scope="module")
def ramps(model_linear, p_I, on_cycle):
    return [speed_ramp(model_linear, p_I, on_cycle.x_final, V_START, r, CycleSettings()) for r in (0.05, 0.025)]


@pytest.mark.slow
def test_ramp_is_quasi_static(ramps):
    r1, r2 = ramps
    # halving the rate moves the collapse speed by less than 1 km/h, and the slower ramp lags less
    assert abs(r1.v_nl_kmh - r2.v_nl_kmh) < 1.0
    assert r1.v_nl_kmh < r2.v_nl_kmh < V_START


@pytest.mark.slow
def test_ramp_trace(ramps):
    r = ramps[0]
    k = np.nonzero(r.amp_m < 1e-3)[0][0]
    j = np.nonzero(r.amp_m < 9.1e-3)[0][0]
    # on the large branch every cycle runs in flange contact (|y| > delta = 9.1 mm) ...
    assert np.all(r.amp_m[:j] > 9.1e-3) and j > 100
    # ... then the motion leaves the flange and decays monotonically (linear inside the dead band)
    assert np.all(np.diff(r.amp_m[j:]) < 0) and k - j < 40
    assert r.v_kmh[k - 1] > r.v_nl_kmh > r.v_kmh[k]
    assert np.all(np.diff(r.v_kmh) < 0)
    assert r.v_kmh[0] == pytest.approx(V_START, abs=0.05)
    assert set(r.amp_all_m) == {"w12", "w21", "w22", "t1", "t2"}
    assert all(a.size == r.amp_m.size for a in r.amp_all_m.values())


@pytest.mark.slow
def test_bisection_brackets_the_fold_above_the_ramp(model_linear, p_I, ramps):
    r2 = ramps[1]
    v_hi, x_hi = r2.state_above(r2.v_nl_kmh + 6.0)
    b = bisect_nl(model_linear, p_I, r2.v_nl_kmh, v_hi, x_hi, CycleSettings(), 1e-3, 120.0, 0.5)
    assert b.v_hi_kmh - b.v_lo_kmh <= 0.5
    # the ramp lags behind the fold: the held cycle survives above the slow ramp's collapse speed
    assert r2.v_nl_kmh < b.v_lo_kmh < b.v_hi_kmh < r2.v_nl_kmh + 2.0
    assert b.y_w11_amp_hi_m > 9.1e-3
    tests = {round(t["v_kmh"], 9): t for t in b.tests}
    assert tests[round(b.v_hi_kmh, 9)]["status"] == "cycle"
    assert tests[round(b.v_lo_kmh, 9)]["status"] == "collapsed"
    assert not any(t["unresolved"] for t in b.tests)


@pytest.mark.slow
def test_run_ramp_output(model_linear, p_I, tmp_path):
    """The stage function at coarse settings: keys, units, JSON-able without NaN."""
    rs = RampSettings(start_above_kmh=20.0, rate_kmh_per_s=2.0, bisect_tol_kmh=2.0, hold_s=60.0)
    out = run_ramp(model_linear, p_I, 377.0, CycleSettings(), rs)
    assert len(out.ramps) == 2 and out.start.status == "cycle"
    write_json(tmp_path / "ramp.json", out.to_json(), param_hash="x")
    back = read_json(tmp_path / "ramp.json")
    assert back["rate_kmh_per_s"] == 2.0 and back["v_start_kmh"] == 397.0
    assert back["rate_halving_diff_kmh"] == pytest.approx(back["v_nl_kmh"] - back["v_nl_half_rate_kmh"])
    lo, hi = back["bisect_bracket_kmh"]
    assert hi - lo <= 2.0 and back["v_nl_bisect_kmh"] == hi
    # a fast ramp lags far behind the fold
    assert back["v_nl_kmh"] < back["v_nl_half_rate_kmh"] < back["v_nl_bisect_kmh"]
    tr = back["trace"]
    assert len(tr["v_kmh"]) == len(tr["y_w11_amp_m"]) == len(tr["period_s"]) > 10
    assert back["start_cycle"]["status"] == "cycle"
    assert back["status"] == "found" and back["reason"].startswith("lowest speed where the held cycle survives")


def test_a_spent_budget_gives_a_stated_outcome(model_linear, p_I):
    from railhunt.stagelog import Watch

    with Watch(None, budget_s=1e-9, stage="ramp") as w:
        out = run_ramp(model_linear, p_I, 377.0, CycleSettings(), RampSettings(), watch=w)
    assert out["status"] == "budget_exhausted" and out["v_nl_kmh"] is None and out["v_nl_bisect_kmh"] is None
    assert out["reason"].startswith("wall-clock budget of 1e-09 s (budget_s.ramp) reached at: converging the large "
                                    "cycle at the ramp start 427.00 km/h; found so far: nothing, 0 bisection holds")
