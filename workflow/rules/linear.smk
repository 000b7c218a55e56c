# Stage `linear`: equilibrium, root locus, hunting speed, principal eigenpairs.


rule linear:
    """Equilibrium, root locus, hunting speed v_cr, Hopf frequency, dominant and shadow eigenpairs."""
    input:
        manifest=manifest(),
        code=code_inputs("linear.py"),
    output:
        summary="results/{run}/{case}/{creep}/linear.json",
        rootlocus="results/{run}/{case}/{creep}/rootlocus.npz",
        modes="results/{run}/{case}/{creep}/linear_modes.npz",
        cpu="results/{run}/{case}/{creep}/cpu/linear.tsv",
    params:
        parameters=case_parameters,
        settings=lambda wc: config["linear"],
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
    priority: PRIORITY["linear"]
    log:
        "logs/{run}/linear_{case}_{creep}.log",
    script:
        "../scripts/linear.py"


rule rootlocus_figure:
    """Root locus of one case and creep law: eigenvalues against speed, the critical pair marked."""
    input:
        rootlocus="results/{run}/{case}/{creep}/rootlocus.npz",
        summary="results/{run}/{case}/{creep}/linear.json",
        code=code_inputs("rootlocus_figure.py"),
    output:
        pdf=report("results/{run}/figures/rootlocus_{case}_{creep}.pdf", category="Linear stability"),
        png="results/{run}/figures/rootlocus_{case}_{creep}.png",
    log:
        "logs/{run}/rootlocus_figure_{case}_{creep}.log",
    script:
        "../scripts/rootlocus_figure.py"


rule calibrate:
    """Target: the calibrated creep factor (not part of `all`): snakemake calibrate."""
    input:
        f"results/{RUN}/calibration.json",


rule calibration:
    """The creep factor that puts the calibration case at the target speed."""
    input:
        manifest=manifest(config['calibration']['creep']),
        code=code_inputs("calibrate.py"),
    output:
        "results/{run}/calibration.json",
    params:
        cfg=lambda wc: run_config(wc, "linear", "calibration"),
    log:
        "logs/{run}/calibrate.log",
    script:
        "../scripts/calibrate.py"
