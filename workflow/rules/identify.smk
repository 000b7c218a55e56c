# Identification of the paper's vehicle (target `identify`; docs/parameters.md): the unprinted parameters and
# k_creep fitted to the paper's two linear-creep critical speeds, then every identified vehicle run through the
# whole pipeline (run names `identify.runs`, each vehicle as fitted: config/identified/<name>.yaml), and the sensitivity
# of the nonlinear critical speed to every unprinted parameter.
rule identify:
    """Target: the fit, its solutions and the pipeline's predictions for every identified vehicle."""
    input:
        f"results/{RUN}/identify/identify.json",
        [f"results/{RUN}/identify/vnl_sensitivity_{c}_{k}.json" for c, k in VNL_COMBOS],
        expand("results/{id}/summary.json", id=ID_RUNS),


rule identify_fit:
    """Target: the multi-start fit only (no pipeline runs): solutions and candidate overlays."""
    input:
        f"results/{RUN}/identify/identify.json",


rule identify_chunk:
    """One share of the start points of the multi-start fit."""
    input:
        manifest=manifest("linear"),
        code=code_inputs("identify_chunk.py"),
    output:
        "results/{run}/identify/fit_{chunk}.json",
    wildcard_constraints:
        chunk=r"\d+",
    params:
        cfg=_identify_cfg,
    priority: PRIORITY["identify_chunk"]
    log:
        "logs/{run}/identify_chunk_{chunk}.log",
    script:
        "../scripts/identify_chunk.py"


rule identify_summary:
    """Every solution checked with the linear stage, identifiability, predictions, candidate overlays."""
    input:
        chunks=expand("results/{{run}}/identify/fit_{k}.json", k=range(IDENT["chunks"])),
        manifests=lambda wc: [manifest(k)(wc) for k in ("linear", "heuristic")],
        frozen=[str(REPO / "config" / "identified" / f"{n}.yaml") for n in ID_RUNS],
        code=code_inputs("identify_summary.py"),
    output:
        json="results/{run}/identify/identify.json",
        csv="results/{run}/identify/solutions.csv",
        overlays=directory("results/{run}/identify/overlays"),
    params:
        cfg=_identify_cfg,
        frozen=lambda wc: ID_VEHICLES,
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
    priority: PRIORITY["identify_summary"]
    log:
        "logs/{run}/identify_summary.log",
    script:
        "../scripts/identify_summary.py"


rule vnl_sensitivity:
    """Which unprinted parameter moves the nonlinear critical speed most (bisection of direct integration)."""
    input:
        manifest=manifest(),
        code=code_inputs("vnl_sensitivity.py"),
    output:
        "results/{run}/identify/vnl_sensitivity_{case}_{creep}.json",
    params:
        parameters=run_parameters,
        case=run_case,
        identify=lambda wc: config["identify"],
        linear=lambda wc: config["linear"],
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
        simulate=lambda wc: sim_settings(),
        ramp=lambda wc: {**config["ramp"], "rate_kmh_per_s": IDENT["sensitivity"]["ramp_rate_kmh_per_s"]},
    priority: PRIORITY["vnl_sensitivity"]
    log:
        "logs/{run}/vnl_sensitivity_{case}_{creep}.log",
    script:
        "../scripts/vnl_sensitivity.py"


rule run_summary:
    """The numbers of one run that the comparison with the paper needs, in one file."""
    input:
        unpack(_summary_inputs),
        code=code_inputs("run_summary.py"),
    output:
        "results/{run}/summary.json",
    params:
        cases=CASES,
        creeps=CREEPS,
    log:
        "logs/{run}/run_summary.log",
    script:
        "../scripts/run_summary.py"
