"""railhunt.rundiff: two result trees compared number by number."""

from __future__ import annotations

import json

from railhunt import rundiff


def _tree(root, v, extra=None):
    (root / "I").mkdir(parents=True)
    (root / "I" / "a.json").write_text(json.dumps({"v_kmh": v, "param_hash": "x", "rows": [1, 2, "ok"]}))
    (root / "I" / "t.csv").write_text("# railhunt_version: 0\nv,y\n1.0,2.0\n")
    if extra:
        (root / extra).write_text("{}")


def test_identical_trees_compare_equal(tmp_path, capsys):
    _tree(tmp_path / "a", 377.0)
    _tree(tmp_path / "b", 377.0)
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 0
    assert "2 files compared, 0 differ" in capsys.readouterr().out


def test_a_changed_number_and_an_unpaired_file_are_reported(tmp_path, capsys):
    _tree(tmp_path / "a", 377.0)
    _tree(tmp_path / "b", 377.001, extra="only.json")
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 1
    out = capsys.readouterr().out
    assert "only in B: only.json" in out and "I/a.json: 1 differences" in out and "/v_kmh" in out
    # within a tolerance they agree
    assert rundiff.compare(tmp_path / "a", tmp_path / "b", rtol=1e-5, ignore=()) == 1  # the unpaired file remains
    assert "0 differ" not in capsys.readouterr().out
    assert rundiff.diff({"v": 377.0}, {"v": 377.001}, rtol=1e-5, atol=0.0, ignore=set()) == []


def test_missing_values_are_equal_only_when_asked():
    a, b = {"rows": [["1.0", "nan"]], "x": None}, {"rows": [["1.0", ""]], "x": float("nan")}
    assert len(rundiff.diff(a, b, 0.0, 0.0, set())) == 2
    assert rundiff.diff(a, b, 0.0, 0.0, set(), missing_equal=True) == []
    # a number against a missing value is still a difference
    assert len(rundiff.diff({"x": 1.0}, {"x": None}, 0.0, 0.0, set(), missing_equal=True)) == 1


def test_a_hash_that_reads_as_a_number_is_text_in_json(tmp_path, capsys):
    # "6e54103473015571" reads as an infinite float and inf - inf is NaN: equal hashes were reported as different
    for side, h in (("a", "6e54103473015571"), ("b", "6e54103473015571")):
        (tmp_path / side).mkdir()
        (tmp_path / side / "r.json").write_text(json.dumps({"param_hash": h, "v": float("inf")}))
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 0
    # two all-digit hashes beyond 2**53 are the same float but not the same text
    (tmp_path / "b" / "r.json").write_text(json.dumps({"param_hash": "9007199254740993", "v": float("inf")}))
    (tmp_path / "a" / "r.json").write_text(json.dumps({"param_hash": "9007199254740992", "v": float("inf")}))
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 1
    assert "/param_hash" in capsys.readouterr().out


def test_csv_cells_compare_as_numbers(tmp_path):
    for side, cell in (("a", "1.0"), ("b", "1.00")):
        (tmp_path / side).mkdir()
        (tmp_path / side / "t.csv").write_text(f"v,w\n{cell},inf\n")
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 0
    assert len(rundiff.diff({"v": "1.0"}, {"v": "1.00"}, 0.0, 0.0, set(), strings_are_numbers=False)) == 1


def _outcome(v_nl, b_kmh, n_branches=4, crit="subcritical", coexisting=12, rows=(1.0, 2.0)):
    return {"status": "found", "v_nl_kmh": v_nl, "n_branches": n_branches, "rows": list(rows),
            "labels": {"A": {"v_kmh": 349.9, "branch": 1}, "B": {"v_kmh": b_kmh, "branch": 1}},
            "hopf_points": [{"kind": "critical", "criticality": crit}],
            "coexisting_below_v_cr": {"total": coexisting, "stable": 4, "v_kmh": 340.0}}


def test_outcomes_compare_what_the_stages_found_not_every_bit(tmp_path, capsys):
    for side, doc in (("a", _outcome(330.68, 334.18)), ("b", _outcome(330.68 + 4e-8, 334.18, rows=(1.1, 2.0)))):
        (tmp_path / side / "II").mkdir(parents=True)
        (tmp_path / side / "II" / "bifurcation_order3.json").write_text(json.dumps(doc))
    # the rows and a v_nl 4e-8 km/h apart: numbers differ, outcomes do not
    assert rundiff.compare(tmp_path / "a", tmp_path / "b") == 1
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b") == 0
    assert "8 outcome facts in 1 files compared, 0 changed" in capsys.readouterr().out
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b", kmh=1e-9) == 1
    assert "v_nl_kmh 330.68 -> " in capsys.readouterr().out
    (tmp_path / "b" / "II" / "bifurcation_order3.json").write_text(json.dumps(
        _outcome(329.85, 334.19, n_branches=5, crit="supercritical", coexisting=15)))
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b") == 1
    out = capsys.readouterr().out.splitlines()
    assert "II/bifurcation_order3.json: v_nl_kmh 330.68 -> 329.85 (-0.83)" in out
    assert "II/bifurcation_order3.json: n_branches 4 -> 5 (+1)" in out
    assert "II/bifurcation_order3.json: label B 334.18 -> 334.19 (+0.01)" in out
    assert "II/bifurcation_order3.json: hopf critical 0 'subcritical' -> 'supercritical'" in out
    assert "II/bifurcation_order3.json: coexisting total 12 -> 15 (+3)" in out
    assert out[-1].endswith("5 changed or unpaired (speeds within 1e-06 km/h, errors within 1e-06 %)")


def test_outcomes_report_a_label_or_a_file_only_one_side_has(tmp_path, capsys):
    a, b = _outcome(330.68, 334.18), _outcome(330.68, 334.18)
    del b["labels"]["B"]
    for side, doc in (("a", a), ("b", b)):
        (tmp_path / side).mkdir()
        (tmp_path / side / "r.json").write_text(json.dumps(doc))
    (tmp_path / "b" / "new.json").write_text(json.dumps({"v_nl_kmh": 1.0}))
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b") == 1
    out = capsys.readouterr().out
    assert "r.json: label B 334.18 -> None" in out and "only in B: new.json" in out


def test_a_negative_speed_tolerance_is_refused(tmp_path, capsys):
    import pytest

    with pytest.raises(SystemExit):
        rundiff.main([str(tmp_path), str(tmp_path), "--outcomes", "--kmh", "-1"])
    assert "--kmh = -1.0: must be a finite number >= 0" in capsys.readouterr().err


def test_a_results_directory_that_does_not_exist_is_refused(tmp_path, capsys):
    import pytest

    (tmp_path / "a").mkdir()
    for extra in ([], ["--outcomes"]):
        with pytest.raises(SystemExit):
            rundiff.main([str(tmp_path / "a"), str(tmp_path / "nope"), *extra])
        assert f"{tmp_path / 'nope'}: no such results directory" in capsys.readouterr().err


_T1_HEADER = ("speed,v_kmh,cycle,y_max_sim_m,sim_status,y_max_first_m,err_first_pct,note_first,y_max_second_m,"
              "err_second_pct,note_second,branch_order1,branch_order2")


def _table1_csv(err_first: str, note_second: str = "") -> str:
    second = ",," if note_second else "0.0125,15.76,"
    return (f"# param_hash: x\n{_T1_HEADER}\n"
            f"paper 525.5,525.5,1,0.0108,cycle,0.0114,{err_first},,{second}{note_second},1,2\n")


def test_table1_rows_are_outcomes_from_the_csv_file_and_from_a_summary_copy(tmp_path, capsys):
    # the CSV file's facts and those of the same row in a run summary are the same facts
    (tmp_path / "table1.csv").write_text(_table1_csv("5.2"))
    csv_facts = rundiff.outcome_facts(rundiff._load(tmp_path / "table1.csv"), "table1.csv")
    row = {"speed": "paper 525.5", "v_kmh": 525.5, "cycle": 1.0, "sim_status": "cycle", "err_first_pct": 5.2,
           "note_first": None, "err_second_pct": 15.76, "note_second": None}
    assert rundiff.outcome_facts({"table1": [row]}) == csv_facts == {
        "table1 rows": 1, "table1 paper 525.5 cycle 1 sim_status": "cycle", "table1 paper 525.5 cycle 1 note_first":
        None, "table1 paper 525.5 cycle 1 note_second": None, "table1 paper 525.5 cycle 1 err_first_pct": 5.2,
        "table1 paper 525.5 cycle 1 err_second_pct": 15.76}
    for side, text in (("a", _table1_csv("5.2")), ("b", _table1_csv("5.2000001"))):
        (tmp_path / side / "II").mkdir(parents=True)
        (tmp_path / side / "II" / "table1.csv").write_text(text)
        (tmp_path / side / "II" / "branches_order1.csv").write_text("v\n1\n")  # not an outcome: not compared
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b") == 0
    assert "6 outcome facts in 1 files compared, 0 changed" in capsys.readouterr().out
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b", pct=1e-9) == 1
    assert "II/table1.csv: table1 paper 525.5 cycle 1 err_first_pct 5.2 -> 5.2000001" in capsys.readouterr().out
    # the second approximation no longer finds the cycle
    (tmp_path / "b" / "II" / "table1.csv").write_text(_table1_csv("5.2", "not found by this approximation"))
    assert rundiff.compare_outcomes(tmp_path / "a", tmp_path / "b") == 1
    out = capsys.readouterr().out
    assert "cycle 1 note_second None -> 'not found by this approximation'" in out
    assert "cycle 1 err_second_pct 15.76 -> None" in out


def test_predictions_frozen_vehicles_and_sensitivities_are_outcomes():
    ident = {"status": "ok", "n_distinct_verified": 20,
             "predictions": {"v_cr/I/heuristic": {"n": 20, "median": 366.9, "min": 336.2, "max": 376.0, "paper": 376}},
             "frozen": {"id1": {"reproduces_targets": True, "u": [0.1]}}}
    assert rundiff.outcome_facts(ident) == {
        "status": "ok", "n_distinct_verified": 20, "prediction v_cr/I/heuristic n": 20,
        "prediction v_cr/I/heuristic median_kmh": 366.9, "prediction v_cr/I/heuristic min_kmh": 336.2,
        "prediction v_cr/I/heuristic max_kmh": 376.0, "frozen id1 reproduces_targets": True}
    vnl = {"case": "II", "baseline": {"status": "ok", "v_nl_kmh": 331.77},
           "rows": [{"parameter": "conicity", "status": "ok", "v_cr_kmh": 332.24, "v_nl_kmh": 310.85, "value": 0.035}]}
    assert rundiff.outcome_facts(vnl) == {"baseline status": "ok", "baseline v_nl_kmh": 331.77,
                                          "conicity status": "ok", "conicity v_cr_kmh": 332.24,
                                          "conicity v_nl_kmh": 310.85}
    swap = {"base": {"I": 377.0}, "swapped": [{"case": "I", "key": "C_pz", "v_cr_kmh": 406.76, "error": None}]}
    assert rundiff.outcome_facts(swap) == {"base I v_cr_kmh": 377.0, "swap I C_pz v_cr_kmh": 406.76,
                                           "swap I C_pz error": None}
    # the speeds among them are compared within --kmh, the rest exactly
    assert not rundiff._changed("prediction v_cr/I/heuristic median_kmh", 366.9, 366.9 + 1e-9, 1e-6)
    assert rundiff._changed("frozen id1 reproduces_targets", True, False, 1e-6)


def test_a_negative_error_tolerance_is_refused(tmp_path, capsys):
    import pytest

    with pytest.raises(SystemExit):
        rundiff.main([str(tmp_path), str(tmp_path), "--outcomes", "--pct", "-1"])
    assert "--pct = -1.0: must be a finite number >= 0" in capsys.readouterr().err
