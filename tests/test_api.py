"""The public API (railhunt.api) and its worked example in docs/api.md."""

from __future__ import annotations

import contextlib
import io
import re

import numpy as np
import pytest

from railhunt import api, paths
from railhunt.params import ConfigError


def test_parameters_apply_changes_through_the_schema(cfg):
    p0 = api.parameters(cfg, "II")
    p1 = api.parameters(cfg, "II", C_sx=20e3)
    from railhunt.params import P_INDEX

    assert p1[P_INDEX["C_sx"]] == 20e3 and p0[P_INDEX["C_sx"]] == 10e3
    assert np.array_equal(np.delete(p0, P_INDEX["C_sx"]), np.delete(p1, P_INDEX["C_sx"]))
    assert cfg["cases"]["II"]["C_sx"]["value"] == 10e3  # the config itself is untouched
    with pytest.raises(ConfigError, match="not a parameter of the config"):
        api.parameters(cfg, "II", K_nope=1.0)
    with pytest.raises(ConfigError, match="K_px"):
        api.parameters(cfg, "II", K_px=-1.0)  # out of the schema's range
    with pytest.raises(ConfigError, match="'III'"):
        api.parameters(cfg, "III")


@pytest.mark.slow
def test_linear_is_the_linear_stage(cfg, model_linear):
    """The API's linear stage gives the baseline's hunting speed (Case II, linear creep: 352.57 km/h)."""
    lin = api.linear(api.model("linear", cfg), api.parameters(cfg, "II"), cfg)
    assert lin["summary"]["v_cr_kmh"] == pytest.approx(352.57, abs=0.01)
    assert lin["summary"]["f_hopf_hz"] == pytest.approx(2.1663, abs=1e-3)


def _example() -> str:
    text = (paths.REPO / "docs" / "api.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1
    return blocks[0]


@pytest.mark.slow
def test_the_worked_example_runs_and_says_what_it_promises(model_linear):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(_example(), "docs/api.md", "exec"), {})
    lines = out.getvalue().splitlines()
    assert [ln.split(":")[0] for ln in lines] == ["baseline", "2 x K_px"]
    got = [tuple(float(x) for x in re.findall(r"= ([0-9.]+) km/h", ln)) for ln in lines]
    (vcr0, vnl0), (vcr1, vnl1) = got
    assert vcr0 == pytest.approx(352.57, abs=0.01)  # the baseline's linear stage
    assert vnl0 < vcr0 and vnl1 < vcr1  # a subcritical Hopf point in both: the fold of cycles lies below it
    assert abs(vcr1 - vcr0) > 1.0  # the stiffer primary suspension moves the hunting speed
