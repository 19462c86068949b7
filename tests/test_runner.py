"""Runner: fast path equals stepwise path, determinism, divergence handling, time steps."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from auv_mujoco import runner
from auv_mujoco.scenarios import DivergenceLimits, Scenario
from tests.conftest import make_spec, short


@pytest.mark.parametrize("controller", ["adaptive-hsmc", "ideal-hsmc"])
@pytest.mark.parametrize("scenario", ["paper-s1", "paper-s3"])
def test_fast_path_equals_stepwise_path_bit_for_bit(scenario: str, controller: str) -> None:
    spec = make_spec(short(scenario, 3.0), controller=controller)
    fast, slow = runner.run(spec), runner.run(spec, stepwise=True)
    assert fast.n == 3001
    assert fast.equal(slow)


def test_same_seed_bit_identical_other_seed_differs() -> None:
    sc = short("paper-s2", 5.0)
    a = runner.run(make_spec(sc))
    b = runner.run(make_spec(sc))
    c = runner.run(make_spec(replace(sc, seed=1)))
    assert a.equal(b)
    assert not np.array_equal(a.tau, c.tau)


@pytest.mark.parametrize("vehicle", ["paper-printed", "paper-corrected"])
def test_printed_observer_diverges_and_is_stopped(vehicle: str) -> None:
    tr = runner.run(make_spec(short("paper-s1", 20.0), vehicle=vehicle, observer="paper-printed"))
    assert tr.status == "diverged"
    assert 0.5 < tr.t_end < 10.0
    assert f"t = {tr.t_end + 0.001:.3f} s" in tr.cause
    assert tr.n == round(tr.t_end / 0.001) + 1
    assert np.all(np.isfinite(tr.eta)) and np.all(np.isfinite(tr.tau))


def test_position_bound_stops_run() -> None:
    sc = replace(short("paper-s1", 50.0), limits=DivergenceLimits(position_m=2.0))
    tr = runner.run(make_spec(sc))
    assert tr.status == "diverged"
    assert "position" in tr.cause
    assert np.max(np.abs(tr.eta[:, :3])) <= 2.0


def test_heave_invariant_conserved_in_closed_loop_and_depth_not_held() -> None:
    """Phi is conserved along S1; z_d = -5 m is requested but z returns to 0 (PAPER_NOTES)."""
    tr = runner.run(make_spec(short("paper-s1", 60.0)))
    assert np.max(np.abs(tr.phi - tr.phi[0])) < 1e-9
    assert abs(tr.eta[-1, 2]) < 0.05
    assert tr.eta_d[-1, 2] == -5.0


def test_non_dividing_time_steps_raise() -> None:
    with pytest.raises(ValueError, match="integer multiple"):
        Scenario(name="bad", control_dt_s=0.001, physics_dt_s=0.0003)
    with pytest.raises(ValueError, match="integer multiple"):
        Scenario(name="bad", duration_s=1.0005, control_dt_s=0.001)


def test_substeps_follow_the_physics_step() -> None:
    sc = replace(short("paper-s1", 2.0), physics_dt_s=0.00025)
    assert sc.n_substeps == 4
    fine = runner.run(make_spec(sc, controller="ideal-hsmc"))
    coarse = runner.run(make_spec(short("paper-s1", 2.0), controller="ideal-hsmc"))
    assert fine.n == coarse.n
    assert 0 < np.max(np.abs(fine.eta - coarse.eta)) < 1e-3
