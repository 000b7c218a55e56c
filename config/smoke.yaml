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
orbits:
  speed_window_kmh: [-120.0, 25.0]
  continuation: {ds: 0.2, ds_min: 1.0e-4, ds_max: 4.0, max_points: 90, max_turn: 0.5, tol: 1.0e-8, max_iter: 12}
  simulation: {offset_kmh: 20.0, start_amplitude_m: 1.0e-3, t_max_s: 60.0, tol_rel: 1.0e-3}
  multiplier_check_periods: 5
  dt_check: false
expansion:
  modes_kmh: {start: 290.0, stop: 470.0, step: 5.0}
  track_step_kmh: 5.0
  convergence: {n_phase: [32, 64], widths_m: [2.0e-4, 1.0e-4], jvp_steps: [1.0e-3, 1.0e-4], fd_steps: [3.0e-2, 1.0e-2],
                depths: [1.2]}
  fig3: {a1_m: 0.0095, t_end_s: 5.0, dt_s: 0.05, dt_slow_s: 0.25, n_phase: 32}
branches:
  orders: [1, 2]
  v_range_kmh: [300.0, 460.0]
  n_phase: 32
  seed_speeds_kmh: [420.0]
  seed_a1_m: [0.012]
  seed_a2_m: [0.002]
  seed_n_theta: 1
  ds_max: 2.0
  max_steps: 60
  diagnostics_order: 1
validate:                    # a few points, short checks
  check_s: 5.0
  sample_step_kmh: 150.0
  examples: 1
crosscheck:                  # CI: one case and creep law, one width, a short branch (Hopf point, fold, back up 5 km/h)
  combinations: [[II, linear]]
  widths_m: [1.0e-4]
  compare_width_m: 1.0e-4
  speed_window_kmh: [-20.0, 5.0]
  auto: {ntst: 60}
  strict: true
identify:                    # the fit from two starts over the shipped ranges, no pipeline runs of its solutions
  n_starts: 2
  chunks: 1
  max_nfev: 20
  homotopy_steps: 2
  runs: []
  sensitivity:
    only: [K_py, conicity, delta]
    combinations: [[II, linear]]   # one pair keeps the CI smoke run short
    ramp_rate_kmh_per_s: 2.0   # as the smoke ramp
