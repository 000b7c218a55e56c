"""The smoke overlay runs the whole default DAG: every figure, table, recording and the report exist."""

from __future__ import annotations

import json

import pytest

from railhunt import paths, tables
from railhunt.rrlog import read_rrd

from .workflow_utils import job_inputs, scheduled_jobs, snakemake

pytestmark = pytest.mark.workflow

CASES = ("I", "II")
CREEPS = ("linear", "heuristic")


def test_every_figure_of_the_paper_is_produced(smoke_dir):
    figs = smoke_dir / "results/smoke/figures"
    for n in ("03", "04", "05", "06", "07", "08", "09", "10"):
        for ext in ("pdf", "png"):
            assert (figs / f"fig{n}.{ext}").stat().st_size > 1000, f"fig{n}.{ext}"


def test_the_fig3_series_are_computed_for_the_figure_only(smoke_dir):
    import numpy as np

    for k in CREEPS:  # fig03 draws Case I; the series are a job of their own, from the tracked modes
        ser = np.load(smoke_dir / f"results/smoke/I/{k}/approx_vcr.npz")
        for o in (1, 2, 3):
            assert float(ser[f"max_abs_y_m_order{o}"]) == np.abs(ser[f"y_order{o}"]).max() > 1e-3
        assert not (smoke_dir / f"results/smoke/II/{k}/approx_vcr.npz").exists()


def test_stage_outputs_for_every_case_and_creep_law(smoke_dir):
    for c in CASES:
        for k in CREEPS:
            d = smoke_dir / "results/smoke" / c / k
            lin = json.loads((d / "linear.json").read_text())
            for name in ("ramp", "orbits", "validation", "bifurcation_order1", "bifurcation_order2"):
                j = json.loads((d / f"{name}.json").read_text())
                assert j["param_hash"] and j["railhunt_version"]
            ramp = json.loads((d / "ramp.json").read_text())
            assert 100 < ramp["v_nl_kmh"] < lin["v_cr_kmh"]  # subcritical: collapse below the hunting speed
            table = tables.read_csv(d / "branches_order2.csv")
            rows = table.rows
            bif2 = json.loads((d / "bifurcation_order2.json").read_text())
            assert table.meta["param_hash"] == bif2["param_hash"]  # the table carries its stage's hash
            assert rows and set(rows[0]) >= {"v_kmh", "a1", "a2", "theta", "y_max_m", "stable", "branch", "point_type"}
            # each continuation piece is one contiguous run of rows with its own number (crossings and figures
            # join consecutive rows of one piece only)
            pieces = [int(r["piece"]) for r in rows]
            starts = [q for i, q in enumerate(pieces) if i == 0 or q != pieces[i - 1]]
            assert starts == sorted(set(starts)) and starts[0] == 1, f"{c} {k}: piece runs {starts}"
            val = json.loads((d / "validation.json").read_text())
            assert val["stability"]["n_points"] >= 1


def test_one_simulate_job_runs_every_named_run_of_its_case_and_creep_law(smoke_dir, cfg):
    """Each run gets the linear critical speed only if it needs it, as it would in a job of its own."""
    from railhunt.simulate.section import needs_linear

    log = (smoke_dir / "logs/smoke/simulate_II_heuristic.log").read_text()
    for name, spec in cfg["simulate"]["runs"].items():
        got = json.loads((smoke_dir / f"results/smoke/II/heuristic/sim/{name}.json").read_text())
        assert got["name"] == name and got["spec"] == spec
        assert (got["start"]["v_cr_kmh"] is not None) == needs_linear(spec), name
        assert f"run {name}: " in log
    h = {json.loads(f.read_text())["param_hash"] for f in (smoke_dir / "results/smoke/II/heuristic/sim").glob("*.json")}
    assert len(h) == 1  # one job, one stage hash


def test_simulations_are_recorded_for_rerun(smoke_dir):
    rrd = smoke_dir / "results/smoke/I/linear/sim/hopf.rrd"
    content = read_rrd(rrd)  # read back and checked for content, never compared byte for byte
    assert any("phase" in e for e in content["entities"]) and content["views"]


def test_table1_and_report(smoke_dir):
    table = tables.read_csv(smoke_dir / "results/smoke/II/heuristic/table1.csv")
    t1 = table.rows
    assert table.meta["param_hash"] and table.meta["table"].startswith("case II, heuristic creep; v_cr ")
    assert {r["speed"] for r in t1} >= {"paper 525.5", "paper 550"}
    md = (smoke_dir / "results/smoke/report.md").read_text()
    assert "| linear critical (hunting) speed, Case I, linear creep (km/h) |" in md
    assert "withheld" not in md and "| 644 |" in md  # every published number is in, as printed
    assert "## Nonlinear critical speed by every method" in md
    tex = (smoke_dir / "paper/generated/smoke/numbers.tex").read_text()
    assert "\\newcommand{\\rhvcrIlinear}{37" in tex and "\\newcommand{\\rhRun}{smoke}" in tex
    assert (smoke_dir / "paper/generated/smoke/figures/fig08.pdf").exists()


def test_editing_one_case_II_damping_reschedules_only_case_II(smoke_dir, tmp_path):
    """Full DAG: a Case II damping edit reruns Case II stages and the reports that gather all cases, never a
    Case I stage or the model."""
    edit = tmp_path / "edit.yaml"
    edit.write_text("cases:\n  II:\n    C_sz: {value: 90.0e+3, source: paper}\n")
    r = snakemake(smoke_dir, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", edit))
    jobs = scheduled_jobs(r.output)
    assert jobs
    assert not [j for j in jobs if j[1].get("case") == "I"]
    rules = {rule for rule, _ in jobs}
    assert "model" not in rules
    assert {"linear", "branches", "simulate", "ramp", "orbits", "validate"} <= rules
    case_I_figures = {"fig03", "fig04", "fig07", "fig08_09"}
    assert not rules & case_I_figures


def test_adding_an_approximation_order_reruns_no_other_order(smoke_dir, tmp_path):
    """branches.orders [1, 2] -> [1, 2, 3]: order-3 branches and their consumers, never an order-1/2 branch."""
    edit = tmp_path / "orders.yaml"
    edit.write_text("branches:\n  orders: [1, 2, 3]\n")
    r = snakemake(smoke_dir, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", edit))
    jobs = scheduled_jobs(r.output)
    branch_orders = sorted({wc["order"] for rule, wc in jobs if rule == "branches"})
    assert branch_orders == ["3"]
    rules = {rule for rule, _ in jobs}
    assert not rules & {"model", "linear", "expansion", "simulate", "ramp", "orbits", "table1"}


def test_table1_sees_only_its_settings(smoke_dir, tmp_path):
    """validate.examples (which states Figs. 5 and 6 show) reruns the validation, never Table 1."""
    edit = tmp_path / "examples.yaml"
    edit.write_text("validate:\n  examples: 2\n")
    r = snakemake(smoke_dir, "-n", configfiles=(paths.CONFIG_DIR / "smoke.yaml", edit))
    rules = {rule for rule, _ in scheduled_jobs(r.output)}
    assert "validate" in rules and "table1" not in rules


def test_restyling_a_figure_reschedules_no_simulation(smoke_dir):
    """A figure rule's rerun (what editing its style triggers) reschedules only itself and the reports.

    Simulation rules never take figure modules as inputs, and nothing but the reports consumes a figure.
    """
    r = snakemake(smoke_dir, "-n", "--forcerun", "fig04")
    rules = {rule for rule, _ in scheduled_jobs(r.output)}
    assert "fig04" in rules
    assert rules <= {"fig04", "report", "paper_sources", "all"}
    # and the simulate stage does not list any figure code among its inputs
    r2 = snakemake(smoke_dir, "-n", "--forcerun", "simulate")
    inputs = job_inputs(r2.output, "simulate")
    assert inputs and all(any("railhunt/simulate/" in f for f in job) for job in inputs)
    assert not [f for job in inputs for f in job if "railhunt/figures/" in f]


def test_snakemake_html_report(smoke_dir, tmp_path):
    out = tmp_path / "report.html"
    snakemake(smoke_dir, "--report", str(out))
    text = out.read_text(errors="ignore")
    assert out.stat().st_size > 10_000 and "fig08" in text
