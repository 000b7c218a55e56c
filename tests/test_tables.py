"""The CSV dialect (railhunt.tables): header lines, typed reading, empty cells, the branch tables."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from railhunt import tables


def test_header_lines_and_typed_columns(tmp_path):
    rows = [{"v_kmh": 300.5, "stable": True, "note": None}, {"v_kmh": 0.1 + 0.2, "stable": False, "note": "x"}]
    tables.write_csv(tmp_path / "t.csv", rows, ("v_kmh", "stable", "note"), param_hash="abc")
    text = (tmp_path / "t.csv").read_text().splitlines()
    assert text[0].startswith("# railhunt_version: ") and text[1] == "# param_hash: abc"
    assert text[2:] == ["v_kmh,stable,note", "300.5,true,", "0.30000000000000004,false,x"]
    t = tables.read_csv(tmp_path / "t.csv", types={"v_kmh": float, "stable": tables.boolean})
    assert t.meta["param_hash"] == "abc" and t.columns == ["v_kmh", "stable", "note"]
    assert t.rows == [{"v_kmh": 300.5, "stable": True, "note": ""}, {"v_kmh": 0.1 + 0.2, "stable": False, "note": "x"}]


def test_a_table_without_rows_keeps_its_columns(tmp_path):
    tables.write_csv(tmp_path / "e.csv", [], ("a", "b"))
    t = tables.read_csv(tmp_path / "e.csv")
    assert t.rows == [] and t.columns == ["a", "b"]


def test_non_finite_is_refused_and_a_bad_boolean_named(tmp_path):
    with pytest.raises(ValueError, match=r"row 0: a = inf is not finite"):
        tables.write_csv(tmp_path / "x.csv", [{"a": math.inf}], ("a",))
    assert not (tmp_path / "x.csv").exists()  # nothing half-written
    with pytest.raises(ValueError, match="not a boolean cell: 'yes'"):
        tables.boolean("yes")


def test_branch_table_nan_is_an_empty_cell_and_reads_back_as_nan(tmp_path):
    row = {k: 1.0 for k in tables.BRANCH_COLUMNS}
    row.update(stable=True, branch=2, chart=1, piece=3, point_type="fold", label="B", f_hz=math.nan)
    del row["recon2"]  # a value the row does not have
    tables.write_branches(tmp_path / "b.csv", [row], param_hash="h")
    assert tables.read_csv(tmp_path / "b.csv").rows[0]["f_hz"] == ""
    back = tables.read_branches(tmp_path / "b.csv")[0]
    assert math.isnan(back["f_hz"]) and math.isnan(back["recon2"])
    assert (back["stable"], back["branch"], back["point_type"], back["label"], back["v_kmh"]) == (True, 2, "fold",
                                                                                                 "B", 1.0)


def test_reading_a_table_loads_no_numerical_stage():
    code = ("import sys; import railhunt.tables, railhunt.orbits.table; "
            "print(sorted(m for m in ('numba', 'sympy', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_plain_converts_numpy_complex_and_containers():
    from pathlib import Path

    import numpy as np

    from railhunt.io import plain

    v = plain({"a": np.float64(1.5), "b": (np.int64(2), np.bool_(True)), "c": np.array([1 + 2j, 3.0]),
               "d": Path("x/y"), "e": None, "f": "s"})
    assert v == {"a": 1.5, "b": [2, True], "c": [[1.0, 2.0], [3.0, 0.0]], "d": "x/y", "e": None, "f": "s"}
    assert type(v["a"]) is float and type(v["b"][0]) is int and type(v["b"][1]) is bool
