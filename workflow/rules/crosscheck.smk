# Target `crosscheck` (not in `all`): railhunt against AUTO-07p on the same smoothed model (docs/crosscheck.md).
# Needs AUTO-07p with gcc and gfortran (`apt-get install auto-07p gfortran`); without them the target stops at once.
CC = config["crosscheck"]
CC_COMBOS = [tuple(x) for x in CC["combinations"]]
CC_WIDTHS = {f"{w:g}": float(w) for w in CC["widths_m"]}
CC_CASES = list(dict.fromkeys(c for c, _ in CC_COMBOS))
# the parts of the config a width job uses (editing the widths list or the tolerances reruns no job)
CC_JOB_KEYS = ("hopf_window_kmh", "speed_window_kmh", "amplitude_max_m", "max_restarts", "restart_ahead_points", "auto")
CC_ORBIT_KEYS = ("dt_max_s", "contact_substeps", "scales", "continuation", "neutral_tol", "hopf_amplitude_m",
                 "amplitude_min_m")


wildcard_constraints:
    width="[0-9.]+(e[-+][0-9]+)?",


rule crosscheck_width:
    """Both tools on one case, creep law and flange smoothing width (AUTO's files stay in a temporary directory)."""
    input:
        manifest=manifest(),
        modes="results/{run}/{case}/{creep}/linear_modes.npz",
        code=code_inputs("crosscheck_width.py"),
    output:
        json="results/{run}/{case}/{creep}/auto/w{width}/job.json",
    params:
        parameters=case_parameters,
        width=lambda wc: CC_WIDTHS[wc.width],
        settings=lambda wc: {k: CC[k] for k in CC_JOB_KEYS},
        orbits=lambda wc: {k: config["orbits"][k] for k in CC_ORBIT_KEYS},
    log:
        stage="logs/{run}/crosscheck_{case}_{creep}_w{width}.log",
        auto="logs/{run}/crosscheck_{case}_{creep}_w{width}_auto.log",
    script:
        "../scripts/crosscheck_width.py"


rule crosscheck_case:
    """AUTO's branch table of every width, railhunt's on the same models, and the comparison (crosscheck.json)."""
    input:
        jobs=lambda wc: [f"results/{wc.run}/{wc.case}/{wc.creep}/auto/w{w}/job.json" for w in CC_WIDTHS],
        linear="results/{run}/{case}/{creep}/linear.json",
        orbits="results/{run}/{case}/{creep}/orbits.json",
        code=code_inputs("crosscheck_case.py"),
    output:
        auto_csv="results/{run}/{case}/{creep}/auto/branch.csv",
        railhunt_csv="results/{run}/{case}/{creep}/auto/railhunt.csv",
        json="results/{run}/{case}/{creep}/crosscheck.json",
    params:
        settings=lambda wc: {k: CC[k] for k in ("compare_width_m", "tolerances")},
    log:
        "logs/{run}/crosscheck_case_{case}_{creep}.log",
    script:
        "../scripts/crosscheck_case.py"


rule crosscheck_figure:
    """Per case: both tools' branches overlaid, and the fold against the smoothing width, for each creep law."""
    input:
        json=lambda wc: [f"results/{wc.run}/{wc.case}/{k}/crosscheck.json" for c, k in CC_COMBOS if c == wc.case],
        auto_csv=lambda wc: [f"results/{wc.run}/{wc.case}/{k}/auto/branch.csv" for c, k in CC_COMBOS if c == wc.case],
        railhunt_csv=lambda wc: [f"results/{wc.run}/{wc.case}/{k}/auto/railhunt.csv" for c, k in CC_COMBOS
                                 if c == wc.case],
        code=code_inputs("crosscheck_figure.py"),
    output:
        pdf=report("results/{run}/figures/crosscheck_{case}.pdf", category="Cross-check"),
        png="results/{run}/figures/crosscheck_{case}.png",
    params:
        creeps=lambda wc: [k for c, k in CC_COMBOS if c == wc.case],
    log:
        "logs/{run}/crosscheck_figure_{case}.log",
    script:
        "../scripts/crosscheck_figure.py"


rule crosscheck_summary:
    """results/<run>/crosscheck.md (the report section as a document) and crosscheck.tex (the table)."""
    input:
        json=[f"results/{{run}}/{c}/{k}/crosscheck.json" for c, k in CC_COMBOS],
        code=code_inputs("crosscheck_summary.py"),
    output:
        md=report("results/{run}/crosscheck.md", category="Cross-check"),
        tex="results/{run}/crosscheck.tex",
    params:
        combos=CC_COMBOS,
        strict=CC["strict"],
    log:
        "logs/{run}/crosscheck_summary.log",
    script:
        "../scripts/crosscheck_summary.py"


rule crosscheck:
    """Target: the cross-check of every configured case and creep law against AUTO-07p."""
    input:
        _needs_auto,
        f"results/{RUN}/crosscheck.md",
        [f"results/{RUN}/figures/crosscheck_{c}.pdf" for c in CC_CASES],
