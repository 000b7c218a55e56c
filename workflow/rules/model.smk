# Stage `model`: generated numeric code of the right-hand side and Jacobian.
# Depends on the model source and the model switches (config `model`), never on parameter values.


rule model:
    """The generated and compiled numba right-hand side and Jacobian of one creep law (from the model cache)."""
    input:
        code=code_inputs("model.py"),
    output:
        code="results/{run}/model/{creep}/generated_model.py",
        manifest="results/{run}/model/{creep}/manifest.json",
    params:
        options=lambda wc: config["model"],
    priority: PRIORITY["model"]
    log:
        "logs/{run}/model_{creep}.log",
    script:
        "../scripts/model.py"


rule model_variant:
    """The generated model of a variant (config `variants`, `study.model`), keyed by its switches."""
    input:
        code=code_inputs("model.py"),
    output:
        code="results/{run}/variants/model/{mkey}/{creep}/generated_model.py",
        manifest="results/{run}/variants/model/{mkey}/{creep}/manifest.json",
    params:
        options=lambda wc: VARIANT_MODELS[wc.mkey].as_dict(),
    log:
        "logs/{run}/model_variant_{mkey}_{creep}.log",
    script:
        "../scripts/model.py"
