"""The AUTO-07p cross-check of one case: both tools' branches overlaid, and the fold against the smoothing width.

One row per creep law: y_max against speed at the compared width (railhunt's branch as lines,
stable solid and unstable dashed; AUTO's points as markers, filled where AUTO finds the cycle
stable), the same near the lowest fold, the period against speed, and the lowest fold of each tool
against the width with railhunt's exact (unsmoothed) fold and the extrapolated limit of AUTO's folds.
"""

from __future__ import annotations

import numpy as np

from . import new_figure
from .orbits import draw_branches


def _at_width(t: dict, w: float) -> dict:
    sel = np.isclose(np.asarray(t["width_m"], dtype=float), w, rtol=1e-9, atol=0)
    return {k: np.asarray(v)[sel] for k, v in t.items() if k != "meta"}


def crosscheck_figure(case: str, entries: list[tuple[str, dict, dict, dict]]):
    """Figure of one case: ``entries`` are ``(creep, crosscheck.json, AUTO branch table, railhunt table)``."""
    fig, axes = new_figure(len(entries), 4, figsize=(17.0, 3.6 * len(entries)), layout="constrained", squeeze=False)
    for row, (creep, cc, au, rh) in zip(axes, entries):
        w = float(cc["compare_width_m"])
        a, r = _at_width(au, w), _at_width(rh, w)
        for ax, q, scale, lab in ((row[0], "y_max_m", 1e3, "max $y_{w11}$ (mm)"),
                                  (row[1], "y_max_m", 1e3, "max $y_{w11}$ (mm), near the lowest fold"),
                                  (row[2], "period_s", 1.0, "period (s)")):
            draw_branches(ax, r, q, color="k", label="railhunt (shooting)")
            st = np.asarray(a["stable"]).astype(bool)
            v, y = np.asarray(a["v_kmh"], dtype=float), np.asarray(a[q], dtype=float) * scale
            ax.plot(v[st], y[st], "o", ms=3.2, color="tab:blue", label="AUTO (collocation): stable")
            ax.plot(v[~st], y[~st], "o", ms=3.2, mfc="none", color="tab:blue", label="AUTO: unstable")
            fold = np.asarray(a["point_type"]) == "fold"
            ax.plot(v[fold], y[fold], "v", ms=7, color="tab:red", label="AUTO fold (LP)")
            ax.set_xlabel("speed (km/h)")
            ax.set_ylabel(lab)
        folds = [f["auto"] for wd in cc["widths"] if wd["width_m"] == cc["compare_width_m"]
                 for f in wd["folds"]["pairs"] if f.get("auto")]
        if folds:
            f = min(folds, key=lambda x: x["v_kmh"])
            vv = np.r_[np.asarray(a["v_kmh"], dtype=float), np.asarray(r["v_kmh"], dtype=float)]
            yy = np.r_[np.asarray(a["y_max_m"], dtype=float), np.asarray(r["y_max_m"], dtype=float)] * 1e3
            near = (vv > f["v_kmh"] - 0.5) & (vv < f["v_kmh"] + 3.0) & (np.abs(yy - 1e3 * f["y_max_m"]) < 0.3)
            row[1].set_xlim(f["v_kmh"] - 0.5, f["v_kmh"] + 3.0)
            if near.any():
                pad = 0.1 * (yy[near].max() - yy[near].min()) + 1e-3
                row[1].set_ylim(yy[near].min() - pad, yy[near].max() + pad)
        h = cc["hopf"]
        row[0].set_title(f"Case {case}, {creep} creep, width {w:.0e} m: Hopf {h['auto_v_kmh']:.4f} km/h (AUTO), "
                         f"{h['linear_v_kmh']:.4f} (linear stage)", fontsize=8)
        row[0].legend(loc="best", fontsize=7)
        # the lowest fold against the width
        cv = cc["convergence"]
        ax = row[3]
        ws = np.array([c["width_m"] for c in cv["rows"]], dtype=float)
        va = np.array([np.nan if c["auto_fold_kmh"] is None else c["auto_fold_kmh"] for c in cv["rows"]])
        vr = np.array([np.nan if c["railhunt_fold_kmh"] is None else c["railhunt_fold_kmh"] for c in cv["rows"]])
        ax.semilogx(ws, va, "o", color="tab:blue", label="AUTO, smoothed")
        ax.semilogx(ws, vr, "x", color="k", ms=7, label="railhunt, smoothed")
        if cv["exact_fold_kmh"] is not None:
            ax.axhline(cv["exact_fold_kmh"], color="k", lw=0.8, ls=":",
                       label=f"railhunt exact (w = 0): {cv['exact_fold_kmh']:.2f} km/h")
        fit = cv.get("auto_fit")
        if fit:
            wf = np.geomspace(ws.min() / 10, ws.max(), 60)
            ax.semilogx(wf, fit["limit_kmh"] + fit["coefficient_kmh"] * (wf / fit["w_ref_m"]) ** fit["exponent"],
                        "--", color="tab:blue", lw=0.9,
                        label=f"fit: limit {fit['limit_kmh']:.3f} km/h, $w^{{{fit['exponent']:.2f}}}$")
        ax.set_xlabel("flange smoothing width w (m)")
        ax.set_ylabel("lowest fold of cycles (km/h)")
        ax.set_title("fold against the smoothing width", fontsize=8)
        ax.legend(loc="best", fontsize=7)
    return fig
