"""Root-locus figure of one case and creep law (thin wrapper)."""
import numpy as np

from railhunt.figures import save
from railhunt.figures.rootlocus import root_locus_figure
from railhunt.io import read_json

sm = snakemake  # noqa: F821
d = np.load(sm.input.rootlocus)
s = read_json(sm.input.summary)
fig = root_locus_figure(d["v_kmh"], d["lam"], int(d["critical_branch"]), int(d["shadow_branch"]), s["v_cr_kmh"],
                        title=f"Case {sm.wildcards.case}, {sm.wildcards.creep} creep")
save(fig, sm.output.pdf)
