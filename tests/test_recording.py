"""Rerun recordings read back with rerun.chunk.RrdReader (rerun-sdk 0.41)."""

from __future__ import annotations

import dataclasses
import io
import json
from pathlib import Path

import numpy as np
import pytest

from auv_mujoco import recording as R
from auv_mujoco.errors import ConfigError
from auv_mujoco.experiment import execute, resolved_config
from auv_mujoco.reproduce import make_spec
from auv_mujoco.trajectory import Trajectory

rerun_chunk = pytest.importorskip("rerun.chunk")


@pytest.fixture(scope="module")
def short_run() -> tuple[Trajectory, dict]:
    """paper-s2 shortened to 5 s (with the disturbance), sampled at 100 Hz as write_run does."""
    spec = make_spec("paper-s2", "paper-corrected", "paper-text", "paper-corrected", "analytic")
    spec = dataclasses.replace(spec, scenario=dataclasses.replace(spec.scenario, duration_s=5.0))
    result = execute(spec)
    return result.trajectory.sampled(spec.scenario.sample_every), resolved_config(spec)


def _read(path: Path) -> dict[str, list]:
    """Chunks of the recording store by entity path (temporal and static)."""
    reader = rerun_chunk.RrdReader(path)
    out: dict[str, list] = {}
    for chunk in reader.store().stream().to_chunks():
        out.setdefault(chunk.entity_path, []).append(chunk)
    return out


def _temporal(chunks: dict[str, list], entity: str, column: str) -> tuple[np.ndarray, np.ndarray]:
    """(time in s, values (rows, k)) of one component over ``sim_time``, sorted by time."""
    times, values = [], []
    for chunk in chunks[entity]:
        if chunk.is_static:
            continue
        rb = chunk.to_record_batch()
        times.append(rb.column(R.TIMELINE).cast("int64").to_numpy() * 1e-9)
        values.append(np.array(rb.column(column).to_pylist(), dtype=float))
    t, v = np.concatenate(times), np.concatenate(values)
    order = np.argsort(t, kind="stable")
    return t[order], v[order].reshape(len(t), -1)


def _static(chunks: dict[str, list], entity: str, column: str) -> list:
    """The instances of a static component (its one row)."""
    for chunk in chunks[entity]:
        rb = chunk.to_record_batch()
        if chunk.is_static and column in rb.schema.names:
            return rb.column(column).to_pylist()[0]
    raise KeyError(f"{entity}: no static {column}")


def test_series_rows_and_values_match_trajectory(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    path = tmp_path / "run.rrd"
    R.record_run(path, tr, config)
    chunks = _read(path)
    for series in R.series_of(tr):
        t, v = _temporal(chunks, series.entity, "Scalars:scalars")
        assert v.shape == (tr.n, len(series.names)), series.entity
        np.testing.assert_allclose(t, tr.t, atol=1e-9)
        np.testing.assert_array_equal(v, series.values, strict=False)
    # Final values against the arrays of trajectory.npz, entity by entity.
    _, x = _temporal(chunks, "/plots/eta/x", "Scalars:scalars")
    assert x[-1, 0] == tr.eta[-1, 0] and x[-1, 1] == tr.eta_d[-1, 0]
    _, z = _temporal(chunks, "/plots/eta/z", "Scalars:scalars")
    assert z[-1, 0] == tr.eta[-1, 2]
    _, tau = _temporal(chunks, "/plots/tau", "Scalars:scalars")
    np.testing.assert_array_equal(tau[-1], tr.tau[-1])
    _, w = _temporal(chunks, "/plots/w_norm", "Scalars:scalars")
    assert w[-1, 0] == tr.w_norm[-1]
    _, phi = _temporal(chunks, "/plots/phi", "Scalars:scalars")
    assert phi[-1, 0] == tr.phi[-1]


def test_scene_entities_and_pose(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    path = tmp_path / "run.rrd"
    R.record_run(path, tr, config)
    chunks = _read(path)
    for entity in ("/world", "/world/axes", "/world/vehicle/hull", "/world/path",
                   "/world/reference/path", "/world/reference/point"):
        assert entity in chunks, entity
    np.testing.assert_allclose(_static(chunks, "/world/vehicle/hull", "Ellipsoids3D:half_sizes"),
                               [[0.6, 0.15, 0.15]], rtol=1e-6)  # float32 in Rerun
    idx = R.scene_indices(tr)
    t, pos = _temporal(chunks, "/world/vehicle", "Transform3D:translation")
    np.testing.assert_allclose(t, tr.t[idx], atol=1e-9)
    np.testing.assert_allclose(pos[-1], tr.eta[-1, :3], rtol=1e-6)  # Vec3D is float32
    _, quat = _temporal(chunks, "/world/vehicle", "Transform3D:quaternion")
    psi = tr.eta[-1, 3]
    np.testing.assert_allclose(quat[-1], [0.0, 0.0, np.sin(psi / 2), np.cos(psi / 2)], atol=1e-7)
    _, arrows = _temporal(chunks, "/world/vehicle/disturbance", "Arrows3D:vectors")
    np.testing.assert_allclose(arrows[-1, :2], tr.disturbance[-1] * R.DIST_SCALE_M_PER_N,
                               rtol=1e-6)
    strip = _static(chunks, "/world/path", "LineStrips3D:strips")[0]
    np.testing.assert_allclose(strip[-1], tr.eta[-1, :3], rtol=1e-6)


def test_properties_hold_the_configuration(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    path = tmp_path / "run.rrd"
    R.record_run(path, tr, config)
    chunks = _read(path)
    stored = json.loads(_static(chunks, "/__properties/config", "Config:json")[0])
    assert stored == config
    assert json.loads(_static(chunks, "/__properties/config", "Config:gains")[0]) == config["gains"]
    assert _static(chunks, "/__properties/run", "Run:seed") == [config["seed"]]
    assert _static(chunks, "/__properties/run", "Run:errata_in_force") == config["errata_in_force"]
    assert _static(chunks, "/__properties/versions", "Versions:rerun-sdk") == [
        config["versions"]["rerun-sdk"]]
    if config["git_revision"] is not None:
        assert _static(chunks, "/__properties/run", "Run:git_revision") == [config["git_revision"]]
    assert _static(chunks, "/__properties", "RecordingInfo:name") == [R.recording_name(config)]


def test_blueprint_is_stored(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    path = tmp_path / "run.rrd"
    R.record_run(path, tr, config)
    reader = rerun_chunk.RrdReader(path)
    blueprints = reader.blueprints()
    assert len(blueprints) == 1
    views = {}
    for chunk in reader.store(store=blueprints[0]).stream().to_chunks():
        rb = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in rb.schema.names:
            origin = rb.column("ViewBlueprint:space_origin").to_pylist()[0][0]
            views[origin] = rb.column("ViewBlueprint:class_identifier").to_pylist()[0][0]
    assert views["/world"] == "3D"
    for entity in ("/plots/eta/x", "/plots/eta/z", "/plots/tau", "/plots/sliding", "/plots/phi",
                   "/plots/w_norm", "/plots/disturbance", "/plots/nu"):
        assert views[entity] == "TimeSeries", entity


def test_attitude_extra_channels_and_box_hull(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    roll, pitch = 0.1 * np.sin(tr.t), 0.05 * np.cos(tr.t)
    tr6 = dataclasses.replace(tr, extra={"roll": roll, "pitch": pitch, "thrust": tr.tau[:, 0]})
    path = tmp_path / "run6.rrd"
    R.record_run(path, tr6, config, hull=R.HullShape(kind="box", half_sizes_m=(0.5, 0.2, 0.1)))
    chunks = _read(path)
    _, r = _temporal(chunks, "/plots/attitude/roll", "Scalars:scalars")
    np.testing.assert_array_equal(r[:, 0], roll)
    _, p = _temporal(chunks, "/plots/attitude/pitch", "Scalars:scalars")
    np.testing.assert_array_equal(p[:, 0], pitch)
    assert "/plots/extra/thrust" in chunks
    np.testing.assert_allclose(_static(chunks, "/world/vehicle/hull", "Boxes3D:half_sizes"),
                               [[0.5, 0.2, 0.1]], rtol=1e-6)
    idx = R.scene_indices(tr6)
    _, quat = _temporal(chunks, "/world/vehicle", "Transform3D:quaternion")
    expected = R.attitude_quaternions(tr.eta[idx, 3], roll[idx], pitch[idx])
    np.testing.assert_allclose(quat, expected, atol=1e-7)


def test_quaternion_convention_matches_rotation_matrix() -> None:
    """z-y-x Euler angles: R = Rz(psi) Ry(theta) Rx(phi), checked against the matrix."""
    psi, theta, phi = np.array([0.7]), np.array([-0.3]), np.array([0.2])
    x, y, z, w = R.attitude_quaternions(psi, phi, theta)[0]
    rq = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
    c, s = np.cos, np.sin
    rz = np.array([[c(0.7), -s(0.7), 0], [s(0.7), c(0.7), 0], [0, 0, 1]])
    ry = np.array([[c(-0.3), 0, s(-0.3)], [0, 1, 0], [-s(-0.3), 0, c(-0.3)]])
    rx = np.array([[1, 0, 0], [0, c(0.2), -s(0.2)], [0, s(0.2), c(0.2)]])
    np.testing.assert_allclose(rq, rz @ ry @ rx, atol=1e-12)


def test_written_atomically_and_replaces(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    path = tmp_path / "run.rrd"
    path.write_bytes(b"old")
    R.record_run(path, tr, config)
    assert path.stat().st_size > 1000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.rrd"]


def test_failed_recording_leaves_nothing(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    bad = dataclasses.replace(tr, eta=tr.eta[:3])  # inconsistent lengths
    with pytest.raises(Exception):  # noqa: B017 - whatever Rerun raises
        R.record_run(tmp_path / "bad.rrd", bad, config)
    assert list(tmp_path.iterdir()) == []


def test_empty_trajectory(tmp_path: Path, short_run) -> None:
    tr, config = short_run
    empty = tr.sampled(1)
    empty = Trajectory(**{k: getattr(empty, k)[:0] for k in
                          ("t", "eta", "nu", "tau", "eta_d", "eta_d_dot", "S", "s1", "s2",
                           "w_norm", "phi", "disturbance")}, status="diverged", cause="at t = 0")
    R.record_run(tmp_path / "empty.rrd", empty, config)
    chunks = _read(tmp_path / "empty.rrd")
    assert _static(chunks, "/__properties/run", "Run:status") == ["diverged"]


def test_hull_from_mujoco_geom() -> None:
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body name='auv'><freejoint/>"
        "<geom name='hull' type='ellipsoid' size='0.7 0.2 0.18' pos='0.1 0 0'/>"
        "<geom name='fin' type='box' size='0.05 0.1 0.01'/>"
        "<geom name='pod' type='capsule' size='0.1 0.3'/>"
        "</body></worldbody></mujoco>")
    hull = R.HullShape.from_mujoco_geom(model, "hull")
    assert hull.kind == "ellipsoid"
    np.testing.assert_allclose(hull.half_sizes_m, (0.7, 0.2, 0.18))
    np.testing.assert_allclose(hull.centre_m, (0.1, 0.0, 0.0))
    assert R.HullShape.from_mujoco_geom(model, "fin").kind == "box"
    np.testing.assert_allclose(R.HullShape.from_mujoco_geom(model, "pod").half_sizes_m,
                               (0.1, 0.1, 0.4))
    with pytest.raises(ConfigError):
        R.HullShape.from_mujoco_geom(model, "nope")
    with pytest.raises(ConfigError):
        R.HullShape(kind="cone")


def test_open_viewer_without_display(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "x.rrd"
    path.write_bytes(b"")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = io.StringIO()
    assert R.open_viewer(path, out=out) == 0
    text = out.getvalue()
    assert R.view_command(path) in text and "--web-viewer" in text
    assert R.view_command(path) == f"rerun {path.absolute()}"


def test_open_viewer_with_display_starts_rerun(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "x.rrd"
    path.write_bytes(b"")
    started: list[list[str]] = []

    class FakePopen:
        def __init__(self, args: list[str], **kwargs: object) -> None:
            started.append(args)

    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr("subprocess.Popen", FakePopen)
    monkeypatch.setattr(R, "viewer_executable", lambda: "/opt/rerun")
    assert R.open_viewer(path, out=io.StringIO()) == 0
    assert started == [["/opt/rerun", str(path)]]


def test_open_viewer_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such recording"):
        R.open_viewer(tmp_path / "missing.rrd", out=io.StringIO())
