"""Stage `validate`: branch points integrated directly; v_nl of the approximations against the ramp."""
import numpy as np

from railhunt import branches, stagerun, validate
from railhunt.io import read_json, write_json, write_npz
from railhunt.simulate import CycleSettings
from railhunt.stagelog import Watch
from railhunt.tables import read_branches

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
vs = validate.ValidateSettings.from_config(dict(sm.params.settings))
sim = CycleSettings.from_config(dict(sm.params.simulate))
ex = dict(sm.params.expansion)
bst = branches.BranchSettings.from_config(dict(sm.params.branches), ex)
with stagerun.start(sm, "validate", settings=vs.__dict__) as st:
    log, ph, model, p = st.log, st.hash, st.model(), st.p
    orders = list(sm.params.branches["orders"])
    problems_k = validate.problems_by_order(model, p, sm.input.modes, ex, bst, orders)
    rows_k = {k: read_branches(sm.input[f"csv{k}"]) for k in orders}
    d = np.load(sm.input.hopf_npz) if "hopf_npz" in sm.input.keys() else None
    s = read_json(sm.input.hopf_sim) if d is not None else {}
    spectrum = (d["spec_f_hz"], d["spec_db"], s["freq_hz"]) if d is not None and "spec_f_hz" in d.files \
        and s.get("freq_hz") else None
    v_cr, ramp = read_json(sm.input.linear)["v_cr_kmh"], read_json(sm.input.ramp)
    bifs = {k: read_json(sm.input[f"bif{k}"]) for k in orders}
    with Watch(log, sm.params.budget_s, stage="validate") as watch:
        res = validate.run(model, p, problems_k, rows_k, sim, vs, bst.v_range_kmh, v_cr, ramp, bifs,
                           int(sm.params.settings.get("examples", 3)), spectrum, log=log, watch=watch)
    write_npz(sm.output.traj, **res.arrays, param_hash=ph)
    write_json(sm.output.json, {"case": case, "creep": creep, **res.to_json()}, param_hash=ph)
