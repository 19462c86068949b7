"""Rerun recordings of a run (one ``.rrd`` file), and how to open them.

A recording written by :func:`record_run` holds, on the ``sim_time`` timeline (s):

=============================  ===================  =============================================
entity                         archetype            content (units)
=============================  ===================  =============================================
``/world``                     ViewCoordinates      right-handed, z up (static)
``/world/axes``                Arrows3D             world x, y, z axes, 1 m each (static)
``/world/vehicle``             Transform3D          pose every ``SCENE_DT_S``: translation x, y, z
                                                    (m); yaw psi (and roll, pitch when recorded)
``/world/vehicle/hull``        Ellipsoids3D/Boxes   the hull (static, body frame)
``/world/vehicle/disturbance`` Arrows3D             Delta, body frame, ``DIST_SCALE_M_PER_N``
                                                    (only when a disturbance acts)
``/world/path``                LineStrips3D         the travelled path of the whole run (static)
``/world/reference/path``      LineStrips3D         the reference path (static)
``/world/reference/point``     Points3D             the reference point over time (static when
                                                    the reference is constant)
``/plots/eta/<dof>``           Scalars (2)          [eta, eta_d] per DOF: x, y, z (m, up), psi (rad)
``/plots/nu``                  Scalars (4)          u, v, w (m/s), r (rad/s)
``/plots/tau``                 Scalars (2)          X, Y (N)
``/plots/sliding``             Scalars (6)          S_1, S_2, s1_x, s1_y, s2_z, s2_psi, eqs. (16-17)
``/plots/w_norm``              Scalars (1)          ||W-hat||_F (only with an observer)
``/plots/phi``                 Scalars (1)          heave invariant Phi (N s)
``/plots/disturbance``         Scalars (2)          Delta_X, Delta_Y (N, body)
``/plots/attitude/<name>``     Scalars (1)          roll, pitch (rad) when ``extra`` has them
``/plots/extra/<name>``        Scalars (1)          any other plant channel
=============================  ===================  =============================================

Every time series is sent in bulk with ``send_columns`` (one call per entity, not per
sample) at the trajectory's own rate; the 3D scene is thinned to ``SCENE_DT_S`` (25 Hz), which
plays back smoothly and keeps the file and the write time small (the cost of a recording
grows with the number of rows and entities, so related series share one entity). The
default blueprint puts the 3D view beside tabs of grouped time-series panels.
The resolved configuration is stored as recording properties: ``config`` (one JSON string per
top-level key of ``config.json``, plus ``json``, the whole), ``run`` (seed, git revision,
controller, plant, scenario, status) and ``versions`` (package versions).
"""

from __future__ import annotations

import functools
import json
import os
import shutil
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from auv_mujoco.atomic import atomic_path
from auv_mujoco.errors import ConfigError
from auv_mujoco.trajectory import Trajectory

APPLICATION_ID = "auv-testbed"
TIMELINE = "sim_time"
#: Length of the disturbance arrow per newton (m/N): 20 N draws a 1 m arrow.
DIST_SCALE_M_PER_N = 0.05
#: Length of the world axes and of the vehicle's body axes (m).
WORLD_AXIS_M = 1.0
BODY_AXIS_M = 0.4
#: Time between logged poses of the 3D scene (s); the time series keep every sample.
SCENE_DT_S = 0.04
DOF = ("x", "y", "z", "psi")
DOF_LABEL = {"x": "x (m)", "y": "y (m)", "z": "z (m, up; depth = -z)", "psi": "psi (rad)"}
ATTITUDE = ("roll", "pitch")

_BLUE, _ORANGE, _GREEN, _RED, _GREY = (
    (31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (120, 120, 120))
_PURPLE, _BROWN = (148, 103, 189), (140, 86, 75)


@dataclass(frozen=True, kw_only=True)
class HullShape:
    """The hull drawn in the 3D view: an ellipsoid or a box, centred on the body origin.

    ``half_sizes_m`` are the semi-axes (ellipsoid) or half-extents (box) along the body
    x, y, z axes (m).
    """

    kind: str = "ellipsoid"
    half_sizes_m: tuple[float, float, float] = (0.6, 0.15, 0.15)
    centre_m: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if self.kind not in ("ellipsoid", "box"):
            raise ConfigError(f"hull kind must be 'ellipsoid' or 'box', got '{self.kind}'")
        if len(self.half_sizes_m) != 3 or not all(h > 0.0 for h in self.half_sizes_m):
            raise ConfigError(f"hull half sizes must be three positive lengths (m), "
                              f"got {self.half_sizes_m}")

    @classmethod
    def from_mujoco_geom(cls, model: Any, geom: str) -> HullShape:
        """The shape of the MuJoCo geom named ``geom`` of ``model`` (an ``mujoco.MjModel``).

        Ellipsoids and boxes map directly; spheres, capsules and cylinders become the
        ellipsoid with the same extents (capsule and cylinder axes are the geom's local z).
        """
        import mujoco

        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, geom)
        if gid < 0:
            raise ConfigError(f"the model has no geom named '{geom}'")
        size = np.asarray(model.geom_size[gid], dtype=float)
        gtype = int(model.geom_type[gid])
        centre = tuple(float(c) for c in model.geom_pos[gid])
        g = mujoco.mjtGeom
        if gtype == g.mjGEOM_BOX:
            return cls(kind="box", half_sizes_m=_vec3(size), centre_m=_vec3(centre))
        if gtype == g.mjGEOM_ELLIPSOID:
            return cls(kind="ellipsoid", half_sizes_m=_vec3(size), centre_m=_vec3(centre))
        if gtype == g.mjGEOM_SPHERE:
            return cls(half_sizes_m=(size[0],) * 3, centre_m=_vec3(centre))
        if gtype in (g.mjGEOM_CAPSULE, g.mjGEOM_CYLINDER):
            half_len = size[1] + (size[0] if gtype == g.mjGEOM_CAPSULE else 0.0)
            return cls(half_sizes_m=(size[0], size[0], half_len), centre_m=_vec3(centre))
        raise ConfigError(f"geom '{geom}' has type {gtype}: only box, ellipsoid, sphere, "
                          "capsule and cylinder hulls are drawn")


DEFAULT_HULL = HullShape()


def _vec3(v: Any) -> tuple[float, float, float]:
    a, b, c = (float(x) for x in v)
    return (a, b, c)


# --- pose -----------------------------------------------------------------------------------


def attitude_quaternions(psi: np.ndarray, roll: np.ndarray | None = None,
                         pitch: np.ndarray | None = None) -> np.ndarray:
    """Quaternions ``(n, 4)`` in Rerun's order x, y, z, w for yaw psi about world z (rad).

    With roll and pitch (rad) the rotation is z-y-x (yaw, then pitch, then roll), the usual
    vehicle Euler convention, here about the z-up world axes.
    """
    zero = np.zeros_like(psi)
    phi = zero if roll is None else roll
    theta = zero if pitch is None else pitch
    cr, sr = np.cos(phi / 2), np.sin(phi / 2)
    cp, sp = np.cos(theta / 2), np.sin(theta / 2)
    cy, sy = np.cos(psi / 2), np.sin(psi / 2)
    return np.stack([
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ], axis=1)


# --- recording ------------------------------------------------------------------------------


def record_run(path: Path, trajectory: Trajectory, config: dict[str, Any], *,
               hull: HullShape | None = None) -> None:
    """Write the Rerun recording of one run to ``path`` (atomically: temporary name, rename).

    ``trajectory`` is logged as given (pass ``trajectory.sampled(every)`` for a lighter
    file); ``config`` is the resolved configuration of ``config.json``
    (:func:`auv_mujoco.experiment.resolved_config`). ``hull`` defaults to
    :data:`DEFAULT_HULL`, an ellipsoid of semi-axes (0.6, 0.15, 0.15) m.
    """
    import rerun as rr

    path = Path(path)
    rec = rr.RecordingStream(APPLICATION_ID)
    with atomic_path(path) as tmp:
        rec.save(tmp, default_blueprint=default_blueprint(trajectory))
        try:
            _send_properties(rec, trajectory, config)
            _log_scene(rec, trajectory, hull or DEFAULT_HULL)
            if trajectory.n:
                _send_series(rec, trajectory)
                _send_scene_columns(rec, trajectory)
            rec.flush()
        finally:
            rec.disconnect()


def recording_name(config: dict[str, Any]) -> str:
    """A short human name of the run, e.g. ``paper-s1 adaptive-hsmc analytic paper-corrected/paper-text``."""
    sources = config.get("sources", {})
    scenario = config.get("scenario", {}).get("name", "?")

    def short(axis: str) -> str:
        return str(sources.get(axis, "?")).removeprefix("preset:")

    return (f"{scenario} {config.get('controller', '?')} {config.get('plant', '?')} "
            f"{short('vehicle')}/{short('gains')}")


def _send_properties(rec: Any, tr: Trajectory, config: dict[str, Any]) -> None:
    """Recording name and the ``config``, ``run`` and ``versions`` properties."""
    import rerun as rr

    rec.send_recording_name(recording_name(config))
    sections = {k: json.dumps(v, sort_keys=True) for k, v in config.items()}
    sections["json"] = json.dumps(config, sort_keys=True)
    rec.send_property("config", rr.DynamicArchetype("Config", components=sections))
    run = {
        "seed": config.get("seed"),
        "git_revision": config.get("git_revision"),
        "controller": config.get("controller"),
        "plant": config.get("plant"),
        "scenario": config.get("scenario", {}).get("name"),
        "errata_in_force": list(config.get("errata_in_force", [])) or None,
        "status": tr.status,
        "cause": tr.cause or None,
    }
    rec.send_property("run", rr.DynamicArchetype("Run", components=run))
    versions = {k: v for k, v in config.get("versions", {}).items() if v is not None}
    if versions:
        rec.send_property("versions", rr.DynamicArchetype("Versions", components=versions))


def _log_scene(rec: Any, tr: Trajectory, hull: HullShape) -> None:
    """The static part of the 3D scene: axes, hull, whole paths."""
    import rerun as rr

    rec.log("/world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("/world/axes", rr.Arrows3D(
        vectors=np.eye(3) * WORLD_AXIS_M, colors=[_RED, _GREEN, _BLUE],
        labels=["x", "y", "z (up)"], radii=0.015), static=True)
    rec.log("/world/vehicle", rr.TransformAxes3D(BODY_AXIS_M), static=True)
    rec.log("/world/vehicle/hull", _hull_archetype(hull), static=True)
    if tr.n:
        idx = scene_indices(tr)
        rec.log("/world/path", rr.LineStrips3D([tr.eta[idx, :3]], colors=[_BLUE], radii=0.02,
                                               labels=["travelled path"]), static=True)
        rec.log("/world/reference/path", rr.LineStrips3D(
            [tr.eta_d[idx, :3]], colors=[_GREY], radii=0.01, labels=["reference"]), static=True)


def _hull_archetype(hull: HullShape) -> Any:
    import rerun as rr

    if hull.kind == "box":
        return rr.Boxes3D(half_sizes=[hull.half_sizes_m], centers=[hull.centre_m],
                          colors=[(230, 200, 40)], fill_mode="solid")
    return rr.Ellipsoids3D(half_sizes=[hull.half_sizes_m], centers=[hull.centre_m],
                           colors=[(230, 200, 40)], fill_mode="solid")


def scene_indices(tr: Trajectory, dt_s: float | None = None) -> np.ndarray:
    """Sample indices of the 3D scene: every ``dt_s`` (default :data:`SCENE_DT_S`), and the last."""
    dt_s = SCENE_DT_S if dt_s is None else dt_s
    if tr.n < 2:
        return np.arange(tr.n)
    sample_dt = float(tr.t[1] - tr.t[0])
    every = max(1, int(round(dt_s / sample_dt))) if sample_dt > 0 else 1
    idx = np.arange(0, tr.n, every)
    return idx if idx[-1] == tr.n - 1 else np.append(idx, tr.n - 1)


def _send_scene_columns(rec: Any, tr: Trajectory) -> None:
    """Pose, reference point and disturbance arrow over time, in bulk, at :data:`SCENE_DT_S`."""
    import rerun as rr

    idx = scene_indices(tr)
    times = [rr.TimeColumn(TIMELINE, duration=tr.t[idx])]
    eta = tr.eta[idx]
    quat = attitude_quaternions(eta[:, 3], *(tr.extra[k][idx] if k in tr.extra else None
                                             for k in ATTITUDE))
    rec.send_columns("/world/vehicle", indexes=times, columns=rr.Transform3D.columns(
        translation=eta[:, :3], quaternion=quat))
    point = rr.Points3D.from_fields(radii=[0.08], colors=[_ORANGE], labels=["reference"])
    ref = tr.eta_d[idx, :3]
    if np.all(ref == ref[0]):
        rec.log("/world/reference/point", point, rr.Points3D.from_fields(positions=ref[:1]),
                static=True)
    else:
        rec.log("/world/reference/point", point, static=True)
        rec.send_columns("/world/reference/point", indexes=times,
                         columns=rr.Points3D.columns(positions=ref))
    dist = tr.disturbance[idx]
    if np.any(dist != 0.0):
        vectors = np.zeros((idx.size, 3))
        vectors[:, :2] = dist * DIST_SCALE_M_PER_N
        rec.log("/world/vehicle/disturbance", rr.Arrows3D.from_fields(
            colors=[_RED], radii=[0.02], labels=["disturbance"]), static=True)
        rec.send_columns("/world/vehicle/disturbance", indexes=times,
                         columns=rr.Arrows3D.columns(vectors=vectors))


@dataclass(frozen=True)
class Series:
    """One time-series entity: its path, the values ``(n, k)`` and the k series names."""

    entity: str
    values: np.ndarray
    names: tuple[str, ...]
    colors: tuple[tuple[int, int, int], ...]


def series_of(tr: Trajectory) -> list[Series]:
    """The time series that :func:`record_run` logs, in order (see the module table)."""
    pair = (_BLUE, _ORANGE)
    out = [
        Series(f"/plots/eta/{d}", np.column_stack([tr.eta[:, i], tr.eta_d[:, i]]),
               (DOF_LABEL[d], f"{d}_d (reference)"), (_BLUE, _GREY))
        for i, d in enumerate(DOF)
    ]
    out += [
        Series("/plots/nu", tr.nu, ("u (m/s)", "v (m/s)", "w (m/s)", "r (rad/s)"),
               (_BLUE, _ORANGE, _GREEN, _RED)),
        Series("/plots/tau", tr.tau, ("X (N)", "Y (N)"), pair),
        Series("/plots/sliding", np.column_stack([tr.S, tr.s1, tr.s2]),
               ("S_1", "S_2", "s1_x", "s1_y", "s2_z", "s2_psi"),
               (_BLUE, _ORANGE, _GREEN, _RED, _PURPLE, _BROWN)),
        Series("/plots/phi", tr.phi[:, None], ("Phi (N s)",), (_PURPLE,)),
        Series("/plots/disturbance", tr.disturbance, ("Delta_X (N)", "Delta_Y (N)"), pair),
    ]
    if not np.all(np.isnan(tr.w_norm)):
        out.append(Series("/plots/w_norm", tr.w_norm[:, None], ("||W-hat||_F",), (_BROWN,)))
    for name, values in tr.extra.items():
        group = "attitude" if name in ATTITUDE else "extra"
        unit = " (rad)" if name in ATTITUDE else ""
        out.append(Series(f"/plots/{group}/{name}", np.asarray(values)[:, None],
                          (f"{name}{unit}",), (_GREEN if name == "roll" else _RED,)))
    return out


def _send_series(rec: Any, tr: Trajectory) -> None:
    import rerun as rr

    times = [rr.TimeColumn(TIMELINE, duration=tr.t)]
    for s in series_of(tr):
        rec.log(s.entity, rr.SeriesLines(names=list(s.names), colors=list(s.colors)),
                static=True)
        rec.send_columns(s.entity, indexes=times, columns=rr.Scalars.columns(scalars=s.values))


def default_blueprint(tr: Trajectory) -> Any:
    """The 3D scene beside tabs of grouped time-series panels."""
    has_w = not bool(np.all(np.isnan(tr.w_norm)))
    return _blueprint(has_w, any(k in tr.extra for k in ATTITUDE),
                      any(k not in ATTITUDE for k in tr.extra))


@functools.lru_cache(maxsize=8)
def _blueprint(has_w: bool, has_attitude: bool, has_extra: bool) -> Any:
    import rerun.blueprint as rrb

    def ts(origin: str, name: str) -> Any:
        return rrb.TimeSeriesView(origin=origin, name=name)

    tracking = rrb.Grid(*(ts(f"/plots/eta/{d}", f"{DOF_LABEL[d]} vs reference") for d in DOF),
                        grid_columns=2, name="tracking")
    inputs = rrb.Grid(ts("/plots/tau", "tau (N)"), ts("/plots/disturbance", "disturbance (N)"),
                      ts("/plots/nu", "nu (m/s, rad/s)"), grid_columns=1, name="inputs")
    diag = [ts("/plots/sliding", "sliding surfaces S, s1, s2"),
            ts("/plots/phi", "heave invariant Phi (N s)")]
    if has_w:
        diag.append(ts("/plots/w_norm", "||W-hat||_F"))
    tabs = [tracking, inputs, rrb.Grid(*diag, grid_columns=2, name="diagnostics")]
    if has_attitude:
        tabs.append(ts("/plots/attitude", "roll, pitch (rad)"))
    if has_extra:
        tabs.append(ts("/plots/extra", "plant channels"))
    scene = rrb.Spatial3DView(origin="/world", name="scene (z up)")
    return rrb.Blueprint(
        rrb.Horizontal(scene, rrb.Tabs(*tabs), column_shares=[2, 3]),
        rrb.TimePanel(timeline=TIMELINE),
        collapse_panels=False,
    )


# --- viewing --------------------------------------------------------------------------------


def viewer_executable() -> str | None:
    """The ``rerun`` executable installed with rerun-sdk (next to Python, or on PATH)."""
    beside = Path(sys.executable).parent / "rerun"
    if beside.exists():
        return str(beside)
    return shutil.which("rerun")


def has_display() -> bool:
    """True when a graphical display is available (``DISPLAY`` or ``WAYLAND_DISPLAY`` set)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def view_command(path: Path) -> str:
    """The shell command that opens the recording ``path`` in the Rerun viewer."""
    return f"rerun {_quote(Path(path).absolute())}"


def _quote(path: Path) -> str:
    import shlex

    return shlex.quote(str(path))


def open_viewer(path: Path, *, out: TextIO | None = None) -> int:
    """``auv-testbed view FILE.rrd``: start the viewer where a display exists; exit status.

    Without a display (or without the ``rerun`` executable) print how to open the file and
    return 0. Raises :class:`ConfigError` when ``path`` is not a readable ``.rrd`` file.
    """
    import subprocess

    path = Path(path)
    stream = out or sys.stdout
    if not path.is_file():
        raise ConfigError(f"{path}: no such recording file")
    exe = viewer_executable()
    if has_display() and exe is not None:
        subprocess.Popen([exe, str(path)], start_new_session=True)  # noqa: S603 - our own viewer
        stream.write(f"started the Rerun viewer on {path}\n")
        return 0
    why = "no display (DISPLAY and WAYLAND_DISPLAY unset)" if exe else "no rerun executable found"
    for line in _how_to_open(path, why):
        stream.write(line + "\n")
    return 0


def _how_to_open(path: Path, why: str) -> Iterator[str]:
    absolute = _quote(Path(path).absolute())
    yield f"{why}; to look at {path}:"
    yield f"  on a machine with a display:  {view_command(path)}"
    yield f"  in a browser (web viewer):    rerun --web-viewer {absolute}"
    yield "    then open http://localhost:9090 (forward ports 9090 and 9876 over ssh if remote)"
    yield "  or drag the file onto https://rerun.io/viewer (rerun-sdk 0.41)"
