"""Bifurcation diagrams (Figs. 8-10) and steady modal amplitudes (Fig. 7) from branch tables.

Stable branches solid, unstable dashed (as in the paper); the equilibrium (y = 0) is drawn
stable below the linear critical speed and unstable above; labelled points A-D are marked.
"""

from __future__ import annotations

import numpy as np

from . import new_figure
from .orbits import stability_legend

LABEL_STYLE = dict(marker="o", ms=4, mfc="w", mec="k", ls="none", zorder=5)


def _runs(rows: list[dict]):
    """Consecutive rows of one branch with the same stability (failed rows split runs)."""
    run, out = [], []
    for r in rows:
        if r["point_type"] == "failed" or not np.isfinite(r["y_max_m"]):
            if len(run) > 1:
                out.append(run)
            run = []
            continue
        if run and r["stable"] != run[-1]["stable"]:
            out.append(run + [r])  # share the boundary point: no gap at a stability change
            run = [r]
            continue
        run.append(r)
    if len(run) > 1:
        out.append(run)
    return out


def _by_branch(rows):
    """Rows per branch, as a list of pieces (a branch continued in two charts has several; each is a curve)."""
    out = {}
    for r in rows:
        out.setdefault(r["branch"], {}).setdefault(r.get("piece", 0), []).append(r)
    return {b: list(ps.values()) for b, ps in out.items()}


def _stable_of_run(run):
    return run[1]["stable"] if len(run) > 1 else run[0]["stable"]


def branch_lines(ax, rows: list[dict], key: str, scale: float = 1.0, colors=True):
    """Draw one quantity of every branch against speed: stable solid, unstable dashed."""
    for k, (b, pieces) in enumerate(sorted(_by_branch(rows).items())):
        c = f"C{k % 10}" if colors else "k"
        for run in (r for rs in pieces for r in _runs(rs)):
            v = [r["v_kmh"] for r in run]
            y = [r[key] * scale for r in run]
            ax.plot(v, y, color=c, ls="-" if _stable_of_run(run) else "--", lw=1.2 if _stable_of_run(run) else 0.9)
        ax.plot([], [], color=c, label=f"branch {b}")


def _label_points(summary: dict) -> list[tuple[str, float, float]]:
    """(name, v_kmh, y_max_mm) of the labelled points A-D (A on the equilibrium)."""
    return [(name, d["v_kmh"], 0.0 if name == "A" else d.get("y_max_m", 0.0) * 1e3)
            for name, d in sorted(summary.get("labels", {}).items())]


def place_labels(ax, points: list[tuple[str, float, float]], size_pt: float = 9.0) -> list:
    """Annotate ``(text, x, y)`` points so that no two texts overlap: each takes the first offset of a short
    list (right above, right below, further above, left, ...) whose box is clear of the texts placed before
    (boxes estimated from the font size in display units). Returns the annotations."""
    fig = ax.figure
    px = size_pt * fig.dpi / 72.0  # font size in pixels
    offsets = [(4, 4), (4, -1.6 * size_pt), (4, 2.2 * size_pt), (-1.6 * size_pt, 4), (4, -3.0 * size_pt),
               (4, 3.6 * size_pt), (-1.6 * size_pt, -1.6 * size_pt)]
    placed, out = [], []
    for text, x, y in sorted(points, key=lambda p: (p[1], p[2])):
        X, Y = ax.transData.transform((x, y))
        w, h = 0.7 * px * len(text) + 2, px + 2
        for dx, dy in offsets:
            x0, y0 = X + dx * fig.dpi / 72.0, Y + dy * fig.dpi / 72.0
            box = (x0, y0, x0 + w, y0 + h)
            if not any(box[0] < b[2] and b[0] < box[2] and box[1] < b[3] and b[1] < box[3] for b in placed):
                break
        placed.append(box)
        out.append(ax.annotate(text, (x, y), textcoords="offset points", xytext=(dx, dy), fontsize=size_pt,
                               weight="bold"))
    return out


def structure_range(summary: dict, pad_kmh: float = 4.0) -> tuple[float, float]:
    """Speed range around the labelled points, v_nl and v_cr: where a zoomed panel should look."""
    vs = [summary["v_cr_kmh"]] + [p[1] for p in _label_points(summary)]
    vs += [c["v_kmh"] for c in summary.get("v_nl_candidates") or []][:1]
    lo, hi = min(vs), max(vs)
    pad = max(pad_kmh, 0.15 * (hi - lo))
    return lo - pad, hi + pad


def bifurcation_axes(ax, rows: list[dict], summary: dict, title: str = "", flange_m: float | None = None,
                     v_range: tuple[float, float] | None = None, legend: str | None = "center left"):
    """y_max (mm) against speed with the equilibrium, the labelled points and v_cr, v_nl.

    ``v_range``: the speed axis (default: the continuation range); the amplitude axis follows what is
    drawn inside it. ``legend``: its location (None: no legend).
    """
    v_cr = summary["v_cr_kmh"]
    lo, hi = summary.get("settings", {}).get("v_range_kmh",
                                             [min(r["v_kmh"] for r in rows), max(r["v_kmh"] for r in rows)])
    ax.plot([lo, v_cr], [0, 0], "k-", lw=1.4)
    ax.plot([v_cr, hi], [0, 0], "k--", lw=1.0)
    branch_lines(ax, rows, "y_max_m", 1e3)
    for _, v, y in _label_points(summary):
        ax.plot([v], [y], **LABEL_STYLE)
    b = summary.get("labels", {}).get("B")
    nl = (summary.get("v_nl_candidates") or [None])[0]
    pts = _label_points(summary)
    if nl is not None and (b is None or abs(b["v_kmh"] - nl["v_kmh"]) > 1e-9):
        # the nonlinear critical speed lies elsewhere than at B: on another branch, or at a torus bifurcation
        ax.plot([nl["v_kmh"]], [nl["y_max_m"] * 1e3], marker="s", ms=4, mfc="w", mec="k", ls="none", zorder=5)
        pts.append(("$v_{nl}$", nl["v_kmh"], nl["y_max_m"] * 1e3))
    flange_m = flange_m if flange_m is not None else summary.get("flange_clearance_m")
    if flange_m:
        ax.axhline(flange_m * 1e3, color="0.6", lw=0.6, ls=":")
    ax.axvline(v_cr, color="0.5", lw=0.6, ls=":")
    txt = f"$v_{{cr}}$ = {v_cr:.1f} km/h"
    if summary.get("v_nl_kmh") is not None:
        txt += f", $v_{{nl}}$ = {summary['v_nl_kmh']:.1f} km/h"
    ax.set_title((title + "\n" if title else "") + txt, fontsize=9)
    ax.set_xlim(*(v_range or (lo, hi)))
    if v_range is not None:
        inside = [r["y_max_m"] * 1e3 for r in rows
                  if v_range[0] <= r["v_kmh"] <= v_range[1] and np.isfinite(r["y_max_m"])]
        ax.set_ylim(-0.5, 1.08 * max(inside + [flange_m * 1e3 if flange_m else 1.0]))
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("max lateral displacement $y_{w11}$ (mm)")
    place_labels(ax, [p for p in pts if ax.get_xlim()[0] <= p[1] <= ax.get_xlim()[1]])
    if legend:
        stability_legend(ax, color="k")
        ax.legend(loc=legend, fontsize=7)


def bifurcation_figure(panels: list[tuple[list, dict, str]], flange_m: float | None = None, zoom: bool = False):
    """One bifurcation diagram per panel: (rows, summary, title). With ``zoom``, a second row shows each
    panel again over :func:`structure_range` (where the labelled points, v_nl and v_cr lie)."""
    nrow = 2 if zoom else 1
    fig, axs = new_figure(nrow, len(panels), figsize=(5.2 * len(panels), 4.2 * nrow), squeeze=False,
                          layout="constrained")
    for j, (rows, summ, title) in enumerate(panels):
        # with a zoomed row the structure is shown below: the legend goes where the top row is empty
        bifurcation_axes(axs[0, j], rows, summ, title, flange_m, legend="upper left" if zoom else "center left")
        if zoom:
            rng = structure_range(summ)
            bifurcation_axes(axs[1, j], rows, summ, f"zoom: {rng[0]:.0f}-{rng[1]:.0f} km/h", flange_m,
                             v_range=rng, legend=None)
            axs[0, j].axvspan(*rng, color="0.85", zorder=0, lw=0)
    return fig


def steady_figure(panels: list[tuple[list, dict, str]]):
    """Fig. 7: a1 and a2 (mm, left) and theta-hat (rad, right) of the steady states, one row per panel."""
    fig, axs = new_figure(len(panels), 2, figsize=(10, 3.4 * len(panels)), squeeze=False, layout="constrained")
    for (rows, _summ, title), (ax, bx) in zip(panels, axs):
        for k, (b, pieces) in enumerate(sorted(_by_branch(rows).items())):
            c = f"C{k % 10}"
            for run in (r for rs in pieces for r in _runs(rs)):
                st = _stable_of_run(run)
                v = [r["v_kmh"] for r in run]
                ax.plot(v, [r["a1"] * 1e3 for r in run], color=c, ls="-" if st else "--")
                ax.plot(v, [r["a2"] * 1e3 for r in run], color=c, ls="-" if st else "--", alpha=0.45)
                th = np.unwrap([r["theta"] for r in run])
                th = (th + np.pi) % (2 * np.pi) - np.pi
                bx.plot(v, th, ".", color=c, ms=2 if st else 1)
            ax.plot([], [], color=c, label=f"branch {b}")
        ax.set_ylabel("$a_1$ (opaque), $a_2$ (faint) (mm)")
        bx.set_ylabel(r"$\hat\theta$ (rad)")
        bx.set_ylim(-np.pi, np.pi)
        for z in (ax, bx):
            z.set_xlabel("speed (km/h)")
            z.set_title(title, fontsize=9)
        stability_legend(ax, color="k")
        ax.legend(fontsize=7)
    return fig
