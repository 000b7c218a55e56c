"""Model variants of the pipeline (config sections ``model`` and ``variants``).

A variant is a set of model switches (:class:`.model.options.ModelOptions`, on top of the config's ``model``)
and parameter overrides. Each variant runs the linear and orbits stages for every case and creep law with a
generated model of its own, keyed by :meth:`ModelOptions.key`; the table (:mod:`.variants_table`) sets them
beside the baseline, the run's own results. :func:`high_conicity` is the check of the contact modes at
conicities far above the shipped one, where the printed contact (A.34) goes unstable.
"""

from __future__ import annotations

import copy

import numpy as np

from . import config as rh_config
from . import params
from .model.options import ModelOptions
from .params import ConfigError

BASELINE = "baseline"


def options(cfg: dict, name: str) -> ModelOptions:
    """Model options of a variant (``"baseline"``: the config's ``model`` section)."""
    base = dict(cfg.get("model", {}))
    if name == BASELINE:
        return ModelOptions.from_config(base)
    return ModelOptions.from_config({**base, **_run(cfg, name).get("model", {})})


def _run(cfg: dict, name: str) -> dict:
    runs = cfg.get("variants", {}).get("runs", {})
    if name not in runs:
        raise ConfigError(f"variants.runs: unknown variant {name!r} (defined: {', '.join(runs) or 'none'})")
    return runs[name]


def label(cfg: dict, name: str) -> str:
    if name == BASELINE:
        o = options(cfg, BASELINE)
        return "baseline" if o.is_default else f"baseline ({o.key()})"
    return _run(cfg, name).get("label", name)


def variant_config(cfg: dict, name: str) -> dict:
    """The config of a variant: its parameter overrides applied, validated again (same range checks)."""
    out = copy.deepcopy(cfg)
    if name == BASELINE:
        return out
    del out["variants"]  # a variant's config has no variants of its own
    for key, value in _run(cfg, name).get("parameters", {}).items():
        placed = False
        for case in out["cases"].values():
            if key in case:
                case[key] = dict(case[key], value=value)
                placed = True
        if key in out["parameters"]:
            out["parameters"][key] = dict(out["parameters"][key], value=value)
            placed = True
        if not placed:
            raise ConfigError(f"config error: variants.runs.{name}.parameters.{key}: not a parameter of the config")
    out["model"] = options(cfg, name).as_dict()
    try:
        return rh_config.validate(out)
    except ConfigError as e:
        raise ConfigError(f"config error: variants.runs.{name}: {str(e).removeprefix('config error: ')}") from None


def case_parameters(cfg: dict, name: str, case: str) -> dict:
    """Resolved parameter values of one case in a variant."""
    vc = variant_config(cfg, name)
    return params.resolve(vc["parameters"], vc["cases"][case])


def model_keys(cfg: dict) -> dict[str, ModelOptions]:
    """Every model a variant needs that the run's own model stage does not build, by key."""
    base = options(cfg, BASELINE)
    out = {}
    for name in cfg.get("variants", {}).get("runs", {}):
        o = options(cfg, name)
        if o != base:
            out[o.key()] = o
    return out


def check(cfg: dict) -> None:
    """Cross-key checks of the ``variants`` section (one-line errors, before any stage runs)."""
    var = cfg.get("variants")
    if not var:
        return
    for name in var["runs"]:
        variant_config(cfg, name)
    for name in var["high_conicity"]["runs"]:
        if name not in var["runs"]:
            raise ConfigError(f"config error: variants.high_conicity.runs: {name!r} is not a variant of variants.runs")


def high_conicity(model, values: dict, conicities, grid_kmh, eq_kw: dict | None = None,
                  min_frequency_hz: float = 0.0) -> list[dict]:
    """Largest real part of the eigenvalues of the linearised model over a speed grid, per conicity.

    ``values`` are the resolved parameters (``delta_0`` follows the conicity). Each row gives the largest
    real part (1/s) among the eigenvalues of frequency ``min_frequency_hz`` and above (the wheel-rail contact
    modes, ~190 Hz, when it is 50 Hz), the frequency (Hz) of that eigenvalue and the speed (km/h) where it
    occurs, and the largest real part of all eigenvalues (``max_re_all_per_s``).
    """
    from . import linear  # here: the rule files import this module while Snakemake builds the DAG

    rows = []
    for lam in conicities:
        p = params.vector(dict(values, conicity=float(lam), delta_0=float(np.arctan(lam))))
        best, worst_all = None, -np.inf
        for v in grid_kmh:
            A, _ = linear.jacobian(model, p, params.kmh_to_ms(v), **(eq_kw or {}))
            ev = np.linalg.eigvals(A)
            worst_all = max(worst_all, float(ev.real.max()))
            ev = ev[np.abs(ev.imag) / (2 * np.pi) >= min_frequency_hz]
            k = int(np.argmax(ev.real))
            if best is None or ev[k].real > best[0]:
                best = (float(ev[k].real), float(abs(ev[k].imag) / (2 * np.pi)), float(v))
        rows.append({"conicity": float(lam), "max_re_per_s": best[0], "freq_hz": best[1], "v_kmh": best[2],
                     "max_re_all_per_s": worst_all})
    return rows
