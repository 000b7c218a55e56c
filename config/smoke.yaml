# Smoke overlay (CI): same DAG as the full reproduction on small grids; results in results/smoke/.
#   snakemake --cores 2 --configfile config/smoke.yaml
run: smoke
linear:
  rootlocus_kmh: {start: 100.0, stop: 700.0, step: 20.0}
orbits:
  speed_window_kmh: [-120.0, 25.0]
  continuation: {ds: 0.2, ds_min: 1.0e-4, ds_max: 4.0, max_points: 90, max_turn: 0.5, tol: 1.0e-8, max_iter: 12}
  simulation: {offset_kmh: 20.0, start_amplitude_m: 1.0e-3, t_max_s: 60.0, tol_rel: 1.0e-3}
  multiplier_check_periods: 5
  dt_check: false
