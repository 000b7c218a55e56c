"""Fig. 4: phase portraits of the limit cycle at the hunting speed for both creep laws (thin wrapper)."""
import numpy as np

from railhunt import dofs
from railhunt.figures import save
from railhunt.figures.phase import phase_portraits
from railhunt.io import read_json
from railhunt.stagelog import stage_log

sm = snakemake  # noqa: F821
with stage_log(sm.log[0], "fig04", inputs=list(sm.input.npz)):
    panels = []
    for k, (npz, js, creep) in enumerate(zip(sm.input.npz, sm.input.summary, sm.params.creeps)):
        d, s = np.load(npz), read_json(js)
        tail = d["tail_x"]
        rec, names = d["rec"], list(d["rec_names"])
        flag = "" if s["status"] == "cycle" else f"\n(status: {s['status']})"
        panels.append({
            "key": creep,
            "y": tail[:, dofs.Y_W11], "dy": tail[:, dofs.DY_W11],
            "approach": (rec[:, names.index("y_w11")], rec[:, names.index("d_y_w11")]),
            "title": f"({'ab'[k] if k < 2 else k}) {creep} creep, Case {sm.params.case}, {s['v_kmh']:.1f} km/h{flag}",
        })
    # the first and second approximations' cycles at the same speed (validate stage), dashed
    extra = {}
    for creep, npz in zip(sm.params.creeps, sm.input.approx):
        a = np.load(npz)
        extra[creep] = [{"y": a[f"approx{k}_y"], "dy": a[f"approx{k}_dy"], "label": f"approximation {k}",
                         "ls": "--" if k == 2 else ":", "color": f"C{k}"}
                        for k in (1, 2) if f"approx{k}_y" in a.files]
    save(phase_portraits(panels, extra=extra), sm.output.pdf)
