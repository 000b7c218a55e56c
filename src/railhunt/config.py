"""Read and validate the workflow config (YAML, safe loader only).

The same schema (workflow/schemas/config.schema.yaml) serves Snakemake and the
command line. A bad value stops everything with one line naming the key, the
value and what is allowed, e.g.::

    config error: parameters.m_c.value = -1.0: must be > 0 (carbody mass, kg)
"""

from __future__ import annotations

import copy
import functools
import math
from collections.abc import Mapping
from pathlib import Path

import jsonschema
import yaml

from . import paths
from .params import ConfigError


def read_yaml(path: Path | str) -> dict:
    """Parse a YAML file with the safe loader; the error names the file."""
    path = Path(path)
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except FileNotFoundError:
        raise ConfigError(f"config file {path} does not exist") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"config file {path}: not valid YAML ({str(e).splitlines()[0]})") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path}: top level must be a mapping, got {type(data).__name__}")
    return data


def deep_merge(base: Mapping, overlay: Mapping) -> dict:
    """Recursive merge of mappings, as Snakemake merges ``--configfile`` overlays."""
    out = copy.deepcopy(dict(base))
    for k, v in overlay.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), Mapping):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


@functools.lru_cache(maxsize=1)
def _schema_cached(path: str, mtime: float) -> dict:
    return read_yaml(path)


def schema() -> dict:
    """The config schema (parsed once per process unless the file changes)."""
    return copy.deepcopy(_schema_cached(str(paths.SCHEMA), paths.SCHEMA.stat().st_mtime))


def _fmt_path(path) -> str:
    parts = []
    for p in path:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "(top level)"


def _schema_at(root: dict, path) -> tuple[dict, str | None]:
    """The sub-schema of an instance path, and the nearest description on the way."""

    def resolve(s):
        while isinstance(s, dict) and "$ref" in s and "properties" not in s:
            s = root["$defs"][s["$ref"].rsplit("/", 1)[-1]]
        return s

    s, desc = root, root.get("description")
    for key in path:
        nxt = None
        if isinstance(s, dict):
            props = s.get("properties", {})
            if key in props:
                nxt = props[key]
            elif isinstance(s.get("additionalProperties"), dict):
                nxt = s["additionalProperties"]
            elif "items" in s:
                nxt = s["items"]
            elif "$ref" in s:
                ref = resolve({"$ref": s["$ref"]})
                nxt = ref.get("properties", {}).get(key)
        if nxt is None:
            break
        s = resolve(nxt) if "properties" not in nxt else nxt
        desc = nxt.get("description", desc) if isinstance(nxt, dict) else desc
    return s, desc


def _describe(err: jsonschema.ValidationError) -> str:
    s = err.schema if isinstance(err.schema, dict) else {}
    desc = s.get("description") or _schema_at(schema(), list(err.absolute_path))[1]
    v = err.validator
    inst = err.instance
    if v == "minimum":
        msg = f"must be >= {err.validator_value}"
    elif v == "exclusiveMinimum":
        msg = f"must be > {err.validator_value}"
    elif v == "maximum":
        msg = f"must be <= {err.validator_value}"
    elif v == "exclusiveMaximum":
        msg = f"must be < {err.validator_value}"
    elif v == "type":
        msg = f"must be of type {err.validator_value}, got {type(inst).__name__}"
    elif v == "required":
        missing = [k for k in err.validator_value if k not in (inst or {})]
        return f"config error: {_fmt_path(err.absolute_path)}: missing required key {', '.join(map(repr, missing))}"
    elif v == "additionalProperties":
        allowed = sorted(s.get("properties", {}))
        extra = sorted(set(inst) - set(allowed)) if isinstance(inst, dict) else []
        hint = ", ".join(allowed) if len(allowed) <= 12 else "see workflow/schemas/config.schema.yaml"
        return f"config error: {_fmt_path(err.absolute_path)}: unknown key {', '.join(map(repr, extra))} (allowed: {hint})"
    elif v == "enum":
        msg = f"must be one of {err.validator_value}"
    elif v in ("minItems", "maxItems"):
        msg = f"must have {'at least' if v == 'minItems' else 'at most'} {err.validator_value} item(s)"
    else:
        msg = err.message
    where = _fmt_path(err.absolute_path)
    tail = f" ({desc})" if desc else ""
    return f"config error: {where} = {inst!r}: {msg}{tail}"


def _defaults(validator_cls):
    """A validator that fills ``default`` values of the schema (as Snakemake's validate does)."""
    validate_props = validator_cls.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and prop not in instance:
                    instance[prop] = copy.deepcopy(sub["default"])
        yield from validate_props(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_cls, {"properties": set_defaults})


def _reject_nan(node, where: str) -> None:
    """NaN passes every JSON-schema range check (all comparisons are false): refuse it first."""
    if isinstance(node, float) and math.isnan(node):
        raise ConfigError(f"config error: {where or '(top level)'} = nan: must be a number")
    if isinstance(node, dict):
        for k, v in node.items():
            _reject_nan(v, f"{where}.{k}" if where else str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _reject_nan(v, f"{where}[{i}]")


def _semantic_checks(cfg: dict) -> None:
    """Cross-key checks a JSON schema cannot express."""
    g = cfg.get("linear", {}).get("rootlocus_kmh")
    if g and not g["stop"] > g["start"]:
        raise ConfigError(f"config error: linear.rootlocus_kmh: stop = {g['stop']!r} must exceed start = {g['start']!r}")
    if g and g["step"] > g["stop"] - g["start"]:
        raise ConfigError(f"config error: linear.rootlocus_kmh.step = {g['step']!r}: larger than the grid span")
    kb = cfg.get("calibration", {}).get("k_bracket")
    if kb and not kb[1] > kb[0]:
        raise ConfigError(f"config error: calibration.k_bracket = {kb!r}: upper bound must exceed lower bound")
    for name in cfg.get("analysis", {}).get("cases", []):
        if name not in cfg.get("cases", {}):
            raise ConfigError(f"config error: analysis.cases: case {name!r} is not defined under 'cases'")
    st = cfg.get("study")
    if st:
        if st["case"] not in cfg.get("cases", {}):
            raise ConfigError(f"config error: study.case = {st['case']!r}: not defined under 'cases'")
        for axis in ("x", "y"):
            key = st[axis]["key"]
            if key not in cfg["parameters"] and key not in cfg["cases"][st["case"]]:
                raise ConfigError(f"config error: study.{axis}.key = {key!r}: not a parameter of the config")
            if cfg["parameters"].get(key, {}).get("value") == "derived":
                raise ConfigError(f"config error: study.{axis}.key = {key!r}: a derived value cannot be varied")
        if st["x"]["key"] == st["y"]["key"]:
            raise ConfigError(f"config error: study: x and y vary the same key {st['x']['key']!r}")
    orders = cfg.get("branches", {}).get("orders", [])
    if "validate" in cfg and cfg["validate"].get("order", 2) not in orders:
        raise ConfigError(f"config error: validate.order = {cfg['validate'].get('order', 2)!r}: not among "
                          f"branches.orders = {orders!r}")
    if "validate" in cfg and not {1, 2} <= set(orders):
        raise ConfigError(f"config error: branches.orders = {orders!r}: Table 1 (validate.table1) needs orders 1 and 2")
    t1 = cfg.get("validate", {}).get("table1")
    if t1:
        if t1["case"] not in cfg.get("analysis", {}).get("cases", []):
            raise ConfigError(f"config error: validate.table1.case = {t1['case']!r}: not among analysis.cases")
        if t1["creep"] not in cfg.get("analysis", {}).get("creep_laws", []):
            raise ConfigError(f"config error: validate.table1.creep = {t1['creep']!r}: not among analysis.creep_laws")
        lo, hi = t1["paper_range_kmh"]
        if not hi > lo:
            raise ConfigError(f"config error: validate.table1.paper_range_kmh = {[lo, hi]!r}: upper must exceed lower")
    par = cfg.get("parameters", {})
    fw, dl = (par.get(k, {}).get("value") for k in ("flange_width", "delta"))
    if isinstance(fw, (int, float)) and isinstance(dl, (int, float)) and not fw < dl:
        raise ConfigError(f"config error: parameters.flange_width.value = {fw!r}: must be < delta = {dl!r} "
                          "(the two flanges' blends would overlap)")
    cc = cfg.get("crosscheck")
    if cc:
        for case, _ in cc["combinations"]:
            if case not in cfg.get("cases", {}):
                raise ConfigError(f"config error: crosscheck.combinations: case {case!r} is not defined under 'cases'")
        if not any(math.isclose(cc["compare_width_m"], w, rel_tol=1e-9) for w in cc["widths_m"]):
            raise ConfigError(f"config error: crosscheck.compare_width_m = {cc['compare_width_m']!r}: not among "
                              f"crosscheck.widths_m = {cc['widths_m']!r}")
        if isinstance(dl, (int, float)) and max(cc["widths_m"]) >= dl:
            raise ConfigError(f"config error: crosscheck.widths_m = {cc['widths_m']!r}: every width must be < delta = {dl!r}")
        lo, hi = cc["speed_window_kmh"]
        if not lo < 0 < hi:
            raise ConfigError(f"config error: crosscheck.speed_window_kmh = {[lo, hi]!r}: must contain 0 (the Hopf point)")
    cal = cfg.get("calibration", {})
    if cal and cal.get("case") not in cfg.get("cases", {}):
        raise ConfigError(f"config error: calibration.case = {cal.get('case')!r}: not defined under 'cases'")



def validate(cfg: Mapping) -> dict:
    """Validate a config against the schema, fill defaults, and return the result.

    Raises :class:`ConfigError` with a one-line message on the first problem.
    """
    if not isinstance(cfg, Mapping):
        raise ConfigError(f"config error: top level must be a mapping, got {type(cfg).__name__}")
    cfg = copy.deepcopy(dict(cfg))
    _reject_nan(cfg, "")
    sch = schema()
    Validator = _defaults(jsonschema.Draft202012Validator)
    errors = sorted(Validator(sch).iter_errors(cfg), key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        # the deepest error is the most specific one for oneOf/anyOf failures
        err = errors[0]
        best = jsonschema.exceptions.best_match([err]) or err
        if best.context:
            best = max(best.context, key=lambda e: len(e.absolute_path))
        raise ConfigError(_describe(best))
    _semantic_checks(cfg)
    return cfg


def load(path: Path | str | None = None, overlays: list[Path | str] | tuple = ()) -> dict:
    """Read the config (default ``config/config.yaml``), merge overlays, validate."""
    cfg = read_yaml(path or paths.DEFAULT_CONFIG)
    for o in overlays:
        cfg = deep_merge(cfg, read_yaml(o))
    return validate(cfg)
