"""Tests of auv_mujoco.audit against numbers computed here, by hand or in closed form."""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from auv_mujoco import audit
from auv_mujoco.audit import AuditReport, Check, format_markdown, format_table, run_audit
from auv_mujoco.model4dof import damping_matrix, mass_matrix
from auv_mujoco.params import (
    PAPER_CORRECTED_OBSERVER,
    PAPER_CORRECTED_VEHICLE,
    PAPER_PRINTED_OBSERVER,
    PAPER_PRINTED_VEHICLE,
    PAPER_TEXT_GAINS,
    VehicleParams,
)
from auv_mujoco.scenarios import PAPER_SCENARIOS, Reference, Scenario

S1 = PAPER_SCENARIOS["paper-s1"]
S2 = PAPER_SCENARIOS["paper-s2"]
NAMES = (
    "inertia_positive",
    "mass_matrix_symmetric",
    "mass_matrix_positive_definite",
    "m22_positive_definite",
    "mbar_positive_definite",
    "damping_dissipative",
    "coriolis_no_power",
    "observer_ac_hurwitz",
    "observer_lyapunov_p",
    "observer_gain_conditions",
    "g2_invertible",
    "lam_g1_beta_g2_invertible",
    "heave_reachable",
    "reaching_condition",
)

#: A hand-built vehicle: CG at the origin, positive symmetric added mass, positive damping.
HAND = VehicleParams(
    mass_kg=10.0, x_g_m=0.0, y_g_m=0.0, inertia_z_kgm2=2.0,
    X_u=1.0, X_uu=0.5, X_udot=1.0, X_wdot=0.5,
    Y_v=2.0, Y_vv=0.5, Y_vdot=2.0, Y_rdot=0.0,
    Z_w=3.0, Z_ww=0.1, Z_udot=0.5, Z_wdot=1.0, Z_0=0.0,
    N_r=1.0, N_rr=0.2, N_vdot=0.0, N_rdot=0.5,
)


def _audit(vehicle=PAPER_CORRECTED_VEHICLE, gains=PAPER_TEXT_GAINS,
           observer=PAPER_CORRECTED_OBSERVER, scenario=S1) -> AuditReport:
    return run_audit(vehicle, gains, observer, scenario)


def _lyapunov_by_kronecker(a: np.ndarray) -> np.ndarray:
    """Solve A^T P + P A = -I as (I kron A^T + A^T kron I) vec(P) = -vec(I), row-major vec."""
    n = a.shape[0]
    eye = np.eye(n)
    op = np.kron(a.T, eye) + np.kron(eye, a.T)
    return np.linalg.solve(op, -eye.reshape(-1)).reshape(n, n)


def _g_matrices(p: VehicleParams) -> tuple[np.ndarray, np.ndarray]:
    """g1 = Mbar^-1, g2 = -M22^-1 M21 Mbar^-1 (eq. 14), computed here from M."""
    m = mass_matrix(p)
    m11, m12, m21, m22 = m[:2, :2], m[:2, 2:], m[2:, :2], m[2:, 2:]
    mbar = m11 - m12 @ np.linalg.inv(m22) @ m21
    g1 = np.linalg.inv(mbar)
    return g1, -np.linalg.inv(m22) @ m21 @ g1


def test_check_names_are_stable_and_ordered() -> None:
    report = _audit()
    assert tuple(c.name for c in report.checks) == NAMES
    assert report.check("heave_reachable").name == "heave_reachable"
    with pytest.raises(KeyError, match="no check 'nope'"):
        report.check("nope")


# --- vehicle presets -------------------------------------------------------------------------


def test_printed_vehicle_fails_inertia_with_both_numbers() -> None:
    c = _audit(vehicle=PAPER_PRINTED_VEHICLE).check("inertia_positive")
    assert not c.passed
    assert c.numbers["i_z"] == pytest.approx(-12.32)
    assert c.numbers["i_cg"] == pytest.approx(-12.32 - 18.5 * (0.25 + 0.25))  # -21.57
    assert "I_z = -12.32" in c.detail


def test_printed_mass_matrix_is_not_symmetric() -> None:
    c = _audit(vehicle=PAPER_PRINTED_VEHICLE).check("mass_matrix_symmetric")
    m = mass_matrix(PAPER_PRINTED_VEHICLE)
    assert not c.passed
    expected = np.linalg.norm(m - m.T) / np.linalg.norm(m)
    assert c.numbers["relative_asymmetry"] == pytest.approx(expected, rel=1e-12)
    # sway-yaw pair: Y_rdot + m x_g = -1.03 + 9.25 versus m x_g + N_vdot = 9.25 + 0.32
    assert c.numbers["largest_pair"] == [2, 4]
    assert c.numbers["largest_pair_values"] == pytest.approx([8.22, 9.57])


def test_printed_mass_matrix_is_not_positive_definite() -> None:
    report = _audit(vehicle=PAPER_PRINTED_VEHICLE)
    m = mass_matrix(PAPER_PRINTED_VEHICLE)
    c = report.check("mass_matrix_positive_definite")
    assert not c.passed
    sym = np.linalg.eigvalsh(0.5 * (m + m.T))
    assert c.numbers["sym_eig"] == pytest.approx(sym.tolist(), rel=1e-12)
    assert c.numbers["min_sym_eig"] < -18.0
    assert "not symmetric" in c.detail
    # M22 is diagonal: eigenvalues I_z + N_rdot = -14.47 and m + Z_wdot = 18.5 - 0.32e-6
    c22 = report.check("m22_positive_definite")
    assert not c22.passed
    assert c22.numbers["sym_eig"] == pytest.approx([-12.32 - 2.15, 18.5 - 0.32e-6], rel=1e-12)


def test_corrected_vehicle_passes_inertia_symmetry_and_definiteness() -> None:
    report = _audit()
    inertia = report.check("inertia_positive")
    assert inertia.passed
    assert inertia.numbers["i_cg"] == pytest.approx(3.07)
    assert report.check("mass_matrix_symmetric").passed
    assert report.check("mass_matrix_symmetric").numbers["relative_asymmetry"] == 0.0
    m = mass_matrix(PAPER_CORRECTED_VEHICLE)
    c = report.check("mass_matrix_positive_definite")
    assert c.passed
    assert c.numbers["sym_eig"] == pytest.approx(np.linalg.eigvalsh(m).tolist(), rel=1e-12)
    c22 = report.check("m22_positive_definite")
    assert c22.passed
    assert c22.numbers["sym_eig"] == pytest.approx([12.32 + 2.15, 18.5 + 0.32e-6], rel=1e-12)


def test_mbar_eigenvalues_match_the_2x2_closed_form() -> None:
    m = mass_matrix(PAPER_CORRECTED_VEHICLE)
    mbar = m[:2, :2] - m[:2, 2:] @ np.linalg.inv(m[2:, 2:]) @ m[2:, :2]
    sym = 0.5 * (mbar + mbar.T)
    tr, det = np.trace(sym), np.linalg.det(sym)
    disc = math.sqrt(tr**2 / 4.0 - det)
    c = _audit().check("mbar_positive_definite")
    assert c.passed
    assert c.numbers["sym_eig"] == pytest.approx([tr / 2 - disc, tr / 2 + disc], rel=1e-10)


def test_mbar_of_printed_vehicle_is_positive_definite_but_not_symmetric() -> None:
    c = _audit(vehicle=PAPER_PRINTED_VEHICLE).check("mbar_positive_definite")
    assert c.passed
    assert c.numbers["relative_asymmetry"] > 1e-3
    assert "not symmetric" in c.detail


# --- hand-built vehicle: definiteness and dissipativity --------------------------------------


def test_hand_built_vehicle_passes_definiteness_and_dissipativity() -> None:
    report = _audit(vehicle=HAND)
    for name in ("inertia_positive", "mass_matrix_symmetric", "mass_matrix_positive_definite",
                 "m22_positive_definite", "mbar_positive_definite", "damping_dissipative",
                 "coriolis_no_power"):
        assert report.check(name).passed, name
    m = mass_matrix(HAND)
    assert report.check("mass_matrix_positive_definite").numbers["sym_eig"] == pytest.approx(
        np.linalg.eigvalsh(m).tolist(), rel=1e-12
    )
    d = report.check("damping_dissipative")
    # D is diagonal: the smallest nu^T D nu on the 0.5-step grid is one DOF at 0.5:
    # min over i of (D_i + D_ii|.| 0.5) 0.25 = yaw: (1 + 0.2 * 0.5) * 0.25 = 0.275 W
    assert d.numbers["min_power"] == pytest.approx(0.275, rel=1e-12)
    assert [abs(x) for x in d.numbers["min_power_at"]] == [0.0, 0.0, 0.0, 0.5]
    assert d.numbers["diag_min"] == pytest.approx([1.0, 2.0, 3.0, 1.0])


def test_negative_linear_surge_damping_fails_dissipativity() -> None:
    c = _audit(vehicle=replace(HAND, X_u=-1.0)).check("damping_dissipative")
    assert not c.passed
    # (X_u + X_uu |u|) u^2 on the grid u in {0.5, 1, 1.5, 2}: min at |u| = 1.5, -0.5625 W
    assert c.numbers["min_power"] == pytest.approx((-1.0 + 0.5 * 1.5) * 1.5**2, rel=1e-12)
    assert [abs(x) for x in c.numbers["min_power_at"]] == [1.5, 0.0, 0.0, 0.0]
    assert c.numbers["diag_min"][0] == pytest.approx(-1.0)
    assert "D_uu = -1" in c.detail


def test_printed_damping_fails_on_sway_and_yaw() -> None:
    c = _audit(vehicle=PAPER_PRINTED_VEHICLE).check("damping_dissipative")
    assert not c.passed
    # diagonal minima: 6.53 - 0.58*2, 0.08 - 0.62*2, Z_w = 4.57 (at w = 0), N_r = -12.32
    assert c.numbers["diag_min"] == pytest.approx([5.37, -1.16, 4.57, -12.32])
    # most negative: v = r = +-2: (0.08 - 1.24) 4 + (-12.32 + 1e-6) 4
    assert c.numbers["min_power"] == pytest.approx(4 * (0.08 - 1.24) + 4 * (-12.32 + 1e-6))


def test_coriolis_does_no_work_for_every_preset() -> None:
    for vehicle in (PAPER_PRINTED_VEHICLE, PAPER_CORRECTED_VEHICLE, HAND):
        c = _audit(vehicle=vehicle).check("coriolis_no_power")
        assert c.passed
        assert c.numbers["max_abs_power"] < 1e-12
        assert c.numbers["max_skew_residual"] == 0.0


def test_vectorised_grid_matches_pointwise_evaluation() -> None:
    nus = audit.velocity_grid()
    assert nus.shape == (9**4 - 1, 4)
    stack = audit.matrices_on_grid(lambda nu: damping_matrix(PAPER_PRINTED_VEHICLE, nu), nus,
                                   np.abs)
    for i in (0, 17, 2024, len(nus) - 1):
        np.testing.assert_allclose(stack[i], damping_matrix(PAPER_PRINTED_VEHICLE, nus[i]),
                                   rtol=1e-14, atol=1e-14)
    # a function that is not affine in the features falls back to one call per point
    outer = audit.matrices_on_grid(lambda nu: np.outer(nu, nu), nus[:50], lambda x: x)
    np.testing.assert_allclose(outer, np.einsum("ni,nj->nij", nus[:50], nus[:50]))


# --- observer --------------------------------------------------------------------------------


def test_printed_observer_fails_hurwitz_and_lyapunov() -> None:
    report = _audit(observer=PAPER_PRINTED_OBSERVER)
    hurwitz = report.check("observer_ac_hurwitz")
    assert not hurwitz.passed
    # [[4, 2], [1, 3]]: trace 7, det 10 -> eigenvalues 2 and 5
    assert hurwitz.numbers["eig_real"] == pytest.approx([2.0, 5.0], rel=1e-12)
    assert hurwitz.numbers["eig_imag"] == pytest.approx([0.0, 0.0], abs=1e-12)
    assert hurwitz.numbers["max_real_part"] == pytest.approx(5.0)
    lyap = report.check("observer_lyapunov_p")
    assert not lyap.passed
    p = _lyapunov_by_kronecker(np.array(PAPER_PRINTED_OBSERVER.a_c))
    np.testing.assert_allclose(lyap.numbers["p"], p, rtol=1e-10)
    assert lyap.numbers["eig"] == pytest.approx(np.linalg.eigvalsh(p).tolist(), rel=1e-10)
    assert max(lyap.numbers["eig"]) < 0.0  # negative definite
    assert lyap.numbers["residual"] < 1e-12


def test_corrected_observer_passes_hurwitz_and_lyapunov() -> None:
    report = _audit(observer=PAPER_CORRECTED_OBSERVER)
    hurwitz = report.check("observer_ac_hurwitz")
    assert hurwitz.passed
    assert hurwitz.numbers["eig_real"] == pytest.approx([-5.0, -2.0], rel=1e-12)
    lyap = report.check("observer_lyapunov_p")
    assert lyap.passed
    p = _lyapunov_by_kronecker(np.array(PAPER_CORRECTED_OBSERVER.a_c))
    np.testing.assert_allclose(lyap.numbers["p"], p, rtol=1e-10)
    # negating A_c negates P
    p_printed = _lyapunov_by_kronecker(np.array(PAPER_PRINTED_OBSERVER.a_c))
    np.testing.assert_allclose(p, -p_printed, rtol=1e-12)
    assert min(lyap.numbers["eig"]) > 0.0


def test_observer_alpha_matches_closed_form() -> None:
    # A_c = -[[4, 2], [1, 3]]: A_c^-1 = -[[3, -2], [-1, 4]] / 10. (A_c^-1)^T A_c^-1 has trace
    # 0.3 and determinant 0.01, so alpha^2 = (0.3 + sqrt(0.05)) / 2 = (15 + 5 sqrt 5) / 100.
    alpha = math.sqrt((15.0 + 5.0 * math.sqrt(5.0)) / 100.0)
    c = _audit(observer=PAPER_CORRECTED_OBSERVER).check("observer_gain_conditions")
    assert c.passed
    assert c.numbers["alpha"] == pytest.approx(alpha, rel=1e-12)
    assert c.numbers["psi1_min"] == pytest.approx(2.0 * alpha**2 / 4.0, rel=1e-12)
    assert c.numbers["psi2_min"] == pytest.approx(0.2)
    # the sign of A_c does not change alpha: the printed observer passes these conditions too
    printed = _audit(observer=PAPER_PRINTED_OBSERVER).check("observer_gain_conditions")
    assert printed.passed
    assert printed.numbers["alpha"] == pytest.approx(alpha, rel=1e-12)


@pytest.mark.parametrize(("psi1", "psi2"), [(0.1, 0.3), (1.0, 0.1), (0.1, 0.1)])
def test_observer_conditions_fail_when_either_fails(psi1: float, psi2: float) -> None:
    obs = replace(PAPER_CORRECTED_OBSERVER, psi1=psi1, psi2=psi2)  # psi1_min = 0.1309, F2 = 0.2
    c = _audit(observer=obs).check("observer_gain_conditions")
    assert not c.passed
    assert "fail" in c.detail


def test_singular_and_marginal_observers_do_not_crash() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        singular = _audit(observer=replace(PAPER_CORRECTED_OBSERVER, a_c=((1.0, 1.0), (1.0, 1.0))))
        centre = _audit(observer=replace(PAPER_CORRECTED_OBSERVER, a_c=((0.0, 1.0), (-1.0, 0.0))))
    cond = singular.check("observer_gain_conditions")
    assert not cond.passed and cond.numbers["alpha"] is None
    assert "singular" in cond.detail
    assert not singular.check("observer_lyapunov_p").passed  # eigenvalue 0: 0 + 0 = 0
    lyap = centre.check("observer_lyapunov_p")
    assert not lyap.passed and lyap.numbers["p"] is None
    assert "no unique solution" in lyap.detail
    hurwitz = centre.check("observer_ac_hurwitz")
    assert not hurwitz.passed
    assert hurwitz.numbers["eig_imag"] == pytest.approx([-1.0, 1.0])


# --- input gains -----------------------------------------------------------------------------


def test_condition_numbers_of_g2_and_sliding_gain() -> None:
    report = _audit()
    g1, g2 = _g_matrices(PAPER_CORRECTED_VEHICLE)
    c2 = report.check("g2_invertible")
    assert c2.passed
    assert c2.numbers["cond"] == pytest.approx(np.linalg.cond(g2), rel=1e-9)
    cs = report.check("lam_g1_beta_g2_invertible")
    assert cs.passed
    assert cs.numbers["cond"] == pytest.approx(np.linalg.cond(600.0 * g1 + 2.5 * g2), rel=1e-9)


def test_g2_singular_without_heave_surge_coupling() -> None:
    # Z_udot = 0 and m x_g + N_vdot = 0 make M21 = [[0, 0], [-m y_g, 0]] singular, so g2 is too
    vehicle = replace(PAPER_CORRECTED_VEHICLE, Z_udot=0.0, X_wdot=0.0, N_vdot=-9.25, Y_rdot=-9.25)
    c = _audit(vehicle=vehicle).check("g2_invertible")
    assert not c.passed
    assert "singular" in c.detail


def test_singular_m22_fails_the_dependent_checks_without_raising() -> None:
    vehicle = replace(PAPER_CORRECTED_VEHICLE, inertia_z_kgm2=-PAPER_CORRECTED_VEHICLE.N_rdot)
    report = _audit(vehicle=vehicle, scenario=S2)
    assert report.check("m22_positive_definite").numbers["min_sym_eig"] == pytest.approx(0.0)
    for name in ("mbar_positive_definite", "g2_invertible", "lam_g1_beta_g2_invertible",
                 "reaching_condition"):
        c = report.check(name)
        assert not c.passed, name
        assert "M22 is singular" in c.detail, name
    json.dumps(report.to_dict(), allow_nan=False)


# --- heave -----------------------------------------------------------------------------------


def test_heave_fails_for_paper_s1_with_the_surge_speed_needed() -> None:
    c = _audit(scenario=S1).check("heave_reachable")
    assert not c.passed
    assert c.numbers["z_d"] == -5.0
    assert c.numbers["z_rest"] == 0.0
    assert c.numbers["phi0"] == 0.0
    # w = 0 at steady state: Z_udot u + Z_w z_d = Phi0 -> u = (0 - 4.57 (-5)) / 0.32
    assert c.numbers["u_hold"] == pytest.approx(4.57 * 5.0 / 0.32)
    assert "cannot be held at rest" in c.detail
    assert "z_d = -5 m" in c.detail


def test_heave_passes_when_the_reference_is_the_rest_depth() -> None:
    still = replace(S1, name="still", reference=(Reference(offset=11.0), Reference(offset=8.0),
                                                 Reference(offset=0.0), Reference(offset=0.6)))
    c = _audit(scenario=still).check("heave_reachable")
    assert c.passed
    assert c.numbers["u_hold"] == 0.0


def test_heave_rest_depth_includes_the_initial_velocities() -> None:
    # u0 = 1 m/s, w0 = 0.1 m/s: Phi0 = Z_udot u0 + (m + Z_wdot) w0 = 0.32 + 1.85000003 N s
    p = PAPER_CORRECTED_VEHICLE
    z_rest = (p.Z_udot * 1.0 + (p.mass_kg + p.Z_wdot) * 0.1) / p.Z_w
    moving = replace(S1, name="moving", nu0=(1.0, 0.0, 0.1, 0.0),
                     reference=(Reference(), Reference(), Reference(offset=z_rest), Reference()))
    c = _audit(scenario=moving).check("heave_reachable")
    assert c.passed
    assert c.numbers["z_rest"] == pytest.approx(z_rest, rel=1e-12)


def test_heave_neutral_and_surge_drag_cases() -> None:
    neutral = _audit(vehicle=replace(PAPER_CORRECTED_VEHICLE, Z_w=0.0)).check("heave_reachable")
    assert "neutral" in neutral.detail
    assert neutral.passed  # at rest (Phi0 = 0) every depth is an equilibrium; surge moves z
    drifting = replace(S1, name="drifting", nu0=(0.0, 0.0, 0.1, 0.0))
    drift = _audit(vehicle=replace(PAPER_CORRECTED_VEHICLE, Z_w=0.0), scenario=drifting)
    assert not drift.check("heave_reachable").passed
    drag = _audit(vehicle=replace(PAPER_CORRECTED_VEHICLE, Z_0=0.1)).check("heave_reachable")
    assert drag.passed
    assert drag.numbers["impulse_needed"] == pytest.approx(-4.57 * -5.0)


# --- reaching condition ----------------------------------------------------------------------


def _max_sliding_disturbance(scenario: Scenario, vehicle: VehicleParams = PAPER_CORRECTED_VEHICLE,
                             world: bool = False) -> float:
    g1, g2 = _g_matrices(vehicle)
    g = PAPER_TEXT_GAINS.lam * g1 + PAPER_TEXT_GAINS.beta * g2
    t = np.linspace(0.0, scenario.duration_s, 20001)
    delta = np.column_stack([20.0 * np.sin(0.01 * t), 10.0 * np.cos(0.01 * t)])
    if world:
        return float(np.linalg.norm(g, 2) * np.max(np.linalg.norm(delta, axis=1)))
    return float(np.max(np.linalg.norm(delta @ g.T, axis=1)))


def test_reaching_condition_under_the_paper_disturbance() -> None:
    worst = _max_sliding_disturbance(S2)
    c = _audit(scenario=S2).check("reaching_condition")
    assert not c.passed  # sigma = 5
    assert c.numbers["max_norm"] == pytest.approx(worst, rel=1e-12)
    assert c.numbers["margin"] == pytest.approx(5.0 - worst, rel=1e-12)
    assert c.numbers["s_ultimate_bound"] == pytest.approx((worst - 5.0) / 100.0, rel=1e-12)
    below = _audit(gains=replace(PAPER_TEXT_GAINS, sigma=0.99 * worst), scenario=S2)
    above = _audit(gains=replace(PAPER_TEXT_GAINS, sigma=1.01 * worst), scenario=S2)
    assert not below.check("reaching_condition").passed
    assert above.check("reaching_condition").passed


def test_reaching_condition_without_disturbance_is_trivial() -> None:
    c = _audit(scenario=S1).check("reaching_condition")
    assert c.passed
    assert c.numbers["max_norm"] == 0.0


def test_reaching_condition_world_frame_uses_the_worst_heading() -> None:
    world = replace(S2, disturbance=replace(S2.disturbance, frame="world"))
    c = _audit(scenario=world).check("reaching_condition")
    expected = _max_sliding_disturbance(S2, world=True)
    assert c.numbers["max_norm"] == pytest.approx(expected, rel=1e-12)
    assert c.numbers["max_norm"] >= _max_sliding_disturbance(S2)
    assert "worst heading" in c.detail


# --- output ----------------------------------------------------------------------------------


def _plain_types(value: object) -> bool:
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain_types(v) for k, v in value.items())
    if isinstance(value, list):
        return all(_plain_types(v) for v in value)
    return value is None or type(value) in (bool, int, float, str)


def test_to_dict_is_json_ready() -> None:
    for vehicle in (PAPER_PRINTED_VEHICLE, PAPER_CORRECTED_VEHICLE):
        for observer in (PAPER_PRINTED_OBSERVER, PAPER_CORRECTED_OBSERVER):
            report = _audit(vehicle=vehicle, observer=observer, scenario=S2)
            data = report.to_dict()
            assert _plain_types(data)
            assert data["passed"] is False
            assert [c["name"] for c in data["checks"]] == list(NAMES)
            assert json.loads(json.dumps(data, allow_nan=False)) == data


def test_to_dict_turns_nan_and_inf_into_none() -> None:
    check = Check("x", True, {"a": float("nan"), "b": [np.float64(np.inf), 1.0]}, "d")
    data = AuditReport(checks=(check,)).to_dict()
    assert data == {"passed": True, "checks": [
        {"name": "x", "passed": True, "numbers": {"a": None, "b": [None, 1.0]}, "detail": "d"}]}


def test_format_table_and_markdown() -> None:
    report = _audit(vehicle=PAPER_PRINTED_VEHICLE, observer=PAPER_PRINTED_OBSERVER, scenario=S1)
    table = format_table(report)
    lines = table.splitlines()
    assert lines[0].split() == ["check", "result", "key", "numbers"]
    for c in report.checks:
        row = next(line for line in lines if line.startswith(c.name + " "))
        assert ("PASS" if c.passed else "FAIL") in row
    assert f"{sum(c.passed for c in report.checks)}/14 checks pass" in table
    assert "i_z=-12.32" in table
    md = format_markdown(report).splitlines()
    assert md[0] == "| check | result | key numbers | detail |"
    assert len(md) == 2 + len(NAMES)
    assert md[1] == "|---|---|---|---|"
    assert all(line.startswith("| `") and line.endswith(" |") for line in md[2:])
    assert "**FAIL**" in md[2]  # inertia_positive
