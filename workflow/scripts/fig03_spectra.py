"""Fig. 3 (thin wrapper): spectra of the approximations, optional direct integration inputs."""
import numpy as np

from railhunt.figures import save
from railhunt.figures.spectra import direct_lateral, spectra_figure

sm = snakemake  # noqa: F821
approx = {c: dict(np.load(getattr(sm.input, c))) for c in ("linear", "heuristic")}
direct = {c: direct_lateral(np.load(sm.input[f"direct_{c}"])) for c in ("linear", "heuristic")
          if f"direct_{c}" in sm.input.keys()}
fig = spectra_figure(approx, direct or None, titles={c: f"Case I, {c} creep, v = {float(approx[c]['v_kmh']):.1f} km/h"
                                                      for c in approx})
save(fig, sm.output.pdf)
