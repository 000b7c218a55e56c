# railhunt: full reproduction of Kim & Seok (2010), J. Sound Vib. 329:4017.
# Every parameter carries its provenance tag (see ../shared/parameters.md):
#   paper   printed in Kim & Seok (2010)
#   zhai    high-speed passenger car of W. Zhai, Vehicle-Track Coupled Dynamics
#   std     standard value for standard-gauge high-speed stock
#   derived computed from other values (the formula is in `note` or in railhunt.params)
#   calib   the one calibrated value (railhunt calibrate)
# Units are SI; stiffness and damping are per element (one axle box, one side).
# Validated against workflow/schemas/config.schema.yaml.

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

expansion:                 # method of multiple scales (docs/multiscale.md)
  modes_kmh: {start: 240.0, stop: 760.0, step: 2.0}   # principal pairs tracked on this grid (covers v_range_kmh)
  track_step_kmh: 2.0      # largest speed step of the eigenvector tracking
  fd_step: 1.0e-3          # second difference of the smooth forcing (order 3), relative
  jvp_step: 1.0e-4         # Jacobian-vector products of the smooth forcing, relative
  flange_width_m: 1.0e-4   # Gaussian smoothing of the flange kink in the order-2/3 terms (0: exact, singular at grazing)
  fine_grid: 2048          # largest phase grid for the smoothed flange terms
  convergence: {n_phase: [32, 64, 128, 256], widths_m: [4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5],
                jvp_steps: [1.0e-3, 1.0e-4, 1.0e-5], fd_steps: [1.0e-2, 1.0e-3, 1.0e-4], depths: [1.02, 1.2]}
  fig3: {a1_m: 0.0095, t_end_s: 40.0, dt_s: 0.025, dt_slow_s: 0.1, n_phase: 64}   # start just in flange contact

branches:                  # steady states of the modulation equations (39a)-(39c) in speed
  orders: [1, 2]           # approximations; 3 is available (about twice the cost of 2)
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
  ds: 0.05
  ds_min: 1.0e-5
  ds_max: 1.0
  max_steps: 600
  tol: 1.0e-7              # residual du/dt / a_scale (1/s); >= 20x its rounding floor (~5e-10)
  xtol: 1.0e-6
  dedup_tol: 1.0e-3
  fold_tol_kmh: 0.01
