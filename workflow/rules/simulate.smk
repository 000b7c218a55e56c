# Stages `simulate` (named runs of the full nonlinear model), `ramp` (nonlinear critical speed) and Fig. 4.
SIM_RUNS = list(config["simulate"]["runs"])
FIG04 = config["simulate"].get("figure04", {"run": SIM_RUNS[0], "case": CASES[0]})  # names checked in railhunt.config


rule simulate:
    """The named direct-integration runs of one case and creep law, each to its limit cycle or to rest, with its
    rerun recording. One job per case and creep law: each run takes a second or two, about what a job's start
    (interpreter, imports, compiled model) takes, so one job per run would spend half its time starting."""
    input:
        manifest=manifest(),
        linear=sim_linear_input,
        initial=sim_file_input,
        code=code_inputs("simulate.py"),
    output:
        npz=expand("results/{{run}}/{{case}}/{{creep}}/sim/{name}.npz", name=SIM_RUNS),
        rrd=expand("results/{{run}}/{{case}}/{{creep}}/sim/{name}.rrd", name=SIM_RUNS),
        summary=expand("results/{{run}}/{{case}}/{{creep}}/sim/{name}.json", name=SIM_RUNS),
    params:
        parameters=case_parameters,
        settings=sim_settings,
        runs=config["simulate"]["runs"],
    log:
        "logs/{run}/simulate_{case}_{creep}.log",
    script:
        "../scripts/simulate.py"


rule ramp:
    """Nonlinear critical speed by slow speed ramps and constant-speed bisection of direct integration."""
    input:
        manifest=manifest(),
        linear="results/{run}/{case}/{creep}/linear.json",
        code=code_inputs("ramp.py"),
    output:
        "results/{run}/{case}/{creep}/ramp.json",
        cpu="results/{run}/{case}/{creep}/cpu/ramp.tsv",
    params:
        parameters=case_parameters,
        settings=sim_settings,
        ramp=lambda wc: config["ramp"],
        budget_s=config["budget_s"]["ramp"],
    priority: PRIORITY["ramp"]
    log:
        "logs/{run}/ramp_{case}_{creep}.log",
    script:
        "../scripts/ramp.py"


rule fig04:
    """Fig. 4: phase portraits of the limit cycle at the hunting speed, both creep laws."""
    input:
        npz=expand("results/{{run}}/{case}/{creep}/sim/{name}.npz", case=FIG04["case"], creep=CREEPS,
                   name=FIG04["run"]),
        summary=expand("results/{{run}}/{case}/{creep}/sim/{name}.json", case=FIG04["case"], creep=CREEPS,
                       name=FIG04["run"]),
        approx=expand("results/{{run}}/{case}/{creep}/validation_traj.npz", case=FIG04["case"], creep=CREEPS),
        code=code_inputs("simulate_fig04.py"),
    output:
        pdf=report("results/{run}/figures/fig04.pdf", category="Simulation"),
        png="results/{run}/figures/fig04.png",
    params:
        creeps=CREEPS,
        case=FIG04["case"],
    log:
        "logs/{run}/fig04.log",
    script:
        "../scripts/simulate_fig04.py"
