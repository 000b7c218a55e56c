"""Branch-level convergence in the flange smoothing width (standalone; not part of `all`).

    python workflow/scripts/expansion_width_study.py CASE CREEP ORDER W1 W2 ...   (widths in m)

Runs the branches stage for one case and creep law at each width (other settings from
config/config.yaml) and prints v_nl, the labelled points, the coexisting counts and y_max of
the branches at a few speeds, so that the effect of the width can be read off.
"""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from railhunt import branches, linear, params  # noqa: E402
from railhunt import config as rh_config  # noqa: E402
from railhunt.model import load  # noqa: E402
from railhunt.multiscale import stage  # noqa: E402
from railhunt.params import P_INDEX  # noqa: E402


def main(case, creep, order, widths):
    cfg = rh_config.load()
    m, p = load(creep), params.case_vector(cfg, case)
    rl = linear.root_locus(m, p, np.arange(300.0, 420.1, 5.0))
    h = linear.hunting_speed(m, p, rl)
    ex = dict(cfg["expansion"])
    g = ex["modes_kmh"]
    table = stage.modes_table(m, p, h.v_cr_kmh, h.phi, np.arange(g["start"], g["stop"] + 1e-9, g["step"]),
                              ex["track_step_kmh"])
    for w in widths:
        ex["flange_width_m"] = w
        systems, modes = stage.systems_from_table(m, p, table, ex)
        st = branches.BranchSettings.from_config(cfg["branches"])
        st.flange_width_m = w
        rows, s = branches.run(systems, modes, order, st, float(p[P_INDEX["delta"]]), h.v_cr_kmh)
        ys = {}
        for v in (300.0, 400.0, 500.0, 600.0, 700.0):
            ys[v] = sorted(round(r["y_max_m"] * 1e3, 3) for r in rows
                           if r["point_type"] != "failed" and abs(r["v_kmh"] - v) < 5.0)[-3:]
        print(f"width {w:.1e} m: v_nl {s['v_nl_kmh']}, labels "
              f"{ {k: round(d['v_kmh'], 2) for k, d in s['labels'].items()} }, branches {s['n_branches']}, "
              f"coexisting below v_cr {s['coexisting_below_v_cr']}, y_max (mm) near speeds {ys}, "
              f"time {s['time_s']['total']} s", flush=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]), [float(x) for x in sys.argv[4:]])
