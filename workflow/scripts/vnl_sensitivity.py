"""Stage `vnl_sensitivity`: one-at-a-time sensitivity of v_cr and v_nl to every unprinted parameter (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import params
from railhunt.identify import sensitivity
from railhunt.identify.stage import IdentifySettings, sensitivity_space
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
pars = sm.params.parameters
ident = sm.params.identify
ph = params.param_hash(params.vector(params.resolve(pars, sm.params.case)), creep, ident, sm.params.linear,
                       sm.params.simulate, sm.params.ramp)
with stage_log(sm.log[0], "vnl_sensitivity", case=case, creep=creep, param_hash=ph) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    space = sensitivity_space(IdentifySettings.from_config(ident), ident, pars)
    res = sensitivity.run(model, pars, sm.params.case, space, float(ident["sensitivity"]["step_of_range"]),
                          np.asarray(sm.params.grid_kmh), dict(sm.params.linear), dict(sm.params.simulate),
                          dict(sm.params.ramp), log=log.info)
    write_json(sm.output[0], {"case": case, "creep": creep, **res}, param_hash=ph)
