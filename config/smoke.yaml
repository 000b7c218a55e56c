# Smoke overlay (CI): same DAG as the full reproduction on small grids; results in results/smoke/.
#   snakemake --cores 2 --configfile config/smoke.yaml
run: smoke
linear:
  rootlocus_kmh: {start: 100.0, stop: 700.0, step: 20.0}
