"""What the two MuJoCo plants share: build, bind the hydrodynamic callback, step, project."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import mujoco
import numpy as np

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.mujoco_model import GliderBuild, GliderOptions, build_glider
from auv_mujoco.params import VehicleParams
from auv_mujoco.scenarios import Scenario


class MujocoGliderPlant:
    """A MuJoCo glider advanced in fixed RK4 steps with tau held (the Plant protocol).

    ``options`` is a :class:`GliderOptions`; keyword overrides of its fields (``fluid=``,
    ``bg_m=`` ...) may be given directly. The model's time step is the scenario's physics step.
    The scenario's ocean current (``Scenario.current_samples()``, world frame, held per physics
    step) acts through the velocity relative to the water, as on the analytic plant (see
    :mod:`auv_mujoco.hydrodynamics`).
    """

    name = "mujoco"
    scene = "4dof"

    def __init__(self, vehicle: VehicleParams, scenario: Scenario, *,
                 options: GliderOptions | None = None, **overrides: Any) -> None:
        opts = replace(options or GliderOptions(), **overrides)
        self.vehicle = vehicle
        self.scenario = scenario
        self.build: GliderBuild = build_glider(
            vehicle, self.scene, options=opts, timestep=scenario.physics_dt_s,
            disturbance=scenario.disturbance_table(),
            disturbance_body=scenario.disturbance.frame == "body", plant_name=self.name)
        self.model = self.build.model
        self.data = mujoco.MjData(self.model)
        self.params = self.build.params
        self.binding = hy.HydroBinding(self.model, self.data, self.params)
        self._row = self.binding.row
        self._kind = int(self.params[hy.P_KIND])
        self._dt = float(self.model.opt.timestep)
        self.x = np.zeros(hy.X_SIZE)
        self._work = np.zeros(64)
        #: world-frame current [V_x, V_y] (m/s) per physics step (one row: constant)
        self.current = np.ascontiguousarray(scenario.current_samples(), dtype=np.float64)
        self.reset(np.zeros(4), np.zeros(4))

    # --- Plant protocol -------------------------------------------------------------------
    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        """Put the vehicle in the 4-DOF state (level, roll and pitch rates zero), time 0."""
        eta0 = np.asarray(eta0, dtype=float)
        nu0 = np.asarray(nu0, dtype=float)
        mujoco.mj_resetData(self.model, self.data)
        self._set_state(eta0, nu0)
        self.data.time = 0.0
        hy.set_current(self._row, self.params, self.current[0, 0], self.current[0, 1])
        with hy.passive_forces():
            mujoco.mj_forward(self.model, self.data)
        self.x[:] = 0.0
        self.x[3] = eta0[3]
        hy.project_state(self._kind, self.data.qpos, self.data.qvel, self._work[0:9].reshape(3, 3),
                         np.zeros((6, self.model.nv)), np.zeros(6), self.x)
        self.x[hy.X_HEAVE] = 0.0

    def advance(self, t: float, tau: np.ndarray, n_steps: int, dt: float) -> None:
        """``n_steps`` RK4 steps of ``dt`` from ``t`` with ``ctrl = tau`` held (clamped to range).

        Physics step j takes the current of row ``min(round(t / dt) + j, n - 1)``, held.
        """
        if dt != self._dt:
            if not (math.isfinite(dt) and dt > 0.0):
                raise ValueError(f"dt must be positive, got {dt!r}")
            self.model.opt.timestep = dt
            self._dt = float(dt)
        hy.advance_plant(self._row, self.params, self.x, self._work, tau, t, n_steps, dt, self.current)

    def eta(self) -> np.ndarray:
        """[x, y, z, psi] of the body origin (m, rad); psi continuous."""
        return self.x[0:4]

    def nu(self) -> np.ndarray:
        """[u, v, w, r]: body-frame velocity of the origin and yaw rate (m/s, rad/s)."""
        return self.x[4:8]

    def heave_work(self) -> float:
        """``int (Z_0|u|u + Z_w|w| |w| w) dt`` since reset (N s), trapezoidal per physics step."""
        return float(self.x[hy.X_HEAVE])

    def extra_channels(self) -> dict[str, float]:
        """None on the 4-DOF plant (overridden on the 6-DOF one)."""
        return {}

    def disturbance(self, t: float) -> np.ndarray:
        """Body-frame disturbance [X, Y] (N) the plant applies at time ``t`` in its current pose."""
        return np.array(hy.plant_disturbance(self._kind, self.params, self.data.qpos, t))

    # --- extras ---------------------------------------------------------------------------
    def warnings(self) -> dict[str, int]:
        """MuJoCo warnings raised since reset, by name (empty when none)."""
        return hy._warning_counts(self.data)

    def _set_state(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        raise NotImplementedError
