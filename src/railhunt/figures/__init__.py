"""Figures: one function per paper figure (3-10) plus the root locus.

Each submodule holds the figures of one stage. Figures are written as vector PDF
and PNG by :func:`save`.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..io import atomic_write_bytes  # noqa: E402

STYLE = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 110,
    "savefig.dpi": 150,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "font.size": 9,
    "legend.fontsize": 8,
    "lines.linewidth": 1.3,
}


def new_figure(*args, **kw):
    """``plt.subplots`` under the project style."""
    with plt.rc_context(STYLE):
        return plt.subplots(*args, **kw)


def save(fig, path: Path | str) -> list[Path]:
    """Save ``fig`` as ``<path>.pdf`` and ``<path>.png`` atomically (``path`` without suffix or with one)."""
    import io

    path = Path(path)
    stem = path.with_suffix("") if path.suffix in (".pdf", ".png") else path
    out = []
    for ext in ("pdf", "png"):
        buf = io.BytesIO()
        with plt.rc_context(STYLE):
            fig.savefig(buf, format=ext, bbox_inches="tight", metadata={"CreationDate": None} if ext == "pdf" else None)
        target = stem.with_suffix("." + ext)
        atomic_write_bytes(target, buf.getvalue())
        out.append(target)
    plt.close(fig)
    return out
