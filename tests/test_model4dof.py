"""The analytic model: block reduction, structure, integrator order, heave invariant."""

from __future__ import annotations

import numpy as np
import pytest

from auv_mujoco import model4dof as m
from auv_mujoco import params as P
from auv_mujoco.model4dof import STATE_SIZE, rk4_buffer, rk4_step

PRESETS = list(P.VEHICLE_PRESETS.values())


def _random_states(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-2.0, 2.0, size=(n, 4)), rng.uniform(-200.0, 200.0, size=(n, 2))


@pytest.mark.parametrize("p", PRESETS, ids=list(P.VEHICLE_PRESETS))
def test_block_reduction_reproduces_full_model(p: P.VehicleParams) -> None:
    """[f1 + g1 tau; f2 + g2 tau] (eqs. 10-14, 24) equals M^-1 (tau - C nu - D nu) (eq. 2)."""
    nominal = m.PaperNominalModel(p)
    mass = m.mass_matrix(p)
    f1, f2 = np.zeros(2), np.zeros(2)
    nus, taus = _random_states(500)
    worst = 0.0
    for nu, tau in zip(nus, taus, strict=True):
        forces = np.r_[tau, 0.0, 0.0] - (m.coriolis_matrix(p, nu) + m.damping_matrix(p, nu)) @ nu
        full = np.linalg.solve(mass, forces)
        nominal.f1_f2(nu, f1, f2)
        reduced = np.r_[f1 + nominal.g1 @ tau, f2 + nominal.g2 @ tau]
        worst = max(worst, float(np.max(np.abs(reduced - full)) / max(1.0, np.max(np.abs(full)))))
    assert worst < 1e-12


def test_block_matrices_match_eq10_written_out(corrected: P.VehicleParams) -> None:
    """f1 from the compiled kernel equals Mbar^-1 (-Cbar1 nu1 - Cbar2 nu2) built from eq. (10)."""
    p = corrected
    mass = m.mass_matrix(p)
    m11, m12, m21, m22 = mass[:2, :2], mass[:2, 2:], mass[2:, :2], mass[2:, 2:]
    nominal = m.PaperNominalModel(p)
    f1, f2 = np.zeros(2), np.zeros(2)
    for nu in _random_states(50, seed=3)[0]:
        cd = m.coriolis_matrix(p, nu) + m.damping_matrix(p, nu)
        k = m12 @ np.linalg.inv(m22)
        cbar1 = cd[:2, :2] - k @ cd[2:, :2]
        cbar2 = cd[:2, 2:] - k @ cd[2:, 2:]
        mbar = m11 - k @ m21
        expected_f1 = np.linalg.solve(mbar, -cbar1 @ nu[:2] - cbar2 @ nu[2:])
        expected_f2 = -np.linalg.solve(m22, m21 @ expected_f1 + cd[2:, :2] @ nu[:2] + cd[2:, 2:] @ nu[2:])
        nominal.f1_f2(nu, f1, f2)
        np.testing.assert_allclose(f1, expected_f1, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f2, expected_f2, rtol=1e-12, atol=1e-12)


def test_printed_f2_sign_differs_only_by_the_cbar1_term(corrected: P.VehicleParams) -> None:
    """E-F2-SIGN: eq. (14) as printed changes f2 by 2 M22^-1 M21 Mbar^-1 Cbar1 nu1."""
    p = corrected
    a = m.model_arrays(p)
    exact, printed = m.PaperNominalModel(p), m.PaperNominalModel(p, f2_printed=True)
    nu = np.array([0.7, -0.4, 0.2, 0.3])
    f1, f2e, f2p = np.zeros(2), np.zeros(2), np.zeros(2)
    exact.f1_f2(nu, f1, f2e)
    printed.f1_f2(nu, f1, f2p)
    cd = m.coriolis_matrix(p, nu) + m.damping_matrix(p, nu)
    mass = m.mass_matrix(p)
    cbar1_nu1 = cd[:2, :2] @ nu[:2] - mass[:2, 2:] @ np.linalg.inv(mass[2:, 2:]) @ cd[2:, :2] @ nu[:2]
    expected = f2e - 2.0 * a.m22_inv @ a.m21 @ a.mbar_inv @ cbar1_nu1
    np.testing.assert_allclose(f2p, expected, rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(f2p - f2e)) > 1e-3


@pytest.mark.parametrize("p", PRESETS, ids=list(P.VEHICLE_PRESETS))
def test_coriolis_is_skew_symmetric(p: P.VehicleParams) -> None:
    """E-C-SYM: eq. (5) is skew-symmetric, so nu^T C(nu) nu = 0 (the paper claims C = C^T)."""
    for nu in _random_states(100, seed=1)[0]:
        c = m.coriolis_matrix(p, nu)
        np.testing.assert_allclose(c, -c.T, atol=0.0)
        assert abs(nu @ c @ nu) < 1e-12


def _integrate(p: P.VehicleParams, h: float, t_end: float) -> np.ndarray:
    arrays = m.model_arrays(p)
    x = np.zeros(STATE_SIZE)
    x[4:8] = [0.3, 0.1, 0.05, 0.1]
    buf = rk4_buffer()
    dist = np.array([[20.0, 0.5, 0.0], [10.0, 0.5, 1.0]])
    tau = np.array([15.0, -8.0])
    for k in range(round(t_end / h)):
        rk4_step(arrays, x, k * h, h, tau, dist, True, buf)
    return x


def test_rk4_is_fourth_order(corrected: P.VehicleParams) -> None:
    """Halving the step divides the global error by about 2^4 = 16."""
    reference = _integrate(corrected, 0.00025, 4.0)
    e1 = np.max(np.abs(_integrate(corrected, 0.02, 4.0) - reference))
    e2 = np.max(np.abs(_integrate(corrected, 0.01, 4.0) - reference))
    assert 12.0 < e1 / e2 < 20.0


@pytest.mark.parametrize("p", PRESETS, ids=list(P.VEHICLE_PRESETS))
def test_heave_invariant_is_conserved_open_loop(p: P.VehicleParams) -> None:
    """Phi = Z_udot u + (m + Z_wdot) w + Z_w z + int(...) has zero derivative (no heave input)."""
    x0 = np.zeros(STATE_SIZE)
    x0[4:8] = [0.3, 0.1, 0.05, 0.1]
    x = _integrate(p, 0.001, 4.0)
    phi0 = m.heave_invariant(p, x0[2], x0[4], x0[6], x0[8])
    phi = m.heave_invariant(p, x[2], x[4], x[6], x[8])
    assert abs(phi0) > 1e-3
    assert abs(phi - phi0) < 1e-12 * max(1.0, abs(phi0))
    assert abs(x[2]) > 1e-3  # the vehicle did move in heave
