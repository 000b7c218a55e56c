"""Initial states of the named simulation runs: what each kind takes, and state files.

A run's ``initial`` (config ``simulate.runs.<name>.initial``) is one of

* ``{kind: perturb, <state>: offset, ...}``: the equilibrium plus offsets by state name (SI);
* ``{kind: cycle, perturb_m: 0.01}``: on the large cycle, reached from above;
* ``{kind: file, path: x.npz, key: x0}``: a whole state from an ``.npz`` file: an array of the 62 state
  values under ``key`` (default ``x0``); a file that also names its states (an array ``state_names``, as the
  simulate stage's ``sim/<name>.npz`` does beside ``x_final``) must name them as :data:`railhunt.dofs.STATE_NAMES`.

State names come from the DOF table (:mod:`railhunt.dofs`). :func:`check_spec` refuses a bad spec or file
with one line before any stage runs; :func:`read_state_file` is the one reader of state files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import dofs
from .params import ConfigError

#: the keys each kind takes besides ``kind`` (``None``: the state names)
KIND_KEYS: dict[str, tuple | None] = {"perturb": None, "cycle": ("perturb_m",), "file": ("path", "key")}
NAMES_ARRAY = "state_names"


def allowed_names() -> str:
    """The state names in words, from the DOF table."""
    groups: dict[tuple, list] = {}
    for body, coords in dofs.BODY_COORDS.items():
        groups.setdefault(coords, []).append(body)
    parts = [f"{'/'.join(c)} of {', '.join(b)}" for c, b in groups.items()]
    return (f"<coordinate>_<body> with {'; '.join(parts)} (e.g. {dofs.Q_NAMES[dofs.Y_W11]}), and their rates "
            f"d_<coordinate>_<body> (e.g. d_{dofs.Q_NAMES[dofs.Y_W11]}); {dofs.N_STATES} names in all")


def check_spec(init: dict, where: str, check_files: bool = True, base_dir: Path | str = ".") -> None:
    """Refuse an ``initial`` spec whose keys do not belong to its kind, or whose file is not a state."""
    kind = init["kind"]
    keys = KIND_KEYS[kind]
    for k, v in init.items():
        if k == "kind":
            continue
        if keys is None:
            if k not in dofs.STATE_NAMES:
                other = [kk for kk, ks in KIND_KEYS.items() if ks and k in ks]
                hint = (f"a key of kind {other[0]}, not of kind perturb" if other else
                        f"not a state name; allowed: {allowed_names()}")
                raise ConfigError(f"config error: {where}.{k} = {v!r}: {hint}")
        elif k not in keys:
            allowed = ", ".join(keys)
            what = "a state offset (kind perturb)" if k in dofs.STATE_NAMES else "not a key of any kind"
            raise ConfigError(f"config error: {where}.{k} = {v!r}: {what}; kind {kind} takes {allowed}")
    if kind == "file":
        if "path" not in init:
            raise ConfigError(f"config error: {where}: kind file needs 'path' (an .npz file with the "
                              f"{dofs.N_STATES} state values under 'key', default x0)")
        if check_files:
            read_state_file(Path(base_dir) / init["path"], init.get("key", "x0"), where=f"{where}.path")


def read_state_file(path, key: str = "x0", where: str | None = None) -> np.ndarray:
    """The 62-state vector stored under ``key`` in an ``.npz`` file, checked against the DOF table.

    Raises :class:`ConfigError` with one line naming the file (and ``where``, the config key) otherwise.
    """
    head = f"config error: {where} = {str(path)!r}" if where else f"initial state file {path}"
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{head}: no such file (paths are relative to the working directory)")
    try:
        with np.load(path, allow_pickle=False) as d:
            files = list(d.files)
            if key not in files:
                raise ConfigError(f"{head}: no array {key!r} (the file has {', '.join(files) or 'none'}; "
                                  "set initial.key)")
            x = np.asarray(d[key])
            names = d[NAMES_ARRAY] if NAMES_ARRAY in files else None
    except ConfigError:
        raise
    except (OSError, ValueError, EOFError) as e:  # not an npz, truncated, pickled objects
        raise ConfigError(f"{head}: not a readable .npz file ({type(e).__name__}: {str(e).splitlines()[0]})") from None
    if x.dtype.kind not in "iuf":
        raise ConfigError(f"{head}: array {key!r} holds {x.dtype} values, not numbers")
    if x.shape != (dofs.N_STATES,):
        raise ConfigError(f"{head}: array {key!r} has shape {x.shape}; a state is {dofs.N_STATES} values in the "
                          f"order of railhunt.dofs.STATE_NAMES ({dofs.STATE_NAMES[0]}, ..., {dofs.STATE_NAMES[-1]})")
    x = x.astype(float)
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise ConfigError(f"{head}: array {key!r}: {dofs.STATE_NAMES[bad[0]]} = {float(x[bad[0]])!r} is not finite")
    if names is not None:
        names = [str(n) for n in np.asarray(names).ravel()]
        if names != list(dofs.STATE_NAMES):
            unknown = [n for n in names if n not in dofs.STATE_NAMES]
            if unknown:
                raise ConfigError(f"{head}: {NAMES_ARRAY} has {unknown[0]!r}, not a state name; allowed: "
                                  f"{allowed_names()}")
            missing = [n for n in dofs.STATE_NAMES if n not in names]
            if missing or len(names) != dofs.N_STATES:
                raise ConfigError(f"{head}: {NAMES_ARRAY} lists {len(names)} names"
                                  + (f", without {missing[0]!r}" if missing else "")
                                  + f"; a state is the {dofs.N_STATES} names of railhunt.dofs.STATE_NAMES")
            i = next(i for i, (a, b) in enumerate(zip(names, dofs.STATE_NAMES)) if a != b)
            raise ConfigError(f"{head}: {NAMES_ARRAY} is in another order ({names[i]!r} at position {i}, where "
                              f"railhunt.dofs.STATE_NAMES has {dofs.STATE_NAMES[i]!r})")
    return x
