"""docs/equations.md is written from the symbolic model and must be current."""

from __future__ import annotations

import pytest

from railhunt.model import equations

pytestmark = pytest.mark.slow  # excluded from `make test-fast`


def test_equations_page_is_current():
    """Fails after a model change until `python -m railhunt.model.equations` (or `make equations`) is rerun."""
    assert equations.PATH.read_text() == equations.render(), "docs/equations.md is stale: run make equations"


def test_equations_page_covers_every_generalised_force_and_element():
    text = equations.PATH.read_text()
    from railhunt import dofs
    from railhunt.model import symbolic as S

    for n in dofs.Q_NAMES:
        assert f"Q({n}) =" in text, n
    for el in S.suspension_elements():
        assert f"| `{el.name}` |" in text, el.name
    for eq in [f"A.{k}" for k in range(1, 15)] + ["A.26", "A.33", "A.34", "A.35", "A.36", "A.41"]:
        assert f"{eq}" in text, eq
