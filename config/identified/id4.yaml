# Identified vehicle id4: the unprinted parameters and k_creep fitted to the paper's linear-creep
# critical speeds only; every other number is a prediction. The linear stage gives (km/h):
# v_cr/I/linear = 377.00, v_cr/II/linear = 644.00, v_cr/I/heuristic = 360.76, v_cr/II/heuristic = 703.46.
# Written by `snakemake identify_fit` (solution rank 3, start 6).
#   snakemake --configfile config/identified/id4.yaml   runs the whole pipeline on it
run: id4
parameters:
  K_px: {value: 3.37844e+07, source: ident}   # N/m; baseline 1e+07
  K_py: {value: 1.97812e+06, source: ident}   # N/m; baseline 5e+06
  K_pz: {value: 328090.0, source: ident}   # N/m; baseline 550000.0
  K_sx: {value: 275438.0, source: ident}   # N/m; baseline 150000.0
  K_sy: {value: 338611.0, source: ident}   # N/m; baseline 150000.0
  K_sz: {value: 824153.0, source: ident}   # N/m; baseline 400000.0
  r_0: {value: 0.452257, source: ident}   # m; baseline 0.4575
  L_c: {value: 8.81299, source: ident}   # m; baseline 9.0
  L_t1: {value: 1.47489, source: ident}   # m; baseline 1.2
  L_t2: {value: 1.47489, source: ident}   # m; baseline 1.2
  b_t1: {value: 0.944623, source: ident}   # m; baseline 1.0
  b_t2: {value: 0.944623, source: ident}   # m; baseline 1.0
  b_t3: {value: 0.944623, source: ident}   # m; baseline 1.0
  b_t4: {value: 0.944623, source: ident}   # m; baseline 1.0
  b_c1: {value: 1.03773, source: ident}   # m; baseline 1.23
  b_c2: {value: 1.03773, source: ident}   # m; baseline 1.23
  b_c3: {value: 1.03773, source: ident}   # m; baseline 1.23
  b_c4: {value: 1.03773, source: ident}   # m; baseline 1.23
  h: {value: 1.15981, source: ident}   # m; baseline 1.45
  h_0: {value: 0.351372, source: ident}   # m; baseline 0.3
  h_G: {value: 0.0572367, source: ident}   # m; baseline 0.14
  conicity: {value: 0.266447, source: ident}   # 1; baseline 0.025
  k_creep: {value: 0.5, source: ident}   # 1; baseline 0.83158
