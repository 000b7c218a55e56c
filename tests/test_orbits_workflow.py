"""The `orbits` stage through Snakemake (smoke overlay, Case I, linear creep): files, columns, provenance."""

from __future__ import annotations

import json

import pytest

from railhunt.orbits.run import COLUMNS
from railhunt.orbits.table import read_csv

from .workflow_utils import scheduled_jobs, snakemake

pytestmark = pytest.mark.workflow

TARGETS = ["results/smoke/I/linear/orbits.csv", "results/smoke/I/linear/orbits.json",
           "results/smoke/figures/orbits_I_linear.pdf"]


@pytest.fixture(scope="module")
def orbits_dir(smoke_linear_dir):
    snakemake(smoke_linear_dir, *TARGETS)
    return smoke_linear_dir


def test_orbits_stage_writes_the_table_summary_and_figure(orbits_dir):
    t = read_csv(orbits_dir / TARGETS[0])
    header = [ln for ln in (orbits_dir / TARGETS[0]).read_text().splitlines() if not ln.startswith("#")][0]
    assert header.split(",") == list(COLUMNS)
    s = json.loads((orbits_dir / TARGETS[1]).read_text())
    assert s["param_hash"] == t["meta"]["param_hash"] and s["railhunt_version"]
    assert t["point_type"][0] == "hopf" and t["v_kmh"][0] == pytest.approx(s["v_cr_kmh"])
    # the linear-creep Case I branch folds well below v_cr and comes back stable
    assert 290.0 < s["v_nl_kmh"] < s["v_cr_kmh"] - 20.0
    folds = [p for p in s["special_points"] if p["kind"] == "fold"]
    assert any(abs(p["v_kmh"] - s["v_nl_kmh"]) < 1e-9 and p["located"] for p in folds)
    assert t["stable"].any() and (~t["stable"]).any()
    # the cycle the simulation settles to is stable and on the Hopf branch (at once, or the simulation
    # branch runs into it: the smoke Hopf branch stops short of the simulation's speed)
    sim = s["simulation_start"]
    assert sim["stable"] and sim["shooting_y_max_m"] == pytest.approx(sim["sim_amplitude_m"], rel=1e-3)
    assert sim["on_hopf_branch"] or "joined_hopf_branch" in s["branches"]["simulation"]["end_reason"]
    assert s["trivial_multiplier_max_deviation"] < 1e-3  # folds: the defective pair splits
    assert s["branches"]["hopf"]["trivial_multiplier_max_deviation_regular"] < 1e-6
    assert (orbits_dir / "results/smoke/figures/orbits_I_linear.png").stat().st_size > 10_000
    log = (orbits_dir / "logs/smoke/orbits_I_linear.log").read_text()
    assert "newton" in log and "v_nl =" in log


def test_orbits_stage_is_up_to_date_after_its_run(orbits_dir):
    r = snakemake(orbits_dir, "-n", *TARGETS)
    assert scheduled_jobs(r.output) == []
