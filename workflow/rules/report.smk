# Stages `report` (report.md beside the paper's numbers, the TeX sources of the paper) and `paper` (the PDF).
from railhunt import article as rh_article

FIGS = ["fig03", "fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10"]
EXTRA_FIGS = [f"{kind}_{c}_{k}" for kind in ("rootlocus", "orbits", "compare") for c in CASES for k in CREEPS]


rule report:
    """report.md, every published number beside ours, and the article's generated TeX (numbers, tables)."""
    input:
        unpack(_report_inputs),
        code=code_inputs("report.py"),
    output:
        md=report("results/{run}/report.md", category="Report"),
        tex=expand("results/{{run}}/paper/{name}.tex", name=rh_article.SOURCES),
    params:
        parameters=run_parameters,
        case_params=lambda wc: {c: run_case(wc, c) for c in CASES},
        settings=lambda wc: rh_article.config_settings(config),
        cases=CASES,
        creeps=CREEPS,
        orders=config["branches"]["orders"],
        figures=FIGS + EXTRA_FIGS,
        targets=lambda wc: IDENT["targets"] if IDENT["report"] and wc.run == RUN else [],
        id_runs=lambda wc: ID_RUNS if IDENT["report"] and wc.run == RUN else [],
        crosscheck=_crosscheck_combos,
    log:
        "logs/{run}/report.log",
    script:
        "../scripts/report.py"


PAPER_FIGS = FIGS + ["rootlocus_I_linear"] + [f"compare_{c}_{k}" for c in CASES for k in CREEPS]


rule paper_sources:
    """paper/generated/<run>/: the numbers, tables and figures that paper/ms.tex includes, one folder per run
    (a smoke run never touches the full run's sources)."""
    input:
        tex=expand("results/{{run}}/paper/{name}.tex", name=rh_article.SOURCES),
        figures=expand("results/{{run}}/figures/{f}.pdf", f=PAPER_FIGS),
    output:
        tex=expand("paper/generated/{{run}}/{name}.tex", name=rh_article.SOURCES),
        figures=expand("paper/generated/{{run}}/figures/{f}.pdf", f=PAPER_FIGS),
    log:
        "logs/{run}/paper_sources.log",
    run:
        copy_files([*input.tex, *input.figures], [*output.tex, *output.figures], log[0])


rule paper:
    """paper/build/<run>/ms.pdf with latexmk from the repository's paper/ms.tex and paper/generated/<run>/
    (needs TeX; README). Not part of `all`. Fails on LaTeX errors, undefined references, citations or macros
    and on floats or tables too large for the page (railhunt.texlog)."""
    input:
        tex=str(REPO / "paper" / "ms.tex"),
        bib=str(REPO / "paper" / "references.bib"),
        generated=expand("paper/generated/{run}/{name}.tex", run=RUN, name=rh_article.SOURCES)
                  + expand("paper/generated/{run}/figures/{f}.pdf", run=RUN, f=PAPER_FIGS),
        code=module_code_inputs("texlog.py"),
    output:
        pdf=f"paper/build/{RUN}/ms.pdf",
    params:
        # paper/generated/<run>, paper/build/<run> and the repository's paper/, from the files they hold
        generated=lambda wc, input: os.path.dirname(input.generated[0]),
        outdir=lambda wc, output: os.path.dirname(output.pdf),
        bibdir=lambda wc, input: os.path.dirname(input.bib),
        python=sys.executable,
    log:
        f"logs/{RUN}/paper_latexmk.log",
    shell:
        "command -v latexmk >/dev/null || {{ echo 'paper: latexmk not found; install TeX (README: TeX)' >&2; exit 1; }}; "
        "BIBINPUTS={params.bibdir}: latexmk -pdf -interaction=nonstopmode -halt-on-error -outdir={params.outdir} "
        "-usepretex='\\def\\rhGenerated{{{params.generated}}}' {input.tex} > {log} 2>&1 "
        "|| {{ tail -40 {log} >&2; exit 1; }}; "
        "{params.python} -m railhunt.texlog {params.outdir}/ms.log >> {log} 2>&1 || {{ tail -20 {log} >&2; exit 1; }}"
