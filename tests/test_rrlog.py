"""Rerun recordings of a simulation: read back and check their content (never their bytes)."""

import numpy as np
import pytest

from railhunt import dofs
from railhunt.io import read_json
from railhunt import rrlog
from railhunt.rrlog import read_rrd, write_simulation_rrd
from railhunt.simulate import CycleSettings
from railhunt.simulate.runs import resolve_speed, simulate_run, write_outputs


@pytest.fixture(scope="module")
def written(model_linear, p_I, tmp_path_factory):
    d = tmp_path_factory.mktemp("sim")
    spec = {"speed_kmh": "hopf", "offset_kmh": 23.0, "initial": {"kind": "perturb", "y_w11": 0.01}}
    res, info = simulate_run(model_linear, p_I, spec, CycleSettings(t_max_s=30.0, chunk_s=3.0, n_out_cycles=3),
                             v_cr_kmh=377.0)
    paths = {k: d / f"run.{k}" for k in ("npz", "rrd", "json")}
    write_outputs(res, info, npz=paths["npz"], rrd=paths["rrd"], summary=paths["json"],
                  meta={"case": "I", "creep": "linear", "name": "run"}, param_hash="abc", rrd_every=3)
    return res, paths, d


@pytest.mark.slow
def test_rrd_content_matches_the_simulation(written):
    res, paths, _ = written
    rr = read_rrd(paths["rrd"])
    ents = rr["entities"]
    tr = res.traj
    t = tr.t[::3]
    for body in ("w11", "w12", "w21", "w22", "t1", "t2", "c"):
        e = ents[f"/lateral/y_{body}"]
        assert np.allclose(e["t"], t, atol=2e-9)  # duration timeline in ns
        assert np.allclose(e["Scalars:scalars"], tr[f"y_{body}"][::3] * 1e3)  # mm
        assert e["SeriesLines:names"][0][0].startswith(f"y_{body} (mm)")
    for body in rrlog.PHASE_BODIES:
        plane = f"/phase/{body}/plane"
        phase = np.column_stack([tr[f"y_{body}"] * 1e3, tr[f"d_y_{body}"] * 1e2])  # mm, cm/s
        pt = ents[f"{plane}/state"]
        assert np.allclose(pt["t"], t, atol=2e-9)
        assert np.allclose(pt["Points2D:positions"], phase[::3], rtol=1e-6, atol=1e-6)  # stored as float32
        strip = ents[f"{plane}/trajectory"]
        assert strip["static"] and np.allclose(strip["LineStrips2D:strips"][0], phase, rtol=1e-6, atol=1e-6)
        # mirrored so that positive velocity is drawn up; the stored values are (y, dy/dt)
        assert np.ravel(ents[plane]["Transform3D:scale"][0]).tolist() == [1.0, -1.0, 1.0]
        labels = ents[f"{plane}/ticks"]["Points2D:labels"][0]
        assert labels[:2] == [f"y_{body} (mm)", f"dy_{body}/dt (cm/s)"] and len(labels) > 4
    cyc = ents["/phase/w11/plane/limit_cycle"]["LineStrips2D:strips"][0]
    # the last cycle closes on itself and lies in flange contact (mm)
    assert np.abs(cyc[:, 0]).max() > 9.1
    assert np.allclose(cyc[0], cyc[-1], atol=0.05 * np.abs(cyc).max())
    text = np.ravel(ents["/simulation"]["TextDocument:text"][0])[0]
    assert "status: cycle" in text and "limit cycle found" in text


def test_rrd_blueprint_shows_every_phase_plane_with_units(written):
    rr = read_rrd(written[1]["rrd"])
    ents = rr["entities"]
    planes = [v for v in rr["layout"] if v[0] == "2D"]
    assert [v[1] for v in planes] == [f"/phase/{b}" for b in rrlog.PHASE_BODIES]  # opens on w11
    for _kind, origin, name in planes:
        b = origin.rsplit("/", 1)[1]
        assert f"dy_{b}/dt (cm/s)" in name and f"y_{b} (mm)" in name
        # each plane is bounded to its own motion: the trajectory fits, and fills at least half of each axis
        (bx,) = rr["bounds"][origin]
        xy = ents[f"{origin}/plane/trajectory"]["LineStrips2D:strips"][0]
        for k, rng in ((0, bx["x_range"]), (1, bx["y_range"])):
            half = np.abs(xy[:, k]).max()
            assert rng[0] < -half and rng[1] > half and rng[1] < 2 * half
        # sensible aspect ratio: hunting at 1-2 Hz is about as tall as wide in mm and cm/s; the flange
        # impacts add velocity spikes (up to ~4x the smooth cycle's rate on the leading wheelset)
        ratio = (bx["y_range"][1] - bx["y_range"][0]) / (bx["x_range"][1] - bx["x_range"][0])
        assert 0.25 < ratio < 5, (origin, ratio)
    assert ("TimeSeries", "/lateral", "lateral displacements (mm)") in rr["views"]


@pytest.mark.slow
def test_a_run_that_decays_logs_no_limit_cycle(model_linear, p_I, tmp_path):
    spec = {"speed_kmh": 200.0, "initial": {"kind": "perturb", "y_w11": 1e-3}}
    res, info = simulate_run(model_linear, p_I, spec, CycleSettings(t_max_s=30.0, chunk_s=3.0, n_out_cycles=3))
    assert res.status == "equilibrium"
    paths = {k: tmp_path / f"run.{k}" for k in ("npz", "rrd", "json")}
    write_outputs(res, info, npz=paths["npz"], rrd=paths["rrd"], summary=paths["json"],
                  meta={"case": "I", "creep": "linear", "name": "decay"}, param_hash="abc", rrd_every=3)
    ents = read_rrd(paths["rrd"])["entities"]
    assert not [e for e in ents if e.endswith("limit_cycle")]
    assert "/phase/w11/plane/trajectory" in ents
    assert "no limit cycle: the motion decays to rest" in np.ravel(ents["/simulation"]["TextDocument:text"][0])[0]


def test_outputs_are_atomic_and_complete(written):
    res, paths, d = written
    assert sorted(p.name for p in d.iterdir()) == ["run.json", "run.npz", "run.rrd"]  # no temporary files left
    s = read_json(paths["json"])
    assert s["v_kmh"] == pytest.approx(400.0) and s["param_hash"] == "abc"
    assert s["start"]["initial"] == {"kind": "perturb", "y_w11": 0.01}
    with np.load(paths["npz"]) as z:
        assert z["tail_x"].shape[1] == dofs.N_STATES
        assert np.array_equal(z["x_final"], res.x_final)
        assert list(z["rec_names"]) == list(res.traj.names)


def test_write_failure_leaves_no_file(tmp_path):
    t = np.linspace(0, 1, 11)
    with pytest.raises(ValueError, match="series w11"):
        write_simulation_rrd(tmp_path / "x.rrd", t, {"w11": (t, t)}, {"w11": np.ones(3)})  # wrong length series
    assert list(tmp_path.iterdir()) == []


def test_resolve_speed():
    assert resolve_speed({"speed_kmh": "hopf", "offset_kmh": -20.0}, 377.0) == 357.0
    assert resolve_speed({"speed_kmh": 525.5}, None) == 525.5
    with pytest.raises(ValueError, match="hopf"):
        resolve_speed({"speed_kmh": "hopf"}, None)


def test_recording_is_an_ordinary_file_and_no_temporary_is_left(written):
    """Recordings share the result files' atomic path: umask permissions, no ``.tmp`` left behind."""
    import os
    import stat

    _, paths, d = written
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(os.stat(paths["rrd"]).st_mode) == 0o666 & ~mask
    assert not list(d.glob(".*.tmp"))


def test_failed_recording_leaves_no_file(tmp_path):
    out = tmp_path / "bad.rrd"
    with pytest.raises(ValueError, match="phase plane w11"):
        write_simulation_rrd(out, np.arange(3.0), {"w11": (np.zeros(3), np.zeros(2))}, {})  # ragged phase columns
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))
