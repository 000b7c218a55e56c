"""Bifurcation diagram of the hunting cycles of the full model: amplitude (or period) against speed.

:func:`orbit_branches` draws the branches of an orbits table (stable solid, unstable
dashed, neutral dotted) with their special points, and overlays any number of other
branch tables with the same columns (``v_kmh``, ``y_max_m`` or ``period_s``,
``stable``, ``branch``; e.g. the asymptotic branches of the multiple-scales analysis
or simulation results), so the exact and approximate answers share one axes.
"""

from __future__ import annotations

import numpy as np

from . import new_figure

#: marker of each special point type
MARKERS = {"hopf": ("o", "Hopf"), "fold": ("v", "fold of cycles"), "grazing": ("x", "flange contact onset"),
           "torus": ("D", "torus (Neimark-Sacker)"), "period_doubling": ("s", "period doubling"),
           "branch_point": ("P", "branch point")}
QUANTITY = {"y_max_m": (1e3, "max $y_{w11}$ (mm)"), "period_s": (1.0, "period (s)")}


def marker_legend(ax, table, color="k") -> None:
    """Legend entries for the special-point markers that ``table`` has (fold, Hopf, grazing, ...)."""
    present = set(np.asarray(_as_table(table).get("point_type", [])).tolist())
    for kind, (m, name) in MARKERS.items():
        if kind in present:
            ax.plot([], [], m, color=color, mfc="none" if kind != "fold" else color, ls="none", label=name)


def stability_legend(ax, color="0.3") -> None:
    """Legend entries for the line styles: stable solid, unstable dashed."""
    ax.plot([], [], color=color, ls="-", label="stable")
    ax.plot([], [], color=color, ls="--", label="unstable")


def _segments(v, y, stable):
    """Runs of equal stability: (v, y, stable) pieces, consecutive runs sharing their end point."""
    out = []
    if v.size == 0:
        return out
    start = 0
    for i in range(1, v.size + 1):
        if i == v.size or stable[i] != stable[start]:
            stop = min(i + 1, v.size)
            out.append((v[start:stop], y[start:stop], bool(stable[start])))
            start = i
    return out


def _as_table(t):
    if isinstance(t, dict):
        return t
    rows = list(t)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]} if rows else {}


def draw_branches(ax, table, quantity: str = "y_max_m", color="k", label: str | None = None,
                  markers: bool = True, lw: float = 1.3):
    """Draw every branch of ``table`` on ``ax``: stable solid, unstable dashed; special points marked."""
    t = _as_table(table)
    scale, _ = QUANTITY[quantity]
    branches = t.get("branch", np.array(["branch"] * len(t["v_kmh"])))
    point_type = t.get("point_type", np.array(["regular"] * len(t["v_kmh"])))
    for ib, name in enumerate(dict.fromkeys(branches.tolist())):
        sel = branches == name
        v, y = np.asarray(t["v_kmh"])[sel], np.asarray(t[quantity])[sel] * scale
        stable = np.asarray(t["stable"])[sel].astype(bool)
        # further branches of the same table: the same colour, lighter
        alpha = 1.0 if ib == 0 else 0.55
        for vs, ys, s in _segments(v, y, stable):
            ax.plot(vs, ys, color=color, alpha=alpha, ls="-" if s else "--", lw=lw)
        # the legend names the branch with a solid line of its colour: the line style is stability
        # (the "stable"/"unstable" entries), never a branch
        ax.plot([], [], color=color, alpha=alpha, ls="-", lw=lw, label=f"{label}: {name}" if label else name)
        if markers:
            pt = point_type[sel]
            for kind, (m, _) in MARKERS.items():
                k = pt == kind
                if np.any(k):
                    ax.plot(v[k], y[k], m, color=color, alpha=alpha, ms=5, mfc="none" if kind != "fold" else color,
                            ls="none")


def orbit_branches(table, overlays=(), quantity: str = "y_max_m", title: str = "", v_nl_kmh=None, v_cr_kmh=None,
                   ax=None):
    """Figure of the cycle branches of ``table`` (orbits.csv as read by :func:`railhunt.orbits.table.read_csv`).

    Parameters
    ----------
    table : dict of arrays or list of row dicts
        Columns ``v_kmh``, ``y_max_m``/``period_s``, ``stable``, ``branch``, ``point_type``.
    overlays : sequence of (label, table) or (label, table, color)
        Further branch tables drawn in other colours (same columns; ``point_type`` optional).
    quantity : "y_max_m" or "period_s"
    v_nl_kmh, v_cr_kmh : float, optional
        Vertical guides at the nonlinear and linear critical speeds.
    """
    if ax is None:
        fig, ax = new_figure(layout="constrained")
    else:
        fig = ax.figure
    draw_branches(ax, table, quantity, color="k", label="shooting")
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    for i, ov in enumerate(overlays):
        label, t = ov[0], ov[1]
        color = ov[2] if len(ov) > 2 else colors[i % len(colors)]
        draw_branches(ax, t, quantity, color=color, label=label, markers="point_type" in _as_table(t), lw=1.0)
    if v_cr_kmh is not None:
        ax.axvline(v_cr_kmh, color="0.5", lw=0.8, ls=":")
    if v_nl_kmh is not None:
        ax.axvline(v_nl_kmh, color="tab:red", lw=0.8, ls=":")
    marker_legend(ax, table)
    stability_legend(ax)
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel(QUANTITY[quantity][1])
    parts = [title] if title else []
    if v_nl_kmh is not None:
        parts.append(f"$v_{{nl}}$ = {v_nl_kmh:.2f} km/h")
    if v_cr_kmh is not None:
        parts.append(f"$v_{{cr}}$ = {v_cr_kmh:.2f} km/h")
    ax.set_title(", ".join(parts))
    ax.legend(loc="best")
    return fig
