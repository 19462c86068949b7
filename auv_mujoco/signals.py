"""Reference and disturbance signals, compiled for the closed loop.

A reference row is ``[offset, amplitude, omega, phase]``: ``r(t) = offset + amplitude sin(omega t
+ phase)``, a constant when the amplitude is zero. A disturbance row is ``[amplitude, omega,
phase]`` (N, rad/s, rad).
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def reference_at(ref: np.ndarray, t: float, r_out: np.ndarray, rdot_out: np.ndarray) -> None:
    """Evaluate the (4, 4) reference table at time t (s) into eta_d and its derivative."""
    for i in range(ref.shape[0]):
        arg = ref[i, 2] * t + ref[i, 3]
        r_out[i] = ref[i, 0] + ref[i, 1] * np.sin(arg)
        rdot_out[i] = ref[i, 1] * ref[i, 2] * np.cos(arg)


@njit(cache=True)
def disturbance_force(dist: np.ndarray, body_frame: bool, t: float, psi: float) -> tuple[float, float]:
    """Disturbance Delta(t) as body-frame surge/sway forces (N), E-DIST.

    ``dist`` is (2, 3), one row per axis. With ``body_frame`` false the rows are world-frame
    x/y forces and are rotated into the body frame by J(psi)^T.
    """
    dx = dist[0, 0] * np.sin(dist[0, 1] * t + dist[0, 2])
    dy = dist[1, 0] * np.sin(dist[1, 1] * t + dist[1, 2])
    if body_frame:
        return dx, dy
    c, s = np.cos(psi), np.sin(psi)
    return c * dx + s * dy, -s * dx + c * dy
