"""Map of the critical speeds over a two-parameter grid (the parameter study)."""

from __future__ import annotations

import numpy as np

from . import new_figure


def study_map(rows: list[dict], xkey: str, ykey: str, title: str = ""):
    """Two panels: linear and nonlinear critical speed over (x, y); failed points marked with a cross."""
    xs = sorted({r[xkey] for r in rows})
    ys = sorted({r[ykey] for r in rows})
    fig, axes = new_figure(1, 2, figsize=(9.5, 3.8), layout="constrained", sharey=True)
    for ax, key, name in zip(axes, ("v_cr_kmh", "v_nl_kmh"), ("linear critical speed", "nonlinear critical speed")):
        Z = np.full((len(ys), len(xs)), np.nan)
        for r in rows:
            Z[ys.index(r[ykey]), xs.index(r[xkey])] = np.nan if r[key] is None else r[key]
        if np.isfinite(Z).any():
            m = ax.pcolormesh(_edges(xs), _edges(ys), np.ma.masked_invalid(Z), shading="flat", cmap="viridis")
            fig.colorbar(m, ax=ax, label=f"{name} (km/h)")
            for yi, yv in enumerate(ys):
                for xi, xv in enumerate(xs):
                    if np.isfinite(Z[yi, xi]):
                        ax.text(xv, yv, f"{Z[yi, xi]:.0f}", ha="center", va="center", fontsize=7, color="w")
        bad = [(r[xkey], r[ykey]) for r in rows if r["status"] != "ok" or r[key] is None or not np.isfinite(r[key])]
        if bad:
            ax.plot(*zip(*bad), "rx", ms=8, label="failed")
            ax.legend(loc="upper right")
        ax.set_xlabel(xkey)
        ax.set_title(name)
    axes[0].set_ylabel(ykey)
    if title:
        fig.suptitle(title)
    return fig


def _edges(v):
    v = np.asarray(v, dtype=float)
    if v.size == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.r_[v[0] - (mid[0] - v[0]), mid, v[-1] + (v[-1] - mid[-1])]
