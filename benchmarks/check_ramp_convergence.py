"""Numerical checks of the nonlinear critical speed (not a test; slow): step size and bisection hold time.

    .venv/bin/python benchmarks/check_ramp_convergence.py [--case I] [--creep linear]

For each case and creep law, runs the ramp stage (railhunt.simulate.ramp.run_ramp) with
the config's settings, with half the RK4 step, and with twice the bisection hold time,
and prints v_nl (ramp at rate r, at r/2) and the bisection value for each.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

from railhunt import config, params
from railhunt.io import read_json
from railhunt.model import load
from railhunt.paths import case_dir
from railhunt.simulate import CycleSettings
from railhunt.simulate.ramp import RampSettings, run_ramp
from railhunt.simulate.section import integration_section


def variants(cfg) -> dict:
    """(cycle, ramp) settings per variant: the config's, half the RK4 step, twice the bisection hold."""
    base = CycleSettings.from_config(integration_section(cfg["simulate"]))  # the named runs are not settings
    rs0 = RampSettings.from_config(cfg["ramp"])
    return {
        "config": (base, rs0),
        "dt/2": (dataclasses.replace(base, dt=base.dt / 2, save_every=2 * base.save_every), rs0),
        "hold x2": (base, RampSettings(**{**rs0.__dict__, "hold_s": 2 * rs0.hold_s})),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", action="append")
    ap.add_argument("--creep", action="append")
    a = ap.parse_args(argv)
    cfg = config.load()
    settings = variants(cfg)
    for case in a.case or ["I", "II"]:
        p = params.case_vector(cfg, case)
        for creep in a.creep or ["linear", "heuristic"]:
            m = load(creep)
            lin = case_dir(cfg["run"], case, creep) / "linear.json"
            v_cr = read_json(lin)["v_cr_kmh"]
            for name, (s, rs) in settings.items():
                t0 = time.perf_counter()
                out = run_ramp(m, p, v_cr, s, rs)
                print(f"case {case:2s} {creep:9s} {name:8s}: v_nl {out['v_nl_kmh']:.3f} (r) "
                      f"{out['v_nl_half_rate_kmh']:.3f} (r/2), bisection {out['v_nl_bisect_kmh']:.3f} "
                      f"[{out['bisect_bracket_kmh'][0]:.3f}, {out['bisect_bracket_kmh'][1]:.3f}] km/h, "
                      f"unresolved {out['bisect_unresolved']} ({time.perf_counter() - t0:.1f} s)", flush=True)


if __name__ == "__main__":
    main()
