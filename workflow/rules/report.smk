# Stages `report` (report.md beside the paper's numbers, the TeX sources of the paper) and `paper` (the PDF).
from railhunt import report as rh_report

FIGS = ["fig03", "fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10"]
EXTRA_FIGS = [f"{kind}_{c}_{k}" for kind in ("rootlocus", "orbits", "compare") for c in CASES for k in CREEPS]


def _report_inputs(wc):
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
    if IDENT["report"] and wc.run == RUN:
        d["identify"] = f"results/{wc.run}/identify/identify.json"
        for c in CASES:
            for k in CREEPS:
                d[f"vnlsens_{c}_{k}"] = f"results/{wc.run}/identify/vnl_sensitivity_{c}_{k}.json"
        for n in ID_RUNS:
            d[f"idsummary_{n}"] = f"results/{n}/summary.json"
    return d


rule report:
    input:
        unpack(_report_inputs),
        lib=lib("report.py", "comparison.py", "runsummary.py", "published.py", "captions.py", "identify/render.py",
                "io.py"),
    output:
        md=report("results/{run}/report.md", category="Report"),
        numbers="results/{run}/paper/numbers.tex",
        comparison="results/{run}/paper/comparison.tex",
        identification="results/{run}/paper/identification.tex",
        results="results/{run}/paper/results.tex",
        conclusions="results/{run}/paper/conclusions.tex",
    params:
        parameters=run_parameters,
        cases=CASES,
        creeps=CREEPS,
        figures=FIGS + EXTRA_FIGS,
        targets=lambda wc: IDENT["targets"] if IDENT["report"] and wc.run == RUN else [],
        id_runs=lambda wc: ID_RUNS if IDENT["report"] and wc.run == RUN else [],
    log:
        "logs/{run}/report.log",
    script:
        "../scripts/report.py"


rule paper_sources:
    """paper/generated/: the numbers, generated sections and figures that paper/ms.tex includes."""
    input:
        numbers=f"results/{RUN}/paper/numbers.tex",
        comparison=f"results/{RUN}/paper/comparison.tex",
        identification=f"results/{RUN}/paper/identification.tex",
        results=f"results/{RUN}/paper/results.tex",
        conclusions=f"results/{RUN}/paper/conclusions.tex",
        figures=[f"results/{RUN}/figures/{f}.pdf" for f in FIGS + ["rootlocus_I_linear"]],
    output:
        numbers="paper/generated/numbers.tex",
        comparison="paper/generated/comparison.tex",
        identification="paper/generated/identification.tex",
        results="paper/generated/results.tex",
        conclusions="paper/generated/conclusions.tex",
        figures=[f"paper/generated/figures/{f}.pdf" for f in FIGS + ["rootlocus_I_linear"]],
    run:
        from railhunt.io import atomic_write_bytes

        texts = ("numbers", "comparison", "identification", "results", "conclusions")
        for src, dst in zip([input[t] for t in texts] + list(input.figures),
                            [output[t] for t in texts] + list(output.figures)):
            atomic_write_bytes(dst, Path(src).read_bytes())


rule paper:
    """paper/ms.pdf with latexmk (needs a TeX installation; see the README). Not part of `all`."""
    input:
        tex="paper/ms.tex",
        generated=rules.paper_sources.output,
    output:
        "paper/ms.pdf",
    log:
        "logs/paper_latexmk.log",
    shell:
        "command -v latexmk >/dev/null || {{ echo 'paper: latexmk not found; install TeX (README: TeX)' >&2; exit 1; }}; "
        "latexmk -pdf -interaction=nonstopmode -halt-on-error -cd {input.tex} > {log} 2>&1"
