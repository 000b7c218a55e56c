# Identified vehicle id2: the unprinted parameters and k_creep fitted to the paper's linear-creep
# critical speeds only; every other number is a prediction. The linear stage gives (km/h):
# v_cr/I/linear = 377.00, v_cr/II/linear = 644.00, v_cr/I/heuristic = 342.19, v_cr/II/heuristic = 598.27.
# Written by `snakemake identify_fit` (solution rank 1, start 11).
#   snakemake --configfile config/identified/id2.yaml   runs the whole pipeline on it
run: id2
parameters:
  K_px: {value: 3.46214e+07, source: ident}   # N/m; baseline 1e+07
  K_py: {value: 7.71029e+06, source: ident}   # N/m; baseline 5e+06
  K_pz: {value: 1.14161e+06, source: ident}   # N/m; baseline 550000.0
  K_sx: {value: 302077.0, source: ident}   # N/m; baseline 150000.0
  K_sy: {value: 501590.0, source: ident}   # N/m; baseline 150000.0
  K_sz: {value: 215864.0, source: ident}   # N/m; baseline 400000.0
  r_0: {value: 0.412532, source: ident}   # m; baseline 0.4575
  L_c: {value: 8.39042, source: ident}   # m; baseline 9.0
  L_t1: {value: 1.38342, source: ident}   # m; baseline 1.2
  L_t2: {value: 1.38342, source: ident}   # m; baseline 1.2
  b_t1: {value: 1.0523, source: ident}   # m; baseline 1.0
  b_t2: {value: 1.0523, source: ident}   # m; baseline 1.0
  b_t3: {value: 1.0523, source: ident}   # m; baseline 1.0
  b_t4: {value: 1.0523, source: ident}   # m; baseline 1.0
  b_c1: {value: 1.10006, source: ident}   # m; baseline 1.23
  b_c2: {value: 1.10006, source: ident}   # m; baseline 1.23
  b_c3: {value: 1.10006, source: ident}   # m; baseline 1.23
  b_c4: {value: 1.10006, source: ident}   # m; baseline 1.23
  h: {value: 1.26018, source: ident}   # m; baseline 1.45
  h_0: {value: 0.382776, source: ident}   # m; baseline 0.3
  h_G: {value: 0.270595, source: ident}   # m; baseline 0.14
  conicity: {value: 0.299843, source: ident}   # 1; baseline 0.025
  k_creep: {value: 0.787132, source: ident}   # 1; baseline 0.83158
