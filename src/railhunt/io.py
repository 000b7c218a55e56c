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


def _jsonable(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.bool_,)):
        return bool(o)
    if isinstance(o, complex):
        return [o.real, o.imag]
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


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
