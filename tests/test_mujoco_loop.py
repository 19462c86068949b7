"""The compiled closed loop on the MuJoCo plants: same trajectory as the stepwise runner; speed."""

from __future__ import annotations

import time
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from auv_mujoco import mujoco_loop
from auv_mujoco.params import GAIN_PRESETS, OBSERVER_PRESETS, PAPER_CORRECTED_VEHICLE
from auv_mujoco.plants import make_plant
from auv_mujoco.runner import RunSpec, run
from auv_mujoco.scenarios import PAPER_SCENARIOS


def _spec(plant, scenario="paper-s2", duration=5.0, controller="adaptive-hsmc"):
    sc = replace(PAPER_SCENARIOS[scenario], duration_s=duration)
    return RunSpec(scenario=sc, vehicle=PAPER_CORRECTED_VEHICLE, gains=GAIN_PRESETS["paper-text"],
                   observer=OBSERVER_PRESETS["paper-corrected"], plant=plant, controller=controller)


@pytest.mark.parametrize("plant", ["mujoco-4dof", "mujoco-6dof"])
@pytest.mark.parametrize("controller", ["adaptive-hsmc", "ideal-hsmc"])
def test_fast_path_equals_stepwise_bit_for_bit(plant, controller):
    spec = _spec(plant, controller=controller)
    fast = mujoco_loop.run_fast(spec)
    slow = run(spec, stepwise=True)
    assert fast.status == slow.status == "ok"
    for key in ("eta", "nu", "tau", "S", "phi", "disturbance", "eta_d"):
        assert np.array_equal(getattr(fast, key), getattr(slow, key), equal_nan=True), key
    assert set(fast.extra) == set(slow.extra)
    for key in fast.extra:
        assert np.array_equal(fast.extra[key], slow.extra[key]), key


def test_fast_path_same_seed_identical():
    a = mujoco_loop.run_fast(_spec("mujoco-4dof", duration=2.0))
    b = mujoco_loop.run_fast(_spec("mujoco-4dof", duration=2.0))
    assert np.array_equal(a.eta, b.eta) and np.array_equal(a.w_norm, b.w_norm)


@pytest.mark.slow
def test_closed_loop_at_most_3x_bare_stepping():
    spec = _spec("mujoco-4dof", scenario="paper-s1", duration=200.0)
    plant = make_plant("mujoco-4dof", spec.vehicle, spec.scenario)
    mujoco_loop.run_fast(_spec("mujoco-4dof", duration=0.01))
    data = mujoco.MjData(plant.model)
    bare, loop = [], []
    for _ in range(2):
        mujoco.mj_resetData(plant.model, data)
        t0 = time.perf_counter()
        mujoco.mj_step(plant.model, data, 200_000)
        bare.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        traj = mujoco_loop.run_fast(spec, plant)
        loop.append(time.perf_counter() - t0)
    assert traj.status == "ok"
    assert min(loop) <= 3.0 * min(bare), (min(loop), min(bare))

