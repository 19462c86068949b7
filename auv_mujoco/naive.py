"""A straightforward numpy implementation of the adaptive-HSMC loop on the analytic plant.

Written the way the paper's equations read: 4x4 and 2x2 matrices built and solved with numpy
at every call. It is the speed baseline of ``scripts/bench_analytic.py`` and an independent
oracle for the compiled loop in ``tests/test_naive_oracle.py`` (same equations, different
code). Not used by the testbed's runs.
"""

from __future__ import annotations

import numpy as np

from auv_mujoco.model4dof import coriolis_matrix, damping_matrix, mass_matrix, rotation
from auv_mujoco.params import HsmcGains, ObserverParams, VehicleParams
from auv_mujoco.scenarios import Scenario


def _blocks(p: VehicleParams, nu: np.ndarray) -> tuple[np.ndarray, ...]:
    mass = mass_matrix(p)
    cd = coriolis_matrix(p, nu) + damping_matrix(p, nu)
    m11, m12, m21, m22 = mass[:2, :2], mass[:2, 2:], mass[2:, :2], mass[2:, 2:]
    m22_inv = np.linalg.inv(m22)
    mbar = m11 - m12 @ m22_inv @ m21
    cbar1 = cd[:2, :2] - m12 @ m22_inv @ cd[2:, :2]
    cbar2 = cd[:2, 2:] - m12 @ m22_inv @ cd[2:, 2:]
    g1 = np.linalg.inv(mbar)
    f1 = g1 @ (-cbar1 @ nu[:2] - cbar2 @ nu[2:])
    f2 = -m22_inv @ (m21 @ f1 + cd[2:, :2] @ nu[:2] + cd[2:, 2:] @ nu[2:])
    g2 = -m22_inv @ m21 @ g1
    return f1, g1, f2, g2


def _derivative(p: VehicleParams, x: np.ndarray, t: float, tau: np.ndarray,
                dist: np.ndarray) -> np.ndarray:
    eta, nu = x[:4], x[4:8]
    delta = dist[:, 0] * np.sin(dist[:, 1] * t + dist[:, 2])
    force = np.concatenate([tau + delta, np.zeros(2)])
    nu_dot = np.linalg.solve(mass_matrix(p), force - (coriolis_matrix(p, nu) + damping_matrix(p, nu)) @ nu)
    work = p.Z_0 * abs(nu[0]) * nu[0] + p.Z_ww * abs(nu[2]) * nu[2]
    return np.concatenate([rotation(eta[3]) @ nu, nu_dot, [work]])


def simulate(p: VehicleParams, g: HsmcGains, o: ObserverParams, sc: Scenario,
             duration_s: float | None = None) -> np.ndarray:
    """Run the adaptive HSMC (body-frame disturbance) and return eta at every control step."""
    dt = sc.control_dt_s
    h = dt / sc.n_substeps
    n = round((duration_s or sc.duration_s) / dt)
    rng = np.random.default_rng(sc.seed)
    w = rng.normal(0.0, o.init_std_w, size=(o.n_neurons, 2))
    hh = rng.normal(0.0, o.init_std_h, size=(2, o.n_neurons))
    a_c = np.array(o.a_c)
    a = a_c + np.array(o.injection_gain)
    ac_inv = np.linalg.inv(a_c)
    centres = np.linspace(-o.centre_span, o.centre_span, o.n_neurons)
    ref = sc.reference_table()
    dist = sc.disturbance_table()
    x = np.concatenate([sc.eta0, sc.nu0, [0.0]])
    v2hat = x[6:8].copy()
    out = np.zeros((n + 1, 4))
    for k in range(n + 1):
        t = k * dt
        eta, nu = x[:4], x[4:8]
        eta_d = ref[:, 0] + ref[:, 1] * np.sin(ref[:, 2] * t + ref[:, 3])
        eta_d_dot = ref[:, 1] * ref[:, 2] * np.cos(ref[:, 2] * t + ref[:, 3])
        f1, g1, _, g2 = _blocks(p, nu)
        act = np.exp(-(((hh.T @ v2hat) - centres) / o.width) ** 2)
        f2hat = a @ v2hat + w.T @ act
        v2tilde = nu[2:] - v2hat
        s = g.lam * (g.k1 * (eta[:2] - eta_d[:2]) + nu[:2]) + g.beta * (g.k2 * (eta[2:] - eta_d[2:]) + nu[2:])
        tau_eq1 = -np.linalg.solve(g1, g.k1 * rotation(eta[3])[:2, :2] @ nu[:2] + f1 - g.k1 * eta_d_dot[:2])
        tau_eq2 = -np.linalg.solve(g2, g.k2 * nu[2:] + f2hat - g.k2 * eta_d_dot[2:])
        tau_sw = -np.linalg.solve(g.lam * g1 + g.beta * g2, g.lam * g1 @ tau_eq2 + g.beta * g2 @ tau_eq1
                                  + g.k * s + g.sigma * np.sign(s))
        tau = tau_eq1 + tau_eq2 + tau_sw
        q = v2tilde @ ac_inv
        enorm = np.linalg.norm(v2tilde)
        wdot = -o.F1 * np.outer(act, q) - o.psi1 * enorm * w
        hdot = -o.F2 * np.outer(np.sign(v2hat), (w @ q) * (1.0 - act**2)) - o.psi2 * enorm * hh
        v2hat = v2hat + dt * (f2hat + g2 @ tau + np.array(o.injection_gain) @ v2tilde)
        w, hh = w + dt * wdot, hh + dt * hdot
        out[k] = eta
        if k == n:
            break
        for j in range(sc.n_substeps):
            tj = t + j * h
            k1 = _derivative(p, x, tj, tau, dist)
            k2 = _derivative(p, x + 0.5 * h * k1, tj + 0.5 * h, tau, dist)
            k3 = _derivative(p, x + 0.5 * h * k2, tj + 0.5 * h, tau, dist)
            k4 = _derivative(p, x + h * k3, tj + h, tau, dist)
            x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return out
