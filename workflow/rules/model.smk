# Stage `model`: generated numeric code of the right-hand side and Jacobian.
# Depends on the model source only, never on parameter values.


rule model:
    input:
        MODEL_LIB,
    output:
        code="results/{run}/model/{creep}/generated_model.py",
        manifest="results/{run}/model/{creep}/manifest.json",
    log:
        "logs/{run}/model_{creep}.log",
    script:
        "../scripts/model.py"
