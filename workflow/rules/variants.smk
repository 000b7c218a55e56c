# Model variants (target `variants`, not part of `all`): the linear and orbits stages of every variant, case and
# creep law (config `variants.runs`), each with the generated model of its switches; the high-conicity check of the
# contact modes; the table. The baseline rows are the run's own results.
import re

VARIANTS = config.get("variants") or {"runs": {}, "high_conicity": {"runs": []}}
VARIANT_NAMES = list(VARIANTS["runs"])
HC_NAMES = [rh_variants.BASELINE] + list(VARIANTS["high_conicity"]["runs"])


rule variants:
    """Target: the model-variants table (config `variants`)."""
    input:
        f"results/{RUN}/variants/variants.json",
        f"results/{RUN}/variants/variants.md",
        f"results/{RUN}/variants/variants.tex",


rule variant_linear:
    """The linear stage of one model variant, case and creep law."""
    input:
        manifest=lambda wc: variant_manifest(wc.run, wc.variant, wc.creep),
        code=code_inputs("linear.py"),
    output:
        summary="results/{run}/variants/{variant}/{case}/{creep}/linear.json",
        rootlocus="results/{run}/variants/{variant}/{case}/{creep}/rootlocus.npz",
        modes="results/{run}/variants/{variant}/{case}/{creep}/linear_modes.npz",
        cpu="results/{run}/variants/{variant}/{case}/{creep}/cpu/linear.tsv",
    wildcard_constraints:
        variant="|".join(map(re.escape, VARIANT_NAMES)) or "^$",
    params:
        parameters=lambda wc: rh_variants.case_parameters(config, wc.variant, wc.case),
        settings=lambda wc: config["linear"],
        grid_kmh=lambda wc: grid(config["linear"]["rootlocus_kmh"]),
    log:
        "logs/{run}/variant_linear_{variant}_{case}_{creep}.log",
    script:
        "../scripts/linear.py"


rule variant_orbits:
    """The exact periodic orbits (v_nl) of one model variant, case and creep law."""
    input:
        manifest=lambda wc: variant_manifest(wc.run, wc.variant, wc.creep),
        modes="results/{run}/variants/{variant}/{case}/{creep}/linear_modes.npz",
        code=code_inputs("orbits.py"),
    output:
        csv="results/{run}/variants/{variant}/{case}/{creep}/orbits.csv",
        json="results/{run}/variants/{variant}/{case}/{creep}/orbits.json",
        npz="results/{run}/variants/{variant}/{case}/{creep}/orbits.npz",
        cpu="results/{run}/variants/{variant}/{case}/{creep}/cpu/orbits.tsv",
    wildcard_constraints:
        variant="|".join(map(re.escape, VARIANT_NAMES)) or "^$",
    params:
        parameters=lambda wc: rh_variants.case_parameters(config, wc.variant, wc.case),
        settings=lambda wc: config["orbits"],
        budget_s=config["budget_s"]["orbits"],
    log:
        "logs/{run}/variant_orbits_{variant}_{case}_{creep}.log",
    script:
        "../scripts/orbits.py"


rule variant_high_conicity:
    """The largest real part of the contact modes' eigenvalues at high conicity, for one variant."""
    input:
        manifest=lambda wc: variant_manifest(wc.run, wc.variant, wc.creep),
        code=code_inputs("variant_high_conicity.py"),
    output:
        "results/{run}/variants/{variant}/{case}/{creep}/high_conicity.json",
    wildcard_constraints:
        variant="|".join(map(re.escape, HC_NAMES)),
    params:
        parameters=lambda wc: rh_variants.case_parameters(config, wc.variant, wc.case),
        conicity=VARIANTS["high_conicity"].get("conicity"),
        grid_kmh=lambda wc: grid(VARIANTS["high_conicity"]["speeds_kmh"]),
        min_frequency_hz=VARIANTS["high_conicity"].get("min_frequency_hz", 50.0),
        linear=lambda wc: config["linear"],
    log:
        "logs/{run}/variant_high_conicity_{variant}_{case}_{creep}.log",
    script:
        "../scripts/variant_high_conicity.py"


rule variants_table:
    """The model-variants table (markdown, TeX, JSON) from every variant's results."""
    input:
        unpack(_variants_table_inputs),
        code=code_inputs("variants_table.py"),
    output:
        json="results/{run}/variants/variants.json",
        md="results/{run}/variants/variants.md",
        tex="results/{run}/variants/variants.tex",
    params:
        names=[rh_variants.BASELINE] + VARIANT_NAMES,
        high_conicity=HC_NAMES,
        labels=lambda wc: {n: rh_variants.label(config, n) for n in [rh_variants.BASELINE] + VARIANT_NAMES},
        options=lambda wc: {n: rh_variants.options(config, n).key() for n in [rh_variants.BASELINE] + VARIANT_NAMES},
        cases=CASES,
        creeps=CREEPS,
    log:
        "logs/{run}/variants_table.log",
    script:
        "../scripts/variants_table.py"
