# railhunt: full reproduction of Kim & Seok (2010), J. Sound Vib. 329:4017.
# Every parameter carries its provenance tag (values and sources: docs/parameters.md):
#   paper   printed in Kim & Seok (2010)
#   zhai    high-speed passenger car of W. Zhai, Vehicle-Track Coupled Dynamics
#   std     standard value for standard-gauge high-speed stock
#   derived computed from other values (the formula is in `note` or in railhunt.params)
#   calib   the one calibrated value (railhunt calibrate)
#   ident   fitted by the identification study (config/identified/, never in this baseline)
# Units are SI; stiffness and damping are per element (one axle box, one side).
# Validated against workflow/schemas/config.schema.yaml.

complete: true             # a whole config: checked on its own; files without this line are overlays on it
run: paper                 # results go to results/<run>/

parameters:
  # masses and inertias
  m_c:  {value: 34000.0,  unit: kg, source: paper}
  m_t:  {value: 3000.0,   unit: kg, source: paper}
  m_w:  {value: 1400.0,   unit: kg, source: paper}
  I_cx: {value: 75.06e+3,  unit: kg m^2, source: paper}
  I_cy: {value: 2.086e+6,  unit: kg m^2, source: paper, note: "zhai lists 2.277e+6"}
  I_cz: {value: 2.086e+6,  unit: kg m^2, source: paper}
  I_tx: {value: 2260.0,   unit: kg m^2, source: paper}
  I_ty: {value: 2710.0,   unit: kg m^2, source: paper}
  I_tz: {value: 3160.0,   unit: kg m^2, source: paper}
  I_wx: {value: 915.0,    unit: kg m^2, source: paper}
  I_wy: {value: 140.0,    unit: kg m^2, source: paper}
  I_wz: {value: 915.0,    unit: kg m^2, source: paper}
  # suspension, per element (the case dampings C_pz, C_sx, C_sy, C_sz are under `cases`)
  K_px: {value: 10.0e+6,   unit: N/m, source: zhai, note: "primary longitudinal, per axle box"}
  K_py: {value: 5.0e+6,    unit: N/m, source: zhai, note: "primary lateral, per axle box"}
  K_pz: {value: 0.55e+6,   unit: N/m, source: zhai, note: "primary vertical, per axle box"}
  K_sx: {value: 0.15e+6,   unit: N/m, source: zhai, note: "secondary longitudinal, per side"}
  K_sy: {value: 0.15e+6,   unit: N/m, source: zhai, note: "secondary lateral, per side"}
  K_sz: {value: 0.40e+6,   unit: N/m, source: zhai, note: "secondary vertical, per side"}
  C_px: {value: 0.0,      unit: N s/m, source: zhai, note: "no primary longitudinal damper"}
  C_py: {value: 0.0,      unit: N s/m, source: zhai, note: "no primary lateral damper"}
  # geometry
  a:    {value: 0.7465,   unit: m, source: std, note: "half the distance between contact points (1435 mm gauge)"}
  r_0:  {value: 0.4575,   unit: m, source: zhai, note: "nominal rolling radius"}
  L_c:  {value: 9.0,      unit: m, source: zhai, note: "half the distance between bogie centres"}
  L_t1: {value: 1.2,      unit: m, source: zhai, note: "half wheelbase; arm of the primary lateral spring"}
  L_t2: {value: 1.2,      unit: m, source: zhai, note: "arm of the primary lateral damper"}
  L_w:  {value: 0.0,      unit: m, source: std, note: "offset of the primary lateral spring from the axle"}
  b_t1: {value: 1.0,      unit: m, source: std, note: "half span of the primary longitudinal springs"}
  b_t2: {value: 1.0,      unit: m, source: std, note: "half span of the primary longitudinal dampers"}
  b_t3: {value: 1.0,      unit: m, source: std, note: "half span of the primary vertical springs"}
  b_t4: {value: 1.0,      unit: m, source: std, note: "half span of the primary vertical dampers"}
  b_c1: {value: 1.23,     unit: m, source: std, note: "half span of the secondary longitudinal springs"}
  b_c2: {value: 1.23,     unit: m, source: std, note: "half span of the secondary longitudinal dampers"}
  b_c3: {value: 1.23,     unit: m, source: std, note: "half span of the secondary vertical springs"}
  b_c4: {value: 1.23,     unit: m, source: std, note: "half span of the secondary vertical dampers"}
  h:    {value: 1.45,     unit: m, source: std, note: "carbody mass centre above the wheelset centres"}
  h_0:  {value: 0.30,     unit: m, source: std, note: "secondary suspension above the bogie-frame mass centre"}
  h_G:  {value: 0.14,     unit: m, source: std, note: "bogie-frame mass centre above the wheelset centres"}
  # wheel-rail contact
  conicity: {value: 0.025, unit: "1", source: std, note: "wheel conicity lambda, 1:40 conical tread"}
  delta_0:  {value: derived, unit: rad, source: derived, note: "arctan(conicity): cone on a knife-edge rail"}
  N_0:      {value: derived, unit: N, source: derived, note: "(m_c + 2 m_t + 4 m_w) g / 8, static wheel load (55.9 kN)"}
  k_creep:  {value: 0.83158, unit: "1", source: calib, note: "railhunt calibrate: Case I, linear creep, v_cr = 377 km/h"}
  f_11: {value: 7.39e+6,   unit: N, source: derived, note: "lateral creep coefficient G ab C22 (before k_creep)"}
  f_12: {value: 1.40e+4,   unit: N m, source: derived, note: "lateral/spin G (ab)^1.5 C23"}
  f_22: {value: 60.6,     unit: N m^2, source: derived, note: "spin G (ab)^2 C33"}
  f_33: {value: 8.44e+6,   unit: N, source: derived, note: "longitudinal G ab C11"}
  mu:   {value: 0.3,      unit: "1", source: std, note: "friction coefficient of the heuristic saturation"}
  K_ry: {value: 14.6e+6,   unit: N/m, source: std, note: "lateral rail (flange) stiffness, True's wheelset model"}
  delta: {value: 9.1e-3,  unit: m, source: std, note: "flange clearance, True's wheelset model"}
  flange_width: {value: 0.0, unit: m, source: paper, note: "0: the dead band (A.15) exactly; > 0 blends it (C^2) over delta +- width, for the AUTO cross-check only"}
  K_rz: {value: 1.1e+9,    unit: N/m, source: derived, note: "vertical wheel-rail stiffness, linearised Hertz at N_0"}
  g:    {value: 9.81,     unit: m/s^2, source: std}
  # track
  R_y:    {value: .inf,   unit: m, source: std, note: "curve radius; .inf is tangent track"}
  phi_se: {value: 0.0,    unit: rad, source: std, note: "cant angle"}

cases:
  I:
    description: "large secondary yaw damping (paper, Sec. 6.3)"
    C_pz: {value: 15.0e+3,  unit: N s/m, source: paper}
    C_sx: {value: 200.0e+3, unit: N s/m, source: paper}
    C_sy: {value: 30.0e+3,  unit: N s/m, source: paper}
    C_sz: {value: 80.0e+3,  unit: N s/m, source: paper}
  II:
    description: "large primary vertical damping (paper, Sec. 6.3)"
    C_pz: {value: 450.0e+3, unit: N s/m, source: paper}
    C_sx: {value: 10.0e+3,  unit: N s/m, source: paper}
    C_sy: {value: 10.0e+3,  unit: N s/m, source: paper}
    C_sz: {value: 88.0e+3,  unit: N s/m, source: paper}

model:                       # model variants (docs/model.md, "Model variants"): switches of the generated code
  roll_shift: false          # contact-point shift under wheelset roll in the normal penetration (A.34 omits it)
  preload_stiffness: false   # geometric stiffness of the static spring loads (the printed model omits it)
  lateral_arms: consistent   # primary lateral elements at one point on both bodies; `printed`: the arms of (A.6)

variants:                    # target `variants` (not part of `all`): each switch alone and all together
  report: false              # true: report.md includes the variants table (and `all` runs the target)
  runs:
    roll_shift: {label: "roll shift (A.34)", model: {roll_shift: true}}
    preload: {label: "preload stiffness", model: {preload_stiffness: true}}
    all: {label: "roll shift + preload", model: {roll_shift: true, preload_stiffness: true}}
    # the two arm readings coincide at L_w = 0, L_t2 = L_t1 (the shipped geometry): compared at L_w = 0.1 m
    arms_consistent_Lw: {label: "L_w = 0.1 m, consistent arms", parameters: {L_w: 0.1}}
    arms_printed_Lw: {label: "L_w = 0.1 m, printed arms", model: {lateral_arms: printed}, parameters: {L_w: 0.1}}
  high_conicity:             # largest real part of the eigenvalues of the ~190 Hz contact modes at high conicity
    runs: [roll_shift]
    conicity: [0.55, 0.6, 0.7, 0.8]
    speeds_kmh: {start: 10.0, stop: 300.0, step: 10.0}
    min_frequency_hz: 50.0   # the eigenvalues at and above this frequency (the contact modes)

analysis:
  cases: [I, II]
  creep_laws: [linear, heuristic]

linear:
  rootlocus_kmh: {start: 50.0, stop: 800.0, step: 5.0}   # root-locus speed grid
  tol_kmh: 0.01              # root-finding tolerance of the hunting speed
  equilibrium_tol: 1.0e-12   # Newton tolerance of the static equilibrium (max |F|, SI)
  equilibrium_max_iter: 20

calibration:
  case: I
  creep: linear
  target_kmh: 377.0          # the paper's linear critical speed, Case I, linear creep
  k_bracket: [0.5, 1.0]      # search interval of k_creep
  tol: 1.0e-6                # tolerance on k_creep

simulate:                    # direct integration of the full 62-state model (railhunt.simulate)
  dt_s: 1.0e-3               # RK4 step (s); the wheel-rail contact modes (~1300 rad/s) need dt <= ~2e-3 for stability
  save_every: 2              # record every 2nd step (2 ms)
  y_limit_delta: 3.0         # |y| of any wheelset beyond 3 flange clearances stops the run (flange force 4.8 x wheel load);
                             # the steady-state branches end there too (order-0 |y| of any wheelset)
  start_above_kmh: 50.0      # initial kind "cycle": converge at v_cr + 50 km/h, then step the speed down
  step_down_kmh: 10.0        # largest speed step on the way down (km/h)
  rrd_every: 2               # .rrd time series and moving point: every 2nd recorded sample
  cycle:
    tol_amp_rel: 1.0e-4      # converged: relative change of amplitude between successive cycles below this ...
    tol_period_rel: 1.0e-4   # ... and of period below this ...
    n_confirm: 3             # ... for 3 cycles in a row
    eq_amp_m: 1.0e-6         # settled to equilibrium: all wheelsets within 1 um of it over window_s, not growing
    t_max_s: 300.0           # time budget of one run (s)
    chunk_s: 10.0            # convergence checked every 10 s of simulated time
    hyst_frac: 0.1           # crossing hysteresis (fraction of the local amplitude)
    window_s: 2.0            # local-amplitude and settling window (s)
    n_out_cycles: 16         # converged cycles recorded in full (and the FFT window)
  figure04: {run: hopf, case: I}   # Fig. 4: phase portraits of this run and case, both creep laws
  runs:
    hopf:                    # Fig. 4: the limit cycle at the linear critical speed, reached from above
      speed_kmh: hopf
      initial: {kind: cycle}
    above20_small:           # 20 km/h above v_cr: a small start grows onto the cycle
      speed_kmh: hopf
      offset_kmh: 20.0
      initial: {kind: perturb, y_w11: 1.0e-3}
    below20_small:           # 20 km/h below v_cr: a small start decays to equilibrium ...
      speed_kmh: hopf
      offset_kmh: -20.0
      initial: {kind: perturb, y_w11: 1.0e-3}
    below20_cycle:           # ... while the large cycle, reached from above, coexists
      speed_kmh: hopf
      offset_kmh: -20.0
      initial: {kind: cycle}
    v525:                    # the speeds of the paper's Table 1
      speed_kmh: 525.5
      initial: {kind: perturb, y_w11: 0.01}
    v550:
      speed_kmh: 550.0
      initial: {kind: perturb, y_w11: 0.01}

ramp:                        # nonlinear critical speed: speed ramp down from the large cycle, and bisection
  start_above_kmh: 50.0      # start on the converged cycle at v_cr + 50 km/h
  rate_kmh_per_s: 0.05       # deceleration (km/h per s); also run at half this rate
  collapse_amp_m: 1.0e-3     # collapsed: a cycle's max |y_w11 - y_eq| below 1 mm
  v_floor_kmh: 100.0         # no collapse above this speed is an error
  bisect_tol_kmh: 0.25       # bisection bracket width (km/h)
  bisect_margin_kmh: 10.0    # upper bracket: this far above the slow ramp's collapse speed
  hold_s: 120.0              # each bisection hold runs at most this long (s)
  perturb_m: 0.01            # ramp start: equilibrium with y_w11 += 10 mm
  bisect_max_jump_kmh: 10.0  # bisection tests are approached from above in steps of at most 10 km/h (thin basin)

study:                       # parameter study (target `study`): critical speeds over a grid of two parameters
  case: I
  creep: linear
  # model: {roll_shift: true}   # run the study on a model variant (e.g. conicity maps with the contact-point shift)
  nonlinear: true            # also the nonlinear critical speed (speed ramp + bisection, settings of `ramp`)
  x: {key: conicity, values: [0.02, 0.025, 0.03, 0.035, 0.04]}
  y: {key: C_sx, values: [50.0e+3, 100.0e+3, 200.0e+3, 300.0e+3, 400.0e+3]}
orbits:                      # periodic orbits of the full model (railhunt.orbits): shooting + continuation
  dt_max_s: 1.0e-3           # largest RK4 step on a cycle (the contact modes at ~1300 rad/s need <= ~1e-3 s)
  contact_substeps: 1        # RK4 sub-steps per step while a wheelset is on its flange (1: none)
  speed_window_kmh: [-200.0, 100.0]   # continuation window relative to the linear critical speed
  hopf_amplitude_m: 5.0e-4   # y_w11 amplitude of the first cycle from the Hopf point
  amplitude_min_m: 2.0e-4    # a branch ends when its y_w11 amplitude falls below this
  amplitude_max_m: 0.025     # ... or rises above this (the flange force there is far past derailment)
  neutral_tol: 1.0e-6        # |  |mu| - 1 | below this: a multiplier on the unit circle (neutral)
  scales: {position_m: 1.0e-3, speed_kmh: 100.0, period_s: 0.1}   # units of the scaled unknowns
  continuation: {ds: 0.1, ds_min: 1.0e-4, ds_max: 2.0, max_points: 250, max_turn: 0.5, tol: 1.0e-9, max_iter: 12}
  simulation: {offset_kmh: 20.0, start_amplitude_m: 1.0e-3, t_max_s: 120.0, tol_rel: 1.0e-4}
  multiplier_check_periods: 10   # periods of direct simulation that check the leading multiplier
  dt_check: true             # relocate the lowest fold with half the step (discretisation check)
expansion:                 # method of multiple scales (docs/multiscale.md)
  modes_kmh: {start: 240.0, stop: 760.0, step: 2.0}   # principal pairs tracked on this grid (covers v_range_kmh)
  track_step_kmh: 2.0      # largest speed step of the eigenvector tracking
  fd_step: 1.0e-2          # fourth-order second difference of the smooth forcing (order 3), relative
  jvp_step: 1.0e-4         # Jacobian-vector products of the smooth forcing, relative
  flange_width_m: 1.0e-4   # Gaussian smoothing of the flange kink in the order-2/3 terms (0: exact, singular at grazing)
  fine_grid: 2048          # largest phase grid for the smoothed flange terms
  convergence: {n_phase: [32, 64, 128, 256], widths_m: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5],
                jvp_steps: [1.0e-3, 1.0e-4, 1.0e-5], fd_steps: [3.0e-2, 1.0e-2, 3.0e-3], depths: [1.02, 1.2]}
  fig3: {a1_m: 0.0095, t_end_s: 40.0, dt_s: 0.025, dt_slow_s: 0.1, n_phase: 64}   # start just in flange contact

branches:                  # steady states of the modulation equations (39a)-(39c) in speed
  orders: [1, 2, 3]        # approximations (config/quick.yaml leaves out 3: its branch jobs take 80-220 s each)
  v_range_kmh: [250.0, 750.0]
  n_phase: 64
  a_min_m: 1.0e-4          # valid domain a_pivot > a_min (the Hopf branches end there)
  a_scale_m: 1.0e-3
  lam_scale_kmh: 100.0
  hopf_seed_m: 5.0e-4
  seed_speeds_kmh: [300.0, 450.0, 600.0, 700.0]
  seed_a1_m: [0.004, 0.012]
  seed_a2_m: [0.002, 0.008]
  seed_n_theta: 4
  seed_max_step_m: 0        # 0: full Newton steps for the seeds; 1.0e-3 (with seed_max_iter 60) makes a seed's root
  seed_max_iter: 30          # independent of rounding, with fewer branches found from this grid (docs/multiscale.md)
  chord_corrector: false     # true: continuation points corrected with their base point's Jacobian (faster; the
                             # branches sampled differently, docs/continuation.md)
  ds: 0.05
  ds_min: 1.0e-5
  ds_max: 1.0
  max_steps: 600
  tol: 1.0e-7              # residual du/dt / a_scale (1/s), every order; floor ~5e-10 off the flange, ~1e-8 in contact
  xtol: 1.0e-6
  dedup_tol: 1.0e-3
  fold_tol_kmh: 0.01

budget_s:                    # wall-clock budget of one job of each long stage (s); on reaching it the stage stops
  expansion: 3600            # and writes status "budget_exhausted" with what it found (the longest job of a
  branches: 3600             # default run takes about 5 min, order 3 branches up to 5.5 min)
  ramp: 3600
  orbits: 3600
  validate: 3600

validate:                    # the asymptotic branches against direct integration (Sec. 6.2)
  order: 2                   # approximation whose steady states are checked (the paper's choice)
  check_s: 30.0              # simulated time of each stability check (s)
  stay_tol_rel: 0.15         # "stays": final wheelset amplitudes within 15 % of the start's
  sample_step_kmh: 25.0      # branch points checked every 25 km/h
  newton_tol: 1.0e-7         # refinement of the interpolated steady states
  examples: 3                # Figs. 5 and 6: stable and unstable states shown
  table1:
    case: II
    creep: heuristic
    speeds_kmh: [525.5, 550.0]        # the speeds of the paper's Table 1
    paper_range_kmh: [480.0, 641.0]   # the paper's nonlinear and linear critical speeds around them

crosscheck:                  # AUTO-07p against railhunt on the same smoothed model (target `crosscheck`; docs/crosscheck.md)
  combinations: [[I, linear], [I, heuristic], [II, linear], [II, heuristic]]
  widths_m: [1.0e-4, 3.0e-5, 1.0e-5]   # flange smoothing widths: the fold against the width, and its limit (three: v0 + a w^q)
  compare_width_m: 1.0e-4    # the width of the figure and of the reported cost
  hopf_window_kmh: [-50.0, 50.0]      # AUTO's equilibrium continuation (Hopf points), relative to v_cr
  speed_window_kmh: [-200.0, 10.0]    # both tools' cycle branches, relative to v_cr: from the Hopf point down
                                      # through the folds, ending at the upper bound on the way back up
  amplitude_max_m: 0.025     # ... or at this y_w11 amplitude
  max_restarts: 3            # AUTO restarts from railhunt's cycle where it stops without convergence
  restart_ahead_points: 2    # ... this many railhunt points past the one nearest AUTO's last
  auto: {ntst: 100, ncol: 4, iad: 3, epsl: 1.0e-7, epsu: 1.0e-7, epss: 1.0e-5, ds: 0.05, dsmin: 1.0e-5, dsmax: 5.0,
         nmx: 600, itnw: 7, nwtn: 3}
  tolerances: {hopf_kmh: 0.01, hopf_hz: 1.0e-4, fold_kmh: 0.05, period_rel: 1.0e-4}
  strict: false              # true: the summary fails when a check is outside its tolerance (the CI smoke run)
  report: false              # true: report.md and the article include the cross-check (then `all` needs AUTO-07p)
identify:                    # which vehicle did the paper compute? (target `identify`; docs/parameters.md)
  # The only fitted numbers: the paper's linear-creep critical speeds (keys of railhunt.published).
  targets: [v_cr/I/linear, v_cr/II/linear]
  # Predicted for every solution by the linear stage (the nonlinear numbers come from the pipeline runs).
  predictions: [v_cr/I/heuristic, v_cr/II/heuristic]
  # The free parameters: every unprinted one that enters the linear critical speed, each group one number in a
  # physical range (sources in docs/parameters.md); log scale for stiffnesses and conicity.
  free:
    K_px:     {range: [5.0e+6, 40.0e+6], scale: log}
    K_py:     {range: [0.5e+6, 10.0e+6], scale: log}
    K_pz:     {range: [0.3e+6, 2.0e+6], scale: log}
    K_sx:     {range: [0.1e+6, 1.0e+6], scale: log}
    K_sy:     {range: [0.1e+6, 0.6e+6], scale: log}
    K_sz:     {range: [0.2e+6, 1.0e+6], scale: log}
    r_0:      {range: [0.40, 0.46]}
    L_c:      {range: [8.0, 9.5]}
    L_t:      {keys: [L_t1, L_t2], range: [1.0, 1.5]}
    b_t:      {keys: [b_t1, b_t2, b_t3, b_t4], range: [0.9, 1.1]}
    b_c:      {keys: [b_c1, b_c2, b_c3, b_c4], range: [0.9, 1.3]}
    h:        {range: [0.9, 1.5]}
    h_0:      {range: [0.1, 0.5]}
    h_G:      {range: [0.0, 0.3]}
    conicity: {range: [0.01, 0.3], scale: log}
    k_creep:  {range: [0.5, 1.0]}
  n_starts: 32               # start points: the baseline, then a scrambled Sobol' sequence
  chunks: 2                  # jobs the starts are split into
  seed: 2010
  tol_kmh: 0.01              # a solution reproduces each target within this
  max_nfev: 60               # residual evaluations per start and homotopy step
  homotopy_steps: 4          # the goal moves from the start's own speeds to the targets in this many steps
  window_kmh: {start: 60.0, stop: 1200.0, step: 20.0}   # where critical speeds are searched
  distinct_rms: 0.05         # solutions closer than this (RMS over unit coordinates) count as one
  runs: [id1, id2, id3, id4] # whole vehicles frozen as fitted (config/identified/<name>.yaml), run through the pipeline
  report: true               # the report (and `all`) include the fit, the runs' predictions and the v_nl sensitivity
  sensitivity:               # one-at-a-time v_cr and v_nl (bisection) sensitivity to every unprinted parameter
    step_of_range: 0.1       # each group moved by a tenth of its range
    ramp_rate_kmh_per_s: 0.5 # replaces ramp.rate_kmh_per_s: the ramp only brackets the bisection, which sets v_nl
    extra:                   # not in the fit (they leave the linear speeds unchanged), but in the sensitivity
      K_ry:  {range: [5.0e+6, 50.0e+6], scale: log}
      delta: {range: [5.0e-3, 12.0e-3]}
      mu:    {range: [0.15, 0.45]}
