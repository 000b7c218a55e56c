"""Stage settings: one strict constructor per class, and field defaults equal to the shipped config's values."""

from __future__ import annotations

from dataclasses import dataclass, fields

import pytest

from railhunt import branches, config, settings, validate
from railhunt.crosscheck.driver import AutoSettings
from railhunt.identify.stage import IdentifySettings
from railhunt.params import ConfigError
from railhunt.simulate.limitcycle import CycleSettings
from railhunt.simulate.section import integration_section
from railhunt.simulate.ramp import RampSettings


@pytest.fixture(scope="module")
def shipped():
    return config.load()


def _from_shipped(cfg):
    """Each stage's settings class and the instance the pipeline builds from the shipped config."""
    return [
        (CycleSettings, CycleSettings.from_config(integration_section(cfg["simulate"]))),
        (RampSettings, RampSettings.from_config(cfg["ramp"])),
        (validate.ValidateSettings, validate.ValidateSettings.from_config(cfg["validate"])),
        # as workflow/rules/common.smk builds it: with the physical limit of the simulate section
        (branches.BranchSettings, branches.BranchSettings.from_config(
            {**cfg["branches"], "y_limit_delta": cfg["simulate"]["y_limit_delta"]}, cfg["expansion"])),
        (AutoSettings, AutoSettings.from_config(cfg["crosscheck"]["auto"])),
    ]


def test_defaults_are_the_shipped_config(shipped):
    """A class built from its defaults runs what the pipeline runs (the ramp rate once drifted 10x)."""
    for cls, built in _from_shipped(shipped):
        default = cls()
        drift = {f.name: (getattr(default, f.name), getattr(built, f.name)) for f in fields(cls)
                 if getattr(default, f.name) != getattr(built, f.name)}
        assert not drift, f"{cls.__module__}.{cls.__qualname__}: default != config/config.yaml for {drift}"


def test_every_config_key_reaches_a_field(shipped):
    """Changing any key of a section changes the built settings (no key is read and dropped)."""
    sections = {"ramp": (RampSettings, shipped["ramp"], ()),
                "crosscheck.auto": (AutoSettings, shipped["crosscheck"]["auto"], ())}
    for where, (cls, section, _) in sections.items():
        base = cls.from_config(section)
        for key, value in section.items():
            bumped = cls.from_config({**section, key: value * 2})
            assert bumped != base, f"{where}.{key} is not used"


@pytest.mark.parametrize("build, section, key, where", [
    (RampSettings.from_config, "ramp", "rate_kmh_per_sec", "ramp"),
    (validate.ValidateSettings.from_config, "validate", "stay_tol", "validate"),
    (lambda s: branches.BranchSettings.from_config(s), "branches", "max_step", "branches"),
    (lambda s: AutoSettings.from_config(s), ("crosscheck", "auto"), "ntst_", "crosscheck.auto"),
    (lambda s: CycleSettings.from_config(integration_section(s)), "simulate", "dt", "simulate"),
    (IdentifySettings.from_config, "identify", "n_start", "identify"),
])
def test_unknown_key_is_one_line_naming_it(shipped, build, section, key, where):
    sec = shipped
    for part in (section if isinstance(section, tuple) else (section,)):
        sec = sec[part]
    with pytest.raises(ConfigError, match=rf"^{where}\.{key} = 1: unknown setting \(known: .*\)$"):
        build({**sec, key: 1})


def test_missing_key_is_one_line_naming_it(shipped):
    """A class without defaults (the identification's) names the missing key by its config name."""
    sec = {k: v for k, v in shipped["identify"].items() if k not in ("window_kmh", "seed")}
    with pytest.raises(ConfigError, match=r"^identify: missing setting\(s\) seed, window_kmh$"):
        IdentifySettings.from_config(sec)


def test_unknown_cycle_key_names_the_subsection(shipped):
    sim = integration_section(shipped["simulate"])
    with pytest.raises(ConfigError, match=r"^simulate\.cycle\.t_max = 1: unknown setting"):
        CycleSettings.from_config({**sim, "cycle": {**sim["cycle"], "t_max": 1}})


def test_from_section_renames_skips_and_freezes_lists():
    @dataclass(frozen=True)
    class S:
        dt: float = 1.0
        grid: tuple = ()

    s = settings.from_section(S, {"dt_s": 0.5, "grid": [1, 2], "other": 3}, "x", rename={"dt_s": "dt"},
                              skip=("other",))
    assert s == S(dt=0.5, grid=(1, 2))
    with pytest.raises(ConfigError, match=r"^x\.dt = 2: unknown setting \(known: dt_s, grid\)$"):
        settings.from_section(S, {"dt": 2}, "x", rename={"dt_s": "dt"})
