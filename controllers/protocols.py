"""The interfaces a controller depends on: the nominal model and the controller itself."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class NominalModel(Protocol):
    """The paper's block form ``nu1_dot = f1 + g1 tau``, ``nu2_dot = f2 + g2 tau`` (eq. 14).

    ``g1`` and ``g2`` are constant (2, 2) matrices (M is constant in the paper's model).
    """

    g1: np.ndarray
    g2: np.ndarray

    def f1_f2(self, nu: np.ndarray, f1_out: np.ndarray, f2_out: np.ndarray) -> None:
        """Write f1(nu) and f2(nu) into the given (2,) arrays."""
        ...


class Controller(Protocol):
    """A sampled controller: called once per control step with the measured 4-DOF state."""

    name: str

    def reset(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Start a new run from the given state."""
        ...

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray) -> np.ndarray:
        """Return tau = [X, Y] (N) for this control step; the array is reused between calls."""
        ...

    def diagnostics(self) -> np.ndarray:
        """Diagnostics of the last step: [S(2), s1(2), s2(2), ||W-hat||_F] (NaN where absent)."""
        ...
