"""``mujoco-4dof``: the matched plant, the paper's physics put through MuJoCo.

World slides x, y, z and a yaw hinge (``models/scene_4dof.xml``); MuJoCo supplies the rigid
body (mass matrix with the centre-of-gravity offset, Coriolis/centripetal bias, integration);
:mod:`auv_mujoco.hydrodynamics` supplies the paper's added mass (exact), added-mass Coriolis
and damping D(nu) (eqs. 4-6), buoyancy equal to the weight, and the disturbance. The ocean
current acts through the velocity relative to the water, as in the analytic model
(``model4dof.state_derivative``). Agreement with
:class:`~auv_mujoco.plants.analytic.AnalyticPlant` checks both implementations.
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.plants._mujoco import MujocoGliderPlant


class Mujoco4DofPlant(MujocoGliderPlant):
    """Matched MuJoCo plant; qpos = eta, qvel = J(psi) nu (eq. 3)."""

    name = "mujoco-4dof"
    scene = "4dof"

    def _set_state(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        c, s = math.cos(eta0[3]), math.sin(eta0[3])
        self.data.qpos[:] = eta0
        self.data.qvel[:] = [c * nu0[0] - s * nu0[1], s * nu0[0] + c * nu0[1], nu0[2], nu0[3]]
