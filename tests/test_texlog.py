"""The LaTeX log checks that make `make paper` and CI fail on a wrong article."""

from __future__ import annotations

from railhunt import texlog

CLEAN = """This is pdfTeX, Version 3.141592653-2.6-1.40.24 (TeX Live 2022/Debian) (preloaded format=pdflatex)
(./ms.tex
LaTeX2e <2022-11-01> patch level 1
Overfull \\hbox (0.51372pt too wide) in paragraph at lines 101--102
[1{/var/lib/texmf/fonts/map/pdftex/updmap/pdftex.map}] [2] (./build/paper/ms.aux) )
Output written on build/paper/ms.pdf (12 pages, 812345 bytes).
"""


def _wrapped(line: str) -> str:
    """``line`` as TeX writes it to the log: hard breaks every 79 characters."""
    n = texlog.MAX_PRINT_LINE
    return "\n".join(line[i:i + n] for i in range(0, len(line), n))


def test_a_clean_log_has_no_problems():
    assert texlog.problems(CLEAN) == []


def test_each_kind_of_problem_is_found_once():
    log = CLEAN + "\n".join([
        "LaTeX Warning: Reference `fig:missing' on page 2 undefined on input line 42.",
        "LaTeX Warning: Reference `fig:missing' on page 3 undefined on input line 57.",
        "Package natbib Warning: Citation `nobody2020' on page 1 undefined on input line 12.",
        "LaTeX Warning: Citation `other1999' on page 4 undefined on input line 90.",
        "LaTeX Warning: Float too large for page by 12.3456pt on input line 88.",
        "Overfull \\hbox (15.2pt too wide) in alignment at lines 10--20",
        "! Undefined control sequence.",
        "l.12 \\rhnotamacro",
        "LaTeX Warning: There were undefined references.",
    ])
    assert texlog.problems(log) == [
        "undefined reference fig:missing", "undefined citation nobody2020", "undefined citation other1999",
        "float too large for the page by 12.3456pt", "overfull box, 15.2pt too wide, in alignment at lines 10--20",
        "LaTeX error: Undefined control sequence.", "undefined references"]


def test_warnings_broken_across_log_lines_are_found():
    long = ("LaTeX Warning: Reference `fig:a-label-long-enough-to-be-broken-by-tex-across-two-lines' on page 7 "
            "undefined on input line 123.")
    log = CLEAN + _wrapped(long) + "\n"
    assert len(long) > texlog.MAX_PRINT_LINE
    assert texlog.problems(log) == ["undefined reference fig:a-label-long-enough-to-be-broken-by-tex-across-two-lines"]


def test_main_exit_status(tmp_path, capsys):
    ok, bad = tmp_path / "ok.log", tmp_path / "bad.log"
    ok.write_text(CLEAN)
    bad.write_text(CLEAN + "LaTeX Warning: Citation `x' on page 1 undefined on input line 3.\n")
    assert texlog.main([str(ok)]) == 0
    assert texlog.main([str(bad)]) == 1
    assert "undefined citation x" in capsys.readouterr().err
