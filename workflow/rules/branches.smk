# Stage `branches`: steady states of the modulation equations followed in speed; Figs. 7-10.

wildcard_constraints:
    order="[123]",


rule branches:
    """Steady states of the order-k modulation equations followed in speed: stability, folds, Hopf points, v_nl."""
    input:
        manifest=manifest(),
        linear="results/{run}/{case}/{creep}/linear.json",
        modes="results/{run}/{case}/{creep}/modes.npz",
        code=code_inputs("branches.py"),
    output:
        csv="results/{run}/{case}/{creep}/branches_order{order}.csv",
        json="results/{run}/{case}/{creep}/bifurcation_order{order}.json",
        cpu="results/{run}/{case}/{creep}/cpu/branches_order{order}.tsv",
    params:
        parameters=case_parameters,
        settings=branch_settings,
        expansion=lambda wc: {k: config["expansion"][k] for k in ("fd_step", "jvp_step", "flange_width_m",
                                                                   "fine_grid")},
        budget_s=config["budget_s"]["branches"],
    priority: branch_priority
    log:
        "logs/{run}/branches_{case}_{creep}_order{order}.log",
    script:
        "../scripts/branches.py"


rule fig07:
    """Fig. 7: steady a1, a2 and theta-hat over speed (Case I, both creep laws)."""
    input:
        **_bif("I", "linear"),
        **_bif("I", "heuristic"),
        code=code_inputs("fig07_steady.py"),
    output:
        pdf=report("results/{run}/figures/fig07.pdf", category="Bifurcation"),
        png="results/{run}/figures/fig07.png",
    log:
        "logs/{run}/fig07.log",
    script:
        "../scripts/fig07_steady.py"


rule fig08_09:
    """Figs. 8 and 9: Case I bifurcation diagrams of y_max, linear and heuristic creep."""
    input:
        **_bif("I", "linear"),
        **_bif("I", "heuristic"),
        code=code_inputs("fig08_09_bifurcation.py"),
    output:
        pdf8=report("results/{run}/figures/fig08.pdf", category="Bifurcation"),
        png8="results/{run}/figures/fig08.png",
        pdf9=report("results/{run}/figures/fig09.pdf", category="Bifurcation"),
        png9="results/{run}/figures/fig09.png",
    log:
        "logs/{run}/fig08_09.log",
    script:
        "../scripts/fig08_09_bifurcation.py"


rule fig10:
    """Fig. 10: Case II bifurcation diagrams of y_max, both creep laws."""
    input:
        **_bif("II", "linear"),
        **_bif("II", "heuristic"),
        code=code_inputs("fig10_bifurcation.py"),
    output:
        pdf=report("results/{run}/figures/fig10.pdf", category="Bifurcation"),
        png="results/{run}/figures/fig10.png",
    log:
        "logs/{run}/fig10.log",
    script:
        "../scripts/fig10_bifurcation.py"
