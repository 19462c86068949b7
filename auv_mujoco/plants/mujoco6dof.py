"""``mujoco-6dof``: the independent plant, a free-floating glider with roll and pitch.

Free joint (``models/scene_6dof.xml``). Weight from MuJoCo's gravity at the centre of
gravity, buoyancy at the centre of buoyancy BG above it (restoring roll and pitch moments),
added mass exact, and either the paper's damping and added-mass Coriolis extended to six
DOFs (``fluid="paper"``) or MuJoCo's ellipsoid fluid model (``fluid="mujoco"``). The ocean
current acts on the hydrodynamic terms through the velocity relative to the water
(``nu_c = R^T [V_x, V_y, 0]``; with ``fluid="mujoco"`` as MuJoCo's ``opt.wind``); buoyancy and
gravity are unaffected.

The controller sees the 4-DOF projection: eta = [x, y, z, psi] of the body origin (psi the
ZYX yaw, continuous), nu = [u, v, w, r] its body-frame velocity and body yaw rate. Roll and
pitch (ZYX Euler angles, rad) are recorded through :meth:`extra_channels`.
"""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.plants._mujoco import MujocoGliderPlant


class Mujoco6DofPlant(MujocoGliderPlant):
    """Independent MuJoCo plant (free joint)."""

    name = "mujoco-6dof"
    scene = "6dof"

    def _set_state(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        half = 0.5 * eta0[3]
        c, s = math.cos(eta0[3]), math.sin(eta0[3])
        self.data.qpos[:] = [eta0[0], eta0[1], eta0[2], math.cos(half), 0.0, 0.0, math.sin(half)]
        self.data.qvel[:] = [c * nu0[0] - s * nu0[1], s * nu0[0] + c * nu0[1], nu0[2],
                             0.0, 0.0, nu0[3]]

    def extra_channels(self) -> dict[str, float]:
        """``roll`` and ``pitch`` (rad, ZYX Euler angles of the body)."""
        return {"roll": float(self.x[hy.X_ROLL]), "pitch": float(self.x[hy.X_PITCH])}
