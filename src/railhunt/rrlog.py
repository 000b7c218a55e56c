"""Rerun recordings (.rrd) of simulations: phase plane and lateral displacements.

One recording per simulation (rerun-sdk 0.41):

* ``/phase/trajectory``: the whole phase-plane path (y_w11, dy_w11/dt) as a static
  line strip; ``/phase/limit_cycle``: the last recorded cycle at full resolution
  (static line strip);
* ``/phase/point``: the moving state point (Points2D) on the ``t`` timeline;
* ``/lateral/y_<body>``: the lateral displacements of every wheelset and bogie
  (and the carbody) as Scalars on the ``t`` duration timeline (s);
* a default blueprint: the phase plane (opened first, largest) beside the time series.

Units are SI (m, m/s). A 2D space view draws its vertical axis pointing down
(screen convention), so the phase portrait appears mirrored top to bottom in the
viewer; the stored values are (y, dy/dt) unchanged.

Every call is strict (a malformed batch raises instead of warning and dropping
data). The file is written under a temporary name in the target directory and renamed
when complete. .rrd files are not byte-reproducible (recording ids, timestamps):
compare content (:func:`read_rrd`), never bytes. Nothing here spawns a viewer.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .io import atomic_path

APP_ID = "railhunt_simulate"


def blueprint():
    """Default blueprint: the phase plane first (two thirds of the width), the time series beside it."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(origin="/phase", name="phase plane y_w11 vs dy_w11/dt"),
            rrb.TimeSeriesView(origin="/lateral", name="lateral displacements (m)"),
            column_shares=[2, 1],
        ),
        collapse_panels=False,
    )


def write_simulation_rrd(path, t, y, dy, series: dict, *, cycle: tuple | None = None, every: int = 1,
                         recording_name: str = "", properties: dict | None = None) -> Path:
    """Write the recording of one simulation to ``path`` (atomically).

    Parameters
    ----------
    t, y, dy : ndarray
        Time (s), ``y_w11`` (m) and ``dy_w11/dt`` (m/s).
    series : dict
        ``body -> lateral displacement`` arrays (m) on the same times, e.g. ``{"w11": ...}``.
    cycle : (y, dy), optional
        One cycle at full resolution for ``/phase/limit_cycle``.
    every : int
        Decimation of the time series and of the moving point (every ``every``-th sample).
    """
    import rerun as rr

    path = Path(path)
    sl = slice(None, None, max(1, int(every)))
    t = np.asarray(t, dtype=float)[sl]
    y = np.asarray(y, dtype=float)[sl]
    dy = np.asarray(dy, dtype=float)[sl]
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(APP_ID, send_properties=False)
        rec.save(str(tmp), default_blueprint=blueprint())
        if recording_name:
            rec.send_recording_name(recording_name)
        if properties:
            rec.log("simulation", rr.TextDocument("\n".join(f"{k}: {v}" for k, v in properties.items())),
                    static=True, strict=True)
        phase = np.column_stack([y, dy])
        rec.log("phase/trajectory", rr.LineStrips2D([phase]), static=True, strict=True)
        if cycle is not None:
            rec.log("phase/limit_cycle", rr.LineStrips2D([np.column_stack(cycle)], colors=[[220, 40, 40]]),
                    static=True, strict=True)
        idx = [rr.TimeColumn("t", duration=t)]
        rec.send_columns("phase/point", indexes=idx, columns=rr.Points2D.columns(positions=phase), strict=True)
        for body, v in series.items():
            v = np.asarray(v, dtype=float)[sl]
            rec.send_columns(f"lateral/y_{body}", indexes=idx, columns=rr.Scalars.columns(scalars=v), strict=True)
        rec.flush()
        rec.disconnect()
    return path


def _decode(name: str, vals: list):
    if name.endswith("Scalars:scalars") or name.endswith("Points2D:positions"):
        return np.array([v[0] for v in vals], dtype=float)
    if name.endswith("LineStrips2D:strips"):
        return [np.array(v[0], dtype=float) for v in vals]
    return vals


def read_rrd(path) -> dict:
    """Content of a recording written by :func:`write_simulation_rrd`.

    Returns ``{"entities": {path: {"static": bool, "t": array or None, <component>: values}},
    "views": [(class_identifier, origin, name), ...], "layout": [views in container order]}``.
    Components are keyed by their column name (``"Scalars:scalars"``, ...): Scalars and
    Points2D positions come back as float arrays (n,) and (n, 2), line strips as a
    list of (k, 2) arrays (one per logged row). Time series are sorted by ``t`` (s).
    """
    import pyarrow as pa
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    ents: dict = {}
    for ch in reader.store().stream():
        rb = ch.to_record_batch()
        names = rb.schema.names
        ent = ents.setdefault(ch.entity_path, {"static": ch.is_static, "t": None})
        parts = {n: _decode(n, rb.column(n).to_pylist()) for n in names if ":" in n}
        if "t" in names:
            parts["t"] = rb.column("t").cast(pa.int64()).to_numpy(zero_copy_only=False) * 1e-9  # ns -> s
        for n, v in parts.items():
            if ent.get(n) is None:
                ent[n] = v
            elif isinstance(v, np.ndarray):
                ent[n] = np.concatenate([ent[n], v])
            else:
                ent[n] = list(ent[n]) + list(v)
    # chunks may arrive in any order: sort time series by time
    for ent in ents.values():
        if ent["t"] is not None:
            o = np.argsort(ent["t"], kind="stable")
            for n, v in ent.items():
                if isinstance(v, np.ndarray) and v.shape[:1] == o.shape:
                    ent[n] = v[o]
    views, order = [], []
    bps = reader.blueprints()
    if bps:
        by_id, contents = {}, []
        for ch in reader.store(store=bps[0]).stream():
            rb = ch.to_record_batch()
            names = rb.schema.names
            last = lambda n: rb.column(n).to_pylist()[-1]  # noqa: E731
            if "ViewBlueprint:class_identifier" in names:
                name = last("ViewBlueprint:display_name")[0] if "ViewBlueprint:display_name" in names else ""
                by_id[ch.entity_path.lstrip("/")] = (last("ViewBlueprint:class_identifier")[0],
                                                     last("ViewBlueprint:space_origin")[0], name)
            if "ContainerBlueprint:contents" in names:
                contents.append(list(last("ContainerBlueprint:contents")))
        views = list(by_id.values())
        # views in the order the (single) container lists them: the first is the one the layout opens on
        for c in contents:
            order += [by_id[e] for e in c if e in by_id]
    return {"entities": ents, "views": views, "layout": order}
