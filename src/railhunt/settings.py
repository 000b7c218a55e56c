"""One pattern for every stage's settings: a frozen dataclass built strictly from its config section.

Each stage's settings class (:class:`railhunt.simulate.limitcycle.CycleSettings`,
:class:`railhunt.simulate.ramp.RampSettings`, :class:`railhunt.branches.BranchSettings`,
:class:`railhunt.validate.ValidateSettings`, :class:`railhunt.crosscheck.driver.AutoSettings`,
:class:`railhunt.orbits.branch.OrbitSettings` through :func:`railhunt.orbits.run.continuation_settings`,
:class:`railhunt.identify.stage.IdentifySettings`) has a
``from_config`` that calls :func:`from_section`. Its field defaults are the shipped config's values
(``config/config.yaml``, checked by ``tests/test_settings.py``), so code that builds a class from its defaults
runs what the pipeline runs; the schema (``workflow/schemas/config.schema.yaml``) remains the place where a
setting is documented and range-checked.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import MISSING, fields
from typing import TypeVar

from .params import ConfigError

T = TypeVar("T")


def from_section(cls: type[T], section: Mapping, where: str, *, rename: Mapping[str, str] | None = None,
                 skip: Iterable[str] = ()) -> T:
    """``cls`` from the config section ``where`` (e.g. ``"ramp"``).

    Every key of ``section`` must name a field of ``cls`` (after ``rename``, config key -> field name) or be in
    ``skip`` (keys the section holds for another consumer); lists become tuples (the classes are frozen); fields the
    section does not give keep their default. An unknown key is a :class:`ConfigError` naming ``where.key``, and so
    is a missing one for a field without a default.
    """
    rename = dict(rename or {})
    names = {f.name for f in fields(cls)}
    # a renamed field is known by its config key only
    known = {k: v for k, v in rename.items() if v in names} | {n: n for n in names - set(rename.values())}
    skip = set(skip)
    kw = {}
    for key, value in section.items():
        if key in skip:
            continue
        if key not in known:
            raise ConfigError(f"{where}.{key} = {value!r}: unknown setting (known: {', '.join(sorted(known))})")
        kw[known[key]] = tuple(value) if isinstance(value, list) else value
    missing = [f.name for f in fields(cls) if f.name not in kw and f.default is MISSING
               and f.default_factory is MISSING]
    if missing:
        inv = {v: k for k, v in known.items()}
        raise ConfigError(f"{where}: missing setting(s) {', '.join(inv.get(m, m) for m in missing)}")
    return cls(**kw)
