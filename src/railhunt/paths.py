"""Locations of the repository's files and of results: ask here, never hard-code a path."""

from __future__ import annotations

from pathlib import Path

#: the repository root (the package is installed in editable mode from src/)
REPO = Path(__file__).resolve().parents[2]
CONFIG_DIR = REPO / "config"
DEFAULT_CONFIG = CONFIG_DIR / "config.yaml"
SRC = REPO / "src"
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"
RESULTS = REPO / "results"


def cache_dir() -> Path:
    """The cache of derived and generated code (models, orbit kernels, the derived expansion):
    ``$RAILHUNT_CACHE``, else ``~/.cache/railhunt``. Every entry is keyed by a hash of what it is made from."""
    import os

    env = os.environ.get("RAILHUNT_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "railhunt"


def run_dir(run: str, root: Path | str = RESULTS) -> Path:
    """``results/<run>/``."""
    return Path(root) / run


def case_dir(run: str, case: str, creep: str, root: Path | str = RESULTS) -> Path:
    """``results/<run>/<case>/<creep>/``."""
    return run_dir(run, root) / case / creep


def model_dir(run: str, creep: str, root: Path | str = RESULTS) -> Path:
    """``results/<run>/model/<creep>/``: the generated code of the model stage."""
    return run_dir(run, root) / "model" / creep
