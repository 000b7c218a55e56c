"""Read, layer and validate the workflow config (YAML, safe loader only).

The same schema (workflow/schemas/config.schema.yaml) and the same cross-key checks serve Snakemake and the
command line. A bad value stops everything with one line naming the key, the value and what is allowed, e.g.::

    config error: parameters.m_c.value = -1.0: must be > 0 (carbody mass (kg))

Layers. The workflow reads ``config/config.yaml`` and then every ``--configfile`` in order. A file is an
*overlay*: it is merged over the files before it (mappings key by key; lists and values replaced), so it names
only what it changes (``config/smoke.yaml``). A file with ``complete: true`` is a *whole* config:
``config/config.yaml`` says so, and so does every copy of it. Such a file is validated on its own, so a key
deleted from a copy is an error and is never refilled from ``config/config.yaml``, and it replaces the files
before it. The file given to the command line with ``--config`` is always checked as complete.
:func:`layered` returns the effective config with the file each value came from; ``railhunt config FILES``
prints it and the workflow writes it to ``logs/<run>/config.log``.
"""

from __future__ import annotations

import copy
import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import jsonschema
import yaml

from . import paths
from .params import ConfigError, sample_speeds, speed_grid

#: top-level key of a file that is a whole config (validated alone, replaces the files before it)
COMPLETE_KEY = "complete"
#: label of values filled from the schema's ``default``
SCHEMA_DEFAULT = "schema default"
#: the speeds the model is run at (km/h): every speed a setting implies must lie in (0, SPEED_MAX_KMH]
SPEED_MAX_KMH = 2000.0
#: largest number of points of a speed grid (a tiny step would mean unbounded work)
MAX_GRID_POINTS = 10_000


# --------------------------------------------------------------------------- reading
class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader, refusing a key given twice in one mapping (YAML keeps the last one silently)."""


def _construct_mapping(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            first = seen.get(key)
        except TypeError:  # an unhashable key: let the constructor say so
            break
        if first is not None:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first given on line {first.line + 1})", key_node.start_mark)
        seen[key] = key_node.start_mark
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def read_yaml(path: Path | str) -> dict:
    """Parse a YAML file with the safe loader; an error names the file, line and column."""
    path = Path(path)
    try:
        with open(path) as fh:
            data = yaml.load(fh, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except FileNotFoundError:
        raise ConfigError(f"config error: config file {path} does not exist") from None
    except IsADirectoryError:
        raise ConfigError(f"config error: config file {path} is a directory") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"config error: config file {path}: not text (UTF-8): {e.reason}") from None
    except yaml.MarkedYAMLError as e:
        mark, ctx = e.problem_mark or e.context_mark, e.context_mark
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else str(path)
        context = e.context and (f"{e.context} (line {ctx.line + 1}, column {ctx.column + 1})"
                                 if ctx is not None and ctx is not mark else e.context)
        what = ": ".join(x for x in (context, e.problem) if x)
        raise ConfigError(f"config error: {where}: not valid YAML: {what}") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"config error: config file {path}: not valid YAML ({str(e).splitlines()[0]})") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"config error: config file {path}: top level must be a mapping, got {type(data).__name__}")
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


# --------------------------------------------------------------------------- layers
def _leaves(node, prefix=()):
    """(path, value) of every leaf of a config tree; lists are leaves (an overlay replaces them whole)."""
    if isinstance(node, Mapping) and node:
        for k, v in node.items():
            yield from _leaves(v, prefix + (k,))
    elif prefix:
        yield prefix, node


@dataclass
class Layered:
    """The effective, validated config and where each of its values came from.

    ``layers``: ``(label, role)`` of every file in order, role ``base``, ``complete``, ``overlay`` or
    ``replaced by <label>``; ``sources``: leaf path -> the label of the layer that set it, or
    :data:`SCHEMA_DEFAULT`.
    """

    config: dict
    sources: dict = field(default_factory=dict)
    layers: list = field(default_factory=list)

    def lines(self, only_overlaid: bool = False) -> list[str]:
        """``key = value  # source`` for every leaf (only those not from a base or complete file, if asked)."""
        base = {lab for lab, role in self.layers if role in ("base", "complete")}
        rows = []
        for path, value in _leaves(self.config):
            src = self.sources.get(path, SCHEMA_DEFAULT)
            if only_overlaid and (src in base or src == SCHEMA_DEFAULT):
                continue
            rows.append((fmt_path(path), json.dumps(value, default=str), src))
        width = max((len(k) + len(v) + 3 for k, v, _ in rows), default=0) + 3
        return [f"{f'{k} = {v}':<{width}}# {s}" for k, v, s in rows]

    def header(self) -> str:
        return "effective config: " + ", then ".join(f"{lab} ({role})" for lab, role in self.layers)


def label(path) -> str:
    """How a config file is named in messages: relative to the repository (or the working directory) if inside."""
    p = Path(path).absolute()
    for root in (paths.REPO, Path.cwd()):
        try:
            return str(p.relative_to(root))
        except ValueError:
            pass
    return str(path)


def layered(files=(), *, base: Path | str | None = paths.DEFAULT_CONFIG, overrides: Mapping | None = None,
            label=label) -> Layered:
    """The config the workflow runs: ``base`` (``None``: none), then ``files`` in order, then ``overrides``.

    ``base`` must be a whole config; of ``files``, one with ``complete: true`` is validated on its own first
    and replaces the layers before it, the others are overlays. ``overrides`` is the mapping of Snakemake's
    ``--config``. ``label(path)`` names a file in messages and in :attr:`Layered.sources`.
    """
    entries = [(label(base), read_yaml(base), True)] if base is not None else []
    entries += [(label(f), read_yaml(f), False) for f in files]
    return _stack(entries, overrides)


def load(path: Path | str | None = None, overlays: list[Path | str] | tuple = ()) -> dict:
    """Read a whole config (default ``config/config.yaml``), merge overlays, validate.

    ``path`` is checked as complete whether or not it says ``complete: true``.
    """
    path = path or paths.DEFAULT_CONFIG
    data = read_yaml(path)
    data.setdefault(COMPLETE_KEY, True)  # given as the config: whole by definition
    return _stack([(label(path), data, True)] + [(label(o), read_yaml(o), False) for o in overlays]).config


def _stack(entries, overrides: Mapping | None = None) -> Layered:
    """Merge ``(label, data, is_base)`` layers in order (see :func:`layered`) and validate the result."""
    roles: list[list] = []
    raw: dict = {}
    sources: dict = {}
    for k, (lab, data, is_base) in enumerate(entries):
        complete = data.get(COMPLETE_KEY) is True
        if is_base and not complete:
            raise ConfigError(f"config error: {lab}: {COMPLETE_KEY} = {data.get(COMPLETE_KEY)!r}: a base config must "
                              f"be whole ({COMPLETE_KEY}: true)")
        if not complete and k == 0:
            raise ConfigError(f"config error: {lab}: the first config file must be whole ({COMPLETE_KEY}: true); "
                              "this one is an overlay")
        if complete:
            try:
                validate(data, check_files=False)
            except ConfigError as e:
                raise ConfigError(f"{e} [in {lab}, checked as a whole config: nothing is filled in from other "
                                  "files]") from None
            for r in roles:
                if not r[1].startswith("replaced"):
                    r[1] = f"replaced by {lab}"
            raw, sources = {}, {}
        roles.append([lab, "base" if is_base else "complete" if complete else "overlay"])
        raw = deep_merge(raw, data)
        sources.update((path, lab) for path, _ in _leaves(data))
    if overrides:
        roles.append(["--config", "overlay"])
        raw = deep_merge(raw, overrides)
        sources.update((path, "--config") for path, _ in _leaves(overrides))
    if not roles:
        raise ConfigError("config error: no config file given")
    # a leaf of the merged config comes from the last layer that has it as a leaf
    sources = {path: sources[path] for path, _ in _leaves(raw) if path in sources}
    return Layered(config=validate(raw), sources=sources, layers=[tuple(r) for r in roles])


# --------------------------------------------------------------------------- schema
@functools.lru_cache(maxsize=1)
def _schema_cached(path: str, mtime: float) -> tuple[dict, dict]:
    """The schema as written, and with every ``$ref`` inlined as an ``allOf`` (validated without
    reference resolution, which is most of the cost of a validation)."""
    root = read_yaml(path)
    defs = root.get("$defs", {})

    def inline(n):
        if isinstance(n, dict):
            n = {k: inline(v) for k, v in n.items() if k != "$defs"}
            if "$ref" in n:
                ref = inline(defs[n.pop("$ref").rsplit("/", 1)[-1]])
                n.setdefault("allOf", []).append(ref)
                if "default" in ref:  # a default is filled from the property's own node
                    n.setdefault("default", ref["default"])
            return n
        return [inline(x) for x in n] if isinstance(n, list) else n

    return root, inline(root)


def schema() -> dict:
    """The config schema (parsed once per process unless the file changes)."""
    return copy.deepcopy(_schema())


def _schema(flat: bool = False) -> dict:
    return _schema_cached(str(paths.SCHEMA), paths.SCHEMA.stat().st_mtime)[1 if flat else 0]


def fmt_path(path) -> str:
    """``("parameters", "m_c", "value")`` -> ``parameters.m_c.value``; list indices in brackets."""
    parts = []
    for p in path:
        parts.append(f"[{p}]" if isinstance(p, int) else (("." if parts else "") + str(p)))
    return "".join(parts) or "(top level)"


_fmt_path = fmt_path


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


def _describe(err: jsonschema.ValidationError, prefix: tuple = ()) -> str:
    """The one-line message of a schema error (``prefix``: the path of the validated part of the config)."""
    s = err.schema if isinstance(err.schema, dict) else {}
    path = tuple(prefix) + tuple(err.absolute_path)
    desc = s.get("description") or _schema_at(_schema(), list(path))[1]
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
        return f"config error: {fmt_path(path)}: missing required key {', '.join(map(repr, missing))}"
    elif v == "additionalProperties":
        allowed = sorted(s.get("properties", {}))
        extra = sorted(set(inst) - set(allowed)) if isinstance(inst, dict) else []
        hint = ", ".join(allowed) if len(allowed) <= 12 else "see workflow/schemas/config.schema.yaml"
        return f"config error: {fmt_path(path)}: unknown key {', '.join(map(repr, extra))} (allowed: {hint})"
    elif v == "enum":
        msg = f"must be one of {err.validator_value}"
    elif v == "const":
        msg = f"must be {err.validator_value!r}"
    elif v in ("minItems", "maxItems"):
        msg = f"must have {'at least' if v == 'minItems' else 'at most'} {err.validator_value} item(s)"
    elif v in ("minProperties", "maxProperties"):
        msg = f"must have {'at least' if v == 'minProperties' else 'at most'} {err.validator_value} entr(ies)"
    elif v == "uniqueItems":
        msg = "must not repeat an item"
    elif v == "pattern":
        # a name (propertyNames) or a string: say in words what is allowed, not the regular expression
        words = s.get("description") or f"must match {err.validator_value}"
        return f"config error: {fmt_path(path)}: {inst!r} is not allowed: {words}"
    else:
        msg = err.message
    where = fmt_path(path)
    tail = f" ({desc})" if desc else ""
    return f"config error: {where} = {inst!r}: {msg}{tail}"


def _defaults(validator_cls):
    """A validator that fills ``default`` values of the schema (as Snakemake's validate does).

    Its ``integer`` type excludes floats: ``max_iter: 20.0`` would pass JSON Schema and fail in ``range``.
    """
    validate_props = validator_cls.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for prop, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and prop not in instance:
                    instance[prop] = copy.deepcopy(sub["default"])
        yield from validate_props(validator, properties, instance, schema)

    checker = validator_cls.TYPE_CHECKER.redefine(
        "integer", lambda _, x: isinstance(x, int) and not isinstance(x, bool))
    return jsonschema.validators.extend(validator_cls, {"properties": set_defaults}, type_checker=checker)


_VALIDATOR = _defaults(jsonschema.Draft202012Validator)


def _copy_refusing_nan(node, path=()):
    """A copy of the tree's mappings and lists (leaves are immutable scalars), refusing NaN on the way: NaN
    passes every JSON-schema range check (all comparisons are false)."""
    if isinstance(node, dict):
        return {k: _copy_refusing_nan(v, path + (k,)) for k, v in node.items()}
    if isinstance(node, list):
        return [_copy_refusing_nan(v, path + (i,)) for i, v in enumerate(node)]
    if isinstance(node, float) and node != node:
        raise ConfigError(f"config error: {fmt_path(path)} = nan: must be a number")
    return copy.copy(node)


def _errors(instance, sub: dict, at: tuple) -> list[tuple]:
    """``(sort key, message)`` of the most specific error of ``instance`` against ``sub`` (defaults filled)."""
    out = []
    for err in _VALIDATOR(sub).iter_errors(instance):
        best = jsonschema.exceptions.best_match([err]) or err
        path = at + tuple(err.absolute_path)
        if best.validator in ("anyOf", "oneOf") and all(len(c.absolute_path) == len(best.absolute_path)
                                                        for c in best.context):
            # alternatives of one value (a number or "hopf"): say them all
            words = " or ".join(_words(alt) for alt in best.validator_value)
            desc = _schema_at(_schema(), list(path))[1]
            msg = (f"config error: {fmt_path(path)} = {best.instance!r}: must be {words}"
                   + (f" ({desc})" if desc else ""))
        else:
            if best.context:  # the deepest error is the most specific one for anyOf/oneOf failures of objects
                best = max(best.context, key=lambda e: len(e.absolute_path))
            msg = _describe(best, at)
        out.append(((len(path), list(map(str, path))), msg))
    return out


def _words(sub: dict) -> str:
    """A schema alternative in words: ``a number > 0 and <= 2000``, ``'hopf'``."""
    if "const" in sub:
        return repr(sub["const"])
    if "enum" in sub:
        return f"one of {sub['enum']}"
    bounds = [f"{op} {sub[k]}" for k, op in (("exclusiveMinimum", ">"), ("minimum", ">="), ("exclusiveMaximum", "<"),
                                             ("maximum", "<=")) if k in sub]
    kind = sub.get("type", "value")
    return f"a {kind}" + (" " + " and ".join(bounds) if bounds else "")


@functools.lru_cache(maxsize=512)
def _section(name: str, text: str, mtime: float) -> tuple[list, str]:
    """Errors and defaults-filled content of one top-level section, by its JSON text (cached: a config
    validated again with one section changed re-checks only that section)."""
    data = json.loads(text)
    errs = _errors(data, _schema(flat=True)["properties"][name], (name,))
    return errs, json.dumps(data)


def _schema_error(cfg, at: tuple = ()) -> str | None:
    """The one-line message of the first schema violation of ``cfg`` (filled with defaults, in place), or None.

    ``at``: ``cfg`` is the part of a config at this path, checked against that part of the schema.
    """
    root = _schema(flat=True)
    if at or not isinstance(cfg, dict):
        errs = _errors(cfg, _schema_at(root, at)[0] if at else root, at)
    else:
        shape = {k: v for k, v in root.items() if k != "properties"}
        shape["properties"] = {k: {} for k in root["properties"]}
        errs = _errors(cfg, shape, ())
        mtime = paths.SCHEMA.stat().st_mtime
        for name, sub in root["properties"].items():
            if name not in cfg and "default" in sub:
                cfg[name] = copy.deepcopy(sub["default"])
            if name not in cfg:
                continue
            try:
                text = json.dumps(cfg[name])  # key order kept: it is the order of runs, cases, parameters
            except (TypeError, ValueError):  # keys that JSON cannot hold: check without the cache
                errs += _errors(cfg[name], root["properties"][name], (name,))
                continue
            sec_errs, filled = _section(name, text, mtime)
            errs += sec_errs
            if not sec_errs:
                cfg[name] = json.loads(filled)
    return min(errs)[1] if errs else None


def validate(cfg: Mapping, check_files: bool = True) -> dict:
    """Validate a config against the schema and the cross-key checks, fill defaults, and return the result.

    Raises :class:`ConfigError` with a one-line message on the first problem. ``check_files``: also open
    the files the config names (initial states).
    """
    if not isinstance(cfg, Mapping):
        raise ConfigError(f"config error: top level must be a mapping, got {type(cfg).__name__}")
    cfg = _copy_refusing_nan(dict(cfg))
    msg = _schema_error(cfg)
    if msg:
        raise ConfigError(msg)
    semantic_checks(cfg, check_files=check_files)
    return cfg


# --------------------------------------------------------------------------- semantic checks
# What a JSON schema cannot say: grids that increase, names that refer to other sections, speeds implied by
# two settings, files the config names. One line each: key path, value, what is allowed.
def _err(path: str, value, allowed: str) -> ConfigError:
    return ConfigError(f"config error: {path} = {value!r}: {allowed}")


def _get(cfg: Mapping, dotted: str):
    d = cfg
    for k in dotted.split("."):
        d = d[k]
    return d


def _check_grid(cfg: dict, key: str) -> None:
    """A ``{start, stop, step}`` speed grid: increasing, a step no larger than its span, bounded size."""
    g = _get(cfg, key)
    if not g["stop"] > g["start"]:
        raise _err(f"{key}.stop", g["stop"], f"must exceed {key}.start = {g['start']!r} (an increasing speed grid)")
    if g["step"] > g["stop"] - g["start"]:
        raise _err(f"{key}.step", g["step"], f"must not exceed the grid's span {key}.stop - start = "
                                             f"{g['stop'] - g['start']:g} km/h")
    n = (g["stop"] - g["start"]) / g["step"] + 1
    if n > MAX_GRID_POINTS:
        raise _err(f"{key}.step", g["step"], f"gives {n:.0f} speeds; at most {MAX_GRID_POINTS} allowed "
                                             f"(step >= {(g['stop'] - g['start']) / (MAX_GRID_POINTS - 1):.3g} km/h)")


def _check_pair(cfg: dict, key: str, what: str = "[lower, upper]") -> None:
    lo, hi = _get(cfg, key)
    if not hi > lo:
        raise _err(key, [lo, hi], f"must be increasing: {what} with upper > lower")


def _check_increasing(cfg: dict, key: str) -> None:
    vals = _get(cfg, key)
    for i in range(1, len(vals)):
        if not vals[i] > vals[i - 1]:
            raise _err(f"{key}[{i}]", vals[i],
                       f"must exceed {key}[{i - 1}] = {vals[i - 1]!r} (values strictly increasing)")


def _check_names(cfg: dict) -> None:
    """Every case, creep law, run and order named in one section exists in its own list."""
    cases = cfg["cases"]
    an_cases, an_laws = cfg["analysis"]["cases"], cfg["analysis"]["creep_laws"]
    for i, name in enumerate(an_cases):
        if name not in cases:
            raise _err(f"analysis.cases[{i}]", name, f"not defined under 'cases' (defined: {', '.join(cases)})")
    for key in ("calibration.case", "study.case"):
        if _get(cfg, key) not in cases:
            raise _err(key, _get(cfg, key), f"not defined under 'cases' (defined: {', '.join(cases)})")
    t1 = cfg["validate"]["table1"]
    if t1["case"] not in an_cases:
        raise _err("validate.table1.case", t1["case"], f"not among analysis.cases = {an_cases!r}")
    if t1["creep"] not in an_laws:
        raise _err("validate.table1.creep", t1["creep"], f"not among analysis.creep_laws = {an_laws!r}")
    runs = cfg["simulate"]["runs"]
    f4 = cfg["simulate"].get("figure04")
    if f4 is not None:
        if f4["run"] not in runs:
            raise _err("simulate.figure04.run", f4["run"], f"not among simulate.runs ({', '.join(runs)})")
        if f4["case"] not in an_cases:
            raise _err("simulate.figure04.case", f4["case"], f"not among analysis.cases = {an_cases!r}")
    orders = cfg["branches"]["orders"]
    if cfg["validate"]["order"] not in orders:
        raise _err("validate.order", cfg["validate"]["order"], f"not among branches.orders = {orders!r}")
    if not {1, 2} <= set(orders):
        raise _err("branches.orders", orders, "must include 1 and 2 (Table 1, validate.table1, compares them)")


def _check_study(cfg: dict) -> None:
    st = cfg["study"]
    case = cfg["cases"][st["case"]]
    for axis in ("x", "y"):
        key = st[axis]["key"]
        where = f"study.{axis}.key"
        if key == "description" or (key not in cfg["parameters"] and key not in case):
            raise _err(where, key, f"not a parameter of the config or a damping of case {st['case']!r}")
        if cfg["parameters"].get(key, {}).get("value") == "derived":
            raise _err(where, key, "a derived value cannot be varied (vary what it is derived from)")
        _check_increasing(cfg, f"study.{axis}.values")
    if st["x"]["key"] == st["y"]["key"]:
        raise _err("study.y.key", st["y"]["key"], "must differ from study.x.key (the two axes vary one key)")
    # every value of an axis gets the physical range check of that parameter
    for axis in ("x", "y"):
        key = st[axis]["key"]
        at = ("cases", st["case"], key) if key in case else ("parameters", key)
        entry = _get(cfg, ".".join(at))
        for i, v in enumerate(st[axis]["values"]):
            msg = _schema_error(dict(entry, value=v), at)
            if msg:
                raise _err(f"study.{axis}.values[{i}]", v, msg.removeprefix("config error: "))


def _check_speeds(cfg: dict) -> None:
    """Speeds that follow from two settings: positive, inside the model's range, inside the windows they need."""
    lin = cfg["linear"]["rootlocus_kmh"]
    v_lo, v_hi = lin["start"], lin["stop"]  # the hunting speed v_cr lies inside the root-locus grid
    vmax = SPEED_MAX_KMH
    for name, run in cfg["simulate"]["runs"].items():
        off = run.get("offset_kmh", 0.0)
        key = f"simulate.runs.{name}.offset_kmh"
        if run["speed_kmh"] == "hopf":
            if v_lo + off < 0 or v_hi + off > vmax:
                raise _err(key, off, f"hopf + offset must be a speed in (0, {vmax:g}] km/h for every hunting speed "
                                     f"on linear.rootlocus_kmh ({v_lo:g}-{v_hi:g} km/h): allowed "
                                     f"{-v_lo:g} <= offset <= {vmax - v_hi:g}")
        elif not 0 < run["speed_kmh"] + off <= vmax:
            raise _err(key, off, f"speed_kmh + offset = {run['speed_kmh'] + off:g} km/h must lie in (0, {vmax:g}]")
    c = cfg["calibration"]
    if not v_lo < c["target_kmh"] < v_hi:
        raise _err("calibration.target_kmh", c["target_kmh"], f"must lie inside linear.rootlocus_kmh "
                                                              f"({v_lo:g}-{v_hi:g} km/h), where v_cr is found")
    o = cfg["orbits"]
    lo, hi = o["speed_window_kmh"]
    if not lo < 0 < hi:
        raise _err("orbits.speed_window_kmh", [lo, hi], "must contain the linear critical speed: lower < 0 < upper "
                                                        "(relative to v_cr)")
    off = o["simulation"]["offset_kmh"]
    if not lo <= off <= hi:
        raise _err("orbits.simulation.offset_kmh", off, f"must lie inside orbits.speed_window_kmh = {[lo, hi]!r}")
    if v_lo + off < 0:
        raise _err("orbits.simulation.offset_kmh", off, f"v_cr + offset must be a speed for every v_cr on "
                                                        f"linear.rootlocus_kmh (from {v_lo:g} km/h): "
                                                        f"allowed >= {-v_lo:g}")
    r = cfg["ramp"]
    if r["v_floor_kmh"] > v_lo + r["start_above_kmh"]:
        raise _err("ramp.v_floor_kmh", r["v_floor_kmh"],
                   f"must not exceed the lowest ramp start v_cr + ramp.start_above_kmh = {v_lo:g} + "
                   f"{r['start_above_kmh']:g} km/h (v_cr can be as low as linear.rootlocus_kmh.start)")
    ex = speed_grid(cfg["expansion"]["modes_kmh"])
    blo, bhi = cfg["branches"]["v_range_kmh"]
    if not (ex[0] < blo and ex[-1] > bhi):
        raise _err("expansion.modes_kmh", cfg["expansion"]["modes_kmh"],
                   f"speeds {ex[0]:g}-{ex[-1]:g} km/h must extend beyond branches.v_range_kmh = {[blo, bhi]!r} "
                   "(finite differences in speed)")
    step = cfg["validate"]["sample_step_kmh"]
    if sample_speeds((blo, bhi), step).size == 0:
        raise _err("validate.sample_step_kmh", step, f"no multiple of it lies in branches.v_range_kmh = "
                                                     f"{[blo, bhi]!r}: no branch point would be checked")
    t1 = cfg["validate"]["table1"]
    plo, phi = t1["paper_range_kmh"]
    for i, v in enumerate(t1["speeds_kmh"]):
        if not plo <= v <= phi:
            raise _err(f"validate.table1.speeds_kmh[{i}]", v, f"must lie inside validate.table1.paper_range_kmh = "
                                                              f"{[plo, phi]!r} (its relative place between the "
                                                              "critical speeds is used)")


def _check_steps(cfg: dict) -> None:
    """Step sizes and amplitude bounds that must be ordered."""
    for key in ("orbits.continuation", "branches"):
        d = _get(cfg, key)
        if not d["ds_min"] <= d["ds_max"]:
            raise _err(f"{key}.ds_max", d["ds_max"], f"must be >= {key}.ds_min = {d['ds_min']!r}")
        if not d["ds_min"] <= d["ds"] <= d["ds_max"]:
            raise _err(f"{key}.ds", d["ds"], f"must lie in [{key}.ds_min, {key}.ds_max] = [{d['ds_min']!r}, "
                                              f"{d['ds_max']!r}]")
    o = cfg["orbits"]
    if not o["amplitude_min_m"] < o["hopf_amplitude_m"] < o["amplitude_max_m"]:
        raise _err("orbits.hopf_amplitude_m", o["hopf_amplitude_m"],
                   f"must lie between orbits.amplitude_min_m = {o['amplitude_min_m']!r} and "
                   f"orbits.amplitude_max_m = {o['amplitude_max_m']!r}")
    cyc = cfg["simulate"]["cycle"]
    if cyc["chunk_s"] > cyc["t_max_s"]:
        raise _err("simulate.cycle.chunk_s", cyc["chunk_s"],
                   f"must not exceed simulate.cycle.t_max_s = {cyc['t_max_s']!r}")
    f3 = cfg["expansion"]["fig3"]
    for k in ("dt_s", "dt_slow_s"):
        if f3[k] > f3["t_end_s"]:
            raise _err(f"expansion.fig3.{k}", f3[k], f"must not exceed expansion.fig3.t_end_s = {f3['t_end_s']!r}")


def _check_initial(cfg: dict, check_files: bool) -> None:
    from . import initial_state

    for name, run in cfg["simulate"]["runs"].items():
        if "initial" in run:
            initial_state.check_spec(run["initial"], f"simulate.runs.{name}.initial", check_files=check_files)


def _check_variants(cfg: dict) -> None:
    for name, run in cfg.get("variants", {}).get("runs", {}).items():
        for key in run.get("parameters", {}):
            if cfg["parameters"].get(key, {}).get("value") == "derived":
                raise _err(f"variants.runs.{name}.parameters.{key}", key, "a derived value cannot be set")
    from . import variants  # imports this module

    variants.check(cfg)


def _check_crosscheck(cfg: dict) -> None:
    par = cfg.get("parameters", {})
    fw, dl = (par.get(k, {}).get("value") for k in ("flange_width", "delta"))
    if isinstance(fw, (int, float)) and isinstance(dl, (int, float)) and not fw < dl:
        raise _err("parameters.flange_width.value", fw,
                   f"must be < delta = {dl!r} (the two flanges' blends would overlap)")
    cc = cfg.get("crosscheck")
    if not cc:
        return
    for case, _ in cc["combinations"]:
        if case not in cfg.get("cases", {}):
            raise _err("crosscheck.combinations", case, "not a case defined under 'cases'")
    if not any(math.isclose(cc["compare_width_m"], w, rel_tol=1e-9) for w in cc["widths_m"]):
        raise _err("crosscheck.compare_width_m", cc["compare_width_m"],
                   f"not among crosscheck.widths_m = {cc['widths_m']!r}")
    if isinstance(dl, (int, float)) and max(cc["widths_m"]) >= dl:
        raise _err("crosscheck.widths_m", cc["widths_m"], f"every width must be < delta = {dl!r}")
    lo, hi = cc["speed_window_kmh"]
    if not lo < 0 < hi:
        raise _err("crosscheck.speed_window_kmh", [lo, hi], "must contain 0 (the Hopf point)")


def _check_identify(cfg: dict) -> None:
    combos = cfg.get("identify", {}).get("sensitivity", {}).get("combinations", [])
    an = cfg.get("analysis", {})
    for i, (case, creep) in enumerate(combos):
        if case not in an.get("cases", []) or creep not in an.get("creep_laws", []):
            raise _err(f"identify.sensitivity.combinations[{i}]", [case, creep],
                       f"case among analysis.cases = {an.get('cases')!r}, creep among analysis.creep_laws = "
                       f"{an.get('creep_laws')!r}")


def semantic_checks(cfg: dict, check_files: bool = True) -> None:
    """Cross-key checks a JSON schema cannot express (``cfg`` has passed the schema, defaults filled)."""
    for key in ("linear.rootlocus_kmh", "expansion.modes_kmh"):
        _check_grid(cfg, key)
    for key in ("calibration.k_bracket", "branches.v_range_kmh", "orbits.speed_window_kmh",
                "validate.table1.paper_range_kmh"):
        _check_pair(cfg, key)
    _check_names(cfg)
    _check_study(cfg)
    _check_speeds(cfg)
    _check_steps(cfg)
    _check_initial(cfg, check_files)
    _check_crosscheck(cfg)
    _check_identify(cfg)
    _check_variants(cfg)  # last: it validates each variant's config, which repeats the checks above
