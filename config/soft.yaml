# Overlay: a soft primary suspension that fits the paper's two linear critical speeds (Case I/linear 377 km/h,
# Case II/linear 644.3 km/h against the paper's ~641) with conicity 0.02 (1:50). K_py and the conicity were set
# first, K_sx then raised from 0.65 MN/m (Case II at 497 km/h) until Case II came near 641 km/h; k_creep is the
# calibration's (`railhunt calibrate --overlay config/soft.yaml` gives it back):
#   snakemake --configfile config/soft.yaml      -> results/soft/
# Case II runs along grazing flange contact here, where the orbit continuation is at its costliest (docs/orbits.md).
run: soft
parameters:
  K_py:     {value: 1.1e+6,   unit: N/m, source: calib, note: "primary lateral, per axle box; fits Case II v_cr"}
  K_sx:     {value: 0.835e+6, unit: N/m, source: calib, note: "secondary longitudinal, per side; fits Case II v_cr"}
  conicity: {value: 0.02,     unit: "1", source: calib, note: "1:50 tread"}
  k_creep:  {value: 0.303391, unit: "1", source: calib, note: "railhunt calibrate: Case I, linear creep, 377 km/h"}
calibration:
  k_bracket: [0.05, 5.0]
orbits:
  continuation:
    stall_iter: 4            # stop stalled correctors (grazing contact): Case II/linear orbits in 45 s, not 81 s
