# Workflow profile Snakemake applies implicitly when run from the repository root (or with -s <repo>/Snakefile).
cores: 2                 # the reference machine: 2 cores, 24 GiB
rerun-incomplete: true   # a run killed mid-stage is completed by rerunning the same command ...
nolock: true             # ... which a stale lock left by kill -9 would refuse; do not start two runs in one directory
keep-going: false
