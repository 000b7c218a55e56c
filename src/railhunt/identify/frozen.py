"""The frozen identified vehicles: ``config/identified/<name>.yaml``, one overlay per run of ``identify.runs``.

An identified vehicle is the vehicle the fit saw: the fitted values (tagged ``ident``) and every other value the
linear critical speeds depend on, as the fit had them, the case dampings included. So an edit of the config's
parameters or cases (a Case II damping, a printed mass) leaves the identified vehicles as they were fitted, still
giving the fitted speeds; to follow an edit, refit (``snakemake identify_fit``) and freeze the new overlays.
Only the flange's values, which no linear critical speed depends on (:data:`SHARED`), come from the config.

An overlay holds ``run: <name>``, ``parameters`` (every key but the shared ones) and ``cases`` (every damping of
every case of the config); it is merged over the config and validated like any config, so every identified
vehicle is inside the schema's physical ranges. Kept light (no model, no numerics): the workflow reads it while
it builds the job graph.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

from .. import config as rh_config
from ..params import ConfigError

#: The parameters no linear critical speed depends on, so no fit to critical speeds can see them: the flange's
#: (it acts beyond the clearance, and the equilibrium is centred). An identified vehicle takes them from the
#: config, like every run (tests/test_identify.py checks that they leave every linear critical speed unchanged).
#: The creep saturation mu is not one of them: the heuristic law's critical speeds depend on it.
SHARED = ("K_ry", "delta", "flange_width")

_HINT = "(`snakemake identify_fit` writes complete candidates to results/<run>/identify/overlays/)"


def read_overlay(directory: Path | str, name: str) -> dict:
    """The overlay of run ``name``, checked for its form; ``ConfigError`` names the file and what is wrong."""
    path = Path(directory) / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"config error: identify.runs: {name!r} has no overlay {path} {_HINT}")
    overlay = rh_config.read_yaml(path)
    if overlay.get("run") != name or set(overlay) - {"run", "parameters", "cases"}:
        raise ConfigError(f"{path}: an identified overlay holds `run: {name}`, `parameters` and `cases` only, "
                          f"got keys {sorted(overlay)}")
    return overlay


def _check_complete(path: Path, overlay: Mapping, cfg: Mapping) -> None:
    """Every frozen value present and no shared one: a missing value would silently be the config's."""
    pars = overlay.get("parameters") or {}
    missing = [k for k in cfg["parameters"] if k not in SHARED and k not in pars]
    if missing:
        raise ConfigError(f"{path}: parameters: no {', '.join(missing)}: an identified vehicle holds every "
                          f"parameter but {', '.join(SHARED)} {_HINT}")
    shared = [k for k in pars if k in SHARED]
    if shared:
        raise ConfigError(f"{path}: parameters.{shared[0]}: no linear critical speed depends on it, so no fit "
                          "identifies it; it is the config's for every run")
    cases = overlay.get("cases") or {}
    for c, entries in cfg["cases"].items():
        gone = [k for k in entries if k != "description" and k not in (cases.get(c) or {})]
        if gone:
            raise ConfigError(f"{path}: cases.{c}: no {', '.join(gone)}: an identified vehicle holds the dampings "
                              f"of every case {_HINT}")


def identified_vehicles(cfg: Mapping, directory: Path | str) -> dict[str, dict]:
    """``{name: {"parameters": ..., "cases": ...}}`` of every run in ``cfg["identify"]["runs"]``, each validated."""
    out = {}
    for name in cfg["identify"]["runs"]:
        overlay = read_overlay(directory, name)
        _check_complete(Path(directory) / f"{name}.yaml", overlay, cfg)
        try:
            merged = rh_config.validate(rh_config.deep_merge(cfg, overlay))
        except ConfigError as e:
            raise ConfigError(f"identify.runs: {name}: {e}") from None
        out[name] = {"parameters": merged["parameters"], "cases": merged["cases"]}
    return out


def differences(vehicle: Mapping, cfg: Mapping, fitted=()) -> list[dict]:
    """The frozen values of ``vehicle`` other than ``fitted`` that the config now has otherwise.

    Returns ``[{"key": "cases.II.C_sx", "frozen": 10000.0, "config": 12000.0}, ...]``: what an edit of the
    config changed and the identified vehicle kept (never a flange value: the vehicle has the config's).
    """
    out = []

    def compare(where, frozen: Mapping, now: Mapping):
        for k, e in frozen.items():
            if k in fitted or k == "description" or k not in now:
                continue
            a, b = e["value"], now[k]["value"]
            if a != b:
                out.append({"key": f"{where}{k}", "frozen": a, "config": b})

    compare("parameters.", vehicle["parameters"], cfg["parameters"])
    for c, entries in vehicle["cases"].items():
        compare(f"cases.{c}.", entries, cfg["cases"].get(c, {}))
    return out


def yaml_number(v, digits: int | None = None) -> str:
    """A YAML literal that reads back as the number ``v`` (to ``digits`` significant digits; None: exactly).

    PyYAML's safe loader reads ``1e+07`` and ``inf`` as strings: the mantissa always has a point, infinity is
    ``.inf``. A string (``derived``) is written as it is.
    """
    if isinstance(v, str):
        return v
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    if math.isinf(v):
        return ".inf" if v > 0 else "-.inf"
    s = repr(float(v)) if digits is None else f"{float(v):.{digits}g}"
    mantissa, e, exponent = s.partition("e")
    return (mantissa if "." in mantissa else mantissa + ".0") + e + exponent
