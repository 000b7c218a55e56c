"""Figs. 5 and 6 (thin wrapper): trajectories from three stable and three unstable steady states."""
import numpy as np

from railhunt.figures import save
from railhunt.figures.validation import started_on_steady_states
from railhunt.io import read_json

sm = snakemake  # noqa: F821
val = read_json(sm.input.json)
d = np.load(sm.input.traj)
pts = val["stability"]["points"]
for kind, out, word in (("stable", sm.output.pdf5, "stable"), ("unstable", sm.output.pdf6, "unstable")):
    ex = []
    for n, i in enumerate(val["examples"].get(kind, [])):
        if f"{kind}{n}_y" not in d.files:
            continue
        q = pts[i]
        verdict = "stays" if q["stays"] else "leaves"
        ex.append({"t": d[f"{kind}{n}_t"], "y": d[f"{kind}{n}_y"], "dy": d[f"{kind}{n}_dy"], "held": q["held"],
                   "title": f"{q['v_kmh']:.1f} km/h, branch {q['branch']}: {verdict}"})
    fig = started_on_steady_states(ex, title=f"Case {sm.params.case}, {sm.params.creep} creep: {word} steady states "
                                             f"(order {val['order']}) as initial states")
    save(fig, out)
