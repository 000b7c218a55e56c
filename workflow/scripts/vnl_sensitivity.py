"""Stage `vnl_sensitivity`: one-at-a-time sensitivity of v_cr and v_nl to every unprinted parameter (thin wrapper)."""

import numpy as np

from railhunt import stagerun
from railhunt.identify import sensitivity
from railhunt.identify.stage import IdentifySettings, sensitivity_space
from railhunt.io import write_json

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
pars = sm.params.parameters
ident = sm.params.identify
with stagerun.start(sm, "vnl_sensitivity") as st:
    log, model = st.log, st.model()
    space = sensitivity_space(IdentifySettings.from_config(ident), ident, pars)
    res = sensitivity.run(model, pars, sm.params.case, space, float(ident["sensitivity"]["step_of_range"]),
                          np.asarray(sm.params.grid_kmh), dict(sm.params.linear), dict(sm.params.simulate),
                          dict(sm.params.ramp), log=log.info)
    write_json(sm.output[0], {"case": case, "creep": creep, **res}, param_hash=st.hash)
