"""Rerun recordings of a simulation: read back and check their content (never their bytes)."""

import numpy as np
import pytest

from railhunt import dofs
from railhunt.io import read_json
from railhunt.rrlog import read_rrd, write_simulation_rrd
from railhunt.simulate import Settings
from railhunt.simulate.runs import resolve_speed, simulate_run, write_outputs


@pytest.fixture(scope="module")
def written(model_linear, p_I, tmp_path_factory):
    d = tmp_path_factory.mktemp("sim")
    spec = {"speed_kmh": "hopf", "offset_kmh": 23.0, "initial": {"kind": "perturb", "y_w11": 0.01}}
    res, info = simulate_run(model_linear, p_I, spec, Settings(t_max_s=6.0, chunk_s=3.0, n_out_cycles=3),
                             v_cr_kmh=377.0)
    paths = {k: d / f"run.{k}" for k in ("npz", "rrd", "json")}
    write_outputs(res, info, npz=paths["npz"], rrd=paths["rrd"], summary=paths["json"],
                  meta={"case": "I", "creep": "linear", "name": "run"}, param_hash="abc", rrd_every=3)
    return res, paths, d


def test_rrd_content_matches_the_simulation(written):
    res, paths, _ = written
    rr = read_rrd(paths["rrd"])
    ents = rr["entities"]
    tr = res.traj
    t = tr.t[::3]
    for body in ("w11", "w12", "w21", "w22", "t1", "t2", "c"):
        e = ents[f"/lateral/y_{body}"]
        assert np.allclose(e["t"], t, atol=2e-9)  # duration timeline in ns
        assert np.array_equal(e["Scalars:scalars"], tr[f"y_{body}"][::3])
    pt = ents["/phase/point"]
    assert np.allclose(pt["t"], t, atol=2e-9)
    phase = np.column_stack([tr["y_w11"][::3], tr["d_y_w11"][::3]])
    assert np.allclose(pt["Points2D:positions"], phase, rtol=1e-6, atol=1e-9)  # stored as float32
    strip = ents["/phase/trajectory"]
    assert strip["static"] and strip["LineStrips2D:strips"][0].shape == phase.shape
    cyc = ents["/phase/limit_cycle"]["LineStrips2D:strips"][0]
    # the last cycle closes on itself and lies in flange contact
    assert np.abs(cyc[:, 0]).max() > 9.1e-3
    assert np.allclose(cyc[0], cyc[-1], atol=0.05 * np.abs(cyc).max(axis=0).max())


def test_rrd_default_blueprint_opens_on_the_phase_plane(written):
    rr = read_rrd(written[1]["rrd"])
    assert rr["layout"][0][:2] == ("2D", "/phase")
    assert ("TimeSeries", "/lateral") in [v[:2] for v in rr["views"]]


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
    with pytest.raises(Exception):
        write_simulation_rrd(tmp_path / "x.rrd", t, t, t, {"w11": np.ones(3)})  # wrong length series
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
    with pytest.raises(Exception):
        write_simulation_rrd(out, np.arange(3.0), np.zeros(3), np.zeros(2), {})  # ragged phase columns
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))
