# Parameter study (target `study`, not part of `all`): linear and nonlinear critical speeds over a grid of two
# parameters (config `study`), one job per grid point, gathered into a table and a map figure.
from railhunt import study as rh_study

STUDY = config["study"]
STUDY_NX = len(STUDY["x"]["values"])
STUDY_NY = len(STUDY["y"]["values"])
STUDY_TAG = f"{STUDY['case']}_{STUDY['creep']}"


rule study:
    input:
        f"results/{RUN}/study/{STUDY_TAG}/study.csv",
        f"results/{RUN}/figures/study_{STUDY_TAG}.pdf",


rule study_point:
    input:
        manifest=manifest(STUDY['creep']),
        lib=lib("study.py", "linear.py", "simulate/ramp.py", "simulate/limitcycle.py", "simulate/integrate.py")
        + MODEL_LIB,
    output:
        "results/{run}/study/" + STUDY_TAG + "/point_{i}_{j}.json",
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
        "logs/{run}/study_point_" + STUDY_TAG + "_{i}_{j}.log",
    script:
        "../scripts/study_point.py"


rule study_gather:
    input:
        points=expand("results/{{run}}/study/" + STUDY_TAG + "/point_{i}_{j}.json", i=range(STUDY_NX),
                      j=range(STUDY_NY)),
        lib=lib("study.py", "figures/study.py", "figures/__init__.py"),
    output:
        table="results/{run}/study/" + STUDY_TAG + "/study.csv",
        pdf=report("results/{run}/figures/study_" + STUDY_TAG + ".pdf", category="Parameter study"),
        png="results/{run}/figures/study_" + STUDY_TAG + ".png",
    params:
        study=STUDY,
    log:
        "logs/{run}/study_gather_" + STUDY_TAG + ".log",
    script:
        "../scripts/study_gather.py"
