"""The paper's analytic 4-DOF model, eqs. (2)-(14), and its block reduction.

State ``eta = [x, y, z, psi]`` (world, z up, m and rad) and ``nu = [u, v, w, r]`` (body,
m/s and rad/s). The full model is

    M nu_dot + C(nu) nu + D(nu) nu = [X + Delta_X, Y + Delta_Y, 0, 0],   eta_dot = J(psi) nu,

with ``M`` of eq. (4), ``C`` of eq. (5) (added-mass terms ``a1``, ``a2`` per E-A1A2, and eq. (5)
rather than the C21 block printed after eq. (7), E-C21), ``D`` of eq. (6) with yaw damping in
place of the printed roll term (E-KP). The block reduction of eqs. (10)-(14) gives the
controller's nominal model ``nu1_dot = f1 + g1 tau``, ``nu2_dot = f2 + g2 tau`` (E-EQ9, E-M22,
E-F2-SIGN).

The hot functions are compiled with numba and take a :class:`ModelArrays` bundle of
precomputed constants; the plain-numpy matrix functions are the readable reference used by
the audit and the tests.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from auv_mujoco.params import VehicleParams
from auv_mujoco.signals import disturbance_force

# Indices into ModelArrays.coef.
I_M, I_XG, I_YG, I_XUD, I_XWD, I_YVD, I_YRD = 0, 1, 2, 3, 4, 5, 6
I_XU, I_XUU, I_YV, I_YVV, I_ZW, I_ZWW, I_Z0, I_NR, I_NRR = 7, 8, 9, 10, 11, 12, 13, 14, 15
I_ZUD, I_ZWD = 16, 17
N_COEF = 18


def mass_matrix(p: VehicleParams) -> np.ndarray:
    """Inertia matrix M of eq. (4), rigid body plus added mass (kg, kg m, kg m^2)."""
    m = p.mass_kg
    return np.array(
        [
            [m + p.X_udot, 0.0, p.X_wdot, -m * p.y_g_m],
            [0.0, m + p.Y_vdot, 0.0, p.Y_rdot + m * p.x_g_m],
            [p.Z_udot, 0.0, m + p.Z_wdot, 0.0],
            [-m * p.y_g_m, m * p.x_g_m + p.N_vdot, 0.0, p.inertia_z_kgm2 + p.N_rdot],
        ]
    )


def coriolis_matrix(p: VehicleParams, nu: np.ndarray) -> np.ndarray:
    """Coriolis and centripetal matrix C(nu) of eq. (5), skew-symmetric by construction.

    ``a1 = X_udot u + X_wdot w`` and ``a2 = Y_vdot v + Y_rdot r`` (E-A1A2): the surge and
    sway rows of ``M_A nu`` in Fossen's added-mass Coriolis structure.
    """
    m, xg, yg = p.mass_kg, p.x_g_m, p.y_g_m
    u, v, w, r = nu
    a1 = p.X_udot * u + p.X_wdot * w
    a2 = p.Y_vdot * v + p.Y_rdot * r
    return np.array(
        [
            [0.0, -m * r, 0.0, -m * xg * r - a2],
            [m * r, 0.0, 0.0, -m * yg * r + a1],
            [0.0, 0.0, 0.0, 0.0],
            [m * xg * r + a2, m * yg * r - a1, 0.0, 0.0],
        ]
    )


def damping_matrix(p: VehicleParams, nu: np.ndarray) -> np.ndarray:
    """Hydrodynamic damping D(nu) of eq. (6); the 4th diagonal is yaw, not roll (E-KP)."""
    u, v, w, r = nu
    return np.array(
        [
            [p.X_u + p.X_uu * abs(u), 0.0, 0.0, 0.0],
            [0.0, p.Y_v + p.Y_vv * abs(v), 0.0, 0.0],
            [p.Z_0 * abs(u), 0.0, p.Z_w + p.Z_ww * abs(w), 0.0],
            [0.0, 0.0, 0.0, p.N_r + p.N_rr * abs(r)],
        ]
    )


def rotation(psi: float) -> np.ndarray:
    """Kinematic matrix J(psi) of eq. (3)."""
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def heave_invariant(p: VehicleParams, z: np.ndarray, u: np.ndarray, w: np.ndarray,
                    heave_work: np.ndarray) -> np.ndarray:
    """Phi = Z_udot u + (m + Z_wdot) w + Z_w z + int(Z_0|u|u + Z_w|w| |w| w) dt (N s).

    The heave row of the model has no input and no restoring force, so d(Phi)/dt = 0 exactly.
    ``heave_work`` is the integral term, integrated with the state.
    """
    return p.Z_udot * u + (p.mass_kg + p.Z_wdot) * w + p.Z_w * z + heave_work


class ModelArrays(NamedTuple):
    """Precomputed constants of the model for the compiled kernels (all float64)."""

    coef: np.ndarray  # (N_COEF,) scalar coefficients, indices I_*
    minv: np.ndarray  # (4, 4) M^-1
    mbar_inv: np.ndarray  # (2, 2) Mbar^-1 = g1, eq. (10)
    m12_m22inv: np.ndarray  # (2, 2) M12 M22^-1
    m22_inv: np.ndarray  # (2, 2)
    m21: np.ndarray  # (2, 2)
    g1: np.ndarray  # (2, 2) eq. (14)
    g2: np.ndarray  # (2, 2) eq. (14)


def model_arrays(p: VehicleParams) -> ModelArrays:
    """Precompute the constant matrices of the full model and of its block reduction.

    Raises ``numpy.linalg.LinAlgError`` when M, M22 or Mbar is singular.
    """
    coef = np.zeros(N_COEF)
    coef[[I_M, I_XG, I_YG, I_XUD, I_XWD, I_YVD, I_YRD]] = [
        p.mass_kg, p.x_g_m, p.y_g_m, p.X_udot, p.X_wdot, p.Y_vdot, p.Y_rdot
    ]
    coef[[I_XU, I_XUU, I_YV, I_YVV, I_ZW, I_ZWW, I_Z0, I_NR, I_NRR]] = [
        p.X_u, p.X_uu, p.Y_v, p.Y_vv, p.Z_w, p.Z_ww, p.Z_0, p.N_r, p.N_rr
    ]
    coef[[I_ZUD, I_ZWD]] = [p.Z_udot, p.Z_wdot]
    mass = mass_matrix(p)
    m11, m12, m21, m22 = mass[:2, :2], mass[:2, 2:], mass[2:, :2], mass[2:, 2:]
    m22_inv = np.linalg.inv(m22)
    mbar = m11 - m12 @ m22_inv @ m21  # eq. (10)
    mbar_inv = np.linalg.inv(mbar)
    g2 = -m22_inv @ m21 @ mbar_inv  # eq. (14)
    return ModelArrays(
        coef=coef,
        minv=np.linalg.inv(mass),
        mbar_inv=mbar_inv,
        m12_m22inv=m12 @ m22_inv,
        m22_inv=m22_inv,
        m21=m21.copy(),
        g1=mbar_inv.copy(),
        g2=g2,
    )


@njit(cache=True)
def coriolis_damping_split(c: np.ndarray, nu: np.ndarray, out1: np.ndarray, out2: np.ndarray) -> None:
    """(C(nu) + D(nu)) restricted to columns: ``out1 = (C+D)[:, :2] nu1``, ``out2 = (C+D)[:, 2:] nu2``.

    The sum ``out1 + out2`` is ``C(nu) nu + D(nu) nu`` (N, N m); eqs. (5), (6).
    """
    m, xg, yg = c[I_M], c[I_XG], c[I_YG]
    u, v, w, r = nu[0], nu[1], nu[2], nu[3]
    a1 = c[I_XUD] * u + c[I_XWD] * w
    a2 = c[I_YVD] * v + c[I_YRD] * r
    # columns u, v
    out1[0] = -m * r * v + (c[I_XU] + c[I_XUU] * abs(u)) * u
    out1[1] = m * r * u + (c[I_YV] + c[I_YVV] * abs(v)) * v
    out1[2] = c[I_Z0] * abs(u) * u
    out1[3] = (m * xg * r + a2) * u + (m * yg * r - a1) * v
    # columns w, r
    out2[0] = (-m * xg * r - a2) * r
    out2[1] = (-m * yg * r + a1) * r
    out2[2] = (c[I_ZW] + c[I_ZWW] * abs(w)) * w
    out2[3] = (c[I_NR] + c[I_NRR] * abs(r)) * r


@njit(cache=True)
def full_acceleration(arrays: ModelArrays, nu: np.ndarray, fx: float, fy: float,
                      work: np.ndarray, out: np.ndarray) -> None:
    """``out = M^-1 ([fx, fy, 0, 0] - C(nu) nu - D(nu) nu)``, eq. (2). ``work`` is (12,)."""
    q1 = work[0:4]
    q2 = work[4:8]
    rhs = work[8:12]
    coriolis_damping_split(arrays.coef, nu, q1, q2)
    rhs[0] = fx - q1[0] - q2[0]
    rhs[1] = fy - q1[1] - q2[1]
    rhs[2] = -q1[2] - q2[2]
    rhs[3] = -q1[3] - q2[3]
    mi = arrays.minv
    for i in range(4):
        out[i] = mi[i, 0] * rhs[0] + mi[i, 1] * rhs[1] + mi[i, 2] * rhs[2] + mi[i, 3] * rhs[3]


@njit(cache=True)
def nominal_f(arrays: ModelArrays, nu: np.ndarray, f2_printed: bool, work: np.ndarray,
              f1: np.ndarray, f2: np.ndarray) -> None:
    """Drift terms f1, f2 of the block reduction, eqs. (10)-(14) / (24). ``work`` is (12,).

    ``f1 = Mbar^-1 (-Cbar1 nu1 - Cbar2 nu2)`` and
    ``f2 = -M22^-1 [M21 Mbar^-1 (-Cbar1 nu1 - Cbar2 nu2) + (C21 + D21) nu1 + (C22 + D22) nu2]``
    (eq. 24). With ``f2_printed`` the sign typo of eqs. (13)/(14) is used instead:
    ``M21 Mbar^-1 (+Cbar1 nu1 - Cbar2 nu2)`` (E-F2-SIGN).
    """
    q1 = work[0:4]
    q2 = work[4:8]
    coriolis_damping_split(arrays.coef, nu, q1, q2)
    k = arrays.m12_m22inv
    # Cbar1 nu1 and Cbar2 nu2, eq. (10)
    c1x = q1[0] - (k[0, 0] * q1[2] + k[0, 1] * q1[3])
    c1y = q1[1] - (k[1, 0] * q1[2] + k[1, 1] * q1[3])
    c2x = q2[0] - (k[0, 0] * q2[2] + k[0, 1] * q2[3])
    c2y = q2[1] - (k[1, 0] * q2[2] + k[1, 1] * q2[3])
    b = arrays.mbar_inv
    f1[0] = -(b[0, 0] * (c1x + c2x) + b[0, 1] * (c1y + c2y))
    f1[1] = -(b[1, 0] * (c1x + c2x) + b[1, 1] * (c1y + c2y))
    if f2_printed:
        px = -(b[0, 0] * (c2x - c1x) + b[0, 1] * (c2y - c1y))
        py = -(b[1, 0] * (c2x - c1x) + b[1, 1] * (c2y - c1y))
    else:
        px = f1[0]
        py = f1[1]
    a = arrays.m21
    hz = a[0, 0] * px + a[0, 1] * py + q1[2] + q2[2]
    hr = a[1, 0] * px + a[1, 1] * py + q1[3] + q2[3]
    n = arrays.m22_inv
    f2[0] = -(n[0, 0] * hz + n[0, 1] * hr)
    f2[1] = -(n[1, 0] * hz + n[1, 1] * hr)


# --- the analytic plant's state derivative and RK4 step --------------------------------------
# The integrated state is x = [x, y, z, psi, u, v, w, r, heave_work] (see heave_invariant).
STATE_SIZE = 9


@njit(cache=True)
def state_derivative(arrays: ModelArrays, x: np.ndarray, t: float, tau: np.ndarray, dist: np.ndarray,
                     dist_body: bool, current: np.ndarray, work: np.ndarray, out: np.ndarray) -> None:
    """Time derivative of the analytic plant's state (eqs. 2-6). ``work`` is (16,).

    ``current`` is the world-frame horizontal water velocity ``[V_x, V_y]`` (m/s), irrotational
    and held over the step. With ``nu_r = nu - nu_c`` (``nu_c = J^T V``) the model is
    ``M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r = F`` (Fossen 2011, Property 8.1: C_RB of eq. 5
    depends on r only), i.e. ``nu_dot = M^-1 (F - C(nu_r) nu_r - D(nu_r) nu_r) + nu_c_dot`` with
    ``nu_c_dot = [r v_c, -r u_c, 0, 0]``, the rotation of the held current into the body frame.
    With zero current this is eq. (2) exactly.
    """
    psi = x[3]
    u, v, w, r = x[4], x[5], x[6], x[7]
    c, s = np.cos(psi), np.sin(psi)
    out[0] = c * u - s * v
    out[1] = s * u + c * v
    out[2] = w
    out[3] = r
    uc = c * current[0] + s * current[1]
    vc = -s * current[0] + c * current[1]
    nu_r = work[12:16]
    nu_r[0] = u - uc
    nu_r[1] = v - vc
    nu_r[2] = w
    nu_r[3] = r
    dx, dy = disturbance_force(dist, dist_body, t, psi)
    full_acceleration(arrays, nu_r, tau[0] + dx, tau[1] + dy, work[0:12], out[4:8])
    out[4] += r * vc
    out[5] -= r * uc
    cf = arrays.coef
    out[8] = cf[I_Z0] * abs(nu_r[0]) * nu_r[0] + cf[I_ZWW] * abs(w) * w


@njit(cache=True)
def rk4_step_in_current(arrays: ModelArrays, x: np.ndarray, t: float, h: float, tau: np.ndarray,
                        dist: np.ndarray, dist_body: bool, current: np.ndarray, buf: np.ndarray) -> None:
    """Advance ``x`` in place by one classical RK4 step of ``h`` s with tau and the current held.

    ``buf`` comes from :func:`rk4_buffer`: rows 0-3 stage derivatives, row 4 the stage state,
    rows 5-6 the derivative's work space.
    """
    n = STATE_SIZE
    k1, k2, k3, k4, xs = buf[0, :n], buf[1, :n], buf[2, :n], buf[3, :n], buf[4, :n]
    work = buf[5, :]
    state_derivative(arrays, x, t, tau, dist, dist_body, current, work, k1)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k1[i]
    state_derivative(arrays, xs, t + 0.5 * h, tau, dist, dist_body, current, work, k2)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k2[i]
    state_derivative(arrays, xs, t + 0.5 * h, tau, dist, dist_body, current, work, k3)
    for i in range(n):
        xs[i] = x[i] + h * k3[i]
    state_derivative(arrays, xs, t + h, tau, dist, dist_body, current, work, k4)
    for i in range(n):
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@njit(cache=True)
def rk4_step(arrays: ModelArrays, x: np.ndarray, t: float, h: float, tau: np.ndarray, dist: np.ndarray,
             dist_body: bool, buf: np.ndarray) -> None:
    """:func:`rk4_step_in_current` in still water (the paper's model, eq. 2)."""
    rk4_step_in_current(arrays, x, t, h, tau, dist, dist_body, buf[6, 0:2], buf)


def rk4_buffer() -> np.ndarray:
    """Scratch space for :func:`rk4_step` (row 6 holds the zero current of still water)."""
    return np.zeros((7, 16))


class PaperNominalModel:
    """The controller's nominal model: the paper's f1, g1, f2, g2 (eq. 14) for a parameter set.

    Satisfies the nominal-model protocol of :mod:`controllers.protocols`.
    """

    def __init__(self, params: VehicleParams, *, f2_printed: bool = False) -> None:
        self.params = params
        self.arrays = model_arrays(params)
        self.g1 = self.arrays.g1
        self.g2 = self.arrays.g2
        self.f2_printed = f2_printed
        self._work = np.zeros(12)

    def f1_f2(self, nu: np.ndarray, f1_out: np.ndarray, f2_out: np.ndarray) -> None:
        """Write f1(nu) and f2(nu) (m/s^2, rad/s^2) into the given (2,) arrays."""
        nominal_f(self.arrays, nu, self.f2_printed, self._work, f1_out, f2_out)
