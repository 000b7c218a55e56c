"""Exact periodic orbits against the asymptotic branches and the speed ramp; the approximations' errors."""

from __future__ import annotations

import numpy as np

from . import new_figure
from .orbits import draw_branches, marker_legend, stability_legend


def exact_vs_approximations(orbits, branches: dict, ramp_trace: dict | None, errors: list[dict], title: str = "",
                            v_range=None):
    """Top: exact cycle branches (black), k-th approximation branches (colours), ramp trace (grey dots).
    Bottom: relative error of y_max of each order against the exact stable cycles, versus speed."""
    fig, (ax, bx) = new_figure(2, 1, figsize=(7.0, 6.6), sharex=True, layout="constrained",
                               gridspec_kw={"height_ratios": [2, 1]})
    if ramp_trace:
        ax.plot(ramp_trace["v_kmh"], np.asarray(ramp_trace["y_w11_amp_m"]) * 1e3, ".", color="0.6", ms=2,
                label="speed ramp (direct integration)", zorder=1)
    for k, rows in sorted(branches.items()):
        draw_branches(ax, rows, color=f"C{k - 1}", label=f"approximation {k}", markers=False, lw=1.0)
    draw_branches(ax, orbits, color="k", label="exact (periodic orbits)", lw=1.6)
    ax.set_ylabel("max $y_{w11}$ (mm)")
    marker_legend(ax, orbits)
    stability_legend(ax)
    h, lab = ax.get_legend_handles_labels()
    keep = {}
    for hh, ll in zip(h, lab):
        keep.setdefault(ll.split(":")[0], hh)
    ax.legend(keep.values(), keep.keys(), fontsize=7, loc="best")
    if title:
        ax.set_title(title)
    for k in sorted({e["order"] for e in errors}):
        es = [e for e in errors if e["order"] == k]
        # one curve per segment: consecutive compared cycles of one exact branch, in continuation order
        for n, seg in enumerate(dict.fromkeys(e.get("segment", 0) for e in es)):
            ss = [e for e in es if e.get("segment", 0) == seg]
            v = np.array([e["v_kmh"] for e in ss])
            r = np.array([np.nan if e["rel_error"] is None else e["rel_error"] for e in ss]) * 100
            bx.plot(v, r, ".-", color=f"C{k - 1}", ms=3, lw=0.8, label=f"approximation {k}" if n == 0 else None)
            miss = ~np.isfinite(r)
            if miss.any():
                bx.plot(v[miss], np.zeros(miss.sum()), "x", color=f"C{k - 1}", ms=5)
    bx.axhline(0, color="k", lw=0.6)
    bx.set_xlabel("speed (km/h)")
    bx.set_ylabel("error of $y_{\\max}$ (%)\n(x: no stable cycle)")
    if errors:
        bx.legend(fontsize=7)
    if v_range:
        bx.set_xlim(*v_range)
    return fig
