# Stages `simulate` (named runs of the full nonlinear model), `ramp` (nonlinear critical speed) and Fig. 4.
SIM_RUNS = list(config["simulate"]["runs"])
FIG04 = config["simulate"].get("figure04", {"run": SIM_RUNS[0], "case": CASES[0]})  # names checked in railhunt.config


wildcard_constraints:
    name="|".join(SIM_RUNS),


rule simulate:
    """One named direct-integration run to its limit cycle or to rest, with its rerun recording."""
    input:
        manifest=manifest(),
        linear=sim_linear_input,
        initial=sim_file_input,
        code=code_inputs("simulate.py"),
    output:
        npz="results/{run}/{case}/{creep}/sim/{name}.npz",
        rrd="results/{run}/{case}/{creep}/sim/{name}.rrd",
        summary="results/{run}/{case}/{creep}/sim/{name}.json",
    params:
        parameters=case_parameters,
        settings=sim_settings,
        spec=lambda wc: config["simulate"]["runs"][wc.name],
    log:
        "logs/{run}/simulate_{case}_{creep}_{name}.log",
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
