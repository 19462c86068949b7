"""The interface every plant offers the stepwise closed-loop runner."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class PlantFailure(RuntimeError):
    """The plant could not take its step (e.g. MuJoCo raised a physics error).

    The runner ends the run as ``diverged`` with this message and the time, keeping the data.
    """


class Plant(Protocol):
    """A simulated vehicle advanced in fixed physics steps with the control force held.

    The controller sees the 4-DOF projection ``eta = [x, y, z, psi]`` (world, z up) and
    ``nu = [u, v, w, r]`` (body frame). The plant applies the scenario's disturbance itself.
    """

    name: str

    def reset(self, eta0: np.ndarray, nu0: np.ndarray) -> None:
        """Put the vehicle in the given 4-DOF state (other DOFs at rest, level)."""
        ...

    def advance(self, t: float, tau: np.ndarray, n_steps: int, dt: float) -> None:
        """Integrate ``n_steps`` physics steps of ``dt`` s from time ``t`` with ``tau`` (N) held.

        Physics step j starts at ``t + j * dt``.
        """
        ...

    def eta(self) -> np.ndarray:
        """Current ``[x, y, z, psi]`` (m, rad); psi is continuous (not wrapped)."""
        ...

    def nu(self) -> np.ndarray:
        """Current ``[u, v, w, r]`` (m/s, rad/s), body frame."""
        ...

    def heave_work(self) -> float:
        """``int (Z_0|u|u + Z_w|w| |w| w) dt`` since reset (N s), for the heave invariant."""
        ...

    def extra_channels(self) -> dict[str, float]:
        """Further recorded quantities (e.g. ``roll``, ``pitch`` in rad); empty if none."""
        ...

    def disturbance(self, t: float) -> np.ndarray:
        """The disturbance force the plant applies at time ``t``, body-frame [X, Y] (N)."""
        ...
