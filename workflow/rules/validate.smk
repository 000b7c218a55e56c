# Stage `validate`: the asymptotic branches against direct integration of the full model (Sec. 6.2):
# stability of branch points, Table 1, Figs. 5 and 6, v_nl of the approximations against the ramp.
VAL = config["validate"]
T1 = VAL["table1"]


rule validate:
    """Branch points integrated from their reconstruction: does the predicted stability hold?"""
    input:
        unpack(_val_inputs),
        code=code_inputs("validate.py"),
    output:
        json="results/{run}/{case}/{creep}/validation.json",
        traj="results/{run}/{case}/{creep}/validation_traj.npz",
    params:
        parameters=case_parameters,
        settings=lambda wc: VAL,
        simulate=lambda wc: sim_settings(),
        branches=lambda wc: config["branches"],
        expansion=lambda wc: config["expansion"],
        budget_s=config["budget_s"]["validate"],
    priority: PRIORITY["validate"]
    log:
        "logs/{run}/validate_{case}_{creep}.log",
    script:
        "../scripts/validate.py"


rule table1:
    """The paper's Table 1 for our model (the configured case, by default Case II with heuristic creep)."""
    input:
        manifest=manifest(T1['creep']),
        linear=f"results/{{run}}/{T1['case']}/{T1['creep']}/linear.json",
        modes=f"results/{{run}}/{T1['case']}/{T1['creep']}/modes.npz",
        csv1=f"results/{{run}}/{T1['case']}/{T1['creep']}/branches_order1.csv",
        csv2=f"results/{{run}}/{T1['case']}/{T1['creep']}/branches_order2.csv",
        bif2=f"results/{{run}}/{T1['case']}/{T1['creep']}/bifurcation_order2.json",
        code=code_inputs("table1.py"),
    output:
        report(f"results/{{run}}/{T1['case']}/{T1['creep']}/table1.csv", category="Validation"),
    params:
        parameters=lambda wc: case_parameters(wc, T1["case"]),
        settings=lambda wc: {k: VAL[k] for k in ("newton_tol", "table1")},  # what validate.table1 uses
        simulate=lambda wc: sim_settings(),
        branches=branch_settings,  # orders 1 and 2 only, whatever else is computed
        expansion=lambda wc: config["expansion"],
    log:
        "logs/{run}/table1.log",
    script:
        "../scripts/table1.py"


rule fig05_06:
    """Figs. 5 and 6: direct integrations started on three stable and three unstable steady states."""
    input:
        json=f"results/{{run}}/{T1['case']}/{T1['creep']}/validation.json",
        traj=f"results/{{run}}/{T1['case']}/{T1['creep']}/validation_traj.npz",
        code=code_inputs("fig05_06.py"),
    output:
        pdf5=report("results/{run}/figures/fig05.pdf", category="Validation"),
        png5="results/{run}/figures/fig05.png",
        pdf6=report("results/{run}/figures/fig06.pdf", category="Validation"),
        png6="results/{run}/figures/fig06.png",
    params:
        case=T1["case"],
        creep=T1["creep"],
    log:
        "logs/{run}/fig05_06.log",
    script:
        "../scripts/fig05_06.py"


rule sensitivity:
    """One-at-a-time swap of the case dampings: which one moves the hunting speed (linear creep)."""
    input:
        manifest=manifest("linear"),
        heuristic=manifest("heuristic"),
        code=code_inputs("sensitivity.py"),
    output:
        "results/{run}/sensitivity.json",
    params:
        cfg=lambda wc: run_config(wc, "analysis", "linear"),
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
    priority: PRIORITY["sensitivity"]
    log:
        "logs/{run}/sensitivity.log",
    script:
        "../scripts/sensitivity.py"
