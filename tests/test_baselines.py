"""Baseline controllers: closed-form checks of the laws and a closed-loop sanity run."""

from __future__ import annotations

import numpy as np

from auv_mujoco import model4dof as m
from auv_mujoco import params as P
from auv_mujoco import runner
from controllers.baselines import BodyFramePID, ConventionalSMC
from tests.conftest import make_spec, short


def test_smc_gives_its_reaching_law_with_the_exact_model() -> None:
    """With the exact nominal model and eta1d_ddot = 0: s_dot = -K s - eta sat(s / phi)."""
    p, g = P.PAPER_CORRECTED_VEHICLE, P.BASELINE_SMC
    nominal = m.PaperNominalModel(p)
    ctrl = ConventionalSMC(g, nominal)
    mass = m.mass_matrix(p)
    rng = np.random.default_rng(11)
    lam, k, eta_g, phi = (np.array(g.lam), np.array(g.k), np.array(g.eta), g.boundary_layer)
    for _ in range(100):
        eta, nu = rng.uniform(-3, 3, 4), rng.uniform(-1, 1, 4)
        eta_d, eta_d_dot = rng.uniform(-3, 3, 4), np.zeros(4)
        tau = ctrl.step(0.0, eta, nu, eta_d, eta_d_dot).copy()
        s = ctrl.diagnostics()[0:2].copy()
        cd = m.coriolis_matrix(p, nu) + m.damping_matrix(p, nu)
        nu_dot = np.linalg.solve(mass, np.r_[tau, 0, 0] - cd @ nu)
        j = m.rotation(eta[3])[:2, :2]
        jdot = nu[3] * np.array([[0.0, -1.0], [1.0, 0.0]]) @ j
        s_dot = jdot @ nu[:2] + j @ nu_dot[:2] + lam * (j @ nu[:2])
        np.testing.assert_allclose(s_dot, -k * s - eta_g * np.clip(s / phi, -1, 1), rtol=1e-9, atol=1e-9)


def test_pid_is_a_body_frame_pid() -> None:
    gains = P.BASELINE_PID
    ctrl = BodyFramePID(gains, 0.001)
    ctrl.reset(np.zeros(4), np.zeros(4))
    psi = 0.5
    eta, nu = np.array([1.0, 2.0, 0.0, psi]), np.array([0.1, -0.2, 0.0, 0.0])
    eta_d = np.array([3.0, 1.0, 0.0, 0.0])
    tau = ctrl.step(0.0, eta, nu, eta_d, np.zeros(4)).copy()
    e_b = m.rotation(psi)[:2, :2].T @ (eta_d[:2] - eta[:2])
    np.testing.assert_allclose(tau, np.array(gains.kp) * e_b - np.array(gains.kd) * nu[:2], rtol=1e-12)
    tau2 = ctrl.step(0.001, eta, nu, eta_d, np.zeros(4)).copy()  # the integral has grown by dt e_b
    np.testing.assert_allclose(tau2 - tau, np.array(gains.ki) * 0.001 * e_b, rtol=1e-9)


def test_baselines_reach_the_horizontal_set_point_of_s1() -> None:
    for controller in ("pid", "smc"):
        tr = runner.run(make_spec(short("paper-s1", 120.0), controller=controller))
        assert tr.status == "ok"
        assert np.hypot(*(tr.eta[-1, :2] - tr.eta_d[-1, :2])) < 0.05, controller
