"""Stage `identify_summary`: solutions verified by the linear stage, identifiability, predictions (thin wrapper)."""
from pathlib import Path

import numpy as np

from railhunt import stagerun
from railhunt.identify import stage
from railhunt.io import atomic_write_text, read_json, write_json
from railhunt.model import compiled
from railhunt.tables import write_csv

sm = snakemake  # noqa: F821


def _col(key: str) -> str:
    """``v_cr/I/heuristic`` -> ``v_cr_I_heuristic_kmh``."""
    return key.replace("/", "_") + "_kmh"


cfg = sm.params.cfg
with stagerun.start(sm, "identify_summary", frozen=sorted(sm.params.frozen)) as st:
    log, ph = st.log, st.hash
    models = {c: compiled.load(c, Path(m).parent) for c, m in zip(("linear", "heuristic"), sm.input.manifests)}
    records = [r for f in sm.input.chunks for r in read_json(f)["records"]]
    res = stage.summarise(models, cfg, sorted(records, key=lambda r: r["start"]), sm.params.frozen,
                          np.asarray(sm.params.grid_kmh), log)
    log.info("%d of %d starts converged, %d distinct verified solutions", res["n_converged"], res["n_starts"],
             res["n_distinct_verified"])
    space = stage.space_of(stage.IdentifySettings.from_config(cfg["identify"]), cfg["parameters"])
    out = Path(sm.output.overlays)
    out.mkdir(parents=True, exist_ok=True)
    for name, sol in zip(cfg["identify"]["runs"], stage.run_order(res, len(cfg["identify"]["runs"]))):
        atomic_write_text(out / f"{name}.yaml", stage.overlay_text(name, sol, space, cfg["parameters"], cfg["cases"]))
    keys = list(space.keys)
    speed_keys = list(res["solutions"][0]["speeds_kmh"]) if res["solutions"] else []
    rows = [{"rank": s["rank"], "start": s["start"], "distance_to_baseline": s["distance_to_baseline"],
             **{_col(k): s["speeds_kmh"][k] for k in speed_keys}, **{k: s["values"][k] for k in keys}}
            for s in res["solutions"]]
    write_csv(sm.output.csv, rows, ["rank", "start", "distance_to_baseline", *(_col(k) for k in speed_keys), *keys],
              param_hash=ph)
    write_json(sm.output.json, res, param_hash=ph)
