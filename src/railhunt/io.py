"""Result files: atomic writes, JSON with provenance."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from . import __version__


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success it is renamed to ``path``, on error removed.

    For writers that want a file name rather than a file object (e.g. a rerun recording). The file gets
    the ordinary permissions of the umask, not mkstemp's 0600.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_UMASK)
        os.close(fd)
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


@contextlib.contextmanager
def exclusive(lock_file):
    """Hold an exclusive advisory lock on ``lock_file`` (created if missing) for the ``with`` block.

    Makes one process do a cached computation while another that needs the same entry waits for it (the
    tests' session and its background smoke run both load the models on a fresh machine), instead of both
    doing it and one result overwriting the other.
    """
    import fcntl

    lock_file = Path(lock_file)
    lock_file.parent.mkdir(parents=True, exist_ok=True)
    with open(lock_file, "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def cached_pickle(path, compute):
    """``compute()``, kept as a pickle at ``path`` (an entry of the code cache): read when it is there, else
    computed and written atomically. One process computes an entry while another that wants it waits (a lock
    beside it); an entry that cannot be read is computed again and rewritten."""
    import pickle

    path = Path(path)
    with exclusive(path.with_suffix(".lock")):
        if path.is_file():
            try:
                return pickle.loads(path.read_bytes())
            except Exception:  # a truncated or foreign file: computed again below
                pass
        out = compute()
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, pickle.dumps(out))
        return out


def _atomic(path: Path, write) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())


def atomic_write_text(path, text: str) -> None:
    """Write text to ``path`` via a temporary file and rename: never half-written."""
    _atomic(Path(path), lambda fh: fh.write(text.encode()))


def atomic_write_bytes(path, data: bytes) -> None:
    _atomic(Path(path), lambda fh: fh.write(data))


def plain(v):
    """``v`` in plain JSON values, the one sanitiser of every result: numpy scalars and arrays become Python
    numbers and lists, a complex number ``[re, im]``, a tuple a list, a Path a string; lists, tuples and dicts
    are converted element by element; anything else is returned unchanged."""
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, (complex, np.complexfloating)):
        return [float(v.real), float(v.imag)]
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, Path):
        return str(v)
    return v


def _jsonable(o):
    """``json.dumps``'s hook for what it cannot write itself (:func:`plain`); anything else is an error."""
    out = plain(o)
    if out is o:
        raise TypeError(f"not JSON-serialisable: {type(o).__name__}")
    return out


def write_json(path, data: dict, param_hash: str | None = None) -> None:
    """Write a result JSON atomically, stamped with the package version (and parameter hash)."""
    out = dict(data)
    out.setdefault("railhunt_version", __version__)
    if param_hash is not None:
        out.setdefault("param_hash", param_hash)
    atomic_write_text(path, json.dumps(out, indent=2, sort_keys=False, default=_jsonable, allow_nan=False) + "\n")


def read_json(path) -> dict:
    return json.loads(Path(path).read_text())


def write_npz(path, compressed: bool = False, **arrays) -> None:
    """Write an NPZ atomically (``np.savez``, or ``np.savez_compressed`` with ``compressed``)."""
    save = np.savez_compressed if compressed else np.savez
    _atomic(Path(path), lambda fh: save(fh, **arrays))
