"""Command line: one number without the pipeline, and clear refusals of bad arguments."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from railhunt import paths
from railhunt.cli import main


@pytest.mark.slow
def test_linear_prints_hunting_speed_and_frequency(capsys):
    assert main(["linear", "--case", "I", "--creep", "linear"]) == 0
    out = capsys.readouterr().out
    m = re.search(r"v_cr = ([0-9.]+) km/h, Hopf frequency ([0-9.]+) Hz", out)
    assert m and float(m.group(1)) == pytest.approx(377.0, abs=0.5)
    assert 0.5 < float(m.group(2)) < 5.0


@pytest.mark.slow
def test_linear_json_and_parameter_override(capsys):
    assert main(["linear", "--case", "I", "--creep", "linear", "--json", "--set", "C_sx=100e3"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["case"] == "I" and d["v_cr_kmh"] != pytest.approx(377.0, abs=0.5)  # the override took effect


@pytest.mark.parametrize(
    "argv, message",
    [
        (["linear", "--case", "III", "--creep", "linear"], "--case 'III': not a case of the config"),
        (["linear", "--case", "I", "--creep", "linear", "--set", "k_creep=-1"],
         "parameters.k_creep.value = -1.0: must be > 0"),
        (["linear", "--case", "I", "--creep", "linear", "--set", "C_sx=-3"], "cases.I.C_sx.value = -3.0: must be >= 0"),
        (["linear", "--case", "I", "--creep", "linear", "--set", "foo=1"], "'foo' is not a parameter"),
        (["linear", "--case", "I", "--creep", "linear", "--set", "m_c=heavy"], "value 'heavy' is not a number"),
        (["linear", "--case", "I", "--creep", "linear", "--config", "/nonexistent.yaml"], "does not exist"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err


def test_bad_creep_law_is_refused_by_argparse(capsys):
    with pytest.raises(SystemExit) as e:
        main(["linear", "--case", "I", "--creep", "polach"])
    assert e.value.code == 2
    assert "invalid choice: 'polach'" in capsys.readouterr().err


def test_info(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "railhunt 0.1.0" in out and "model hash (linear creep):" in out and "cache" in out
    assert "model variant: default" in out


def test_model_switches_change_the_variant_and_its_hash(capsys):
    hashes = []
    for argv in ([], ["--model", "roll_shift=true"],
                 ["--model", "lateral_arms=printed", "--model", "roll_shift=false"]):
        assert main(["info", *argv]) == 0
        out = capsys.readouterr().out
        hashes.append(re.search(r"model hash \(linear creep\): (\w+)", out).group(1))
    assert len(set(hashes)) == 3
    assert "model variant: lateral_arms=printed" in out


@pytest.mark.slow
def test_linear_of_a_model_variant(capsys):
    """The roll shift moves the Case I hunting speed up by a fraction of a km/h (compiles the variant once)."""
    assert main(["linear", "--case", "I", "--creep", "linear", "--json", "--model", "roll_shift=true"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["model_options"]["roll_shift"] is True
    assert 377.0 + 0.2 < d["v_cr_kmh"] < 377.0 + 0.8


@pytest.mark.parametrize("argv, message", [
    (["--model", "roll_shift=maybe"], "config error: model.roll_shift = 'maybe': must be of type boolean"),
    (["--model", "lateral_arms=paper"], "config error: model.lateral_arms = 'paper': must be one of"),
    (["--model", "rollshift=true"], "config error: model: unknown key 'rollshift'"),
    (["--model", "roll_shift"], "--model 'roll_shift': expected SWITCH=VALUE"),
])
def test_bad_model_switches_exit_2_with_one_line(capsys, argv, message):
    assert main(["info", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


@pytest.mark.slow
def test_console_script_entry_point():
    exe = Path(sys.executable).parent / "railhunt"
    assert exe.exists(), "the railhunt console script is installed beside the interpreter"
    r = subprocess.run([str(exe), "--version"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("railhunt ")


def test_config_prints_every_value_and_its_file(capsys, tmp_path):
    over = tmp_path / "over.yaml"
    over.write_text("ramp:\n  hold_s: 30.0\n")
    assert main(["config", str(paths.CONFIG_DIR / "smoke.yaml"), str(over)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == (f"# effective config: config/config.yaml (base), then config/smoke.yaml (overlay), "
                      f"then {over} (overlay)")
    assert any(re.match(rf"ramp.hold_s = 30.0 +# {re.escape(str(over))}$", ln) for ln in out)
    assert any(re.match(r"ramp.rate_kmh_per_s = 2.0 +# config/smoke.yaml$", ln) for ln in out)
    assert any(re.match(r"parameters.K_py.value = 5000000.0 +# config/config.yaml$", ln) for ln in out)
    assert main(["config", "--overlaid", str(over)]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == [f"ramp.hold_s = 30.0   # {over}"]


def test_config_refuses_broken_yaml_with_file_line_and_column(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("ramp:\n  hold_s: [1.0\n")
    assert main(["config", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"config error: {bad}:3:1: not valid YAML: while parsing a flow sequence (line 2, column 11)")
    assert "\n" not in err
@pytest.mark.workflow
def test_linear_reuses_the_pipelines_model_and_says_so(smoke_linear_dir, monkeypatch, capsys):
    """After a pipeline run the command line loads that run's generated, compiled model (same model hash)."""
    from railhunt import paths

    monkeypatch.setattr(paths, "RESULTS", smoke_linear_dir / "results")
    assert main(["linear", "--case", "I", "--creep", "linear"]) == 0
    err = capsys.readouterr().err
    assert (f"using the pipeline's generated linear-creep model in "
            f"{smoke_linear_dir / 'results/smoke/model/linear'}") in err
    assert "generating" not in err and "compiling" not in err  # the pipeline's numba cache is warm


def test_first_use_says_what_it_does(model_linear, tmp_path, monkeypatch):
    """No pipeline run and an empty cache: the loader says that it generates and then compiles the model."""
    import shutil

    from railhunt.model import compiled

    monkeypatch.setenv("RAILHUNT_CACHE", str(tmp_path))
    calls = []

    def fake_generate(creep, directory, options=None):  # the real one takes 20-35 s; the control flow is what is tested
        calls.append(directory)
        shutil.copytree(model_linear.path, directory, ignore=shutil.ignore_patterns("__pycache__"))

    monkeypatch.setattr(compiled, "generate", fake_generate)
    said = []
    m = compiled.load("linear", results=tmp_path / "no-results", say=said.append)
    assert calls and m.path == calls[0]
    assert said[0].startswith("generating the linear-creep model from its symbolic derivation")
    assert said[1].startswith("compiling the linear-creep model with numba (first use only")
    said.clear()
    compiled.load("linear", results=tmp_path / "no-results", say=said.append)
    assert said == [] or not said[0].startswith("generating")  # the second call finds the generated code
