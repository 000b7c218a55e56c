# Stage `expansion`: principal modes tracked in speed, numerical checks, Fig. 3 series (docs/multiscale.md).


rule expansion:
    """Principal modes tracked in speed, the expansion's convergence checks and the Fig. 3 series."""
    input:
        manifest=manifest(),
        linear="results/{run}/{case}/{creep}/linear.json",
        linear_modes="results/{run}/{case}/{creep}/linear_modes.npz",
        code=code_inputs("expansion.py"),
    output:
        modes="results/{run}/{case}/{creep}/modes.npz",
        summary="results/{run}/{case}/{creep}/expansion.json",
        approx="results/{run}/{case}/{creep}/approx_vcr.npz",
        cpu="results/{run}/{case}/{creep}/cpu/expansion.tsv",
    params:
        parameters=case_parameters,
        settings=lambda wc: config["expansion"],
        v_range_kmh=lambda wc: config["branches"]["v_range_kmh"],
        budget_s=config["budget_s"]["expansion"],
        diagnostics=lambda wc: wc.run not in ID_PARAMETERS,  # identified runs: mode tracking only
    log:
        "logs/{run}/expansion_{case}_{creep}.log",
    script:
        "../scripts/expansion.py"


rule fig03:
    """Fig. 3: spectra of the first three approximations at the hunting speed (Case I, both creep laws).

    The direct-integration curves are drawn when the inputs `direct_linear` / `direct_heuristic`
    (an NPZ with arrays t and x, e.g. the simulate stage's results/{run}/I/{creep}/sim/<name>.npz)
    are added to this rule.
    """
    input:
        linear="results/{run}/I/linear/approx_vcr.npz",
        heuristic="results/{run}/I/heuristic/approx_vcr.npz",
        **({"direct_linear": "results/{run}/I/linear/sim/hopf.npz",
            "direct_heuristic": "results/{run}/I/heuristic/sim/hopf.npz"}
           if "hopf" in config["simulate"]["runs"] else {}),
        code=code_inputs("fig03_spectra.py"),
    output:
        pdf=report("results/{run}/figures/fig03.pdf", category="Multiple scales"),
        png="results/{run}/figures/fig03.png",
    log:
        "logs/{run}/fig03.log",
    script:
        "../scripts/fig03_spectra.py"
