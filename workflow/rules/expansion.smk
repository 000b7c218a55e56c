# Stage `expansion`: principal modes tracked in speed, numerical checks (docs/multiscale.md); the Fig. 3 series.


rule expansion:
    """Principal modes tracked in speed and the expansion's convergence checks."""
    input:
        manifest=manifest(),
        linear="results/{run}/{case}/{creep}/linear.json",
        linear_modes="results/{run}/{case}/{creep}/linear_modes.npz",
        code=code_inputs("expansion.py"),
    output:
        modes="results/{run}/{case}/{creep}/modes.npz",
        summary="results/{run}/{case}/{creep}/expansion.json",
        cpu="results/{run}/{case}/{creep}/cpu/expansion.tsv",
    params:
        parameters=case_parameters,
        settings=lambda wc: config["expansion"],
        v_range_kmh=lambda wc: config["branches"]["v_range_kmh"],
        budget_s=config["budget_s"]["expansion"],
        diagnostics=lambda wc: wc.run not in ID_VEHICLES,  # identified runs: mode tracking only
    priority: PRIORITY["expansion"]
    log:
        "logs/{run}/expansion_{case}_{creep}.log",
    script:
        "../scripts/expansion.py"


FIG3_SERIES_KEYS = ("fig3", "fd_step", "jvp_step", "flange_width_m")  # what the series read of `expansion`


rule fig3_series:
    """y_w11(t) of the first three approximations at the hunting speed (Fig. 3), from the tracked modes.

    Its own job, after the expansion and beside the branches (which do not need it); fig03 asks for Case I.
    """
    input:
        manifest=manifest(),
        modes="results/{run}/{case}/{creep}/modes.npz",
        code=code_inputs("fig3_series.py"),
    output:
        approx="results/{run}/{case}/{creep}/approx_vcr.npz",
    params:
        parameters=case_parameters,
        settings=lambda wc: {k: config["expansion"][k] for k in FIG3_SERIES_KEYS},
        budget_s=config["budget_s"]["expansion"],
    priority: PRIORITY["fig3_series"]
    log:
        "logs/{run}/fig3_series_{case}_{creep}.log",
    script:
        "../scripts/fig3_series.py"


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
