"""The closed loop of the HSMC family on the analytic plant, compiled end to end.

This is the fast path of :mod:`auv_mujoco.runner`: the same compiled kernels that the
stepwise runner calls one at a time (plant RK4 step, nominal model, control law, observer),
composed in one numba loop so that no Python runs per step. The stepwise runner gives the
same trajectory bit for bit (``tests/test_runner.py``).

Per control step k (t_k = k dt_c): check the state; evaluate the reference; the controller
computes tau from the measured state (zero-order hold); record; integrate ``n_sub`` RK4
physics steps with tau held and the disturbance evaluated at the stage times.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from auv_mujoco.model4dof import ModelArrays, nominal_f, rk4_step_in_current
from auv_mujoco.signals import disturbance_force, reference_at
from controllers.hsmc import HsmcArrays, hsmc_law
from controllers.nn_observer import ObserverArrays, ObserverState, adaptive_hsmc_step

# Divergence causes (index into CAUSES).
OK, NON_FINITE_STATE, POSITION_BOUND, VELOCITY_BOUND, WEIGHT_BOUND, NON_FINITE_TAU = range(6)
CAUSES = (
    "",
    "state became non-finite (on a MuJoCo plant also: MuJoCo reset it after a bad-state warning)",
    "position left the bound limits.position_m",
    "velocity left the bound limits.velocity",
    "observer weight norm left the bound limits.weight_norm",
    "control force became non-finite",
)


@njit(cache=True)
def check_state(x: np.ndarray, limits: np.ndarray) -> int:
    """Divergence code of a plant state ``[eta, nu, ...]`` against ``[pos, vel, weights]``."""
    for i in range(8):
        if not np.isfinite(x[i]):
            return NON_FINITE_STATE
    for i in range(3):
        if abs(x[i]) > limits[0]:
            return POSITION_BOUND
    for i in range(4, 8):
        if abs(x[i]) > limits[1]:
            return VELOCITY_BOUND
    return OK


@njit(cache=True)
def hsmc_sample(k: int, t: float, x: np.ndarray, limits: np.ndarray, ref: np.ndarray, model: ModelArrays,
                f2_printed: bool, ca: HsmcArrays, oa: ObserverArrays, ost: ObserverState,
                use_observer: bool, dt_c: float, work: np.ndarray, f1: np.ndarray, f2: np.ndarray,
                tau: np.ndarray, diag: np.ndarray, eta_d: np.ndarray, eta_d_dot: np.ndarray,
                out_x: np.ndarray, out_tau: np.ndarray, out_diag: np.ndarray, out_ref: np.ndarray) -> int:
    """One control sample of the HSMC family, shared by the compiled loops of every plant.

    Checks the measured state ``x`` (``[eta, nu, ...]``), evaluates the reference, the nominal
    model and the law (with the observer when ``use_observer``), checks tau and the weights, and
    records sample k. Returns a divergence code (``OK`` when the sample was recorded).
    """
    code = check_state(x, limits)
    if code != OK:
        return code
    reference_at(ref, t, eta_d, eta_d_dot)
    eta = x[0:4]
    nu = x[4:8]
    nominal_f(model, nu, f2_printed, work, f1, f2)
    if use_observer:
        adaptive_hsmc_step(ca, oa, ost, dt_c, eta, nu, eta_d, eta_d_dot, f1, tau, diag)
    else:
        hsmc_law(ca, eta, nu, eta_d, eta_d_dot, f1, f2, tau, diag)
    return record_step(k, x, tau, diag, eta_d, eta_d_dot, limits, out_x, out_tau, out_diag, out_ref)


@njit(cache=True)
def simulate_hsmc_analytic(model: ModelArrays, f2_printed: bool, ca: HsmcArrays, oa: ObserverArrays,
                           ost: ObserverState, use_observer: bool, ref: np.ndarray, dist: np.ndarray,
                           dist_body: bool, current: np.ndarray, x: np.ndarray, dt_c: float, n_sub: int,
                           n_steps: int,
                           limits: np.ndarray, out_x: np.ndarray, out_tau: np.ndarray,
                           out_diag: np.ndarray, out_ref: np.ndarray, out_dist: np.ndarray
                           ) -> tuple[int, int]:
    """Run the loop; ``x`` (the plant state) is advanced in place.

    Writes samples 0..n-1 into the ``out_*`` arrays (each with ``n_steps + 1`` rows) and
    returns ``(n, cause)``; ``cause`` is ``OK`` when the run reached its end.
    ``out_ref`` rows are ``[eta_d (4), eta_d_dot (4)]``. ``current`` holds the world-frame current
    per physics step (one row: constant).
    """
    buf = np.zeros((7, 16))
    work = np.zeros(12)
    f1 = np.zeros(2)
    f2 = np.zeros(2)
    tau = np.zeros(2)
    diag = np.full(out_diag.shape[1], np.nan)
    eta_d = np.zeros(4)
    eta_d_dot = np.zeros(4)
    h = dt_c / n_sub
    for k in range(n_steps + 1):
        t = k * dt_c
        code = hsmc_sample(k, t, x, limits, ref, model, f2_printed, ca, oa, ost, use_observer, dt_c,
                           work, f1, f2, tau, diag, eta_d, eta_d_dot, out_x, out_tau, out_diag, out_ref)
        if code != OK:
            return k, code
        dx, dy = disturbance_force(dist, dist_body, t, x[3])
        out_dist[k, 0] = dx
        out_dist[k, 1] = dy
        if k == n_steps:
            break
        last = current.shape[0] - 1
        for j in range(n_sub):
            row = min(k * n_sub + j, last)
            rk4_step_in_current(model, x, t + j * h, h, tau, dist, dist_body, current[row], buf)
    return n_steps + 1, OK


# --- bookkeeping of the stepwise loop (runner.run_stepwise), compiled to keep it off Python --


@njit(cache=True)
def begin_step(t: float, x: np.ndarray, limits: np.ndarray, ref: np.ndarray, eta_d: np.ndarray,
               eta_d_dot: np.ndarray) -> int:
    """Check the measured state and evaluate the reference; returns a divergence code."""
    code = check_state(x, limits)
    if code == OK:
        reference_at(ref, t, eta_d, eta_d_dot)
    return code


@njit(cache=True)
def record_step(k: int, x: np.ndarray, tau: np.ndarray, diag: np.ndarray, eta_d: np.ndarray,
                eta_d_dot: np.ndarray, limits: np.ndarray, out_x: np.ndarray, out_tau: np.ndarray,
                out_diag: np.ndarray, out_ref: np.ndarray) -> int:
    """Check the controller's output and store sample k; returns a divergence code."""
    if not (np.isfinite(tau[0]) and np.isfinite(tau[1])):
        return NON_FINITE_TAU
    if not np.isnan(diag[6]) and not diag[6] <= limits[2]:
        return WEIGHT_BOUND
    out_x[k, :] = x
    out_tau[k, :] = tau
    out_diag[k, :] = diag
    out_ref[k, 0:4] = eta_d
    out_ref[k, 4:8] = eta_d_dot
    return OK
