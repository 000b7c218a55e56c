"""Stage `validate`: branch points integrated directly; v_nl of the approximations against the ramp."""
from pathlib import Path

import numpy as np

from railhunt import branches, params, validate
from railhunt.io import read_json, write_json, write_npz
from railhunt.model import compiled
from railhunt.simulate import CycleSettings
from railhunt.stagelog import Watch, stage_log
from railhunt.tables import read_branches

sm = snakemake  # noqa: F821
case, creep = sm.wildcards.case, sm.wildcards.creep
p = params.vector(sm.params.parameters)
vs = validate.ValidateSettings.from_config(dict(sm.params.settings))
sim = CycleSettings.from_config(dict(sm.params.simulate))
ex = dict(sm.params.expansion)
bst = branches.BranchSettings.from_config(dict(sm.params.branches), ex)
ph = params.param_hash(p, creep, vs.__dict__, sm.params.simulate)
with stage_log(sm.log[0], "validate", case=case, creep=creep, param_hash=ph, settings=vs.__dict__) as log:
    model = compiled.load(creep, Path(sm.input.manifest).parent)
    orders = list(sm.params.branches["orders"])
    problems_k = validate.problems_by_order(model, p, sm.input.modes, ex, bst, orders)
    rows_k = {k: read_branches(sm.input[f"csv{k}"]) for k in orders}
    problems, rows = problems_k[vs.order], rows_k[vs.order]
    with Watch(log, sm.params.budget_s, stage="validate") as watch:
        chk = validate.stability_check(model, p, rows, problems, sim, vs, bst.v_range_kmh, log=log.info, watch=watch)
    if chk["status"] != "complete":
        log.warning("stability check %s: %s", chk["status"], chk["reason"])
    traj = chk.pop("_trajectories")
    ex_idx = validate.pick_examples(chk["points"], int(sm.params.settings.get("examples", 3)))
    arrays = {}
    for kind, idx in ex_idx.items():
        for n, i in enumerate(idx):
            if traj[i] is not None:
                t, y, dy = traj[i]
                arrays[f"{kind}{n}_t"], arrays[f"{kind}{n}_y"], arrays[f"{kind}{n}_dy"] = t, y, dy
    # the approximations' cycles at the hunting speed, for Fig. 4
    v_cr = read_json(sm.input.linear)["v_cr_kmh"]
    arrays["approx_v_kmh"] = v_cr
    for k in orders:
        cur = validate.cycle_curve(problems_k[k], rows_k[k], v_cr - 1e-6, k, vs.newton_tol)
        if cur is not None:
            arrays[f"approx{k}_y"], arrays[f"approx{k}_dy"] = cur[0], cur[1]
    ramp = read_json(sm.input.ramp)
    v_nl = {"ramp_kmh": ramp["v_nl_kmh"], "ramp_bisect_kmh": ramp["v_nl_bisect_kmh"]}
    for k in sm.params.branches["orders"]:
        v_nl[f"order{k}_kmh"] = read_json(sm.input[f"bif{k}"])["v_nl_kmh"]
    out = {"case": case, "creep": creep, "order": vs.order, "stability": chk, "examples": ex_idx, "v_nl": v_nl}
    if "hopf_npz" in sm.input.keys():
        d = np.load(sm.input.hopf_npz)
        s = read_json(sm.input.hopf_sim)
        if "spec_f_hz" in d.files and s.get("freq_hz"):
            out["fundamental_above_harmonics_db"] = validate.spectrum_margin_db(d["spec_f_hz"], d["spec_db"],
                                                                                s["freq_hz"])
    log.info("stability held at %s of %d points; v_nl %s", chk["fraction_held"], chk["n_points"], v_nl)
    write_npz(sm.output.traj, **arrays, param_hash=ph)
    write_json(sm.output.json, out, param_hash=ph)
