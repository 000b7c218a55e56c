# Identified vehicle id3: the unprinted parameters and k_creep fitted to the paper's linear-creep
# critical speeds only; every other number is a prediction. The linear stage gives (km/h):
# v_cr/I/linear = 377.00, v_cr/II/linear = 644.00, v_cr/I/heuristic = 372.10, v_cr/II/heuristic = 642.07.
# Written by `snakemake identify_fit` (solution rank 2, start 22).
#   snakemake --configfile config/identified/id3.yaml   runs the whole pipeline on it
run: id3
parameters:
  K_px: {value: 3.97441e+07, source: ident}   # N/m; baseline 1e+07
  K_py: {value: 569388.0, source: ident}   # N/m; baseline 5e+06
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
