# Parameter study (target `study`, not part of `all`): linear and nonlinear critical speeds over a grid of two
# parameters (config `study`), one job per grid point, gathered into a table and a map figure. `study.model` runs
# it on a model variant (e.g. conicity maps with the roll shift); its results then carry the variant key.
from railhunt import study as rh_study

STUDY = config["study"]
STUDY_NX = len(STUDY["x"]["values"])
STUDY_NY = len(STUDY["y"]["values"])
STUDY_OPTIONS = study_options()
STUDY_VARIANT = "" if STUDY_OPTIONS == rh_variants.options(config, "baseline") else f"_{STUDY_OPTIONS.key()}"
STUDY_TAG = f"{STUDY['case']}_{STUDY['creep']}{STUDY_VARIANT}"


rule study:
    """Target: the parameter study's table and map (config `study`)."""
    input:
        f"results/{RUN}/study/{STUDY_TAG}/study.csv",
        f"results/{RUN}/figures/study_{STUDY_TAG}.pdf",


rule study_point:
    """Linear and nonlinear critical speeds at one grid point of the parameter study."""
    input:
        manifest=lambda wc: model_manifest(wc.run, STUDY_OPTIONS, STUDY["creep"]),
        code=code_inputs("study_point.py"),
    output:
        f"results/{{run}}/study/{STUDY_TAG}/point_{{i}}_{{j}}.json",
    wildcard_constraints:
        i=r"\d+",
        j=r"\d+",
    params:
        parameters=lambda wc: rh_study.point_parameters(config, int(wc.i), int(wc.j)),
        creep=STUDY["creep"],
        linear=lambda wc: config["linear"],
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
        simulate=lambda wc: sim_settings(),
        ramp=lambda wc: config["ramp"],
        nonlinear=STUDY.get("nonlinear", True),
    resources:
        runtime=30,
    log:
        f"logs/{{run}}/study_point_{STUDY_TAG}_{{i}}_{{j}}.log",
    script:
        "../scripts/study_point.py"


rule study_gather:
    """The parameter study's points gathered into one table and the map figure."""
    input:
        points=expand("results/{{run}}/study/{tag}/point_{i}_{j}.json", tag=STUDY_TAG, i=range(STUDY_NX),
                      j=range(STUDY_NY)),
        code=code_inputs("study_gather.py"),
    output:
        table=f"results/{{run}}/study/{STUDY_TAG}/study.csv",
        pdf=report(f"results/{{run}}/figures/study_{STUDY_TAG}.pdf", category="Parameter study"),
        png=f"results/{{run}}/figures/study_{STUDY_TAG}.png",
    params:
        study=STUDY,
        variant=STUDY_OPTIONS.key(),
    log:
        f"logs/{{run}}/study_gather_{STUDY_TAG}.log",
    script:
        "../scripts/study_gather.py"
