"""Phase portraits of the lateral displacement (the paper's Figs. 4-6): y_w11 against dy_w11/dt."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import new_figure


def phase_portraits(panels: Sequence[dict], extra: dict | None = None, ncols: int | None = None):
    """One phase-plane panel per entry of ``panels``.

    Parameters
    ----------
    panels : sequence of dict
        Each with ``y`` and ``dy`` (the converged cycle: m, m/s; drawn in mm and m/s), ``title``, and
        optionally ``label`` (legend of the cycle), ``approach`` (``(y, dy)`` of the
        transient, drawn faintly) and ``key`` (identifies the panel for ``extra``).
    extra : dict, optional
        ``key -> list of curves`` added to that panel, each a dict with ``y``, ``dy``,
        ``label`` and optional matplotlib style keywords (e.g. the asymptotic
        approximation's cycle for comparison).

    Returns
    -------
    matplotlib Figure
    """
    n = len(panels)
    ncols = ncols or n
    nrows = int(np.ceil(n / ncols))
    fig, axes = new_figure(nrows, ncols, figsize=(3.4 * ncols, 3.2 * nrows), squeeze=False)
    extra = extra or {}
    for ax, pan in zip(axes.flat, panels):
        if pan.get("approach") is not None:
            ya, dya = pan["approach"]
            ax.plot(np.asarray(ya) * 1e3, dya, color="0.8", lw=0.5, label="transient", zorder=1)
        ax.plot(np.asarray(pan["y"]) * 1e3, pan["dy"], color="k", lw=1.3,
                label=pan.get("label", "direct integration (RK4)"), zorder=3)
        for cur in extra.get(pan.get("key"), []):
            style = {k: v for k, v in cur.items() if k not in ("y", "dy", "label")}
            style.setdefault("ls", "--")
            ax.plot(np.asarray(cur["y"]) * 1e3, cur["dy"], label=cur.get("label"), zorder=4, **style)
        ax.set_xlabel("lateral displacement $y_{w11}$ (mm)")
        ax.set_ylabel("lateral velocity $\\dot y_{w11}$ (m/s)")
        ax.set_title(pan.get("title", ""), fontsize=8)
        ax.legend(loc="center", fontsize=7)  # the inside of a cycle is empty
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return fig
