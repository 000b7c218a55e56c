# Smoke overlay (CI): same DAG as the full reproduction on small grids; results in results/smoke/.
#   snakemake --cores 2 --configfile config/smoke.yaml
run: smoke
linear:
  rootlocus_kmh: {start: 100.0, stop: 700.0, step: 20.0}
simulate:                    # tiny runs: a few seconds of simulated time each
  start_above_kmh: 20.0
  step_down_kmh: 20.0
  rrd_every: 5
  cycle:
    t_max_s: 4.0
    chunk_s: 2.0
    n_out_cycles: 3
ramp:                        # a fast ramp and a coarse bisection (~1 s of wall time in the integrator)
  start_above_kmh: 20.0
  rate_kmh_per_s: 2.0
  bisect_tol_kmh: 2.0
  hold_s: 60.0
study:                       # a 2 x 2 grid
  x: {key: conicity, values: [0.025, 0.03]}
  y: {key: C_sx, values: [100.0e+3, 200.0e+3]}
