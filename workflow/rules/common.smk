# Helpers shared by all rules: validated config, wildcards, parameter slices, library inputs.
from railhunt import config as rh_config
from railhunt import params as rh_params
from railhunt.params import ConfigError

try:
    # `--configfile` replaces the configfile directive: overlays (config/smoke.yaml) go on top of the base
    _merged = rh_config.deep_merge(rh_config.read_yaml(REPO / "config" / "config.yaml"), config)
    _validated = rh_config.validate(_merged)
except ConfigError as _e:
    # one line naming the key, the value and the allowed range; nothing runs
    sys.stderr.write(f"{_e}\n")
    raise SystemExit(1)
config.clear()
config.update(_validated)

RUN = config["run"]
CASES = list(config["analysis"]["cases"])
CREEPS = list(config["analysis"]["creep_laws"])


try:
    # the identified vehicles: run names with their own parameters (config/identified/<name>.yaml)
    from railhunt.identify.frozen import identified_parameters

    ID_PARAMETERS = identified_parameters(config, REPO / "config" / "identified")
except ConfigError as _e:
    sys.stderr.write(f"{_e}\n")
    raise SystemExit(1)
IDENT = config["identify"]
ID_RUNS = list(ID_PARAMETERS)
#: the parameter section of every run this workflow can make: the configured run and the identified vehicles
RUN_PARAMETERS = {RUN: config["parameters"], **ID_PARAMETERS}


wildcard_constraints:
    run="|".join(RUN_PARAMETERS),
    case="|".join(CASES),
    creep="linear|heuristic",


def lib(*modules):
    """Source files of railhunt modules a script imports, so a code change reruns that stage."""
    out = []
    for m in modules:
        p = SRC / "railhunt" / m
        out.append(str(p) if p.suffix == ".py" else str(p.with_suffix(".py")))
    return out


def model_run(run: str) -> str:
    """The run whose `model` stage generates the code a run uses: an identified run shares the base run's
    (the model depends on the source only, never on parameter values)."""
    return RUN if run in ID_PARAMETERS else run


def manifest(creep=None):
    """Input function: the generated model's manifest for the job's creep law (or ``creep``)."""
    return lambda wc: f"results/{model_run(wc.run)}/model/{creep or wc.creep}/manifest.json"


MODEL_LIB = lib("model/symbolic.py", "model/codegen.py", "model/compiled.py", "dofs.py", "params.py")


def run_parameters(wc):
    """The ``parameters`` section of the run ``wc.run`` (an identified run has its own)."""
    return RUN_PARAMETERS[wc.run]


def case_parameters(wc):
    """Resolved parameter values of one case of a run: the only parameter slice a case's rules see."""
    return rh_params.resolve(RUN_PARAMETERS[wc.run], config["cases"][wc.case])


def grid(spec):
    """Speed grid dict -> list of km/h values (inclusive stop)."""
    return rh_params.speed_grid(spec).round(9).tolist()
