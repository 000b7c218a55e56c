# Smoke overlay (CI): same DAG as the full reproduction on small grids; results in results/smoke/.
#   snakemake --cores 2 --configfile config/smoke.yaml
run: smoke
linear:
  rootlocus_kmh: {start: 100.0, stop: 700.0, step: 20.0}
expansion:
  modes_kmh: {start: 290.0, stop: 470.0, step: 5.0}
  track_step_kmh: 5.0
  convergence: {n_phase: [32, 64], widths_m: [2.0e-4, 1.0e-4], jvp_steps: [1.0e-3, 1.0e-4], fd_steps: [1.0e-2, 1.0e-3],
                depths: [1.2]}
  fig3: {a1_m: 0.0095, t_end_s: 5.0, dt_s: 0.05, dt_slow_s: 0.25, n_phase: 32}
branches:
  orders: [1]
  v_range_kmh: [300.0, 460.0]
  n_phase: 32
  seed_speeds_kmh: [420.0]
  seed_a1_m: [0.012]
  seed_a2_m: [0.002]
  seed_n_theta: 1
  ds_max: 2.0
  max_steps: 60
  diagnostics_order: 1
