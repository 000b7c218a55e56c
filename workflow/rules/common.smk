# Helpers shared by all rules: validated config, wildcards, parameter slices, library inputs; and the input and
# params functions of the stage files (below, by file).
from railhunt import codeinputs as rh_codeinputs
from railhunt import config as rh_config
from railhunt import cost as rh_cost
from railhunt import params as rh_params
from railhunt import report as rh_report
from railhunt import variants as rh_variants
from railhunt.crosscheck import auto as rh_auto
from railhunt.params import ConfigError
from railhunt.simulate import section as rh_sim_section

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
    # the identified vehicles: run names with their own parameters and case dampings (config/identified/<name>.yaml)
    from railhunt.identify.frozen import identified_vehicles

    ID_VEHICLES = identified_vehicles(config, REPO / "config" / "identified")
except ConfigError as _e:
    sys.stderr.write(f"{_e}\n")
    raise SystemExit(1)
IDENT = config["identify"]
#: the (case, creep law) pairs of the v_nl sensitivity (default: every analysed pair)
VNL_COMBOS = [tuple(x) for x in IDENT["sensitivity"].get("combinations", [[c, k] for c in CASES for k in CREEPS])]
ID_RUNS = list(ID_VEHICLES)
#: the vehicle of every run this workflow can make, its ``parameters`` and ``cases`` sections: an identified
#: vehicle's are its own (an edit of the config leaves them as fitted), the configured run's the config's, also
#: when it is an identified one (`--configfile config/identified/id1.yaml edit.yaml`: the edit is meant for it)
RUN_VEHICLES = {**ID_VEHICLES, RUN: {"parameters": config["parameters"], "cases": config["cases"]}}


# Scheduling: of the jobs that are ready, Snakemake starts the one with the highest priority first. These are rough
# job times in seconds plus the work that waits on them (paper and default runs, 2 cores), so that the stages
# everything waits for and the long branch jobs start first, and a run does not end with one long job alone on
# one core (longest-first list scheduling). They change the order of the jobs, never a result.
# The branch jobs by order: 12-26 s (order 1), 25-61 s (order 2), 82-217 s (order 3) in the paper run.
PRIORITY = {"model": 400, "linear": 350, "expansion": 300, "branches": {1: 40, 2: 80, 3: 200}, "identify_chunk": 180,
            "identify_summary": 110, "vnl_sensitivity": 100, "orbits": 50, "ramp": 30, "fig3_series": 20,
            "validate": 15, "sensitivity": 15}


def branch_priority(wc):
    return PRIORITY["branches"][int(wc.order)]


wildcard_constraints:
    run="|".join(RUN_VEHICLES),
    case="|".join(CASES),
    creep="linear|heuristic",


def code_inputs(script):
    """The code inputs of a rule: every railhunt source file its script (in workflow/scripts) imports,
    directly or through other modules (railhunt.codeinputs), so editing any of them reruns the rule."""
    return [str(p) for p in rh_codeinputs.closure(REPO / "workflow" / "scripts" / script, SRC)]


def module_code_inputs(module):
    """The code inputs of a rule that runs a railhunt module with ``python -m``, the module and its closure."""
    path = SRC / "railhunt" / module
    return [str(path)] + [str(p) for p in rh_codeinputs.closure(path, SRC) if p != path]


def model_run(run: str) -> str:
    """The run whose `model` stage generates the code a run uses: an identified run shares the base run's
    (the model depends on the source and the model switches only, never on parameter values)."""
    return RUN if run in ID_VEHICLES else run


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
    return RUN_VEHICLES[wc.run]["parameters"]


def run_case(wc, case=None):
    """The ``cases`` entry of case ``case`` (default ``wc.case``) of the run ``wc.run``."""
    return RUN_VEHICLES[wc.run]["cases"][case or wc.case]


def run_config(wc, *sections):
    """The run's vehicle (``parameters``, ``cases``) and the config's ``sections``: a stage's config slice."""
    return {**RUN_VEHICLES[wc.run], **{k: config[k] for k in sections}}


def case_parameters(wc, case=None):
    """Resolved parameter values of case ``case`` (default ``wc.case``) of a run: the only parameter slice a
    case's rules see."""
    return rh_params.resolve(run_parameters(wc), run_case(wc, case))


def grid(spec):
    """Speed grid dict -> list of km/h values (inclusive stop)."""
    return rh_params.speed_grid(spec).round(9).tolist()


# The input and params functions of the stage files, one section per file. Some read constants a stage file
# defines (SIM_RUNS, T1, FIGS, CC_COMBOS, VARIANT_NAMES, ...): they run when jobs are built, after every file has
# been included (_bif and fig_order, called while rules/branches.smk is read, use the config only).


# rules/simulate.smk
def sim_settings(wc=None):
    """The integration settings (everything in `simulate` but the runs and the figure choice)."""
    return rh_sim_section.integration_section(config["simulate"])


def sim_linear_input(wc):
    """linear.json, when one of the runs needs the linear critical speed."""
    runs = config["simulate"]["runs"].values()
    return [f"results/{wc.run}/{wc.case}/{wc.creep}/linear.json"] if any(map(rh_sim_section.needs_linear, runs)) \
        else []


def sim_file_input(wc):
    """The initial state files of the runs that start from one (``initial.kind: file``), each once."""
    inits = [spec.get("initial", {}) for spec in config["simulate"]["runs"].values()]
    return sorted({init["path"] for init in inits if init.get("kind") == "file"})


# rules/branches.smk
def branch_settings(wc=None):
    """The ``branches`` section without ``orders`` (which orders are computed is not a setting of any one
    order's continuation, so adding an order must not rerun the others), with the physical limit of the
    wheelset displacement, ``simulate.y_limit_delta``: the branches are not followed past it."""
    return {**{k: v for k, v in config["branches"].items() if k != "orders"},
            "y_limit_delta": config["simulate"]["y_limit_delta"]}


def fig_order():
    """The approximation the bifurcation figures show: 2 (the paper's) if computed, else the highest."""
    orders = config["branches"]["orders"]
    return 2 if 2 in orders else max(orders)


def _bif(case, creep):
    """The branch table and bifurcation summary of ``case`` and ``creep`` a figure shows (order fig_order())."""
    k = fig_order()
    return {f"{creep}_csv": f"results/{{run}}/{case}/{creep}/branches_order{k}.csv",
            f"{creep}_json": f"results/{{run}}/{case}/{creep}/bifurcation_order{k}.json"}


# rules/validate.smk (SIM_RUNS: rules/simulate.smk)
def _val_inputs(wc):
    """What the validation of one case and creep law reads (and the `hopf` run's summary and trajectory, if
    `simulate.runs` has one)."""
    d = {
        "manifest": manifest()(wc),
        "linear": f"results/{wc.run}/{wc.case}/{wc.creep}/linear.json",
        "modes": f"results/{wc.run}/{wc.case}/{wc.creep}/modes.npz",
        "ramp": f"results/{wc.run}/{wc.case}/{wc.creep}/ramp.json",
    }
    for k in config["branches"]["orders"]:
        d[f"bif{k}"] = f"results/{wc.run}/{wc.case}/{wc.creep}/bifurcation_order{k}.json"
        d[f"csv{k}"] = f"results/{wc.run}/{wc.case}/{wc.creep}/branches_order{k}.csv"
    if "hopf" in SIM_RUNS:
        d["hopf_sim"] = f"results/{wc.run}/{wc.case}/{wc.creep}/sim/hopf.json"
        d["hopf_npz"] = f"results/{wc.run}/{wc.case}/{wc.creep}/sim/hopf.npz"
    return d


# rules/report.smk (T1: rules/validate.smk, CC and CC_COMBOS: rules/crosscheck.smk)
def _report_inputs(wc):
    """Every result and figure the report stage reads (report.md, the article's TeX sources), by name."""
    d = {"sensitivity": f"results/{wc.run}/sensitivity.json",
         "table1": f"results/{wc.run}/{T1['case']}/{T1['creep']}/table1.csv"}
    for c in CASES:
        for k in CREEPS:
            for name in rh_report.CASE_RESULTS:
                d[f"{name}_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/{name}.json"
            for o in config["branches"]["orders"]:
                d[f"bif{o}_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/bifurcation_order{o}.json"
    for f in FIGS + EXTRA_FIGS:
        d[f"png_{f}"] = f"results/{wc.run}/figures/{f}.png"
    d.update(_cost_inputs(wc))
    if IDENT["report"] and wc.run == RUN:
        d["identify"] = f"results/{wc.run}/identify/identify.json"
        for c, k in VNL_COMBOS:
            d[f"vnlsens_{c}_{k}"] = f"results/{wc.run}/identify/vnl_sensitivity_{c}_{k}.json"
        for n in ID_RUNS:
            d[f"idsummary_{n}"] = f"results/{n}/summary.json"
    if config["variants"]["report"] and wc.run == RUN:
        d["variants"] = f"results/{wc.run}/variants/variants.json"
    return d


def _crosscheck_combos(wc):
    """The cross-check results the report includes (config crosscheck.report; the run's own only)."""
    return CC_COMBOS if CC["report"] and wc.run == RUN else []  # rules/crosscheck.smk


def _cost_inputs(wc):
    """What the cost table reads: each method stage's CPU file, the exact orbits (railhunt.cost)."""
    d = {}
    for c in CASES:
        for k in CREEPS:
            d[f"orbits_csv_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/orbits.csv"
            for st in rh_cost.stages(config["branches"]["orders"]):
                d[f"cpu_{st}_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/cpu/{st}.tsv"
    for c, k in _crosscheck_combos(wc):  # the AUTO-07p row: its cost and its stable cycles
        d[f"crosscheck_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/crosscheck.json"
        d[f"auto_csv_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/auto/branch.csv"
    return d


def copy_files(sources, targets, log):
    """Each file of ``sources`` copied to the file of ``targets`` at the same place (atomic writes); one line per
    file into ``log``."""
    from railhunt.io import atomic_write_bytes

    lines = []
    for src, dst in zip(sources, targets):
        atomic_write_bytes(dst, Path(src).read_bytes())
        lines.append(f"{src} -> {dst}")
    Path(log).write_text("\n".join(lines) + "\n")


# rules/variants.smk
def variant_manifest(run, name, creep):
    """The model-stage manifest of the model variant ``name`` (config `variants`)."""
    return model_manifest(run, rh_variants.options(config, name), creep)


def _variants_table_inputs(wc):
    """The baseline's and every variant's linear, orbits and high-conicity results, by name."""
    d = {}
    for c in CASES:
        for k in CREEPS:
            for stage in ("linear", "orbits"):
                d[f"{rh_variants.BASELINE}__{c}__{k}__{stage}"] = f"results/{wc.run}/{c}/{k}/{stage}.json"
                for n in VARIANT_NAMES:
                    d[f"{n}__{c}__{k}__{stage}"] = f"results/{wc.run}/variants/{n}/{c}/{k}/{stage}.json"
            for n in HC_NAMES:
                d[f"{n}__{c}__{k}__high_conicity"] = f"results/{wc.run}/variants/{n}/{c}/{k}/high_conicity.json"
    return d


# rules/crosscheck.smk
def _needs_auto(*_):
    """Stop the DAG at once, with one line, when AUTO-07p (or its compilers) is missing."""
    msg = rh_auto.missing_tools()
    if msg:
        sys.stderr.write(f"crosscheck: {msg}\n")
        raise SystemExit(1)
    return []


# rules/identify.smk (T1: rules/validate.smk)
def _identify_cfg(wc):
    """The identification's config slice (fit and summary): the run's parameters, cases, linear, identify."""
    return run_config(wc, "linear", "identify")


def _summary_inputs(wc):
    """The results of one run that its summary.json collects, by name."""
    d = {"table1": f"results/{wc.run}/{T1['case']}/{T1['creep']}/table1.csv"}
    for c in CASES:
        for k in CREEPS:
            d[f"linear_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/linear.json"
            d[f"orbits_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/orbits.json"
            d[f"ramp_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/ramp.json"
            for o in (1, 2):
                d[f"bif{o}_{c}_{k}"] = f"results/{wc.run}/{c}/{k}/bifurcation_order{o}.json"
    return d
