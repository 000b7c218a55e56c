"""Config: the shipped file, provenance tags, overlays, and the one-line errors for bad input."""

from __future__ import annotations

import copy
import math

import pytest
import yaml

from railhunt import config, params, paths
from railhunt.params import ConfigError

#: provenance tags as docs/parameters.md gives them (a sample of each kind)
EXPECTED_TAGS = {
    "m_c": "paper", "I_wy": "paper", "K_px": "zhai", "K_sz": "zhai", "C_py": "zhai", "r_0": "zhai", "L_c": "zhai",
    "a": "std", "h_G": "std", "conicity": "std", "mu": "std", "K_ry": "std", "delta": "std",
    "f_11": "derived", "K_rz": "derived", "delta_0": "derived", "N_0": "derived", "k_creep": "calib",
}


def test_shipped_config_validates_and_carries_every_tag(cfg):
    for key, tag in EXPECTED_TAGS.items():
        assert cfg["parameters"][key]["source"] == tag, key
    for case in ("I", "II"):
        for key in params.CASE_KEYS:
            assert cfg["cases"][case][key]["source"] == "paper"
    # exactly one calibrated value
    assert [k for k, e in cfg["parameters"].items() if e["source"] == "calib"] == ["k_creep"]


def test_case_dampings_as_published(cfg):
    """Sec. 6.3: 15, 200, 30, 80 kNs/m (Case I) and 450, 10, 10, 88 kNs/m (Case II)."""
    got = {c: [cfg["cases"][c][k]["value"] / 1e3 for k in params.CASE_KEYS] for c in ("I", "II")}
    assert got == {"I": [15, 200, 30, 80], "II": [450, 10, 10, 88]}


def test_every_model_parameter_comes_from_the_config(cfg):
    vals = params.resolve(cfg["parameters"], cfg["cases"]["I"])
    p = params.vector(vals)
    assert p.size == len(params.MODEL_PARAMS)
    assert vals["delta_0"] == pytest.approx(math.atan(0.025))
    assert vals["N_0"] == pytest.approx(55.9e3, rel=2e-3)
    assert vals["curv"] == 0.0


def test_smoke_overlay(cfg):
    smoke = config.load(overlays=[paths.CONFIG_DIR / "smoke.yaml"])
    assert smoke["run"] == "smoke"
    assert smoke["parameters"] == cfg["parameters"]  # an overlay changes grids, never the physics
    assert smoke["linear"]["rootlocus_kmh"]["step"] > cfg["linear"]["rootlocus_kmh"]["step"]


def test_defaults_are_filled(cfg):
    raw = config.read_yaml(paths.DEFAULT_CONFIG)
    raw["linear"].pop("tol_kmh", None)
    assert config.validate(raw)["linear"]["tol_kmh"] == 0.01


def _set(path, value):
    def mut(c):
        d = c
        for k in path[:-1]:
            d = d[k]
        d[path[-1]] = value

    return mut


def _del(path):
    def mut(c):
        d = c
        for k in path[:-1]:
            d = d[k]
        del d[path[-1]]

    return mut


BAD = [
    (_set(["parameters", "m_c", "value"], -1.0), "parameters.m_c.value = -1.0: must be > 0 (carbody mass (kg))"),
    (_set(["parameters", "m_w", "value"], 0.0), "parameters.m_w.value = 0.0: must be > 0"),
    (_set(["parameters", "conicity", "value"], 1.0), "parameters.conicity.value = 1.0: must be < 1"),
    (_set(["parameters", "conicity", "value"], 0.0), "parameters.conicity.value = 0.0: must be > 0"),
    (_set(["parameters", "K_py", "value"], -5.0e6), "parameters.K_py.value = -5000000.0: must be >= 0"),
    (_set(["parameters", "I_cz", "value"], "2e6"), "parameters.I_cz.value = '2e6': must be of type number"),
    (_set(["parameters", "a", "value"], 3.0), "parameters.a.value = 3.0: must be <= 1.5"),
    (_set(["parameters", "delta", "value"], 0.5), "parameters.delta.value = 0.5: must be <= 0.1"),
    (_set(["parameters", "mu", "value"], 0.0), "parameters.mu.value = 0.0: must be > 0"),
    (_set(["parameters", "k_creep", "value"], 20.0), "parameters.k_creep.value = 20.0: must be <= 10"),
    (_set(["parameters", "R_y", "value"], 10.0), "parameters.R_y.value = 10.0: must be >= 50"),
    (_set(["parameters", "g", "value"], None), "parameters.g.value = None: must be of type number"),
    (_set(["parameters", "k_creep", "source"], "guess"), "parameters.k_creep.source = 'guess': must be one of"),
    (_set(["parameters", "m_cc"], {"value": 1.0, "source": "std"}), "parameters: unknown key 'm_cc'"),
    (_set(["parameters", "m_c", "valeu"], 1.0), "parameters.m_c: unknown key 'valeu'"),
    (_del(["parameters", "K_rz"]), "parameters: missing required key 'K_rz'"),
    (_del(["parameters", "m_t", "source"]), "parameters.m_t: missing required key 'source'"),
    (_set(["cases", "II", "C_sx", "value"], -5), "cases.II.C_sx.value = -5: must be >= 0"),
    (_del(["cases", "I", "C_pz"]), "cases.I: missing required key 'C_pz'"),
    (_set(["cases", "I", "C_px"], {"value": 1.0, "source": "paper"}), "cases.I: unknown key 'C_px'"),
    (_set(["linear", "rootlocus_kmh", "step"], 0.0), "linear.rootlocus_kmh.step = 0.0: must be > 0"),
    (_set(["linear", "rootlocus_kmh", "start"], -10.0), "linear.rootlocus_kmh.start = -10.0: must be > 0"),
    (_set(["linear", "rootlocus_kmh", "stop"], 40.0), "linear.rootlocus_kmh: stop = 40.0 must exceed start = 50.0"),
    (_set(["linear", "tol_kmh"], -0.01), "linear.tol_kmh = -0.01: must be > 0"),
    (_set(["linear", "equilibrium_max_iter"], 2.5), "linear.equilibrium_max_iter = 2.5: must be of type integer"),
    (_set(["linear", "grid"], 1), "linear: unknown key 'grid'"),
    (_set(["calibration", "k_bracket"], [1.0, 0.5]), "calibration.k_bracket = [1.0, 0.5]: upper bound must exceed"),
    (_set(["calibration", "k_bracket"], [0.5]), "calibration.k_bracket = [0.5]: must have at least 2 item(s)"),
    (_set(["calibration", "case"], "III"), "calibration.case = 'III': not defined under 'cases'"),
    (_set(["calibration", "creep"], "kalker"), "calibration.creep = 'kalker': must be one of"),
    (_set(["analysis", "cases"], ["I", "III"]), "analysis.cases: case 'III' is not defined"),
    (_set(["analysis", "creep_laws"], ["polach"]), "analysis.creep_laws[0] = 'polach': must be one of"),
    (_set(["run"], "my run"), "run = 'my run':"),
    (_del(["calibration"]), "(top level): missing required key 'calibration'"),
    (_set(["extra_section"], {}), "(top level): unknown key 'extra_section'"),
]


@pytest.mark.parametrize("mutate, message", BAD, ids=[m for _, m in BAD])
def test_bad_input_gives_one_line_naming_key_and_value(cfg, mutate, message):
    bad = copy.deepcopy(cfg)
    mutate(bad)
    with pytest.raises(ConfigError) as err:
        config.validate(bad)
    text = str(err.value)
    assert "\n" not in text
    assert text.startswith("config error: ")
    assert message in text


def test_yaml_is_read_with_the_safe_loader(tmp_path):
    f = tmp_path / "evil.yaml"
    f.write_text("run: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        config.read_yaml(f)


def test_missing_file_and_non_mapping(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        config.read_yaml(tmp_path / "nope.yaml")
    f = tmp_path / "list.yaml"
    f.write_text(yaml.safe_dump([1, 2]))
    with pytest.raises(ConfigError, match="top level must be a mapping"):
        config.read_yaml(f)


def test_yaml_exponent_without_sign_is_caught(tmp_path, cfg):
    """PyYAML reads 10.0e6 (no exponent sign) as a string: the schema must say so, not the model."""
    raw = config.read_yaml(paths.DEFAULT_CONFIG)
    text = yaml.safe_load("x: 10.0e6")["x"]
    raw["parameters"]["K_px"]["value"] = text
    with pytest.raises(ConfigError, match="parameters.K_px.value = '10.0e6': must be of type number"):
        config.validate(raw)
