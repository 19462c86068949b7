"""dm-control task: track a scenario's reference with the MuJoCo glider.

``load(scenario, plant="mujoco-4dof", **options)`` returns a
``dm_control.rl.control.Environment`` (``legacy_step=False``):

==============  ======================  =====================================================
item            shape / range           meaning
==============  ======================  =====================================================
action          (2,) in ``ctrlrange``   tau = [X, Y], body-frame surge/sway force (N)
obs ``eta``     (4,)                    [x, y, z, psi] of the body origin (m, rad), world z up
obs ``nu``      (4,)                    [u, v, w, r] body frame (m/s, rad/s)
obs ``reference``      (4,)             eta_d(t) of the scenario
obs ``reference_rate`` (4,)             d eta_d / dt
obs ``roll_pitch``     (2,)             roll, pitch (rad); 6-DOF plant only
reward          [0, 1]                  mean over x, y, z, psi of a Gaussian tolerance of the
                                        tracking error (margins 1 m, 1 m, 1 m, 0.5 rad)
==============  ======================  =====================================================

The control step is the scenario's ``control_dt_s``, the physics step its ``physics_dt_s``,
an episode lasts ``duration_s``. The hydrodynamic callback is installed around every
``Physics.step`` and ``Physics.forward`` only (:func:`auv_mujoco.hydrodynamics.passive_forces`).

The physics is stepped exactly as the MuJoCo plants step it (``MujocoGliderPlant.advance``,
:func:`auv_mujoco.hydrodynamics.advance_plant`): physics step ``i`` (counted from reset) of
control step ``k = i // n_sub`` starts at ``mjData.time = k dt_c + (i % n_sub) h`` with
``h = dt_c / n_sub``, takes the scenario's ocean current of row ``min(i, n - 1)`` of
``Scenario.current_samples()`` (held over the step; also ``model.opt.wind`` for
``fluid="mujoco"``), and after it the plant's state projection (psi continuous) and heave-work
integral are advanced (:meth:`GliderPhysics.plant_state`). So one ``env.step(tau)`` is one
``plant.advance(k dt_c, tau, n_sub, h)``, bit for bit.

:func:`run_closed_loop` is the closed-loop runner driven through this environment: the same
:class:`~auv_mujoco.trajectory.Trajectory` as ``runner.run(spec, stepwise=True)``.
"""

from __future__ import annotations

import collections
import math
import os
from dataclasses import replace
from typing import Any

# No rendering here: without a display dm-control would try (and warn about) an OpenGL context.
# A user who wants rendering sets MUJOCO_GL before importing this module.
os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402
from dm_control import mujoco as dm_mujoco  # noqa: E402
from dm_control.mujoco.wrapper import core as dm_core  # noqa: E402
from dm_control.rl import control  # noqa: E402
from dm_control.suite import base  # noqa: E402
from dm_control.utils import rewards  # noqa: E402
from numba import njit  # noqa: E402

from auv_mujoco import hydrodynamics as hy  # noqa: E402
from auv_mujoco import runner  # noqa: E402
from auv_mujoco.errors import ConfigError  # noqa: E402
from auv_mujoco.mujoco_model import GliderOptions, build_glider  # noqa: E402
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE, VehicleParams  # noqa: E402
from auv_mujoco.plants.base import PlantFailure  # noqa: E402
from auv_mujoco.scenarios import Scenario, resolve_scenario  # noqa: E402
from auv_mujoco.signals import reference_at  # noqa: E402
from auv_mujoco.trajectory import Trajectory

SCENES = {"mujoco-4dof": "4dof", "mujoco-6dof": "6dof"}
MARGINS = np.array([1.0, 1.0, 1.0, 0.5])  # m, m, m, rad


@njit(cache=True)
def _begin_physics_step(row: np.ndarray, par: np.ndarray, qpos: np.ndarray, x: np.ndarray,
                        rot: np.ndarray, current: np.ndarray, i: int) -> float:
    """Set physics step ``i``'s current; the heave-work rate at its start (as ``advance_plant``)."""
    k = min(i, current.shape[0] - 1)
    hy.set_current(row, par, current[k, 0], current[k, 1])
    hy.pose_rotation(int(par[hy.P_KIND]), qpos, rot)
    return hy.relative_heave_work_rate(par, rot, x)


@njit(cache=True)
def _end_physics_step(par: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, rot: np.ndarray,
                      tmat: np.ndarray, nu6: np.ndarray, x: np.ndarray, rate0: float,
                      dt: float) -> None:
    """Project the new state into ``x`` and advance the heave work (as ``advance_plant``)."""
    hy.project_state(int(par[hy.P_KIND]), qpos, qvel, rot, tmat, nu6, x)
    x[hy.X_HEAVE] += 0.5 * dt * (rate0 + hy.relative_heave_work_rate(par, rot, x))


class GliderPhysics(dm_mujoco.Physics):
    """Physics of the glider with named quantities; steps with the hydrodynamic callback.

    Steps as the MuJoCo plants do (module doc): clock, ocean current per physics step, and
    the plant's state projection with psi continuous (:meth:`plant_state`).
    """

    _binding: hy.HydroBinding | None = None
    _x: np.ndarray

    def bind(self, params: np.ndarray, current: np.ndarray | None = None,
             control_dt: float | None = None, n_sub: int = 1) -> None:
        """Register this physics' data with the compiled callback.

        ``current`` is ``Scenario.current_samples()`` (world-frame [V_x, V_y] per physics step;
        None: still water). ``control_dt`` / ``n_sub`` fix the clock: physics step ``i`` starts
        at ``(i // n_sub) control_dt + (i % n_sub) h``, ``h = control_dt / n_sub`` (default:
        the model's time step, one step per control step).
        """
        self._binding = hy.HydroBinding(self.model.ptr, self.data.ptr, params)
        self._kind = int(params[hy.P_KIND])
        self._x = np.zeros(hy.X_SIZE)
        self._work = np.zeros(64)
        if current is None:
            current = np.zeros((1, 2))
        self._current = np.ascontiguousarray(current, dtype=np.float64)
        if self._current.ndim != 2 or self._current.shape[0] < 1 or self._current.shape[1] != 2:
            raise ValueError(f"current must have shape (n, 2), got {self._current.shape}")
        if control_dt is None:
            control_dt = float(self.model.opt.timestep) * n_sub
        if not (math.isfinite(control_dt) and control_dt > 0.0) or n_sub < 1:
            raise ValueError(f"need control_dt > 0 and n_sub >= 1, got {control_dt!r}, {n_sub!r}")
        self._dt_c = float(control_dt)
        self._n_sub = int(n_sub)
        self._h = self._dt_c / self._n_sub
        if float(self.model.opt.timestep) != self._h:  # as MujocoGliderPlant.advance(dt=h)
            self.model.opt.timestep = self._h
        self._index = 0
        self._psi0 = 0.0
        self._state = np.zeros(hy.X_SIZE)
        self._step_work = np.zeros(64)
        # views looked up once (MjData's arrays do not move; the binding relies on it too)
        nv = self.model.nv
        self._qpos, self._qvel = self.data.qpos, self.data.qvel
        w = self._work
        self._proj = (w[0:9].reshape(3, 3), w[9:9 + 6 * nv].reshape(6, nv), w[45:51])
        w = self._step_work
        self._step_views = (w[0:9].reshape(3, 3), w[9:9 + 6 * nv].reshape(6, nv), w[45:51])
        self._set_step_current(0)
        self._init_state()

    def copy(self, share_model: bool = False) -> GliderPhysics:
        """A copy, bound to the callback like this one (else it would step without hydrodynamics)."""
        new = super().copy(share_model=share_model)
        if self._binding is not None:
            new.bind(self._binding.params.copy(), self._current, self._dt_c, self._n_sub)
            new._index = self._index
            new._psi0 = self._psi0
            new._state[:] = self._state
            new._set_step_current(self._index)
        return new

    def _set_step_current(self, i: int) -> None:
        assert self._binding is not None
        row = self._current[min(i, self._current.shape[0] - 1)]
        hy.set_current(self._binding.row, self._binding.params, row[0], row[1])

    def _init_state(self) -> None:
        """The plant's projection after reset: psi from the set heading, heave work zero."""
        x = self._state
        x[:] = 0.0
        x[3] = self._psi0
        nv = self.model.nv
        hy.project_state(self._kind, self.data.qpos, self.data.qvel,
                         self._step_work[0:9].reshape(3, 3), np.zeros((6, nv)), np.zeros(6), x)
        x[hy.X_HEAVE] = 0.0

    def reset(self, keyframe_id: int | None = None) -> None:
        """``mj_resetData`` (time 0, physics step counter 0, current of row 0), then forward."""
        if self._binding is not None:
            self._index = 0
            self._psi0 = 0.0
            self._set_step_current(0)
        super().reset(keyframe_id)

    def after_reset(self) -> None:
        """Forward (actuation off), then start the plant projection and the heave work."""
        super().after_reset()
        if self._binding is not None:
            self._init_state()

    def step(self, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps with the hydrodynamic forces, as the plants do.

        Each step is one dm-control ``Physics.step`` (a MuJoCo warning raises
        ``PhysicsError``), preceded by the clock and the current and followed by the
        projection (:meth:`plant_state`).
        """
        if self._binding is None:
            with hy.passive_forces():
                super().step(nstep)
            return
        row, par = self._binding.row, self._binding.params
        data, x, cur = self.data, self._state, self._current
        qpos, qvel = self._qpos, self._qvel
        rot, tmat, nu6 = self._step_views
        dt_c, n_sub, h = self._dt_c, self._n_sub, self._h
        physics_step = super().step
        with hy.passive_forces():
            for _ in range(nstep):
                i = self._index
                data.time = (i // n_sub) * dt_c + (i % n_sub) * h
                rate0 = _begin_physics_step(row, par, qpos, x, rot, cur, i)
                physics_step(1)
                _end_physics_step(par, qpos, qvel, rot, tmat, nu6, x, rate0, h)
                self._index = i + 1

    def forward(self) -> None:
        """``mj_forward`` with the hydrodynamic forces."""
        with hy.passive_forces():
            super().forward()

    def plant_state(self) -> np.ndarray:
        """The MuJoCo plants' state ``[eta, nu, heave_work, roll, pitch]`` (``hy.X_SIZE``), a view.

        psi is continuous (unwrapped per physics step), the heave work integrated since reset,
        exactly as ``MujocoGliderPlant.eta()`` / ``nu()`` / ``heave_work()``.
        """
        return self._state

    def _project(self) -> np.ndarray:
        rot, tmat, nu6 = self._proj
        hy.project_state(self._kind, self._qpos, self._qvel, rot, tmat, nu6, self._x)
        return self._x

    def eta(self) -> np.ndarray:
        """[x, y, z, psi] (m, rad); on the 6-DOF body psi is the ZYX yaw, wrapped to (-pi, pi]."""
        self._x[3] = 0.0
        return self._project()[0:4].copy()

    def body_velocity(self) -> np.ndarray:
        """[u, v, w, r], body frame (m/s, rad/s)."""
        return self._project()[4:8].copy()

    def depth(self) -> float:
        """Depth of the body origin, ``-z`` (m)."""
        return float(-self.data.qpos[2])

    def roll_pitch(self) -> np.ndarray:
        """[roll, pitch] (rad), zero on the 4-DOF chain."""
        return self._project()[hy.X_ROLL:hy.X_PITCH + 1].copy()

    def set_state_4dof(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Put the glider in a 4-DOF state (level), as the plants do."""
        self._psi0 = float(eta[3])
        c, s = math.cos(eta[3]), math.sin(eta[3])
        vx, vy = c * nu[0] - s * nu[1], s * nu[0] + c * nu[1]
        if self._kind == hy.KIND4:
            self.data.qpos[:] = eta
            self.data.qvel[:] = [vx, vy, nu[2], nu[3]]
        else:
            h = 0.5 * eta[3]
            self.data.qpos[:] = [eta[0], eta[1], eta[2], math.cos(h), 0.0, 0.0, math.sin(h)]
            self.data.qvel[:] = [vx, vy, nu[2], 0.0, 0.0, nu[3]]


class TrackReference(base.Task):
    """Follow the scenario's reference eta_d(t); actions are tau (N)."""

    def __init__(self, scenario: Scenario, random: Any = None) -> None:
        super().__init__(random=random)
        self.scenario = scenario
        self._ref = scenario.reference_table()
        self._eta_d = np.zeros(4)
        self._eta_d_dot = np.zeros(4)

    def initialize_episode(self, physics: GliderPhysics) -> None:
        """Start from the scenario's initial state at t = 0."""
        physics.set_state_4dof(np.array(self.scenario.eta0), np.array(self.scenario.nu0))
        super().initialize_episode(physics)

    def _reference(self, physics: GliderPhysics) -> None:
        reference_at(self._ref, float(physics.data.time), self._eta_d, self._eta_d_dot)

    def get_observation(self, physics: GliderPhysics) -> collections.OrderedDict[str, np.ndarray]:
        """eta, nu, the reference and its rate (and roll, pitch on the 6-DOF plant)."""
        self._reference(physics)
        obs: collections.OrderedDict[str, np.ndarray] = collections.OrderedDict()
        obs["eta"] = physics.eta()
        obs["nu"] = physics.body_velocity()
        obs["reference"] = self._eta_d.copy()
        obs["reference_rate"] = self._eta_d_dot.copy()
        if physics.model.nv == 6:
            obs["roll_pitch"] = physics.roll_pitch()
        return obs

    def get_reward(self, physics: GliderPhysics) -> float:
        """Mean Gaussian tolerance of the tracking error over x, y, z, psi, in [0, 1]."""
        self._reference(physics)
        err = physics.eta() - self._eta_d
        err[3] = math.remainder(err[3], 2.0 * math.pi)
        return float(np.mean(rewards.tolerance(err / MARGINS, bounds=(0.0, 0.0), margin=1.0,
                                               sigmoid="gaussian")))


def load(scenario: Scenario | str, plant: str = "mujoco-4dof", *,
         vehicle: VehicleParams = PAPER_CORRECTED_VEHICLE, time_limit: float | None = None,
         random: Any = None, options: GliderOptions | None = None,
         **option_overrides: Any) -> control.Environment:
    """The tracking environment for ``scenario`` (a :class:`Scenario` or a name / TOML path).

    ``plant`` is ``mujoco-4dof`` or ``mujoco-6dof``; ``options`` / ``option_overrides`` are
    :class:`GliderOptions` fields. Raises ``UnrepresentableParams`` as the plants do.
    The scenario's ocean current acts as on the plants (module doc).
    """
    if isinstance(scenario, str):
        scenario, _ = resolve_scenario(scenario)
    if plant not in SCENES:
        raise ConfigError(f"unknown task plant '{plant}': expected one of {', '.join(SCENES)}")
    opts = replace(options or GliderOptions(), **option_overrides)
    build = build_glider(vehicle, SCENES[plant], options=opts, timestep=scenario.physics_dt_s,
                         disturbance=scenario.disturbance_table(),
                         disturbance_body=scenario.disturbance.frame == "body", plant_name=plant)
    physics = GliderPhysics.from_model(dm_core.MjModel(build.model))
    physics.bind(build.params, scenario.current_samples(), scenario.control_dt_s,
                 scenario.n_substeps)
    task = TrackReference(scenario, random=random)
    return control.Environment(
        physics, task, time_limit=scenario.duration_s if time_limit is None else time_limit,
        control_timestep=scenario.control_dt_s, legacy_step=False)


class TaskPlant:
    """The dm-control environment of :func:`load` seen through the Plant protocol.

    ``advance`` is one ``env.step(tau)`` (dm-control takes the scenario's physics substeps);
    eta, nu and the heave work come from :meth:`GliderPhysics.plant_state`. A dm-control
    ``PhysicsError`` (a MuJoCo warning) becomes a :class:`PlantFailure`, which the runner
    records as a divergence.
    """

    def __init__(self, env: control.Environment, name: str) -> None:
        self.env = env
        self.name = name
        self.physics: GliderPhysics = env.physics
        self._six = self.physics.model.nv == 6
        self._x = self.physics.plant_state()

    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        """Start an episode (the task puts the vehicle in the scenario's initial state)."""
        self.env.reset()
        self._x = self.physics.plant_state()

    def advance(self, t: float, tau: np.ndarray, n_steps: int, dt: float) -> None:
        """One control step of the environment with tau (N) held."""
        try:
            self.env.step(tau)
        except control.PhysicsError as exc:
            raise PlantFailure(f"MuJoCo physics error: {exc}") from None

    def eta(self) -> np.ndarray:
        """[x, y, z, psi] (psi continuous)."""
        return self._x[0:4]

    def nu(self) -> np.ndarray:
        """[u, v, w, r], body frame."""
        return self._x[4:8]

    def heave_work(self) -> float:
        """The heave-work integral since reset (N s)."""
        return float(self._x[hy.X_HEAVE])

    def extra_channels(self) -> dict[str, float]:
        """Roll and pitch (rad) on the 6-DOF scene."""
        if not self._six:
            return {}
        return {"roll": float(self._x[hy.X_ROLL]), "pitch": float(self._x[hy.X_PITCH])}

    def disturbance(self, t: float) -> np.ndarray:
        """Not used by the runner (it evaluates the disturbance in bulk)."""
        raise NotImplementedError


def run_closed_loop(spec: runner.RunSpec) -> Trajectory:
    """The closed loop of ``spec`` driven through the dm-control environment of :func:`load`.

    ``spec`` is a ``runner.RunSpec`` with plant ``mujoco-4dof`` or ``mujoco-6dof`` and any
    controller of ``runner.CONTROLLERS``. The runner's own stepwise loop
    (:func:`runner.run_stepwise`) drives a :class:`TaskPlant`, so the bookkeeping, divergence
    checks and outputs are those of every other path, and the trajectory equals
    ``runner.run(spec, stepwise=True)``. A ``PhysicsError`` of dm-control ends the run as
    ``diverged`` with cause ``"MuJoCo physics error: ... at t = ..."``, keeping the samples.
    """
    if spec.plant not in SCENES:
        raise ConfigError(f"run_closed_loop drives the dm-control task: plant must be one of "
                          f"{', '.join(SCENES)}, got '{spec.plant}'")
    if spec.controller not in runner.CONTROLLERS:
        raise ConfigError(f"unknown controller '{spec.controller}': expected one of "
                          f"{', '.join(runner.CONTROLLERS)}")
    env = load(spec.scenario, spec.plant, vehicle=spec.vehicle, time_limit=math.inf,
               **spec.plant_options)
    controller = runner.CONTROLLERS[spec.controller](spec, runner.nominal_model(spec))
    return runner.run_stepwise(spec.scenario, TaskPlant(env, spec.plant), controller, spec.vehicle)
