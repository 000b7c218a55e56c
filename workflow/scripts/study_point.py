"""One grid point of the parameter study: linear and nonlinear critical speeds (thin wrapper)."""
import numpy as np

from railhunt import stagerun, study
from railhunt.io import write_json

sm = snakemake  # noqa: F821
i, j = int(sm.wildcards.i), int(sm.wildcards.j)
with stagerun.start(sm, "study_point", creep=sm.params.creep) as st:
    log, p, model = st.log, st.p, st.model(sm.params.creep)
    nl = bool(sm.params.nonlinear)
    out = study.run_point(model, p, np.asarray(sm.params.grid_kmh), dict(sm.params.linear),
                          dict(sm.params.simulate) if nl else None, dict(sm.params.ramp) if nl else None,
                          log=log.info)
    log.info("point (%d, %d): %s", i, j, out)
    write_json(sm.output[0], {"i": i, "j": j, "model_options": model.options.key(), **out}, param_hash=st.hash)
