"""benchmarks/bench_simulate.py and check_ramp_convergence.py: their settings come from the config as shipped."""

from __future__ import annotations

import importlib.util

import pytest

from railhunt import paths


def _benchmark(name: str):
    """The script benchmarks/<name>.py as a module."""
    spec = importlib.util.spec_from_file_location(name, paths.REPO / "benchmarks" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
def test_the_ramp_benchmark_runs_on_the_shipped_config(cfg, p_I, model_linear):
    """The config's ``simulate`` section also names runs and a figure; the ramp takes only its integration
    settings (the benchmark stopped with "simulate.figure04 = ...: unknown setting" before)."""
    r = _benchmark("bench_simulate").bench_ramp(p_I, cfg, quick=True)
    assert r["rate_kmh_per_s"] == pytest.approx(10 * cfg["ramp"]["rate_kmh_per_s"])
    assert r["v_start_kmh"] == pytest.approx(377.0 + cfg["ramp"]["start_above_kmh"])
    # Case I, linear creep: the cycle collapses below the hunting speed (about 310 km/h at the default rate)
    assert 250.0 < r["v_nl_kmh"] < 377.0
    assert r["sim_s"] == pytest.approx((r["v_start_kmh"] - r["v_nl_kmh"]) / r["rate_kmh_per_s"])
    assert r["wall_s"] > 0.0


def test_the_ramp_convergence_check_builds_its_variants_from_the_shipped_config(cfg):
    v = _benchmark("check_ramp_convergence").variants(cfg)
    (base, rs), (half, rs_half), (same, rs_long) = v["config"], v["dt/2"], v["hold x2"]
    assert base.dt == pytest.approx(cfg["simulate"]["dt_s"]) and half.dt == pytest.approx(base.dt / 2)
    assert half.save_every == 2 * base.save_every and rs_half == rs
    assert same == base and rs_long.hold_s == pytest.approx(2 * cfg["ramp"]["hold_s"])
