"""The report: published numbers paired with ours, only declared inputs read, TeX macros."""

from __future__ import annotations

import json

import pytest

from railhunt import comparison, published, report


def _write(d, case, creep, name, data):
    p = d / case / creep / f"{name}.json"
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(data))
    return p


def _lin(v, f):
    return {"v_cr_kmh": v, "f_hopf_hz": f, "shadow_pair": [-0.7, 9.4], "kappa": [-0.001, 0.08]}


def test_comparison_rows_pair_published_and_computed(tmp_path):
    run = tmp_path / "paper"
    files = {"linear_I_linear": _write(run, "I", "linear", "linear", _lin(377.004, 1.4974)),
             "linear_I_heuristic": _write(run, "I", "heuristic", "linear", _lin(368.18, 1.469)),
             "bif2_I_linear": _write(run, "I", "linear", "bifurcation_order2",
                                     {"v_nl_kmh": 301.5, "n_branches": 2,
                                      "coexisting_below_v_cr": {"total": 3, "stable": 1, "unstable": 2}}),
             # a file the rule does not name is not read (a stale result of another configuration)
             }
    _write(run, "I", "linear", "bifurcation_order3", {"v_nl_kmh": 999.0})
    res = report.collect(files, "paper")
    assert "bifurcation_order3" not in res["per_case"][("I", "linear")]
    rows = {r.key: r for r in comparison.rows(report.summary(res), {}, comparison.Evidence())}
    assert rows["v_cr/I/linear"].paper == 377 and rows["v_cr/I/linear"].ours == pytest.approx(377.004)
    assert rows["v_cr/I/heuristic"].difference == pytest.approx(-7.82)
    assert rows["v_nl/I/linear"].paper == 367 and rows["v_nl/I/linear"].ours == 301.5
    assert rows["branches/I/linear"].difference == -1
    assert rows["coexist/I/linear"].difference == -5
    assert rows["coexist/I/linear"].ours == 3 and rows["coexist_stable/I/linear"].ours == 1
    assert rows["v_cr/II/linear"].ours is None
    tex = report.render_tex(res, list(rows.values()))
    assert "\\newcommand{\\rhvcrIlinear}{377.00}" in tex
    assert "\\newcommand{\\rhvcrIIlinear}{n/a}" in tex
    md = report.render_markdown(res, list(rows.values()), [("rootlocus_I_linear", "figures/rootlocus_I_linear.png")],
                                {"counts": {"paper": 2}, "not_from_paper": {"K_px": (1e7, "zhai")}})
    assert "| linear critical (hunting) speed, Case I, linear creep (km/h) |" in md
    assert "withheld" not in md
    assert "![Root locus, Case I, linear creep](figures/rootlocus_I_linear.png)" in md
    assert "| `K_px` | 10000000.0 | zhai |" in md


def test_macro_names_are_letters_only():
    for p in published.PUBLISHED:
        name = report._macro_name(p.key)
        assert name.isalpha(), name
    assert len({report._macro_name(p.key) for p in published.PUBLISHED}) == len(published.PUBLISHED)


def test_result_files_are_ordinary_readable_files(tmp_path):
    """Atomic writes go through mkstemp (mode 0600): the final file must honour the umask instead."""
    import os
    import stat

    from railhunt.io import write_json

    f = tmp_path / "x.json"
    write_json(f, {"a": 1})
    mode = stat.S_IMODE(os.stat(f).st_mode)
    mask = os.umask(0)
    os.umask(mask)
    assert mode == 0o666 & ~mask


def _declared(run):
    """The report rule's input names of every per-case result file written under ``run``."""
    return {f"{p.stem}_{p.parent.parent.name}_{p.parent.name}": p for p in run.glob("*/*/*.json")}


def test_stage_outcomes_explain_every_missing_number(tmp_path):
    run = tmp_path / "soft"
    for c in ("I", "II"):
        _write(run, c, "linear", "linear", _lin(377.0 if c == "I" else 644.3, 1.0))
        _write(run, c, "linear", "ramp", {"status": "found", "reason": "lowest speed ...", "v_nl_kmh": 300.0})
    _write(run, "I", "linear", "orbits", {"status": "found", "v_nl_kmh": 312.2})
    _write(run, "II", "linear", "orbits", {"status": "budget_exhausted", "v_nl_kmh": None,
                                           "reason": "wall-clock budget of 600 s (budget_s.orbits) reached at: ..."})
    _write(run, "II", "linear", "validation", {"stability": {"status": "no_points", "reason": "no branch point"}})
    res = report.collect(_declared(run), "soft", cases=("I", "II"), creeps=("linear",))
    L = report.render_outcomes(res)
    assert L[0] == "## Stage outcomes"
    assert "| case | creep | ramp | orbits | validation |" in L
    assert "| I | linear | found | found | - |" in L and "| II | linear | found | budget_exhausted | no_points |" in L
    assert ("- Case II, linear creep, orbits: **budget_exhausted**: wall-clock budget of 600 s (budget_s.orbits) "
            "reached at: ...") in L
    assert "- Case II, linear creep, validation: **no_points**: no branch point" in L
    # the nonlinear table shows '-' for the null, the outcome section says why; with everything found, one line
    nl = report.nonlinear_speeds(res)
    assert any("| - |" in ln for ln in report.render_nonlinear(nl))
    _write(run, "II", "linear", "orbits", {"status": "found", "v_nl_kmh": 644.3})
    _write(run, "II", "linear", "validation", {"stability": {"status": "complete"}})
    assert report.render_outcomes(report.collect(_declared(run), "soft", ("I", "II"), ("linear",)))[-1] == \
        "Every stage found what it looked for."


def test_table1_finding_counts_what_each_approximation_finds():
    """The Table 1 sentence is computed: a cycle the second approximation misses is said, not assumed found."""
    rows = [{"speed": "paper 525.5", "y_max_first_m": "", "y_max_second_m": "0.01", "err_second_pct": "2.0"},
            {"speed": "paper 550", "y_max_first_m": "0.012", "y_max_second_m": "", "err_second_pct": ""},
            {"speed": "relative to 550", "y_max_first_m": "", "y_max_second_m": "", "err_second_pct": ""}]
    res = {"per_case": {report.PAPER_TABLE1: {"table1": rows}}}
    (line,) = [s for s in report.findings(res, None, nl=[]) if s.startswith("Table 1")]
    assert line.startswith("Table 1 (Case II, heuristic creep) at 525.5 and 550 km/h: 2 stable cycles; the first "
                           "approximation finds 1 of them, the second 1 of them, with errors of +2.0 % against "
                           "direct integration.")
    # neither finds a cycle (the smoke run's small grids): said so, without an empty range of errors
    for r in rows:
        r.update(y_max_first_m="", y_max_second_m="", err_second_pct="")
    (line,) = [s for s in report.findings(res, None, nl=[]) if s.startswith("Table 1")]
    assert line.endswith("2 stable cycles; neither approximation finds any of them.")
    rows[0].update(y_max_second_m="0.01", err_second_pct="2.5")
    rows[1].update(y_max_second_m="0.011", err_second_pct="-1.0")
    (line,) = [s for s in report.findings(res, None, nl=[]) if s.startswith("Table 1")]
    assert line.endswith("the first approximation finds none, the second all, with errors of -1.0 to +2.5 % "
                         "against direct integration.")
    # only the first finds one: no errors of the second to give
    for r in rows:
        r.update(y_max_second_m="", err_second_pct="")
    rows[0]["y_max_first_m"] = "0.01"
    (line,) = [s for s in report.findings(res, None, nl=[]) if s.startswith("Table 1")]
    assert line.endswith("the first approximation finds 1 of them, the second none.")


def test_branches_table_counts_the_folds_at_a_corner():
    fold = lambda v, turning, label="": {"kind": "fold", "v_kmh": v, "turning": turning, "label": label}  # noqa: E731
    bif = {"n_branches": 2, "coexisting_below_v_cr": {"total": 4, "stable": 2, "unstable": 2},
           "hopf_points": [{"kind": "critical", "v_kmh": 377.0, "criticality": "degenerate"}],
           "labels": {"B": {"v_kmh": 331.2}},
           "special_points": [fold(331.2, True, "B"), fold(520.2, False), fold(274.6, False), fold(600.0, None),
                              {"kind": "hopf", "v_kmh": 692.2, "label": ""}]}
    lines = report.render_branches({"per_case": {("I", "linear"): {"bifurcation_order2": bif}}})
    assert lines[-3].endswith("| corners |")
    assert lines[-1] == "| I | linear | 2 | 4 (2 / 2) | critical 377.00 km/h: degenerate | B 331.2 | 2 |"


def test_a_number_only_one_identified_vehicle_has_is_not_a_range():
    """'25.3 (all 1)' and '(25.3 to 25.3, nearest 21.3 away)' read as a range of one; said as one value."""
    one = {"values": {"id1": 25.3, "id2": None}, "n": 1, "median": 25.3, "min": 25.3, "max": 25.3}
    many = {"values": {"id1": 25.3, "id2": 30.0}, "n": 2, "median": 27.65, "min": 25.3, "max": 30.0}
    assert comparison.fmt_identified(one, "% (about)") == "25.3 (n = 1)"
    assert comparison.fmt_identified(many, "% (about)") == "27.6 [25.3, 30.0] (n = 2)"
    row = comparison.Row("err", "Table 1 error", "% (about)", "Table 1", 4.0, 17.3, one, "")
    assert comparison._removed(row, 1.0) == (" The one identified vehicle with a value here stays above it (25.3, "
                                             "21.3 away): the two fitted speeds do not fix this number.")
    row.identified = many
    assert comparison._removed(row, 1.0) == (" The identified vehicles stay above it (25.3 to 30.0, nearest 21.3 "
                                             "away): the two fitted speeds do not fix this number.")
    row.paper = 26.0
    assert comparison._removed(row, 1.0).startswith(" The identified vehicles span the paper's value (25.3 to 30.0)")


def test_a_v_nl_at_a_torus_bifurcation_is_marked_in_both_tables():
    from railhunt import article

    per = {("II", "heuristic"): {"linear": {"v_cr_kmh": 349.91},
                                 "bifurcation_order1": {"v_nl_kmh": 331.2, "v_nl_kind": "fold"},
                                 "bifurcation_order2": {"v_nl_kmh": 333.38, "v_nl_kind": "hopf"},
                                 "bifurcation_order3": {"v_nl_kmh": None, "v_nl_kind": None}}}
    nl = report.nonlinear_speeds({"per_case": per})
    assert [nl[0][f"order{k}_torus"] for k in (1, 2, 3)] == [False, True, False]
    assert "`T`: the stable cycles of that approximation begin at a torus bifurcation" in report.render_nonlinear(nl)[2]
    (row,) = [ln for ln in report.render_nonlinear(nl) if ln.startswith("| II | heuristic")]
    assert row.startswith("| II | heuristic | 349.91 | 331.20 | 333.38T | - |")
    (tex,) = [ln for ln in article.nonlinear_tex(nl).splitlines() if ln.startswith("II & heuristic")]
    assert tex.startswith("II & heuristic & 349.91 & 331.20 & 333.38$^T$ & -- &")
