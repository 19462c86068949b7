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
"""

from __future__ import annotations

import collections
import math
from dataclasses import replace
from typing import Any

import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco.wrapper import core as dm_core
from dm_control.rl import control
from dm_control.suite import base
from dm_control.utils import rewards

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco_model import GliderOptions, build_glider
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE, VehicleParams
from auv_mujoco.scenarios import Scenario, resolve_scenario
from auv_mujoco.signals import reference_at

SCENES = {"mujoco-4dof": "4dof", "mujoco-6dof": "6dof"}
MARGINS = np.array([1.0, 1.0, 1.0, 0.5])  # m, m, m, rad


class GliderPhysics(dm_mujoco.Physics):
    """Physics of the glider with named quantities; steps with the hydrodynamic callback."""

    _binding: hy.HydroBinding | None = None
    _x: np.ndarray

    def bind(self, params: np.ndarray) -> None:
        """Register this physics' data with the compiled callback."""
        self._binding = hy.HydroBinding(self.model.ptr, self.data.ptr, params)
        self._kind = int(params[hy.P_KIND])
        self._x = np.zeros(hy.X_SIZE)
        self._work = np.zeros(64)

    def copy(self, share_model: bool = False) -> GliderPhysics:
        """A copy, bound to the callback like this one (else it would step without hydrodynamics)."""
        new = super().copy(share_model=share_model)
        if self._binding is not None:
            new.bind(self._binding.params)
        return new

    def step(self, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps with the hydrodynamic forces."""
        with hy.passive_forces():
            super().step(nstep)

    def forward(self) -> None:
        """``mj_forward`` with the hydrodynamic forces."""
        with hy.passive_forces():
            super().forward()

    def _project(self) -> np.ndarray:
        nv = self.model.nv
        hy.project_state(self._kind, self.data.qpos, self.data.qvel,
                         self._work[0:9].reshape(3, 3), self._work[9:9 + 6 * nv].reshape(6, nv),
                         self._work[45:51], self._x)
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
    """
    if isinstance(scenario, str):
        scenario, _ = resolve_scenario(scenario)
    if plant not in SCENES:
        raise ConfigError(f"unknown task plant '{plant}': expected one of {', '.join(SCENES)}")
    if scenario.current.enabled:
        raise ConfigError(f"scenario {scenario.name}: the dm-control task does not model an ocean "
                          "current yet; use the plants through `auv-testbed run` instead")
    opts = replace(options or GliderOptions(), **option_overrides)
    build = build_glider(vehicle, SCENES[plant], options=opts, timestep=scenario.physics_dt_s,
                         disturbance=scenario.disturbance_table(),
                         disturbance_body=scenario.disturbance.frame == "body", plant_name=plant)
    physics = GliderPhysics.from_model(dm_core.MjModel(build.model))
    physics.bind(build.params)
    task = TrackReference(scenario, random=random)
    return control.Environment(
        physics, task, time_limit=scenario.duration_s if time_limit is None else time_limit,
        control_timestep=scenario.control_dt_s, legacy_step=False)
