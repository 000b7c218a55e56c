"""Stage `linear`: equilibrium, root locus, hunting speed, principal eigenpairs (thin wrapper)."""
import numpy as np

from railhunt import linear, stagerun
from railhunt.io import write_json, write_npz

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
settings = dict(sm.params.settings)
grid = np.asarray(sm.params.grid_kmh, dtype=float)
with stagerun.start(sm, "linear", settings=settings, grid_kmh=[grid[0], grid[-1], grid.size]) as st:
    result = linear.run_linear(st.model(), st.p, grid, settings)
    st.log.info("v_cr = %.3f km/h, f_hopf = %.4f Hz, kappa = %s", result["summary"]["v_cr_kmh"],
                result["summary"]["f_hopf_hz"], result["summary"]["kappa"])
    write_npz(sm.output.rootlocus, **result["rootlocus"], param_hash=st.hash)
    write_npz(sm.output.modes, **result["modes"], param_hash=st.hash)
    write_json(sm.output.summary, {"case": case, "creep": creep, **result["summary"]}, param_hash=st.hash)
    st.clock.write(sm.output.cpu)
