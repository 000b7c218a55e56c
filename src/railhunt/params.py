"""Model parameters: names, loading from the config, derived values, hashing.

SI units throughout; speeds appear in km/h only at the edges (config grids, CLI,
result files with ``_kmh`` in the key). Every parameter in the config carries a
provenance tag (``paper``, ``zhai``, ``std``, ``derived``, ``calib``, ``ident``; see
docs/parameters.md).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping

import numpy as np

#: Names of the parameter vector ``p`` the generated model code takes, in order.
#: Keys equal the config keys (the paper's symbols), except ``curv`` = 1/R_y.
MODEL_PARAMS: tuple[str, ...] = (
    # masses and inertias
    "m_c", "m_t", "m_w",
    "I_cx", "I_cy", "I_cz", "I_tx", "I_ty", "I_tz", "I_wx", "I_wy", "I_wz",
    # suspension (per element)
    "K_px", "K_py", "K_pz", "K_sx", "K_sy", "K_sz",
    "C_px", "C_py", "C_pz", "C_sx", "C_sy", "C_sz",
    # geometry
    "a", "r_0", "L_c", "L_t1", "L_t2", "L_w",
    "b_t1", "b_t2", "b_t3", "b_t4", "b_c1", "b_c2", "b_c3", "b_c4",
    "h", "h_0", "h_G",
    # wheel-rail contact
    "conicity", "delta_0", "k_creep", "f_11", "f_12", "f_22", "f_33",
    "mu", "K_ry", "delta", "flange_width", "K_rz", "g",
    # track
    "curv", "phi_se",
)
P_INDEX: dict[str, int] = {n: i for i, n in enumerate(MODEL_PARAMS)}

#: the damping values that differ between the paper's two cases
CASE_KEYS: tuple[str, ...] = ("C_pz", "C_sx", "C_sy", "C_sz")
CASES: tuple[str, ...] = ("I", "II")
CREEP_LAWS: tuple[str, ...] = ("linear", "heuristic")


class ConfigError(ValueError):
    """A config value that is missing, of the wrong type or out of range."""


def kmh_to_ms(v_kmh):
    """Speed in km/h to m/s."""
    return np.asarray(v_kmh, dtype=float) / 3.6 if np.ndim(v_kmh) else float(v_kmh) / 3.6


def speed_grid(spec: Mapping) -> np.ndarray:
    """A config speed grid ``{start, stop, step}`` (km/h) as an array, ``stop`` included."""
    return np.arange(spec["start"], spec["stop"] + 0.5 * spec["step"], spec["step"])


def sample_speeds(v_range, step: float) -> np.ndarray:
    """The multiples of ``step`` (km/h) inside ``v_range = (lo, hi)``: the speeds where branches are sampled."""
    lo, hi = v_range
    first = math.ceil(lo / step) * step
    return np.arange(first, hi + 1e-9, step)


def ms_to_kmh(v_ms):
    """Speed in m/s to km/h."""
    return np.asarray(v_ms, dtype=float) * 3.6 if np.ndim(v_ms) else float(v_ms) * 3.6


def _value(entry, key):
    if isinstance(entry, Mapping):
        if "value" not in entry:
            raise ConfigError(f"parameters.{key}: entry has no 'value'")
        return entry["value"]
    return entry


def derived_values(values: Mapping[str, float]) -> dict[str, float]:
    """Values the model needs that follow from others.

    ``delta_0 = arctan(conicity)``: the contact angle of a conical wheel on a
    knife-edge rail equals the cone angle. ``N_0 = (m_c + 2 m_t + 4 m_w) g / 8``:
    the static wheel load. ``curv = 1 / R_y`` (0 on tangent track).
    """
    out: dict[str, float] = {}
    out["delta_0"] = math.atan(values["conicity"])
    out["N_0"] = (values["m_c"] + 2 * values["m_t"] + 4 * values["m_w"]) * values["g"] / 8.0
    R_y = values["R_y"]
    out["curv"] = 0.0 if math.isinf(R_y) else 1.0 / R_y
    return out


def resolve(parameters: Mapping, case: Mapping | None = None) -> dict[str, float]:
    """Flat dict of every parameter value for one case.

    Parameters
    ----------
    parameters : mapping
        ``config["parameters"]``: key -> ``{value, unit, source}`` (or a bare number).
        A value of ``"derived"`` is computed by :func:`derived_values`.
    case : mapping, optional
        ``config["cases"][name]``: overrides (the case dampings), same entry form.
    """
    values: dict[str, object] = {k: _value(v, k) for k, v in parameters.items()}
    if case:
        for k, v in case.items():
            if k == "description":
                continue
            values[k] = _value(v, f"cases.{k}")
    base = {k: v for k, v in values.items() if v != "derived"}
    missing = [k for k in ("conicity", "m_c", "m_t", "m_w", "g", "R_y") if k not in base]
    if missing:
        raise ConfigError(f"parameters: missing required key(s) {', '.join(missing)}")
    derived = derived_values(base)  # type: ignore[arg-type]
    out: dict[str, float] = {}
    for k, v in values.items():
        out[k] = float(derived[k]) if v == "derived" else float(v)  # type: ignore[arg-type]
    out["curv"] = derived["curv"]
    return out


def vector(values: Mapping[str, float]) -> np.ndarray:
    """Parameter vector ``p`` in :data:`MODEL_PARAMS` order."""
    missing = [n for n in MODEL_PARAMS if n not in values]
    if missing:
        raise ConfigError(f"parameters: missing model parameter(s) {', '.join(missing)}")
    return np.array([float(values[n]) for n in MODEL_PARAMS])


def case_vector(config: Mapping, case: str) -> np.ndarray:
    """Parameter vector of a named case (``"I"`` or ``"II"``) of a config."""
    cases = config.get("cases", {})
    if case not in cases:
        raise ConfigError(f"cases: unknown case {case!r}; the config defines {', '.join(cases) or 'none'}")
    return vector(resolve(config["parameters"], cases[case]))


def param_hash(p: np.ndarray, *extra) -> str:
    """Short, stable hash of a parameter vector (and any JSON-able extras)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(np.asarray(p, dtype=np.float64)).tobytes())
    for e in extra:
        h.update(json.dumps(e, sort_keys=True, default=str).encode())
    return h.hexdigest()[:16]
