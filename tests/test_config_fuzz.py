"""Property test: any mutation of the config is either accepted or refused with the one-line message."""

from __future__ import annotations

import copy
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railhunt import config, params
from railhunt.params import ConfigError

BASE = config.read_yaml(config.paths.DEFAULT_CONFIG)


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


def _apply(cfg, op):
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


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(mutation, min_size=1, max_size=3))
def test_validation_accepts_or_refuses_in_one_line(ops):
    cfg = copy.deepcopy(BASE)
    for op in ops:
        try:
            _apply(cfg, op)
        except (KeyError, IndexError, TypeError):
            pass  # the path vanished under an earlier mutation
    try:
        good = config.validate(cfg)
    except ConfigError as e:
        msg = str(e)
        assert msg.startswith("config error: ") and "\n" not in msg
        return
    # accepted: every case must then give a finite parameter vector
    for case in good["cases"]:
        p = params.case_vector(good, case)
        assert all(math.isfinite(v) or params.MODEL_PARAMS[i] == "curv" for i, v in enumerate(p))
