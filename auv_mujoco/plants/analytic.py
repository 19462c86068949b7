"""The paper's analytic 4-DOF model as a stepwise plant (fixed-step RK4)."""

from __future__ import annotations

import numpy as np

from auv_mujoco.model4dof import STATE_SIZE, model_arrays, rk4_buffer, rk4_step_in_current
from auv_mujoco.params import VehicleParams
from auv_mujoco.scenarios import Scenario
from auv_mujoco.signals import disturbance_force


class AnalyticPlant:
    """``M nu_dot + C(nu) nu + D(nu) nu = [tau + Delta; 0; 0]``, ``eta_dot = J(psi) nu``."""

    name = "analytic"

    def __init__(self, vehicle: VehicleParams, scenario: Scenario) -> None:
        self.vehicle = vehicle
        self.arrays = model_arrays(vehicle)
        self.dist = scenario.disturbance_table()
        self.dist_body = scenario.disturbance.frame == "body"
        self.current = scenario.current_samples()
        self.x = np.zeros(STATE_SIZE)
        self._buf = rk4_buffer()

    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        """Set eta, nu and zero the heave-work integral."""
        self.x[:] = 0.0
        self.x[0:4] = eta0
        self.x[4:8] = nu0

    def advance(self, t: float, tau: np.ndarray, n_steps: int, dt: float) -> None:
        """RK4 steps with tau and the current held; the disturbance is evaluated at the stage times."""
        first, last = round(t / dt), self.current.shape[0] - 1
        for j in range(n_steps):
            cur = self.current[min(first + j, last)]
            rk4_step_in_current(self.arrays, self.x, t + j * dt, dt, tau, self.dist, self.dist_body, cur,
                                self._buf)

    def eta(self) -> np.ndarray:
        """[x, y, z, psi]."""
        return self.x[0:4]

    def nu(self) -> np.ndarray:
        """[u, v, w, r]."""
        return self.x[4:8]

    def heave_work(self) -> float:
        """Integral term of the heave invariant, integrated with the state."""
        return float(self.x[8])

    def extra_channels(self) -> dict[str, float]:
        """None on the 4-DOF analytic plant."""
        return {}

    def disturbance(self, t: float) -> np.ndarray:
        """Body-frame disturbance at time t."""
        return np.array(disturbance_force(self.dist, self.dist_body, t, self.x[3]))
