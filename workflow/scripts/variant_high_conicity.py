"""High-conicity check of one variant, case and creep law: largest real part of the eigenvalues (thin wrapper)."""
import numpy as np

from railhunt import stagerun, variants
from railhunt.io import write_json

sm = snakemake  # noqa: F821
variant, case, creep = sm.wildcards.variant, sm.wildcards.case, sm.wildcards.creep
values = dict(sm.params.parameters)
grid = np.asarray(sm.params.grid_kmh, dtype=float)
lin = dict(sm.params.linear)
fmin = float(sm.params.min_frequency_hz)
with stagerun.start(sm, "variant_high_conicity") as st:
    log, model = st.log, st.model()
    rows = variants.high_conicity(model, values, sm.params.conicity, grid,
                                  eq_kw={"tol": lin["equilibrium_tol"], "max_iter": lin["equilibrium_max_iter"]},
                                  min_frequency_hz=fmin)
    for r in rows:
        log.info("conicity %.3f: max Re %+.3f 1/s at %.1f Hz, %.0f km/h (all modes %+.3f)", r["conicity"],
                 r["max_re_per_s"], r["freq_hz"], r["v_kmh"], r["max_re_all_per_s"])
    write_json(sm.output[0], {"variant": variant, "case": case, "creep": creep, "model_options": model.options.key(),
                              "speeds_kmh": [grid[0], grid[-1], grid.size], "min_frequency_hz": fmin,
                              "rows": rows}, param_hash=st.hash)
