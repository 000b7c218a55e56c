"""The space the identification searches: free parameter groups, each in a physical range, on a unit cube.

A *group* is one free number that sets one or more config parameters to the same value (the four primary spans
``b_t1..b_t4`` are one group, ``b_t``). Each group maps linearly (or logarithmically, for stiffnesses spanning a
decade) from ``[0, 1]`` onto its range, so the optimiser works on a well-scaled unit cube and every point of the
cube is a vehicle inside the documented ranges (``docs/parameters.md``).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..params import ConfigError


@dataclass(frozen=True)
class Group:
    """One free number: the config keys it sets, its range and scale."""

    name: str
    keys: tuple[str, ...]
    lo: float
    hi: float
    log: bool

    def value(self, u: float) -> float:
        """Parameter value at unit coordinate ``u`` in [0, 1]."""
        if self.log:
            return float(math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo))))
        return float(self.lo + u * (self.hi - self.lo))

    def unit(self, value: float) -> float:
        """Unit coordinate of a parameter value (outside [0, 1] when the value is outside the range)."""
        if self.log:
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (value - self.lo) / (self.hi - self.lo)


@dataclass(frozen=True)
class FitSpace:
    groups: tuple[Group, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(g.name for g in self.groups)

    @property
    def keys(self) -> tuple[str, ...]:
        """Every config key the space sets, group by group."""
        return tuple(k for g in self.groups for k in g.keys)

    @property
    def dim(self) -> int:
        return len(self.groups)

    @classmethod
    def from_config(cls, free: Mapping, parameters: Mapping) -> FitSpace:
        """From the config's ``identify.free`` section; every key must be a parameter of ``parameters``.

        ``free`` maps a group name to ``{range: [lo, hi], scale: linear|log, keys: [...]}`` (``keys`` defaults to
        the group name).
        """
        groups = []
        seen: dict[str, str] = {}
        for name, spec in free.items():
            keys = tuple(spec.get("keys", [name]))
            lo, hi = map(float, spec["range"])
            where = f"identify.free.{name}"
            if not lo < hi:
                raise ConfigError(f"{where}.range = {[lo, hi]}: need lo < hi")
            log = spec.get("scale", "linear") == "log"
            if log and lo <= 0:
                raise ConfigError(f"{where}.range = {[lo, hi]}: a log scale needs lo > 0")
            for k in keys:
                if k not in parameters:
                    raise ConfigError(f"{where}.keys: {k!r} is not a parameter of the config")
                if parameters[k].get("value") == "derived":
                    raise ConfigError(f"{where}.keys: {k!r} is derived from other parameters; free those instead")
                if k in seen:
                    raise ConfigError(f"{where}.keys: {k!r} is already free in group {seen[k]!r}")
                seen[k] = name
            groups.append(Group(name, keys, lo, hi, log))
        if not groups:
            raise ConfigError("identify.free: no free parameter")
        return cls(tuple(groups))

    def values(self, u) -> dict[str, float]:
        """``{config key: value}`` at unit point ``u``."""
        u = np.asarray(u, dtype=float)
        return {k: g.value(float(ui)) for g, ui in zip(self.groups, u) for k in g.keys}

    def unit_of(self, parameters: Mapping) -> np.ndarray:
        """Unit point of a config's parameter section (first key of each group)."""
        return np.array([g.unit(float(parameters[g.keys[0]]["value"])) for g in self.groups])

    def apply(self, parameters: Mapping, u, source: str) -> dict:
        """A copy of a config ``parameters`` section with the free keys set from ``u`` and tagged ``source``."""
        out = copy.deepcopy(dict(parameters))
        for k, v in self.values(u).items():
            out[k] = dict(out[k], value=v, source=source)
        return out
