"""Root locus: eigenvalues of A(V) over speed, the critical and shadow branches highlighted."""

from __future__ import annotations

import numpy as np

from . import new_figure


def root_locus_figure(v_kmh, lam, critical: int, shadow: int, v_cr_kmh: float, title: str = ""):
    """Real part against frequency, coloured by speed; right panel: real part of the two principal branches."""
    fig, (ax, bx) = new_figure(1, 2, figsize=(9.5, 3.8), layout="constrained")
    V = np.repeat(v_kmh[:, None], lam.shape[1], axis=1)
    ok = ~np.isnan(lam.real)
    sc = ax.scatter(lam.real[ok], lam.imag[ok] / (2 * np.pi), c=V[ok], s=3, cmap="viridis")
    for j, style, name in ((critical, "-", "critical pair"), (shadow, "--", "shadow pair")):
        ax.plot(lam.real[:, j], lam.imag[:, j] / (2 * np.pi), "k" + style, lw=1, label=name)
        bx.plot(v_kmh, lam.real[:, j], "k" + style, label=name)
    ax.axvline(0, color="r", lw=0.8)
    ax.set_xlabel("Re $\\lambda$ (1/s)")
    ax.set_ylabel("Im $\\lambda$ / 2$\\pi$ (Hz)")
    lo = np.nanpercentile(lam.real, 5)
    ax.set_xlim(max(lo, -30), max(2.0, np.nanmax(lam.real) * 1.1))
    ax.set_ylim(0, min(25.0, np.nanmax(lam.imag) / (2 * np.pi)))
    fig.colorbar(sc, ax=ax, label="speed (km/h)")
    ax.legend(loc="upper left")
    # the two principal pairs are close to each other and to the axis: enlarged in an inset
    pr = lam[:, [critical, shadow]]
    ins = ax.inset_axes([0.52, 0.42, 0.45, 0.5])
    ins.scatter(lam.real[ok], lam.imag[ok] / (2 * np.pi), c=V[ok], s=3, cmap="viridis")
    for j, style in ((critical, "-"), (shadow, "--")):
        ins.plot(lam.real[:, j], lam.imag[:, j] / (2 * np.pi), "k" + style, lw=1)
    ins.axvline(0, color="r", lw=0.8)
    re_lo, re_hi = np.nanmin(pr.real), np.nanmax(pr.real)
    f_lo, f_hi = np.nanmin(pr.imag) / (2 * np.pi), np.nanmax(pr.imag) / (2 * np.pi)
    ins.set_xlim(re_lo - 0.1 * (re_hi - re_lo), re_hi + 0.1 * (re_hi - re_lo))
    ins.set_ylim(f_lo - 0.1 * (f_hi - f_lo), f_hi + 0.1 * (f_hi - f_lo))
    ins.tick_params(labelsize=7)
    ins.set_title("principal pairs (same units)", fontsize=7)
    ax.indicate_inset_zoom(ins, edgecolor="0.4")
    bx.axhline(0, color="r", lw=0.8)
    bx.axvline(v_cr_kmh, color="0.5", lw=0.8, ls=":")
    bx.set_xlabel("speed (km/h)")
    bx.set_ylabel("Re $\\lambda$ (1/s)")
    bx.set_title(f"$v_{{cr}}$ = {v_cr_kmh:.2f} km/h")
    bx.legend()
    if title:
        fig.suptitle(title)
    return fig
