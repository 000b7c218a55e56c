# railhunt: `snakemake --cores 2` from the repository root runs the full reproduction.
# The workflow lives in workflow/Snakefile. A plain `include:` would not carry its default target
# (rule all) over (snakemake issue #2773), hence the explicit flag.
workflow.include("workflow/Snakefile", overwrite_default_target=True)
