"""Bifurcation diagrams (Figs. 8-10) and steady modal amplitudes (Fig. 7) from branch tables.

Stable branches solid, unstable dashed (as in the paper); the equilibrium (y = 0) is drawn
stable below the linear critical speed and unstable above; labelled points A-D are marked.
"""

from __future__ import annotations

import numpy as np

from . import new_figure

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


def bifurcation_axes(ax, rows: list[dict], summary: dict, title: str = "", flange_m: float | None = None):
    """y_max (mm) against speed with the equilibrium, the labelled points and v_cr, v_nl."""
    v_cr = summary["v_cr_kmh"]
    lo, hi = summary.get("settings", {}).get("v_range_kmh", [min(r["v_kmh"] for r in rows), max(r["v_kmh"] for r in rows)])
    ax.plot([lo, v_cr], [0, 0], "k-", lw=1.4)
    ax.plot([v_cr, hi], [0, 0], "k--", lw=1.0)
    branch_lines(ax, rows, "y_max_m", 1e3)
    for name, d in summary.get("labels", {}).items():
        y = 0.0 if name == "A" else d.get("y_max_m", 0.0) * 1e3
        ax.plot([d["v_kmh"]], [y], **LABEL_STYLE)
        ax.annotate(name, (d["v_kmh"], y), textcoords="offset points", xytext=(4, 4), fontsize=9, weight="bold")
    b = summary.get("labels", {}).get("B")
    nl = (summary.get("v_nl_candidates") or [None])[0]
    if nl is not None and (b is None or abs(b["v_kmh"] - nl["v_kmh"]) > 1e-9):
        # the nonlinear critical speed lies on a fold of another branch than the one from A
        ax.plot([nl["v_kmh"]], [nl["y_max_m"] * 1e3], marker="s", ms=4, mfc="w", mec="k", ls="none", zorder=5)
        ax.annotate("$v_{nl}$", (nl["v_kmh"], nl["y_max_m"] * 1e3), textcoords="offset points", xytext=(4, -11),
                    fontsize=8)
    flange_m = flange_m if flange_m is not None else summary.get("flange_clearance_m")
    if flange_m:
        ax.axhline(flange_m * 1e3, color="0.6", lw=0.6, ls=":")
    ax.axvline(v_cr, color="0.5", lw=0.6, ls=":")
    txt = f"$v_{{cr}}$ = {v_cr:.1f} km/h"
    if summary.get("v_nl_kmh") is not None:
        txt += f", $v_{{nl}}$ = {summary['v_nl_kmh']:.1f} km/h"
    ax.set_title((title + "\n" if title else "") + txt, fontsize=9)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("max lateral displacement $y_{w11}$ (mm)")
    ax.legend(loc="center left", fontsize=7)


def bifurcation_figure(panels: list[tuple[list, dict, str]], flange_m: float | None = None):
    """One bifurcation diagram per panel: (rows, summary, title)."""
    fig, axs = new_figure(1, len(panels), figsize=(5.2 * len(panels), 4.2), squeeze=False, layout="constrained")
    for ax, (rows, summ, title) in zip(axs[0], panels):
        bifurcation_axes(ax, rows, summ, title, flange_m)
    return fig


def steady_figure(panels: list[tuple[list, dict, str]]):
    """Fig. 7: a1 and a2 (mm, left) and theta-hat (rad, right) of the steady states, one row per panel."""
    fig, axs = new_figure(len(panels), 2, figsize=(10, 3.4 * len(panels)), squeeze=False, layout="constrained")
    for (rows, summ, title), (ax, bx) in zip(panels, axs):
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
        ax.legend(fontsize=7)
    return fig
