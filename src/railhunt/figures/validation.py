"""Figs. 5 and 6: phase portraits of direct integrations started on steady states of the modulation equations."""

from __future__ import annotations

import numpy as np

from . import new_figure


def started_on_steady_states(examples: list[dict], title: str = ""):
    """One phase-plane panel per example: trajectory, start (circle) and end (triangle), as in the paper.

    Each example: ``t``, ``y``, ``dy`` arrays and ``title``; ``held`` says whether the predicted stability held.
    """
    n = max(1, len(examples))
    fig, axes = new_figure(1, n, figsize=(3.3 * n, 3.2), squeeze=False, layout="constrained")
    for ax, e in zip(axes[0], examples):
        y, dy = np.asarray(e["y"]) * 1e3, np.asarray(e["dy"])
        ax.plot(y, dy, color="0.3", lw=0.5)
        k = max(1, len(y) // 8)
        ax.plot(y[-k:], dy[-k:], color="k", lw=1.2)
        ax.plot(y[0], dy[0], "o", color="C0", ms=6, label="initial state")
        ax.plot(y[-1], dy[-1], "^", color="C3", ms=6, label="final state")
        ax.set_xlabel("$y_{w11}$ (mm)")
        ax.set_title(e["title"], fontsize=8, color="k" if e.get("held", True) else "C3")
    if examples:
        axes[0][0].set_ylabel("$\\dot y_{w11}$ (m/s)")
        axes[0][0].legend(loc="best", fontsize=7)
    else:
        axes[0][0].axis("off")
        axes[0][0].text(0.5, 0.5, "no steady state of this kind on the branches", ha="center", va="center",
                        transform=axes[0][0].transAxes)
    if title:
        fig.suptitle(title)
    return fig
