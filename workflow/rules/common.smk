# Helpers shared by all rules: validated config, wildcards, parameter slices, library inputs.
from railhunt import codeinputs as rh_codeinputs
from railhunt import config as rh_config
from railhunt import params as rh_params
from railhunt import variants as rh_variants
from railhunt.params import ConfigError

try:
    # config/config.yaml (a whole config), then every --configfile in order: overlays are merged over it, a file
    # with `complete: true` is checked on its own and replaces what came before; then --config values.
    # Snakemake has merged the same files into `config`; they are read again here for the checks and for the
    # source of every value (logs/<run>/config.log).
    _cs = workflow.config_settings
    CONFIG_LAYERS = rh_config.layered(
        [Path(f) for f in _cs.configfiles],
        base=None if _cs.replace_workflow_config else REPO / "config" / "config.yaml",
        overrides=dict(_cs.config or {}),
    )
except ConfigError as _e:
    # one line naming the key, the value and the allowed range; nothing runs
    sys.stderr.write(f"{_e}\n")
    raise SystemExit(1)
config.clear()
config.update(CONFIG_LAYERS.config)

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
#: the (case, creep law) pairs of the v_nl sensitivity (default: every analysed pair)
VNL_COMBOS = [tuple(x) for x in IDENT["sensitivity"].get("combinations", [[c, k] for c in CASES for k in CREEPS])]
ID_RUNS = list(ID_PARAMETERS)
#: the parameter section of every run this workflow can make: the configured run and the identified vehicles
RUN_PARAMETERS = {RUN: config["parameters"], **ID_PARAMETERS}


wildcard_constraints:
    run="|".join(RUN_PARAMETERS),
    case="|".join(CASES),
    creep="linear|heuristic",


def code_inputs(script):
    """The code inputs of a rule: every railhunt source file its script (in workflow/scripts) imports,
    directly or through other modules (railhunt.codeinputs), so editing any of them reruns the rule."""
    return [str(p) for p in rh_codeinputs.closure(REPO / "workflow" / "scripts" / script, SRC)]


def module_code_inputs(module):
    """The code inputs of a rule that runs a railhunt module (``python -m``): the module and its closure."""
    path = SRC / "railhunt" / module
    return [str(path)] + [str(p) for p in rh_codeinputs.closure(path, SRC) if p != path]


def model_run(run: str) -> str:
    """The run whose `model` stage generates the code a run uses: an identified run shares the base run's
    (the model depends on the source and the model switches only, never on parameter values)."""
    return RUN if run in ID_PARAMETERS else run


def manifest(creep=None):
    """Input function: the run's generated model's manifest for the job's creep law (or ``creep``)."""
    return lambda wc: f"results/{model_run(wc.run)}/model/{creep or wc.creep}/manifest.json"


def model_manifest(run, options, creep):
    """The model-stage manifest of a model variant: the run's own model when the switches are the run's."""
    if options == rh_variants.options(config, rh_variants.BASELINE):
        return f"results/{model_run(run)}/model/{creep}/manifest.json"
    return f"results/{model_run(run)}/variants/model/{options.key()}/{creep}/manifest.json"


def study_options():
    """Model switches of the parameter study: the run's, with the study's own `model` on top."""
    from railhunt.model.options import ModelOptions

    return ModelOptions.from_config({**config["model"], **config["study"].get("model", {})})


# every model variant a rule loads besides the run's own model, by key (rule model_variant builds them)
VARIANT_MODELS = {**rh_variants.model_keys(config), study_options().key(): study_options()}


def run_parameters(wc):
    """The ``parameters`` section of the run ``wc.run`` (an identified run has its own)."""
    return RUN_PARAMETERS[wc.run]


def case_parameters(wc):
    """Resolved parameter values of one case of a run: the only parameter slice a case's rules see."""
    return rh_params.resolve(RUN_PARAMETERS[wc.run], config["cases"][wc.case])


def grid(spec):
    """Speed grid dict -> list of km/h values (inclusive stop)."""
    return rh_params.speed_grid(spec).round(9).tolist()
