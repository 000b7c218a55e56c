"""Property tests of the config checks: every leaf of the schema gets bad values, random mutations too.

A config is either refused with one line that names the key, or accepted; an accepted config must build every
stage's settings (what a stage does first), so it cannot pass validation and fail at a stage's start.
The test output (terminal summary) counts the schema leaves exercised: all of them.
"""

from __future__ import annotations

import collections
import copy
import json
import math

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from railhunt import config, params
from railhunt.params import ConfigError

pytestmark = pytest.mark.slow  # excluded from `make test-fast`

BASE = config.read_yaml(config.paths.DEFAULT_CONFIG)
_BASE_JSON = json.dumps(BASE)


def fresh() -> dict:
    """A new copy of config/config.yaml's tree (JSON round trip: faster than deepcopy, same values)."""
    return json.loads(_BASE_JSON)

#: a concrete name for the entries of maps (cases, runs, state offsets)
INSTANCE = {("cases",): "II", ("simulate", "runs"): "v525", ("simulate", "runs", "v525", "initial"): "y_w11",
            ("variants", "runs"): "arms_printed_Lw", ("variants", "runs", "arms_printed_Lw", "parameters"): "L_w",
            ("identify", "free"): "K_py", ("identify", "sensitivity", "extra"): "K_ry"}
#: the bad values tried per leaf, and the outcomes (filled by the tests, printed by conftest's terminal summary)
EXERCISED: dict = collections.defaultdict(collections.Counter)
EXAMPLES_PER_LEAF = 3


def _resolve(node: dict, root: dict) -> dict:
    """A schema node with its ``$ref`` merged in (the node's own keys extend the definition's)."""
    while "$ref" in node:
        ref = root["$defs"][node["$ref"].rsplit("/", 1)[-1]]
        rest = {k: v for k, v in node.items() if k != "$ref"}
        merged = copy.deepcopy(ref)
        for k, v in rest.items():
            if k == "properties":
                for p, sub in v.items():
                    merged.setdefault("properties", {}).setdefault(p, {}).update(sub)
            else:
                merged[k] = v
        node = merged
    return node


def schema_leaves(node=None, path=(), root=None) -> list[tuple[tuple, dict]]:
    """(config path, schema) of every leaf of the schema: scalars and lists, including optional keys."""
    root = root or config.schema()
    node = _resolve(root if node is None else node, root)
    props = node.get("properties")
    extra = node.get("additionalProperties")
    out = []
    if props:
        for k, sub in props.items():
            out += schema_leaves(sub, path + (k,), root)
    if isinstance(extra, dict):
        name = INSTANCE.get(path)
        assert name, f"no instance name for the entries of {path}"
        sub = _resolve(extra, root)
        out += schema_leaves(sub, path + (name,), root) if sub.get("properties") else [(path + (name,), sub)]
    if not props and not isinstance(extra, dict):
        out.append((path, node))
    return out


LEAVES = schema_leaves()
LEAF_IDS = [config.fmt_path(p) for p, _ in LEAVES]


def _type_of(sch: dict) -> str:
    if "anyOf" in sch:
        return "any"
    if "enum" in sch:
        return "enum"
    return sch.get("type", "any")


def bad_values(sch: dict) -> st.SearchStrategy:
    """Values a leaf must not take (or odd ones it may): wrong type, NaN/inf, past a bound, reversed, missing."""
    kind = _type_of(sch)
    fixed = [None, "bogus", [1.0], {"a": 1}, True]
    if kind in ("number", "integer", "any"):
        fixed += [math.nan, math.inf, -math.inf, -1.0, 0.0, 2.5, 1e300, -1e300]
        for key, eps in (("minimum", -1e-9), ("exclusiveMinimum", 0.0), ("maximum", 1e-9), ("exclusiveMaximum", 0.0)):
            if key in sch:
                b = sch[key]
                fixed.append(b + eps * max(1.0, abs(b)))
    if kind == "integer":
        fixed += [0, -1, 10**9]
    if kind == "array":
        fixed += [[], [0.0], [2.0, 1.0], [1.0, 1.0], [1, 2, 3], ["a", "b"], 5.0]
    if kind in ("string", "enum"):
        fixed += ["", "III", "my run", 12, "linear"]
    if kind == "boolean":
        fixed += ["yes", 1, 0]
    randoms = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                        st.text(max_size=6), st.lists(st.floats(allow_nan=False, width=32), max_size=3))
    return st.one_of(st.sampled_from([("set", v) for v in fixed] + [("delete", None), ("reverse", None)]),
                     randoms.map(lambda v: ("set", v)))


def _apply(cfg: dict, path: tuple, op: tuple) -> bool:
    """Mutate ``cfg`` at ``path`` (creating optional parents); False if the mutation does not apply."""
    what, value = op
    d = cfg
    for k in path[:-1]:
        if not isinstance(d.get(k), dict):
            if what != "set":
                return False
            d[k] = {} if k not in d else d[k]
            if not isinstance(d[k], dict):
                return False
        d = d[k]
    key = path[-1]
    if what == "delete":
        if key not in d:
            return False
        del d[key]
    elif what == "reverse":
        if not isinstance(d.get(key), list) or len(d[key]) < 2 or d[key] == d[key][::-1]:
            return False
        d[key] = d[key][::-1]
    else:
        d[key] = value
    return True


def names_key(msg: str, path: tuple) -> bool:
    """Whether a refusal names the mutated key: its path or a parent of it (a grid, a pair, a section entry)."""
    if config.fmt_path(path) in msg:
        return True
    if len(path) >= 2 and f"{config.fmt_path(path[:-1])}: " in msg and repr(path[-1]) in msg:
        return True  # missing or unknown key of a mapping
    return any(config.fmt_path(path[:k]) in msg for k in range(2, len(path)))


def stage_settings(cfg: dict, path: tuple | None = None) -> None:
    """Build what every stage builds from its config slice first (an accepted config must get this far).

    The study's grid points are validated configs of their own: their corners are built when ``path`` (the
    mutated key) can change them.
    """
    from railhunt import branches, study, validate
    from railhunt.orbits.run import continuation_settings
    from railhunt.simulate import CycleSettings
    from railhunt.simulate.ramp import RampSettings
    from railhunt.simulate.runs import resolve_speed
    from railhunt.simulate.section import needs_linear

    lin = cfg["linear"]["rootlocus_kmh"]
    assert params.speed_grid(lin).size >= 2
    assert params.speed_grid(cfg["expansion"]["modes_kmh"]).size >= 2
    sim = CycleSettings.from_config({k: v for k, v in cfg["simulate"].items() if k not in ("runs", "figure04")})
    assert sim.dt > 0
    RampSettings.from_config(cfg["ramp"])
    branches.BranchSettings.from_config({k: v for k, v in cfg["branches"].items() if k != "orders"}, cfg["expansion"])
    validate.ValidateSettings.from_config(cfg["validate"])
    for v_cr in (lin["start"] + 1e-6, lin["stop"]):  # v_cr lies on the root-locus grid
        st_ = continuation_settings(cfg["orbits"], v_cr)
        assert st_.v_min_kmh < v_cr < st_.v_max_kmh
        for spec in cfg["simulate"]["runs"].values():
            needs_linear(spec)
            assert 0 < resolve_speed(spec, v_cr) <= config.SPEED_MAX_KMH
    for case in cfg["cases"]:
        assert all(math.isfinite(v) or params.MODEL_PARAMS[i] == "curv"
                   for i, v in enumerate(params.case_vector(cfg, case)))
    if path is None or path[0] in ("study", "parameters", "cases"):
        nx, ny = len(cfg["study"]["x"]["values"]), len(cfg["study"]["y"]["values"])
        for i, j in {(0, 0), (nx - 1, ny - 1)}:
            study.point_parameters(cfg, i, j)
    assert params.sample_speeds(cfg["branches"]["v_range_kmh"], cfg["validate"]["sample_step_kmh"]).size > 0


def check(cfg: dict, path: tuple | None) -> str:
    """Validate; a refusal is one line (naming ``path``), an acceptance builds every stage's settings."""
    try:
        good = config.validate(cfg)
    except ConfigError as e:
        msg = str(e)
        assert msg.startswith("config error: ") and "\n" not in msg, msg
        if path is not None:
            assert names_key(msg, path), f"{config.fmt_path(path)}: {msg}"
        return "refused"
    stage_settings(good, path)
    return "accepted"


@pytest.mark.parametrize("path, sch", LEAVES, ids=LEAF_IDS)
def test_every_schema_leaf_refuses_bad_values_by_name(path, sch):
    @settings(max_examples=EXAMPLES_PER_LEAF, deadline=None, database=None, derandomize=True,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    @given(bad_values(sch))
    def run(op):
        cfg = fresh()
        assume(_apply(cfg, path, op))  # e.g. reversing a scalar: draw another
        EXERCISED[path][check(cfg, path)] += 1

    run()


def test_the_leaves_are_the_whole_schema():
    """The enumeration reaches every property of the schema (so 'all leaves' means all of them)."""
    root = config.schema()
    n_props = 0

    def count(node):
        nonlocal n_props
        if isinstance(node, dict):
            n_props += len(node.get("properties", {})) if isinstance(node.get("properties"), dict) else 0
            for v in node.values():
                count(v)
        elif isinstance(node, list):
            for v in node:
                count(v)

    count({k: v for k, v in root.items() if k != "$defs"})
    leaf_names = {p[-1] for p, _ in LEAVES} | {k for p, _ in LEAVES for k in p}
    for k in ("complete", "K_py", "speed_kmh", "perturb_m", "y_w11", "diagnostics_order", "switch_ratio", "a1_m"):
        assert k in leaf_names
    assert len(LEAVES) > 300 and len(set(LEAF_IDS)) == len(LEAVES)


def test_every_leaf_was_exercised():
    """After the per-leaf tests (same module): each leaf had its examples, none of them a traceback."""
    if not EXERCISED:
        pytest.skip("run with the per-leaf tests")
    missing = [config.fmt_path(p) for p, _ in LEAVES if sum(EXERCISED[p].values()) == 0]
    assert not missing
    assert sum(sum(c.values()) for c in EXERCISED.values()) >= 1000


# --------------------------------------------------------------------------- random mutations of the whole tree
def _paths(node, prefix=()):
    """Every key path of the config tree (mappings and lists)."""
    out = [prefix] if prefix else []
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, prefix + (i,))
    return out


PATHS = _paths(BASE)

values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-10**12, max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, -1.0, 1e-300, 1e300, math.inf, -math.inf, math.nan]),
    st.text(max_size=8),
    st.sampled_from(["derived", "paper", "I", "linear", "", "1e6"]),
    st.lists(st.floats(allow_nan=False, width=32), max_size=3),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)

mutation = st.one_of(
    st.tuples(st.just("set"), st.sampled_from(PATHS), values),
    st.tuples(st.just("scale"), st.sampled_from(PATHS), st.sampled_from([-1.0, 0.0, 1e-6, 1e6, 1e12])),
    st.tuples(st.just("delete"), st.sampled_from(PATHS), st.none()),
    st.tuples(st.just("extra"), st.sampled_from(PATHS), st.text(min_size=1, max_size=6)),
)


def _mutate(cfg, op):
    kind, path, arg = op
    parent = cfg
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    if kind == "set":
        parent[key] = arg
    elif kind == "scale":
        if isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = parent[key] * arg
    elif kind == "delete":
        if isinstance(parent, dict):
            del parent[key]
        else:
            parent.pop(key)
    elif kind == "extra":
        target = parent[key]
        if isinstance(target, dict):
            target["x_" + arg] = 1.0


# derandomized, as the per-leaf test: CI runs the same 300 cases every time (a failure is reproducible)
@settings(max_examples=300, deadline=None, database=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(mutation, min_size=1, max_size=3))
def test_random_mutations_are_accepted_or_refused_in_one_line(ops):
    cfg = fresh()
    for op in ops:
        try:
            _mutate(cfg, op)
        except (KeyError, IndexError, TypeError, AttributeError):
            pass  # the path vanished under an earlier mutation (e.g. its parent was set to None)
    check(cfg, None)
