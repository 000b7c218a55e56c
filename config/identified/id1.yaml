# Identified vehicle id1: the unprinted parameters and k_creep fitted to the paper's linear-creep
# critical speeds only; every other number is a prediction. The linear stage gives (km/h):
# v_cr/I/linear = 377.00, v_cr/II/linear = 644.00, v_cr/I/heuristic = 371.27, v_cr/II/heuristic = 643.07.
# Written by `snakemake identify_fit` (solution rank 0, start 23).
#   snakemake --configfile config/identified/id1.yaml   runs the whole pipeline on it
run: id1
parameters:
  K_px: {value: 6.44662e+06, source: ident}   # N/m; baseline 1e+07
  K_py: {value: 1.75497e+06, source: ident}   # N/m; baseline 5e+06
  K_pz: {value: 1.70851e+06, source: ident}   # N/m; baseline 550000.0
  K_sx: {value: 286007.0, source: ident}   # N/m; baseline 150000.0
  K_sy: {value: 295898.0, source: ident}   # N/m; baseline 150000.0
  K_sz: {value: 586521.0, source: ident}   # N/m; baseline 400000.0
  r_0: {value: 0.450591, source: ident}   # m; baseline 0.4575
  L_c: {value: 9.44321, source: ident}   # m; baseline 9.0
  L_t1: {value: 1.18713, source: ident}   # m; baseline 1.2
  L_t2: {value: 1.18713, source: ident}   # m; baseline 1.2
  b_t1: {value: 1.05873, source: ident}   # m; baseline 1.0
  b_t2: {value: 1.05873, source: ident}   # m; baseline 1.0
  b_t3: {value: 1.05873, source: ident}   # m; baseline 1.0
  b_t4: {value: 1.05873, source: ident}   # m; baseline 1.0
  b_c1: {value: 1.21626, source: ident}   # m; baseline 1.23
  b_c2: {value: 1.21626, source: ident}   # m; baseline 1.23
  b_c3: {value: 1.21626, source: ident}   # m; baseline 1.23
  b_c4: {value: 1.21626, source: ident}   # m; baseline 1.23
  h: {value: 1.23732, source: ident}   # m; baseline 1.45
  h_0: {value: 0.314792, source: ident}   # m; baseline 0.3
  h_G: {value: 0.0304696, source: ident}   # m; baseline 0.14
  conicity: {value: 0.01, source: ident}   # 1; baseline 0.025
  k_creep: {value: 0.924919, source: ident}   # 1; baseline 0.83158
