# Identified vehicle id3: the unprinted parameters and k_creep fitted to the paper's linear-creep
# critical speeds only; every other number is a prediction. The linear stage gives (km/h):
# v_cr/I/linear = 377.00, v_cr/II/linear = 644.00, v_cr/I/heuristic = 372.10, v_cr/II/heuristic = 642.07.
# Written by `snakemake identify_fit` (solution rank 2, start 22).
# The fitted values, then every other value as the fit had them: an edit of the config leaves this
# vehicle as it was fitted. The flange's K_ry, delta, flange_width, which no linear critical speed
# depends on, are the config's.
#   snakemake --configfile config/identified/id3.yaml   runs the whole pipeline on it
run: id3
parameters:
  K_px: {value: 3.97441e+07, source: ident}   # N/m; baseline 1.0e+07
  K_py: {value: 569388.0, source: ident}   # N/m; baseline 5.0e+06
  K_pz: {value: 513570.0, source: ident}   # N/m; baseline 550000.0
  K_sx: {value: 209156.0, source: ident}   # N/m; baseline 150000.0
  K_sy: {value: 168297.0, source: ident}   # N/m; baseline 150000.0
  K_sz: {value: 225398.0, source: ident}   # N/m; baseline 400000.0
  r_0: {value: 0.424005, source: ident}   # m; baseline 0.4575
  L_c: {value: 8.55731, source: ident}   # m; baseline 9.0
  L_t1: {value: 1.49624, source: ident}   # m; baseline 1.2
  L_t2: {value: 1.49624, source: ident}   # m; baseline 1.2
  b_t1: {value: 0.948, source: ident}   # m; baseline 1.0
  b_t2: {value: 0.948, source: ident}   # m; baseline 1.0
  b_t3: {value: 0.948, source: ident}   # m; baseline 1.0
  b_t4: {value: 0.948, source: ident}   # m; baseline 1.0
  b_c1: {value: 1.18412, source: ident}   # m; baseline 1.23
  b_c2: {value: 1.18412, source: ident}   # m; baseline 1.23
  b_c3: {value: 1.18412, source: ident}   # m; baseline 1.23
  b_c4: {value: 1.18412, source: ident}   # m; baseline 1.23
  h: {value: 1.17259, source: ident}   # m; baseline 1.45
  h_0: {value: 0.112521, source: ident}   # m; baseline 0.3
  h_G: {value: 0.167651, source: ident}   # m; baseline 0.14
  conicity: {value: 0.0124853, source: ident}   # 1; baseline 0.025
  k_creep: {value: 0.737884, source: ident}   # 1; baseline 0.83158
  m_c: {value: 34000.0, source: paper}
  m_t: {value: 3000.0, source: paper}
  m_w: {value: 1400.0, source: paper}
  I_cx: {value: 75060.0, source: paper}
  I_cy: {value: 2086000.0, source: paper}
  I_cz: {value: 2086000.0, source: paper}
  I_tx: {value: 2260.0, source: paper}
  I_ty: {value: 2710.0, source: paper}
  I_tz: {value: 3160.0, source: paper}
  I_wx: {value: 915.0, source: paper}
  I_wy: {value: 140.0, source: paper}
  I_wz: {value: 915.0, source: paper}
  C_px: {value: 0.0, source: zhai}
  C_py: {value: 0.0, source: zhai}
  a: {value: 0.7465, source: std}
  L_w: {value: 0.0, source: std}
  delta_0: {value: derived, source: derived}
  N_0: {value: derived, source: derived}
  f_11: {value: 7390000.0, source: derived}
  f_12: {value: 14000.0, source: derived}
  f_22: {value: 60.6, source: derived}
  f_33: {value: 8440000.0, source: derived}
  mu: {value: 0.3, source: std}
  K_rz: {value: 1100000000.0, source: derived}
  g: {value: 9.81, source: std}
  R_y: {value: .inf, source: std}
  phi_se: {value: 0.0, source: std}
cases:
  I:
    C_pz: {value: 15000.0, source: paper}
    C_sx: {value: 200000.0, source: paper}
    C_sy: {value: 30000.0, source: paper}
    C_sz: {value: 80000.0, source: paper}
  II:
    C_pz: {value: 450000.0, source: paper}
    C_sx: {value: 10000.0, source: paper}
    C_sy: {value: 10000.0, source: paper}
    C_sz: {value: 88000.0, source: paper}
