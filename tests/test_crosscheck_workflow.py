"""The `crosscheck` target: its DAG, and the one-line stop on a machine without AUTO-07p."""

from __future__ import annotations

import pytest

from railhunt import config as rh_config
from railhunt.crosscheck import auto as ax

from .workflow_utils import scheduled_jobs, snakemake

pytestmark = pytest.mark.workflow


def test_target_stops_at_once_without_auto(tmp_path):
    r = snakemake(tmp_path, "crosscheck", check=False, env={"AUTO_DIR": str(tmp_path / "no-auto")})
    assert r.returncode != 0
    lines = [ln for ln in r.output.splitlines() if "apt-get install auto-07p gfortran" in ln]
    assert lines == ["crosscheck: AUTO-07p not found ($AUTO_DIR, or the auto-07p command): install it with "
                     "`apt-get install auto-07p gfortran`"]
    assert "Traceback" not in r.output
    assert not (tmp_path / "results").exists()


@pytest.mark.skipif(ax.missing_tools() is not None, reason=str(ax.missing_tools()))
def test_crosscheck_dag_is_not_part_of_all_and_has_one_job_per_width(tmp_path, full_dry_run):
    assert not any(rule.startswith("crosscheck") for rule, _ in scheduled_jobs(full_dry_run))
    r = snakemake(tmp_path, "-n", "crosscheck", configfiles=())
    jobs = scheduled_jobs(r.output)
    widths = {(w["case"], w["creep"], w["width"]) for rule, w in jobs if rule == "crosscheck_width"}
    # every combination at every width of the shipped config (four combinations, three widths)
    cfg = rh_config.load()
    want = {f"{w:g}" for w in cfg["crosscheck"]["widths_m"]}
    assert want == {"0.0001", "3e-05", "1e-05"}
    assert widths == {(c, k, w) for c, k in cfg["crosscheck"]["combinations"] for w in want} and len(widths) == 12
    assert sum(rule == "crosscheck_case" for rule, _ in jobs) == 4
    assert sorted(w["case"] for rule, w in jobs if rule == "crosscheck_figure") == ["I", "II"]
    # the smoke overlay: one case and creep law, one width
    r = snakemake(tmp_path, "-n", "crosscheck")
    jobs = scheduled_jobs(r.output)
    assert {(w["case"], w["creep"], w["width"]) for rule, w in jobs if rule == "crosscheck_width"} == {
        ("II", "linear", "0.0001")}
