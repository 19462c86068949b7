"""Hierarchical sliding-mode control law of Vu et al. 2021, eqs. (15)-(23).

========================  ===================================================  =========
quantity                  definition                                           equation
========================  ===================================================  =========
e1, e2, e3, e4            eta1 - eta1d, nu1, eta2 - eta2d, nu2                  (15)
s1, s2                    k1 e1 + e2, k2 e3 + e4                                (16)
S                         lam s1 + beta s2                                      (17)
tau_eq1                   -g1^-1 (k1 J11 nu1 + f1 - k1 eta1d_dot)               (21)
tau_eq2                   -g2^-1 (k2 J22 nu2 + f2 - k2 eta2d_dot)               (21)
tau_sw                    -(lam g1 + beta g2)^-1 (lam g1 tau_eq2                (21)
                          + beta g2 tau_eq1 + k S + sigma sgn S)
tau                       tau_eq1 + tau_eq2 + tau_sw                            (23)
========================  ===================================================  =========

With the exact f1, f2 this gives ``S_dot = -k S - sigma sgn(S)`` (eq. 22). Note that e1 is a
world-frame position error and e2 a body-frame velocity, as printed (E-S-FRAMES).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from numba import njit

from controllers.protocols import NominalModel

G_K1, G_K2, G_LAM, G_BETA, G_K, G_SIGMA = 0, 1, 2, 3, 4, 5
#: Layout of the diagnostics vector: S (2), s1 (2), s2 (2), ||W-hat||_F.
DIAG_SIZE = 7


class GainsLike(Protocol):
    """Anything with the six HSMC gains (e.g. :class:`auv_mujoco.params.HsmcGains`)."""

    @property
    def k1(self) -> float: ...  # noqa: D102
    @property
    def k2(self) -> float: ...  # noqa: D102
    @property
    def lam(self) -> float: ...  # noqa: D102
    @property
    def beta(self) -> float: ...  # noqa: D102
    @property
    def k(self) -> float: ...  # noqa: D102
    @property
    def sigma(self) -> float: ...  # noqa: D102


class HsmcArrays(NamedTuple):
    """Gains and precomputed constant matrices of the law."""

    gains: np.ndarray  # (6,) indices G_*
    g1_inv: np.ndarray  # (2, 2)
    g2_inv: np.ndarray  # (2, 2)
    lam_g1: np.ndarray  # (2, 2) lam g1
    beta_g2: np.ndarray  # (2, 2) beta g2
    reach_inv: np.ndarray  # (2, 2) (lam g1 + beta g2)^-1


def hsmc_arrays(gains: GainsLike, g1: np.ndarray, g2: np.ndarray) -> HsmcArrays:
    """Precompute the law's matrices; raises ``numpy.linalg.LinAlgError`` if one is singular."""
    vec = np.array([gains.k1, gains.k2, gains.lam, gains.beta, gains.k, gains.sigma], dtype=float)
    return HsmcArrays(
        gains=vec,
        g1_inv=np.linalg.inv(g1),
        g2_inv=np.linalg.inv(g2),
        lam_g1=gains.lam * g1,
        beta_g2=gains.beta * g2,
        reach_inv=np.linalg.inv(gains.lam * g1 + gains.beta * g2),
    )


@njit(cache=True)
def _mul2(a: np.ndarray, x0: float, x1: float) -> tuple[float, float]:
    return a[0, 0] * x0 + a[0, 1] * x1, a[1, 0] * x0 + a[1, 1] * x1


@njit(cache=True)
def hsmc_law(ca: HsmcArrays, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray, f1: np.ndarray, f2: np.ndarray, tau: np.ndarray,
             diag: np.ndarray) -> None:
    """Evaluate eq. (23): write tau (N) and the surfaces S, s1, s2 into ``diag[0:6]``."""
    g = ca.gains
    k1, k2, lam, beta, k, sigma = g[G_K1], g[G_K2], g[G_LAM], g[G_BETA], g[G_K], g[G_SIGMA]
    s1x = k1 * (eta[0] - eta_d[0]) + nu[0]
    s1y = k1 * (eta[1] - eta_d[1]) + nu[1]
    s2z = k2 * (eta[2] - eta_d[2]) + nu[2]
    s2r = k2 * (eta[3] - eta_d[3]) + nu[3]
    sx = lam * s1x + beta * s2z
    sy = lam * s1y + beta * s2r
    c, s = np.cos(eta[3]), np.sin(eta[3])
    b1x = k1 * (c * nu[0] - s * nu[1]) + f1[0] - k1 * eta_d_dot[0]
    b1y = k1 * (s * nu[0] + c * nu[1]) + f1[1] - k1 * eta_d_dot[1]
    b2z = k2 * nu[2] + f2[0] - k2 * eta_d_dot[2]
    b2r = k2 * nu[3] + f2[1] - k2 * eta_d_dot[3]
    e1x, e1y = _mul2(ca.g1_inv, b1x, b1y)
    e2x, e2y = _mul2(ca.g2_inv, b2z, b2r)
    eq1x, eq1y = -e1x, -e1y
    eq2x, eq2y = -e2x, -e2y
    ax, ay = _mul2(ca.lam_g1, eq2x, eq2y)
    bx, by = _mul2(ca.beta_g2, eq1x, eq1y)
    swx, swy = _mul2(ca.reach_inv, ax + bx + k * sx + sigma * np.sign(sx),
                     ay + by + k * sy + sigma * np.sign(sy))
    tau[0] = eq1x + eq2x - swx
    tau[1] = eq1y + eq2y - swy
    diag[0] = sx
    diag[1] = sy
    diag[2] = s1x
    diag[3] = s1y
    diag[4] = s2z
    diag[5] = s2r


class IdealHSMC:
    """``ideal-hsmc``: the law of eq. (23) with the nominal model's own f1 and f2."""

    name = "ideal-hsmc"

    def __init__(self, gains: GainsLike, nominal: NominalModel) -> None:
        self.nominal = nominal
        self.arrays = hsmc_arrays(gains, nominal.g1, nominal.g2)
        self._f1 = np.zeros(2)
        self._f2 = np.zeros(2)
        self._tau = np.zeros(2)
        self._diag = np.full(DIAG_SIZE, np.nan)

    def reset(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Nothing to reset: the ideal law is static."""
        self._diag[:] = np.nan

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray) -> np.ndarray:
        """Return tau (N) for the measured state."""
        self.nominal.f1_f2(nu, self._f1, self._f2)
        hsmc_law(self.arrays, eta, nu, eta_d, eta_d_dot, self._f1, self._f2, self._tau, self._diag)
        return self._tau

    def diagnostics(self) -> np.ndarray:
        """[S, s1, s2, NaN] of the last step."""
        return self._diag
