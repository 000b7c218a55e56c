"""Fig. 3: frequency responses (spectra in dB) of the approximations against direct integration."""

from __future__ import annotations

import numpy as np

from .. import dofs
from . import new_figure


def spectrum_db(t: np.ndarray, y: np.ndarray, t_skip: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided amplitude spectrum of y(t) (uniform t) in dB re 1 m, Hann window, mean removed.

    The window's coherent gain is divided out, so a sinusoid of amplitude Y shows as 20 log10(Y).
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    keep = t >= t[0] + t_skip
    t, y = t[keep], y[keep]
    if t.size < 16:
        raise ValueError(f"spectrum: only {t.size} samples after t_skip = {t_skip} s")
    dt = np.diff(t)
    if np.abs(dt - dt.mean()).max() > 1e-6 * dt.mean():
        raise ValueError("spectrum: the time series is not uniformly sampled")
    w = np.hanning(t.size)
    Y = np.fft.rfft((y - y.mean()) * w)
    amp = 2 * np.abs(Y) / w.sum()
    f = np.fft.rfftfreq(t.size, dt.mean())
    return f, 20 * np.log10(np.maximum(amp, 1e-300))


def direct_lateral(d) -> tuple[np.ndarray, np.ndarray]:
    """(t, y_w11) of a direct-integration record.

    Either arrays ``t`` and ``x`` ((T, 62) states or (T,) y_w11), or the simulate stage's NPZ: the converged
    cycles ``tail_t``/``tail_x`` when present (the spectrum of the settled motion), else ``t`` with the
    recorded components ``rec``/``rec_names``.
    """
    files = getattr(d, "files", d.keys())
    if "x" in files:
        t, x = np.asarray(d["t"], float), np.asarray(d["x"], float)
        return t, (x[:, dofs.Y_W11] if x.ndim == 2 else x)
    if "tail_x" in files and len(d["tail_t"]) > 8:
        return np.asarray(d["tail_t"], float), np.asarray(d["tail_x"], float)[:, dofs.Y_W11]
    names = [str(n) for n in d["rec_names"]]
    return np.asarray(d["t"], float), np.asarray(d["rec"], float)[:, names.index("y_w11")]


def spectra_figure(approx: dict, direct: dict | None = None, orders=(1, 2, 3), f_max_hz: float = 10.0,
                   t_skip: float = 0.0, titles: dict | None = None):
    """Spectra of y_w11 of the first, second and third approximations (rows), one column per entry of ``approx``.

    ``approx``: column name -> mapping with ``t`` and ``y_order<k>`` (the expansion stage's
    approx_vcr.npz); ``direct``: column name -> (t, y) of a direct integration drawn in every row
    (optional; the figure states when it is absent).
    """
    cols = list(approx)
    fig, axs = new_figure(len(orders), len(cols), figsize=(4.2 * len(cols), 2.3 * len(orders)), sharex=True,
                          squeeze=False, layout="constrained")
    for j, name in enumerate(cols):
        a = approx[name]
        for i, k in enumerate(orders):
            ax = axs[i, j]
            f, s = spectrum_db(a["t"], a[f"y_order{k}"], t_skip)
            ax.plot(f, s, "C0", lw=1.0, label=f"approximation {k}")
            if "y_reduced" in a:
                fr, sr = spectrum_db(a["t"], a["y_reduced"], t_skip)
                ax.plot(fr, sr, "C1:", lw=0.9, label="reduced system (9)")
            if direct is not None and name in direct:
                fd, sd = spectrum_db(*direct[name], t_skip=t_skip)
                ax.plot(fd, sd, "k--", lw=0.8, label="direct integration")
            ax.set_xlim(0, f_max_hz)
            top = np.nanmax(s[f <= f_max_hz])
            ax.set_ylim(top - 120, top + 10)
            ax.set_ylabel("|Y| (dB re 1 m)")
            ax.legend(loc="upper right")
            if i == 0:
                ax.set_title((titles or {}).get(name, name))
        axs[-1, j].set_xlabel("frequency (Hz)")
    if direct is None:
        fig.suptitle("direct integration not supplied (see workflow/rules/expansion.smk, rule fig03)", fontsize=8)
    return fig
