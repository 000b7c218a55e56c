# Stage `orbits`: exact periodic orbits of the full 62-state model (shooting + pseudo-arclength continuation).


rule orbits:
    """Exact periodic orbits of the full model: shooting, Floquet multipliers, continuation, folds, v_nl."""
    input:
        manifest=manifest(),
        modes="results/{run}/{case}/{creep}/linear_modes.npz",
        code=code_inputs("orbits.py"),
    output:
        csv="results/{run}/{case}/{creep}/orbits.csv",
        json="results/{run}/{case}/{creep}/orbits.json",
        npz="results/{run}/{case}/{creep}/orbits.npz",
        cpu="results/{run}/{case}/{creep}/cpu/orbits.tsv",
    params:
        parameters=case_parameters,
        settings=lambda wc: config["orbits"],
        budget_s=config["budget_s"]["orbits"],
    priority: PRIORITY["orbits"]
    log:
        "logs/{run}/orbits_{case}_{creep}.log",
    script:
        "../scripts/orbits.py"


rule orbits_figure:
    """The exact orbit branches of one case and creep law: amplitude against speed, stability."""
    input:
        csv="results/{run}/{case}/{creep}/orbits.csv",
        json="results/{run}/{case}/{creep}/orbits.json",
        code=code_inputs("orbits_figure.py"),
    output:
        pdf=report("results/{run}/figures/orbits_{case}_{creep}.pdf", category="Periodic orbits"),
        png="results/{run}/figures/orbits_{case}_{creep}.png",
    log:
        "logs/{run}/orbits_figure_{case}_{creep}.log",
    script:
        "../scripts/orbits_figure.py"


rule compare:
    """Issue 7: exact orbit branches over the asymptotic branches and the ramp; approximation error vs speed."""
    input:
        orbits="results/{run}/{case}/{creep}/orbits.csv",
        ramp="results/{run}/{case}/{creep}/ramp.json",
        branches=expand("results/{{run}}/{{case}}/{{creep}}/branches_order{k}.csv", k=config["branches"]["orders"]),
        code=code_inputs("compare.py"),
    output:
        csv="results/{run}/{case}/{creep}/approx_errors.csv",
        json="results/{run}/{case}/{creep}/approx_errors.json",
        pdf=report("results/{run}/figures/compare_{case}_{creep}.pdf", category="Periodic orbits"),
        png="results/{run}/figures/compare_{case}_{creep}.png",
    params:
        orders=config["branches"]["orders"],
        v_range=config["branches"]["v_range_kmh"],
    log:
        "logs/{run}/compare_{case}_{creep}.log",
    script:
        "../scripts/compare.py"
