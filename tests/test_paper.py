"""The replication article builds from the smoke run, with no LaTeX error, undefined reference, citation or macro
and no float too large for the page; a smoke run never touches the full run's paper sources."""

from __future__ import annotations

import os
import shutil

import pytest

from railhunt import article, texlog

from .workflow_utils import snakemake

pytestmark = pytest.mark.workflow


def test_paper_sources_are_per_run(smoke_dir):
    gen = smoke_dir / "paper" / "generated"
    assert sorted(p.name for p in gen.iterdir()) == ["smoke"]  # nothing written for the full run ("paper")
    for name in article.SOURCES:
        assert (gen / "smoke" / f"{name}.tex").stat().st_size > 50, name
    numbers = (gen / "smoke" / "numbers.tex").read_text()
    # every macro the article's text quotes is defined (an undefined one is a LaTeX error too; this names it)
    import re

    from railhunt import paths

    used = set(re.findall(r"\\(rh[A-Za-z]+)", (paths.REPO / "paper" / "ms.tex").read_text()))
    defined = set(re.findall(r"\\newcommand\{\\(rh[A-Za-z]+)\}", numbers)) | {"rhGenerated", "rhRunName"}
    assert used <= defined, sorted(used - defined)


def test_the_article_builds_from_the_smoke_run(smoke_dir):
    if shutil.which("latexmk") is None:
        if os.environ.get("RAILHUNT_REQUIRE_TEX"):
            pytest.fail("RAILHUNT_REQUIRE_TEX is set but latexmk is not installed")
        pytest.skip("no TeX installation (latexmk); CI installs it and builds the article")
    snakemake(smoke_dir, "paper")
    build = smoke_dir / "paper" / "build" / "smoke"
    assert (build / "ms.pdf").stat().st_size > 100_000
    log = (build / "ms.log").read_text(errors="replace")
    assert texlog.problems(log) == []
    assert "Output written on" in log
