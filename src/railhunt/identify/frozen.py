"""The frozen identified vehicles: ``config/identified/<name>.yaml``, one overlay per run of ``identify.runs``.

An overlay holds ``run: <name>`` and the fitted entries of ``parameters`` only (tagged ``ident``); it is merged
over the run's config and validated like any config, so every identified vehicle is inside the schema's physical
ranges. Kept light (no model, no numerics): the workflow reads it while it builds the job graph.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from .. import config as rh_config
from ..params import ConfigError


def read_overlay(directory: Path | str, name: str) -> dict:
    """The overlay of run ``name``, checked for its form; ``ConfigError`` names the file and what is wrong."""
    path = Path(directory) / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"config error: identify.runs: {name!r} has no overlay {path} (`snakemake identify_fit` "
                          "writes candidates to results/<run>/identify/overlays/)")
    overlay = rh_config.read_yaml(path)
    if overlay.get("run") != name or set(overlay) - {"run", "parameters"}:
        raise ConfigError(f"{path}: an identified overlay holds `run: {name}` and `parameters` only, "
                          f"got keys {sorted(overlay)}")
    return overlay


def identified_parameters(cfg: Mapping, directory: Path | str) -> dict[str, dict]:
    """``{name: parameters section}`` of every run in ``cfg["identify"]["runs"]``, each validated."""
    out = {}
    for name in cfg["identify"]["runs"]:
        overlay = read_overlay(directory, name)
        try:
            out[name] = rh_config.validate(rh_config.deep_merge(cfg, overlay))["parameters"]
        except ConfigError as e:
            raise ConfigError(f"identify.runs: {name}: {e}") from None
    return out
