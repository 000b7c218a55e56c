"""Rerun recordings (.rrd) of simulations: the phase planes of every wheelset and bogie, lateral displacements.

One recording per simulation (rerun-sdk 0.41), in mm and cm/s (:data:`Y_UNIT`, :data:`V_UNIT`):

* ``/phase/<body>/plane/trajectory``: the whole phase-plane path (y, dy/dt) of a wheelset (``w11`` ... ``w22``)
  or bogie frame (``t1``, ``t2``) as a static line strip; ``/phase/<body>/plane/limit_cycle``: the last
  cycle at full resolution, logged only when the run converged to a cycle; ``/phase/<body>/plane/state``:
  the moving state point (Points2D) on the ``t`` timeline (s); ``/phase/<body>/plane/axes``: the two axes
  with their names, units and tick values (labelled points);
* ``/lateral/y_<body>``: lateral displacements (mm) of every wheelset, bogie and the carbody as Scalars on
  the ``t`` timeline, with series names;
* ``/simulation``: a text document with the run's case, speed and status, and whether it found a limit
  cycle or decayed to rest;
* a default blueprint: a grid of the six phase planes, each bounded to its own motion, beside the time
  series.

A 2D view draws its vertical axis pointing down (screen convention); each ``plane`` entity carries a static
transform that mirrors it (scale y by -1), so positive velocity is drawn up while the stored values stay
(y, dy/dt). Velocity is in cm/s so that a hunting cycle (1-2 Hz) is about as tall as it is wide.

Every call is strict (a malformed batch raises instead of warning and dropping data). The file is written
under a temporary name in the target directory and renamed when complete. .rrd files are not
byte-reproducible (recording ids, timestamps): compare content (:func:`read_rrd`), never bytes. Nothing here
spawns a viewer.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .io import atomic_path

APP_ID = "railhunt_simulate"
#: bodies with a phase plane (wheelsets, bogie frames), in the order of the grid
PHASE_BODIES = ("w11", "w12", "w21", "w22", "t1", "t2")
Y_UNIT, Y_SCALE = "mm", 1e3       # lateral displacement: m -> mm
V_UNIT, V_SCALE = "cm/s", 1e2     # lateral velocity: m/s -> cm/s
MIRROR = [1.0, -1.0, 1.0]         # the plane's transform: velocity up on screen
BODY_NAMES = {"w11": "wheelset 11 (front bogie, leading)", "w12": "wheelset 12 (front bogie, trailing)",
              "w21": "wheelset 21 (rear bogie, leading)", "w22": "wheelset 22 (rear bogie, trailing)",
              "t1": "front bogie frame", "t2": "rear bogie frame", "c": "carbody"}


def axis_names(body: str) -> tuple[str, str]:
    """The horizontal and vertical axis names of a body's phase plane, with units."""
    return f"y_{body} ({Y_UNIT})", f"dy_{body}/dt ({V_UNIT})"


def _nice_step(span: float) -> float:
    """A 1-2-5 tick step giving about two ticks on each side of 0 for a half-width ``span``."""
    if not span > 0:
        return 1.0
    raw = span / 2
    mag = 10 ** np.floor(np.log10(raw))
    return float(min((s * mag for s in (1, 2, 5, 10)), key=lambda s: abs(s - raw)))


def _bounds(y: np.ndarray, v: np.ndarray) -> tuple[float, float]:
    """Half-widths of a plane (scene units), 15 % beyond the motion and never zero."""
    hy = float(np.nanmax(np.abs(y))) if y.size else 0.0
    hv = float(np.nanmax(np.abs(v))) if v.size else 0.0
    return 1.15 * hy or 1.0, 1.15 * hv or 1.0


def blueprint(bounds: dict | None = None):
    """Default blueprint: the six phase planes in a grid (two thirds of the width), the time series beside.

    ``bounds``: ``body -> (half-width in mm, half-height in cm/s)``, each plane's visible range.
    """
    import rerun.blueprint as rrb

    bounds = bounds or {}
    planes = []
    for b in PHASE_BODIES:
        xn, yn = axis_names(b)
        kw = {}
        if b in bounds:
            hy, hv = bounds[b]
            kw["visual_bounds"] = rrb.VisualBounds2D(x_range=[-hy, hy], y_range=[-hv, hv])
        planes.append(rrb.Spatial2DView(origin=f"/phase/{b}", name=f"{b}: {yn} against {xn}", **kw))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Grid(*planes, grid_columns=2, name="phase planes"),
            rrb.TimeSeriesView(origin="/lateral", name=f"lateral displacements ({Y_UNIT})"),
            column_shares=[2, 1],
        ),
        collapse_panels=False,
    )


def _log_axes(rec, path: str, body: str, hy: float, hv: float) -> None:
    """Two axes through the origin with their names at the ends and labelled tick points."""
    import rerun as rr

    xn, yn = axis_names(body)
    rec.log(f"{path}/axes", rr.LineStrips2D([[[-hy, 0.0], [hy, 0.0]], [[0.0, -hv], [0.0, hv]]],
                                            colors=[[150, 150, 150]], radii=[-0.6]), static=True, strict=True)
    pos, lab = [[hy, 0.0], [0.0, hv]], [xn, yn]
    for step, axis in ((_nice_step(hy / 1.15), 0), (_nice_step(hv / 1.15), 1)):
        span = hy if axis == 0 else hv
        for k in range(1, int(span / step) + 1):
            for s in (-1, 1):
                p = [0.0, 0.0]
                p[axis] = s * k * step
                pos.append(p)
                lab.append(f"{s * k * step:g}")
    rec.log(f"{path}/ticks", rr.Points2D(pos, labels=lab, show_labels=True, colors=[[150, 150, 150]],
                                         radii=[-2.0]), static=True, strict=True)


def write_simulation_rrd(path, t, phase: dict, series: dict, *, cycle: dict | None = None, every: int = 1,
                         recording_name: str = "", properties: dict | None = None, outcome: str = "") -> Path:
    """Write the recording of one simulation to ``path`` (atomically).

    Parameters
    ----------
    t : ndarray
        Time (s).
    phase : dict
        ``body -> (y, dy/dt)`` arrays (m, m/s) on the times ``t``, for the bodies of :data:`PHASE_BODIES`
        that the run records.
    series : dict
        ``body -> lateral displacement`` arrays (m) on the same times, e.g. ``{"w11": ...}``.
    cycle : dict, optional
        ``body -> (y, dy/dt)`` of the limit cycle at full resolution (``/phase/<body>/plane/limit_cycle``);
        None when the run found no cycle (then ``outcome`` says what it did).
    every : int
        Decimation of the time series and of the moving points (every ``every``-th sample).
    outcome : str
        One line on what the run ended in (cycle found, decayed to rest, not converged), shown in
        ``/simulation``.
    """
    import rerun as rr

    path = Path(path)
    sl = slice(None, None, max(1, int(every)))
    t = np.asarray(t, dtype=float)
    scaled = {b: (np.asarray(y, dtype=float) * Y_SCALE, np.asarray(v, dtype=float) * V_SCALE)
              for b, (y, v) in phase.items()}
    for b, (y, v) in scaled.items():
        if y.shape != t.shape or v.shape != t.shape:
            raise ValueError(f"phase plane {b}: y {y.shape} and dy/dt {v.shape} must have the shape of t {t.shape}")
    bounds = {b: _bounds(y, v) for b, (y, v) in scaled.items()}
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(APP_ID, send_properties=False)
        rec.save(str(tmp), default_blueprint=blueprint(bounds))
        if recording_name:
            rec.send_recording_name(recording_name)
        lines = [f"{k}: {v}" for k, v in (properties or {}).items()] + ([outcome] if outcome else [])
        rec.log("simulation", rr.TextDocument("\n".join(lines)), static=True, strict=True)
        idx = [rr.TimeColumn("t", duration=t[sl])]
        for b, (y, v) in scaled.items():
            plane = f"phase/{b}/plane"
            rec.log(plane, rr.Transform3D(scale=MIRROR), static=True, strict=True)
            pts = np.column_stack([y, v])
            rec.log(f"{plane}/trajectory", rr.LineStrips2D([pts], colors=[[90, 90, 90]]), static=True, strict=True)
            if cycle is not None and b in cycle:
                cy, cv = cycle[b]
                strip = np.column_stack([np.asarray(cy, float) * Y_SCALE, np.asarray(cv, float) * V_SCALE])
                rec.log(f"{plane}/limit_cycle", rr.LineStrips2D([strip], colors=[[220, 40, 40]]), static=True,
                        strict=True)
            rec.send_columns(f"{plane}/state", indexes=idx, columns=rr.Points2D.columns(positions=pts[sl]),
                             strict=True)
            _log_axes(rec, plane, b, *bounds[b])
        for body, v in series.items():
            v = np.asarray(v, dtype=float)
            if v.shape != t.shape:
                raise ValueError(f"series {body}: shape {v.shape}, expected that of t {t.shape}")
            rec.log(f"lateral/y_{body}", rr.SeriesLines(names=f"y_{body} ({Y_UNIT}): {BODY_NAMES.get(body, body)}"),
                    static=True, strict=True)
            rec.send_columns(f"lateral/y_{body}", indexes=idx, columns=rr.Scalars.columns(scalars=v[sl] * Y_SCALE),
                             strict=True)
        rec.flush()
        rec.disconnect()
    return path


def _decode(name: str, vals: list):
    if name.endswith("Scalars:scalars") or name.endswith("Points2D:positions"):
        return np.array([v[0] for v in vals], dtype=float)
    if name.endswith("LineStrips2D:strips"):
        return [np.array(v[0], dtype=float) for v in vals]
    return vals


def _last(rb, name):
    v = rb.column(name).to_pylist()[-1]
    return v[0] if isinstance(v, list) and v else v


def read_rrd(path) -> dict:
    """Content of a recording written by :func:`write_simulation_rrd`.

    Returns ``{"entities": {path: {"static": bool, "t": array or None, <component>: values}},
    "views": [(class_identifier, origin, name), ...], "layout": [views in container order],
    "bounds": {origin: (x_range, y_range)}}``.
    Components are keyed by their column name (``"Scalars:scalars"``, ...): Scalars and Points2D positions
    come back as float arrays (n,) and (n, 2), line strips as a list of (k, 2) arrays (one per logged row),
    other components as lists of their logged rows. Time series are sorted by ``t`` (s).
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
    views, order, bounds = [], [], {}
    bps = reader.blueprints()
    if bps:
        by_id, contents, ranges = {}, [], {}
        for ch in reader.store(store=bps[0]).stream():
            rb = ch.to_record_batch()
            names = rb.schema.names
            ent = ch.entity_path.lstrip("/")
            if "ViewBlueprint:class_identifier" in names:
                name = _last(rb, "ViewBlueprint:display_name") if "ViewBlueprint:display_name" in names else ""
                by_id[ent] = (_last(rb, "ViewBlueprint:class_identifier"), _last(rb, "ViewBlueprint:space_origin"),
                              name)
            if "ContainerBlueprint:contents" in names:
                contents.append(list(rb.column("ContainerBlueprint:contents").to_pylist()[-1]))
            rng = [n for n in names if n.endswith("VisualBounds2D:range")]
            if rng:
                ranges[ent] = rb.column(rng[0]).to_pylist()[-1]
        views = list(by_id.values())
        # views in the order the containers list them: the first is the one the layout opens on
        for c in contents:
            order += [by_id[e] for e in c if e in by_id]
        for ent, r in ranges.items():
            # the bounds of a view are logged under its own entity path
            view = next((v for vid, v in by_id.items() if ent.startswith(vid)), None)
            if view is not None:
                bounds[view[1]] = r
    return {"entities": ents, "views": views, "layout": order, "bounds": bounds}
