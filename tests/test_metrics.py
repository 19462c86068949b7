"""Metric definitions against closed-form responses (docs/metrics.md)."""

from __future__ import annotations

import math

import numpy as np

from auv_mujoco.claims import CLAIMS, FAILS, HOLDS, NOT_MEASURED, judge
from auv_mujoco.metrics import dof_metrics, sign_flips

T = np.linspace(0.0, 100.0, 100001)  # 1 ms


def test_first_order_step_settles_at_tau_ln50() -> None:
    """y = A (1 - exp(-t/T)) enters the 2 % band at t = T ln 50 and never overshoots."""
    tc, step = 5.0, 4.0
    y = step * (1.0 - np.exp(-T / tc))
    r = np.full_like(T, step)
    got = dof_metrics(T, y, r, "x", constant_reference=True)
    assert abs(got["settling_time_s"] - tc * math.log(50.0)) < 2e-3
    assert got["overshoot_pct"] == 0.0
    assert got["band"] == 0.02 * step
    assert abs(got["final_error"] + step * math.exp(-100.0 / tc)) < 1e-12


def test_second_order_overshoot_matches_closed_form() -> None:
    """Underdamped step: overshoot = exp(-zeta pi / sqrt(1 - zeta^2)) (Ogata, eq. 5-20)."""
    zeta, wn = 0.3, 1.0
    wd = wn * math.sqrt(1 - zeta**2)
    y = 1 - np.exp(-zeta * wn * T) * (np.cos(wd * T) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * T))
    got = dof_metrics(T, y, np.ones_like(T), "psi", constant_reference=True)
    expected = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert abs(got["overshoot_pct"] - expected) < 1e-3


def test_zero_step_has_no_overshoot_and_unsettled_run_has_no_settling_time() -> None:
    y = 0.1 * np.sin(T)
    got = dof_metrics(T, y, np.zeros_like(T), "psi", constant_reference=True)
    assert got["overshoot_pct"] is None
    assert got["settling_time_s"] is None
    assert abs(got["max_abs_error"] - 0.1) < 1e-6


def test_sinusoidal_reference_has_no_overshoot() -> None:
    r = 3 * np.sin(0.01 * T)
    got = dof_metrics(T, r + 0.001, r, "x", constant_reference=False)
    assert got["overshoot_pct"] is None
    assert got["settling_time_s"] == 0.0
    assert abs(got["rms_error_second_half"] - 0.001) < 1e-12


def test_sign_flips() -> None:
    assert sign_flips(np.array([1.0, -1.0, 0.0, -2.0, 3.0, 3.0, -1.0])) == 3


def _metrics(status: str = "ok", **dof_overrides: float | None) -> dict:
    dof = {d: {"settling_time_s": 30.0, "overshoot_pct": 0.0, "max_abs_error": 1.0, "band": 0.1,
               "rms_error_second_half": 0.0} for d in ("x", "y", "z", "psi")}
    for key, value in dof_overrides.items():
        d, k = key.split("__")
        dof[d][k] = value
    return {"status": status, "cause": "boom", "dof": dof, "w_norm_max": 1.0, "w_norm_final": 0.01,
            "w_norm_mean_second_half": 2.0}


def test_claim_rules() -> None:
    by_id = {c.id: c for c in CLAIMS}
    x = by_id["s1-x-settling"]
    assert judge(x, _metrics())["verdict"] == HOLDS
    assert judge(x, _metrics(x__settling_time_s=60.0))["verdict"] == FAILS
    assert judge(x, _metrics(x__settling_time_s=None))["verdict"] == FAILS
    assert judge(x, _metrics(status="diverged"))["verdict"] == NOT_MEASURED
    assert judge(by_id["s1-weights-to-zero"], _metrics())["verdict"] == HOLDS
    assert judge(by_id["s3-weights-around-2"], _metrics())["verdict"] == HOLDS
