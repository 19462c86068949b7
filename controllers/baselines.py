"""Baseline controllers for the actuated subsystem (surge/sway), same interface as the HSMC.

Both leave depth and yaw uncontrolled (the vehicle has only surge and sway forces) and read the
same measured 4-DOF state, so every comparison runs on identical plants and scenarios.

PID, body frame
    ``e_b = J11(psi)^T (eta1d - eta1)`` (m), ``de_b = J11^T eta1d_dot - nu1`` (m/s),
    ``tau = Kp e_b + Ki int(e_b) dt + Kd de_b``; the integral is clamped to
    ``+-integral_limit`` (m s) against wind-up and integrated by forward Euler at the control step.

Conventional sliding mode (Slotine & Li 1991, Sec. 7.1), world frame
    ``e = eta1 - eta1d``, ``s = e_dot + Lambda e`` with ``e_dot = J11 nu1 - eta1d_dot``;
    ``tau = (J11 g1)^-1 (-r S J11 nu1 - J11 f1 - Lambda e_dot - K s - eta sat(s / phi))``, using the
    nominal ``f1, g1`` of eq. (14) and ``J11_dot = r S J11`` (``S = [[0, -1], [1, 0]]``). The
    reference's second derivative is not available to a controller here and is taken as zero;
    ``phi = 0`` gives ``sgn``. The coupling through ``nu2`` is left to the robust term.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numba import njit

from controllers.hsmc import DIAG_SIZE
from controllers.protocols import NominalModel


class PidGainsLike(Protocol):
    """Gains of :class:`BodyFramePID` (per axis: surge, sway)."""

    @property
    def kp(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def ki(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def kd(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def integral_limit(self) -> float: ...  # noqa: D102


class SmcGainsLike(Protocol):
    """Gains of :class:`ConventionalSMC` (per axis: x, y)."""

    @property
    def lam(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def k(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def eta(self) -> tuple[float, float]: ...  # noqa: D102
    @property
    def boundary_layer(self) -> float: ...  # noqa: D102


@njit(cache=True)
def pid_law(kp: np.ndarray, ki: np.ndarray, kd: np.ndarray, limit: float, dt: float,
            integral: np.ndarray, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
            eta_d_dot: np.ndarray, tau: np.ndarray) -> None:
    """Body-frame PID: write tau (N) and advance the clamped integral (m s) by one step."""
    c, s = np.cos(eta[3]), np.sin(eta[3])
    ex, ey = eta_d[0] - eta[0], eta_d[1] - eta[1]
    ebx, eby = c * ex + s * ey, -s * ex + c * ey
    dbx = c * eta_d_dot[0] + s * eta_d_dot[1] - nu[0]
    dby = -s * eta_d_dot[0] + c * eta_d_dot[1] - nu[1]
    tau[0] = kp[0] * ebx + ki[0] * integral[0] + kd[0] * dbx
    tau[1] = kp[1] * eby + ki[1] * integral[1] + kd[1] * dby
    integral[0] = min(max(integral[0] + dt * ebx, -limit), limit)
    integral[1] = min(max(integral[1] + dt * eby, -limit), limit)


@njit(cache=True)
def smc_law(lam: np.ndarray, k: np.ndarray, eta_gain: np.ndarray, phi: float, g1: np.ndarray,
            f1: np.ndarray, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
            eta_d_dot: np.ndarray, tau: np.ndarray, s_out: np.ndarray) -> None:
    """Conventional SMC of the actuated subsystem: write tau (N) and the sliding variable s."""
    c, sn = np.cos(eta[3]), np.sin(eta[3])
    r = nu[3]
    v1x = c * nu[0] - sn * nu[1]
    v1y = sn * nu[0] + c * nu[1]
    ex, ey = eta[0] - eta_d[0], eta[1] - eta_d[1]
    edx, edy = v1x - eta_d_dot[0], v1y - eta_d_dot[1]
    sx, sy = edx + lam[0] * ex, edy + lam[1] * ey
    if phi == 0.0:
        wx, wy = np.sign(sx), np.sign(sy)
    else:
        wx, wy = min(max(sx / phi, -1.0), 1.0), min(max(sy / phi, -1.0), 1.0)
    jf1x = c * f1[0] - sn * f1[1]
    jf1y = sn * f1[0] + c * f1[1]
    rx = r * v1y - jf1x - lam[0] * edx - k[0] * sx - eta_gain[0] * wx
    ry = -r * v1x - jf1y - lam[1] * edy - k[1] * sy - eta_gain[1] * wy
    # solve (J11 g1) tau = rhs:  g1 tau = J11^T rhs
    bx, by = c * rx + sn * ry, -sn * rx + c * ry
    det = g1[0, 0] * g1[1, 1] - g1[0, 1] * g1[1, 0]
    tau[0] = (g1[1, 1] * bx - g1[0, 1] * by) / det
    tau[1] = (-g1[1, 0] * bx + g1[0, 0] * by) / det
    s_out[0] = sx
    s_out[1] = sy


class BodyFramePID:
    """``pid``: independent PID loops on the body-frame surge and sway position errors."""

    name = "pid"

    def __init__(self, gains: PidGainsLike, control_dt: float) -> None:
        self.kp = np.array(gains.kp, dtype=float)
        self.ki = np.array(gains.ki, dtype=float)
        self.kd = np.array(gains.kd, dtype=float)
        self.limit = float(gains.integral_limit)
        self.dt = control_dt
        self._integral = np.zeros(2)
        self._tau = np.zeros(2)
        self._diag = np.full(DIAG_SIZE, np.nan)

    def reset(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Zero the integral."""
        self._integral[:] = 0.0

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray) -> np.ndarray:
        """Return tau (N)."""
        pid_law(self.kp, self.ki, self.kd, self.limit, self.dt, self._integral, eta, nu, eta_d,
                eta_d_dot, self._tau)
        return self._tau

    def diagnostics(self) -> np.ndarray:
        """No sliding surfaces, no observer: all NaN."""
        return self._diag


class ConventionalSMC:
    """``smc``: a first-order sliding-mode controller of the actuated subsystem (x, y)."""

    name = "smc"

    def __init__(self, gains: SmcGainsLike, nominal: NominalModel) -> None:
        self.nominal = nominal
        self.lam = np.array(gains.lam, dtype=float)
        self.k = np.array(gains.k, dtype=float)
        self.eta = np.array(gains.eta, dtype=float)
        self.phi = float(gains.boundary_layer)
        self.g1 = np.asarray(nominal.g1, dtype=float)
        self._f1 = np.zeros(2)
        self._f2 = np.zeros(2)
        self._tau = np.zeros(2)
        self._diag = np.full(DIAG_SIZE, np.nan)

    def reset(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Stateless."""
        self._diag[:] = np.nan

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray) -> np.ndarray:
        """Return tau (N); the sliding variable s is reported as S in the diagnostics."""
        self.nominal.f1_f2(nu, self._f1, self._f2)
        smc_law(self.lam, self.k, self.eta, self.phi, self.g1, self._f1, eta, nu, eta_d, eta_d_dot,
                self._tau, self._diag)
        return self._tau

    def diagnostics(self) -> np.ndarray:
        """[s (2), NaN...]."""
        return self._diag
