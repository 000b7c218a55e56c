"""Config: the shipped file, provenance tags, overlays, and the one-line errors for bad input."""

from __future__ import annotations

import copy
import math
import re

import numpy as np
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


def test_the_quick_overlay_leaves_out_order_3_and_the_identification_only(cfg):
    quick = config.load(overlays=[paths.CONFIG_DIR / "quick.yaml"])
    assert cfg["branches"]["orders"] == [1, 2, 3] and cfg["identify"]["report"] is True  # the full run's
    assert quick["branches"]["orders"] == [1, 2] and quick["identify"]["report"] is False
    for key in set(cfg) - {"branches", "identify"}:
        assert quick[key] == cfg[key], key
    assert {k: v for k, v in quick["branches"].items() if k != "orders"} == \
        {k: v for k, v in cfg["branches"].items() if k != "orders"}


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
    (_set(["linear", "rootlocus_kmh", "stop"], 40.0),
     "linear.rootlocus_kmh.stop = 40.0: must exceed linear.rootlocus_kmh.start = 50.0"),
    (_set(["linear", "tol_kmh"], -0.01), "linear.tol_kmh = -0.01: must be > 0"),
    (_set(["linear", "equilibrium_max_iter"], 2.5), "linear.equilibrium_max_iter = 2.5: must be of type integer"),
    (_set(["linear", "grid"], 1), "linear: unknown key 'grid'"),
    (_set(["calibration", "k_bracket"], [1.0, 0.5]), "calibration.k_bracket = [1.0, 0.5]: must be increasing"),
    (_set(["calibration", "k_bracket"], [0.5]), "calibration.k_bracket = [0.5]: must have at least 2 item(s)"),
    (_set(["calibration", "case"], "III"), "calibration.case = 'III': not defined under 'cases'"),
    (_set(["calibration", "creep"], "kalker"), "calibration.creep = 'kalker': must be one of"),
    (_set(["analysis", "cases"], ["I", "III"]), "analysis.cases[1] = 'III': not defined under 'cases'"),
    (_set(["analysis", "creep_laws"], ["polach"]), "analysis.creep_laws[0] = 'polach': must be one of"),
    (_set(["run"], "my run"), "run: 'my run' is not allowed: run name: letters, digits, _ and -"),
    (_del(["calibration"]), "(top level): missing required key 'calibration'"),
    (_set(["extra_section"], {}), "(top level): unknown key 'extra_section'"),
    (_set(["linear", "equilibrium_max_iter"], 20.0), "linear.equilibrium_max_iter = 20.0: must be of type integer"),
    # cross-key checks: grids, pairs, names, implied speeds, step orders
    (_set(["expansion", "modes_kmh"], {"start": 760.0, "stop": 240.0, "step": 2.0}),
     "expansion.modes_kmh.stop = 240.0: must exceed expansion.modes_kmh.start = 760.0"),
    (_set(["expansion", "modes_kmh", "step"], 600.0),
     "expansion.modes_kmh.step = 600.0: must not exceed the grid's span"),
    (_set(["linear", "rootlocus_kmh", "step"], 1e-3), "linear.rootlocus_kmh.step = 0.001: gives 750001 speeds"),
    (_set(["expansion", "modes_kmh", "stop"], 700.0),
     "expansion.modes_kmh = {'start': 240.0, 'stop': 700.0, 'step': 2.0}: "
     "speeds 240-700 km/h must extend beyond branches.v_range_kmh"),
    (_set(["orbits", "speed_window_kmh"], [100.0, -200.0]),
     "orbits.speed_window_kmh = [100.0, -200.0]: must be increasing"),
    (_set(["orbits", "speed_window_kmh"], [10.0, 100.0]),
     "orbits.speed_window_kmh = [10.0, 100.0]: must contain the linear critical speed"),
    (_set(["orbits", "simulation", "offset_kmh"], 150.0), "orbits.simulation.offset_kmh = 150.0: must lie inside "
                                                          "orbits.speed_window_kmh"),
    (_set(["orbits", "hopf_amplitude_m"], 1e-4),
     "orbits.hopf_amplitude_m = 0.0001: must lie between orbits.amplitude_min_m"),
    (_set(["orbits", "continuation", "ds"], 5.0),
     "orbits.continuation.ds = 5.0: must lie in [orbits.continuation.ds_min, orbits.continuation.ds_max]"),
    (_set(["branches", "v_range_kmh"], [750.0, 250.0]), "branches.v_range_kmh = [750.0, 250.0]: must be increasing"),
    (_set(["branches", "orders"], [1, 2, 2]), "branches.orders = [1, 2, 2]: must not repeat an item"),
    (_set(["branches", "orders"], [2, 3]), "branches.orders = [2, 3]: must include 1 and 2"),
    (lambda c: (_set(["branches", "orders"], [1, 2])(c), _set(["validate", "order"], 3)(c)),
     "validate.order = 3: not among branches.orders = [1, 2]"),
    (_set(["validate", "sample_step_kmh"], 900.0), "validate.sample_step_kmh = 900.0: no multiple of it lies in"),
    (_set(["validate", "table1", "speeds_kmh"], [525.5, 700.0]),
     "validate.table1.speeds_kmh[1] = 700.0: must lie inside validate.table1.paper_range_kmh = [480.0, 641.0]"),
    (_set(["validate", "table1", "case"], "III"), "validate.table1.case = 'III': not among analysis.cases"),
    (_set(["simulate", "runs", "below20_small", "offset_kmh"], -900.0),
     "simulate.runs.below20_small.offset_kmh = -900.0: hopf + offset must be a speed in (0, 2000] km/h for every "
     "hunting speed on linear.rootlocus_kmh (50-800 km/h): allowed -50 <= offset <= 1200"),
    (_set(["simulate", "runs", "v525", "offset_kmh"], -600.0),
     "simulate.runs.v525.offset_kmh = -600.0: speed_kmh + offset = -74.5 km/h must lie in (0, 2000]"),
    (_set(["simulate", "figure04", "run"], "nope"), "simulate.figure04.run = 'nope': not among simulate.runs"),
    (_set(["simulate", "cycle", "chunk_s"], 500.0),
     "simulate.cycle.chunk_s = 500.0: must not exceed simulate.cycle.t_max_s"),
    (_set(["simulate", "dt_s"], 1e-9), "simulate.dt_s = 1e-09: must be >= 1e-05"),
    (_set(["ramp", "v_floor_kmh"], 150.0), "ramp.v_floor_kmh = 150.0: must not exceed the lowest ramp start"),
    (_set(["calibration", "target_kmh"], 900.0),
     "calibration.target_kmh = 900.0: must lie inside linear.rootlocus_kmh"),
    (_set(["expansion", "fig3", "t_end_s"], 0.05),
     "expansion.fig3.dt_slow_s = 0.1: must not exceed expansion.fig3.t_end_s"),
    (_set(["study", "x", "values"], [0.02, 0.02]), "study.x.values[1] = 0.02: must exceed study.x.values[0] = 0.02"),
    (_set(["study", "x", "values"], [0.02, 1.5]),
     "study.x.values[1] = 1.5: parameters.conicity.value = 1.5: must be < 1 (wheel conicity lambda (1))"),
    (_set(["study", "y", "values"], [-1.0, 1.0]), "study.y.values[0] = -1.0: cases.I.C_sx.value = -1.0: must be >= 0"),
    (_set(["study", "x", "key"], "description"), "study.x.key = 'description': not a parameter of the config"),
    (_set(["study", "x", "key"], "N_0"), "study.x.key = 'N_0': a derived value cannot be varied"),
    (_set(["study", "y", "key"], "conicity"), "study.y.key = 'conicity': must differ from study.x.key"),
    # initial states: kind, keys and names from the DOF table
    (_set(["simulate", "runs", "v525", "initial"], {"kind": "file"}),
     "simulate.runs.v525.initial: kind file needs 'path'"),
    (_set(["simulate", "runs", "v525", "initial"], {"kind": "perturb", "y_w13": 1e-3}),
     "simulate.runs.v525.initial.y_w13 = 0.001: not a state name; allowed: <coordinate>_<body> with "
     "y/z/psi/phi/gamma of c, t1, t2; y/z/psi/phi of w11, w12, w21, w22 (e.g. y_w11)"),
    (_set(["simulate", "runs", "v525", "initial"], {"kind": "perturb", "gamma_w11": 1e-3}),
     "simulate.runs.v525.initial.gamma_w11 = 0.001: not a state name"),
    (_set(["simulate", "runs", "v525", "initial"], {"kind": "perturb", "perturb_m": 1e-3}),
     "simulate.runs.v525.initial.perturb_m = 0.001: a key of kind cycle, not of kind perturb"),
    (_set(["simulate", "runs", "hopf", "initial"], {"kind": "cycle", "y_w11": 1e-3}),
     "simulate.runs.hopf.initial.y_w11 = 0.001: a state offset (kind perturb); kind cycle takes perturb_m"),
    (_set(["simulate", "runs", "hopf", "initial"], {"kind": "jump"}),
     "simulate.runs.hopf.initial.kind = 'jump': must be one of"),
    (_set(["simulate", "runs", "hopf", "speed_kmh"], "fast"),
     "simulate.runs.hopf.speed_kmh = 'fast': must be a number > 0 and <= 2000 or 'hopf'"),
    (_set(["parameters", "N_0", "value"], "derivd"), "parameters.N_0.value = 'derivd': must be a number or 'derived'"),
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


# --------------------------------------------------------------------------- initial-state files
def _file_run(cfg, path, key=None):
    bad = copy.deepcopy(cfg)
    init = {"kind": "file", "path": str(path)}
    if key:
        init["key"] = key
    bad["simulate"]["runs"]["v525"]["initial"] = init
    return bad


def test_initial_state_files_are_checked_up_front(cfg, tmp_path):
    from railhunt import dofs

    x = np.linspace(-1e-3, 1e-3, dofs.N_STATES)
    where = "simulate.runs.v525.initial.path"
    cases = {
        "missing.npz": (None, "no such file"),
        "short.npz": (dict(x0=x[:-1]), "array 'x0' has shape (61,); a state is 62 values in the order of "
                                       "railhunt.dofs.STATE_NAMES (y_c, ..., d_phi_w22)"),
        "other_key.npz": (dict(state=x), "no array 'x0' (the file has state; set initial.key)"),
        "nan.npz": (dict(x0=np.where(np.arange(x.size) == 40, np.nan, x)),
                    f"{dofs.STATE_NAMES[40]} = nan is not finite"),
        "text.npz": ("not an npz", "not a readable .npz file"),
        "strings.npz": (dict(x0=np.array(["a"] * dofs.N_STATES)), "holds <U1 values, not numbers"),
        "shuffled.npz": (dict(x0=x, state_names=np.array(dofs.STATE_NAMES[1:] + dofs.STATE_NAMES[:1])),
                         "state_names is in another order ('z_c' at position 0, where railhunt.dofs.STATE_NAMES has "
                         "'y_c')"),
        "renamed.npz": (dict(x0=x, state_names=np.array(["y_w13"] + list(dofs.STATE_NAMES[1:]))),
                        "state_names has 'y_w13', not a state name; allowed: <coordinate>_<body>"),
    }
    for name, (content, message) in cases.items():
        f = tmp_path / name
        if isinstance(content, dict):
            np.savez(f, **content)
        elif content is not None:
            f.write_text(content)
        with pytest.raises(ConfigError) as err:
            config.validate(_file_run(cfg, f))
        text = str(err.value)
        assert text.startswith(f"config error: {where} = '{f}': ") and message in text and "\n" not in text, name
    # a file written by the simulate stage (x_final beside state_names) is a valid start
    np.savez(tmp_path / "sim.npz", x_final=x, state_names=np.array(dofs.STATE_NAMES))
    good = config.validate(_file_run(cfg, tmp_path / "sim.npz", key="x_final"))
    assert good["simulate"]["runs"]["v525"]["initial"]["key"] == "x_final"


# --------------------------------------------------------------------------- layers: overlays and whole configs
def test_a_whole_copy_is_checked_on_its_own(tmp_path):
    """A copy of config.yaml says `complete: true`: a key deleted from it is an error, never refilled."""
    text = paths.DEFAULT_CONFIG.read_text()
    copy_ = tmp_path / "mine.yaml"
    copy_.write_text("\n".join(ln for ln in text.splitlines() if not ln.startswith("  K_py:")))
    with pytest.raises(ConfigError, match=r"^config error: parameters: missing required key 'K_py' \[in .*mine.yaml, "
                                          r"checked as a whole config: nothing is filled in from other files\]$"):
        config.layered([copy_])
    # the same file as an overlay (without the line that makes it whole) takes K_py from config/config.yaml
    overlay = tmp_path / "overlay.yaml"
    overlay.write_text(copy_.read_text().replace("complete: true", ""))
    lay = config.layered([overlay])
    assert lay.sources[("parameters", "K_py", "value")] == "config/config.yaml"
    assert lay.sources[("parameters", "K_px", "value")] == str(overlay)
    # and a file given to the command line as the config is whole whatever it says
    with pytest.raises(ConfigError, match="missing required key 'K_py'"):
        config.load(overlay)


def test_a_whole_config_replaces_what_came_before(tmp_path):
    raw = config.read_yaml(paths.DEFAULT_CONFIG)
    raw["simulate"]["runs"] = {"v525": raw["simulate"]["runs"]["v525"]}  # an overlay could never remove a run
    raw["simulate"]["figure04"]["run"] = "v525"
    mine = tmp_path / "mine.yaml"
    mine.write_text(yaml.safe_dump(raw, sort_keys=False))
    lay = config.layered([paths.CONFIG_DIR / "smoke.yaml", mine])
    assert list(lay.config["simulate"]["runs"]) == ["v525"] and lay.config["run"] == "paper"
    assert lay.layers == [("config/config.yaml", f"replaced by {mine}"), ("config/smoke.yaml", f"replaced by {mine}"),
                          (str(mine), "complete")]
    assert set(lay.sources.values()) == {str(mine)}


def test_sources_of_an_overlay_and_of_command_line_values():
    lay = config.layered([paths.CONFIG_DIR / "smoke.yaml"], overrides={"ramp": {"hold_s": 30.0}})
    src = lay.sources
    assert src[("run",)] == "config/smoke.yaml" and src[("parameters", "m_c", "value")] == "config/config.yaml"
    assert src[("ramp", "hold_s")] == "--config" and lay.config["ramp"]["hold_s"] == 30.0
    assert ("simulate", "dt_s") in src and ("branches", "switch_ratio") not in src  # filled from the schema
    lines = lay.lines()
    assert any(re.match(r'run = "smoke" +# config/smoke.yaml$', ln) for ln in lines)
    assert any(re.match(r"branches.switch_ratio = 3.0 +# schema default$", ln) for ln in lines)
    assert lay.header() == ("effective config: config/config.yaml (base), then config/smoke.yaml (overlay), "
                            "then --config (overlay)")
    only = lay.lines(only_overlaid=True)
    assert only and all("config/config.yaml" not in ln and "schema default" not in ln for ln in only)


def test_an_overlay_cannot_stand_alone():
    with pytest.raises(ConfigError, match=r"config/smoke.yaml: the first config file must be whole \(complete: true\)"):
        config.layered([paths.CONFIG_DIR / "smoke.yaml"], base=None)


def test_broken_yaml_names_file_line_and_column(tmp_path):
    cases = {
        "flow.yaml": ("run: paper\nparameters:\n  m_c: {value: 1\n  K_py: 2\n",
                      ":4:7: not valid YAML: while parsing a flow mapping (line 3, column 8): "
                      "did not find expected ',' or '}'"),
        "tab.yaml": ("run: paper\n\tlinear: 1\n",
                     ":2:1: not valid YAML: while scanning a plain scalar (line 1, column 6): "
                     "found a tab character that violates indentation"),
        "dup.yaml": ("ramp:\n  hold_s: 1.0\n  hold_s: 2.0\n",
                     ":3:3: not valid YAML: duplicate key 'hold_s' (first given on line 2)"),
    }
    for name, (text, message) in cases.items():
        f = tmp_path / name
        f.write_text(text)
        with pytest.raises(ConfigError) as err:
            config.read_yaml(f)
        assert str(err.value) == f"config error: {f}{message}", name
