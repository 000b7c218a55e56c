"""Stage `table1`: the paper's Table 1 for our model (thin wrapper)."""
from railhunt import branches, stagerun, validate
from railhunt.io import read_json
from railhunt.simulate import CycleSettings
from railhunt.tables import read_branches, write_csv

sm = snakemake  # noqa: F821
t1 = sm.params.settings["table1"]
case, creep = t1["case"], t1["creep"]
vs = validate.ValidateSettings.from_config(dict(sm.params.settings))
sim = CycleSettings.from_config(dict(sm.params.simulate))
ex = dict(sm.params.expansion)
bst = branches.BranchSettings.from_config(dict(sm.params.branches), ex)
with stagerun.start(sm, "table1", case=case, creep=creep, table1=t1) as st:
    log, model, p = st.log, st.model(creep), st.p
    problems = validate.problems_by_order(model, p, sm.input.modes, ex, bst, (1, 2))
    rows = {1: read_branches(sm.input.csv1), 2: read_branches(sm.input.csv2)}
    v_cr = read_json(sm.input.linear)["v_cr_kmh"]
    bif2 = read_json(sm.input.bif2)
    v_nl = bif2["v_nl_kmh"]
    speeds = [(f"paper {v:g}", float(v)) for v in t1["speeds_kmh"]]
    omitted = ""
    if v_nl is not None:
        lo, hi = t1["paper_range_kmh"]
        rel = validate.relative_speeds(t1["speeds_kmh"], lo, hi, v_nl, v_cr)
        speeds += [(f"relative to {v:g}", float(r)) for v, r in zip(t1["speeds_kmh"], rel)]
    else:
        omitted = (f"; relative speeds omitted: no nonlinear critical speed of the second approximation "
                   f"({bif2.get('status')}: {bif2.get('reason')})")
        log.warning(omitted[2:])
    table = validate.table1(model, p, rows, problems, speeds, sim, vs, log=log.info)
    note = f"case {case}, {creep} creep; v_cr {v_cr:.3f} km/h, v_nl (order 2) {v_nl}{omitted}"
    write_csv(sm.output[0], table, validate.TABLE1_COLUMNS, param_hash=st.hash, meta={"table": note})
