"""Control law and observer: eq. (22) with the exact model, observer stability, isolation."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from auv_mujoco import model4dof as m
from auv_mujoco import params as P
from controllers.hsmc import IdealHSMC
from controllers.nn_observer import (
    initial_state,
    observer_advance,
    observer_arrays,
    observer_estimate,
)


@pytest.mark.parametrize("gains", list(P.GAIN_PRESETS))
@pytest.mark.parametrize("vehicle", list(P.VEHICLE_PRESETS))
def test_exact_model_gives_reaching_law(vehicle: str, gains: str) -> None:
    """With the model's own f1, f2: S_dot = -k S - sigma sgn(S) (eq. 22), to 1e-9."""
    p, g = P.VEHICLE_PRESETS[vehicle], P.GAIN_PRESETS[gains]
    nominal = m.PaperNominalModel(p)
    ctrl = IdealHSMC(g, nominal)
    mass = m.mass_matrix(p)
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(200):
        eta = rng.uniform(-5, 5, 4)
        nu = rng.uniform(-1, 1, 4)
        eta_d = rng.uniform(-5, 5, 4)
        eta_d_dot = rng.uniform(-0.1, 0.1, 4)
        tau = ctrl.step(0.0, eta, nu, eta_d, eta_d_dot).copy()
        S = ctrl.diagnostics()[0:2].copy()
        forces = np.r_[tau, 0.0, 0.0] - (m.coriolis_matrix(p, nu) + m.damping_matrix(p, nu)) @ nu
        nu_dot = np.linalg.solve(mass, forces)
        eta_dot = m.rotation(eta[3]) @ nu
        s1_dot = g.k1 * (eta_dot[:2] - eta_d_dot[:2]) + nu_dot[:2]
        s2_dot = g.k2 * (eta_dot[2:] - eta_d_dot[2:]) + nu_dot[2:]
        S_dot = g.lam * s1_dot + g.beta * s2_dot
        expected = -g.k * S - g.sigma * np.sign(S)
        worst = max(worst, float(np.max(np.abs(S_dot - expected)) / max(1.0, np.max(np.abs(expected)))))
    assert worst < 1e-9


def test_controllers_import_no_mujoco_and_no_plant() -> None:
    code = (
        "import sys, controllers.hsmc, controllers.nn_observer, controllers.protocols;"
        "bad = [m for m in sys.modules if m.startswith(('mujoco', 'dm_control', 'auv_mujoco'))];"
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_analytic_runner_imports_no_mujoco() -> None:
    code = (
        "import sys, auv_mujoco.runner, auv_mujoco.experiment;"
        "assert 'mujoco' not in sys.modules and 'dm_control' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def _run_observer(a_c_preset: str, seconds: float) -> float:
    """Run the observer on a measured v2(t) of the analytic plant under a fixed tau; max error."""
    p = P.PAPER_CORRECTED_VEHICLE
    obs = P.OBSERVER_PRESETS[a_c_preset]
    arrays = m.model_arrays(p)
    oa = observer_arrays(obs, arrays.g2)
    st = initial_state(obs, np.zeros(2), np.random.default_rng(0))
    x = np.zeros(m.STATE_SIZE)
    buf = m.rk4_buffer()
    dt = 0.001
    dist = np.zeros((2, 3))
    worst = 0.0
    for k in range(round(seconds / dt)):
        tau = np.array([10.0 * np.sin(0.5 * k * dt), 5.0])
        observer_estimate(oa, st, x[6:8])
        observer_advance(oa, st, tau, dt)
        m.rk4_step(arrays, x, k * dt, dt, tau, dist, True, buf)
        worst = max(worst, float(np.max(np.abs(st.v2tilde))))
        if not np.isfinite(worst) or worst > 1e6:
            return float("inf")
    return worst


def test_corrected_observer_stays_bounded_and_printed_one_diverges() -> None:
    """E-AC: Hurwitz A_c keeps v2tilde bounded; the printed A_c (eigenvalues +5, +2) blows up."""
    assert _run_observer("paper-corrected", 10.0) < 1.0
    assert _run_observer("paper-printed", 10.0) == float("inf")


def test_exact_gaussian_derivative_matches_finite_difference() -> None:
    """E-PHI option: dact is dh/dz of h(z) = exp(-((z - c)/width)^2)."""
    obs = P.OBSERVER_PRESETS["paper-corrected"]
    from dataclasses import replace

    exact = replace(obs, activation_derivative="exact-gaussian", width=0.7)
    oa = observer_arrays(exact, np.eye(2))
    st = initial_state(exact, np.array([0.3, -0.2]), np.random.default_rng(1))
    observer_estimate(oa, st, np.zeros(2))
    z = st.h.T @ st.v2hat
    eps = 1e-6
    h_plus = np.exp(-(((z + eps) - oa.centres) / 0.7) ** 2)
    h_minus = np.exp(-(((z - eps) - oa.centres) / 0.7) ** 2)
    np.testing.assert_allclose(st.dact, (h_plus - h_minus) / (2 * eps), rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(st.act, np.exp(-((z - oa.centres) / 0.7) ** 2), rtol=1e-14)
