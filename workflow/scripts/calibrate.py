"""Stage `calibration`: the creep factor that puts the calibration case at the target speed."""
from pathlib import Path

from railhunt import calibrate
from railhunt.io import write_json
from railhunt.model import compiled
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
cfg = sm.params.cfg
with stage_log(sm.log[0], "calibrate", calibration=cfg["calibration"]) as log:
    model = compiled.load(cfg["calibration"]["creep"], Path(sm.input.manifest).parent)
    cal = calibrate.calibrate(model, cfg)
    log.info("k_creep = %.6f gives v_cr = %.3f km/h (target %.2f)", cal.k_creep, cal.v_cr_kmh, cal.target_kmh)
    print(f"k_creep = {cal.k_creep:.6f}  (v_cr = {cal.v_cr_kmh:.3f} km/h, f_hopf = {cal.f_hopf_hz:.4f} Hz)")
    write_json(sm.output[0], cal.__dict__ | {"case": cfg["calibration"]["case"], "creep": cfg["calibration"]["creep"]})
