"""The dm-control tracking task: dm_env conformance, specs, physics equal to the plant's, and
the closed loop driven through the environment equal to the runner's, bit for bit."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from absl.testing import absltest
from dm_env import test_utils

from auv_mujoco import hydrodynamics as hy
from auv_mujoco import runner, tasks
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco_model import UnrepresentableParams
from auv_mujoco.params import (
    GAIN_PRESETS,
    OBSERVER_PRESETS,
    PAPER_CORRECTED_VEHICLE,
    PAPER_PRINTED_VEHICLE,
)
from auv_mujoco.plants import make_plant
from auv_mujoco.plants.mujoco4dof import Mujoco4DofPlant
from auv_mujoco.scenarios import PAPER_SCENARIOS, Current
from auv_mujoco.trajectory import ARRAY_KEYS

CURRENT = Current(velocity_m_s=(0.3, -0.2), gm_sigma_m_s=(0.05, 0.05), gm_time_constant_s=20)


class Task4DofConformance(test_utils.EnvironmentTestMixin, absltest.TestCase):
    def setUp(self):
        self._hook = hy.hook_state()
        self._seen = len(hy.warnings_seen())
        super().setUp()

    def tearDown(self):
        super().tearDown()
        assert hy.hook_state() == self._hook
        assert hy.warnings_seen()[self._seen:] == []

    def make_object_under_test(self):
        return tasks.load("paper-s2", plant="mujoco-4dof", time_limit=0.05)


class Task6DofConformance(Task4DofConformance):
    def make_object_under_test(self):
        return tasks.load("paper-s1", plant="mujoco-6dof", time_limit=0.05)


def _spec(plant, scenario="paper-s1", duration=5.0, controller="adaptive-hsmc", **changes):
    sc = replace(PAPER_SCENARIOS[scenario], duration_s=duration, **changes)
    return runner.RunSpec(scenario=sc, vehicle=PAPER_CORRECTED_VEHICLE,
                          gains=GAIN_PRESETS["paper-text"],
                          observer=OBSERVER_PRESETS["paper-corrected"], plant=plant,
                          controller=controller)


def _assert_same_trajectory(a, b):
    """Bit for bit; on failure name the first differing array and its largest difference."""
    for key in ARRAY_KEYS:
        x, y = getattr(a, key), getattr(b, key)
        assert x.shape == y.shape, key
        assert np.array_equal(x, y, equal_nan=True), (key, np.nanmax(np.abs(x - y)))
    assert a.extra.keys() == b.extra.keys()
    for key in a.extra:
        assert np.array_equal(a.extra[key], b.extra[key]), key
    assert (a.status, a.cause) == (b.status, b.cause)
    assert a.equal(b)


def test_specs_are_newtons_in_the_actuator_range():
    env = tasks.load("paper-s1")
    spec = env.action_spec()
    assert spec.shape == (2,)
    np.testing.assert_array_equal(spec.minimum, [-5000.0, -5000.0])
    np.testing.assert_array_equal(spec.maximum, [5000.0, 5000.0])
    obs = env.observation_spec()
    assert list(obs) == ["eta", "nu", "reference", "reference_rate"]
    assert all(obs[k].shape == (4,) for k in obs)
    assert env.physics.model.opt.timestep == 0.001
    assert env.control_timestep() == pytest.approx(0.001)
    assert env.physics.legacy_step is False
    assert "roll_pitch" in tasks.load("paper-s1", plant="mujoco-6dof").observation_spec()


def test_observations_and_reward():
    env = tasks.load("paper-s1")
    ts = env.reset()
    np.testing.assert_array_equal(ts.observation["reference"], [11.0, 8.0, -5.0, 0.6])
    np.testing.assert_array_equal(ts.observation["eta"], np.zeros(4))
    # errors 11, 8, 5 m and 0.6 rad against margins 1, 1, 1, 0.5 (Gaussian at 0.1 per margin)
    ts = env.step(np.zeros(2))
    expected = np.mean([0.1 ** (11.0**2), 0.1 ** (8.0**2), 0.1 ** (5.0**2), 0.1 ** ((0.6 / 0.5) ** 2)])
    assert ts.reward == pytest.approx(expected, rel=1e-6)
    assert 0.0 <= ts.reward <= 1.0


def test_task_steps_the_same_physics_as_the_plant():
    sc = PAPER_SCENARIOS["paper-s2"]
    env = tasks.load(sc, time_limit=1.0)
    env.reset()
    plant = Mujoco4DofPlant(PAPER_CORRECTED_VEHICLE, sc)
    for k in range(500):
        action = np.array([40.0 * np.sin(0.01 * k), -25.0])
        ts = env.step(action)
        plant.advance(k * 0.001, action, 1, 0.001)
    # the task keeps the plant's clock (time set per physics step): bit for bit
    np.testing.assert_array_equal(ts.observation["eta"], plant.eta())
    np.testing.assert_array_equal(ts.observation["nu"], plant.nu())
    np.testing.assert_array_equal(env.physics.plant_state(), plant.x)
    assert np.abs(plant.eta()[0:2]).max() > 1e-3


def test_same_seed_same_episode():
    finals = []
    for _ in range(2):
        env = tasks.load("paper-s2", time_limit=0.2, random=3)
        env.reset()
        rng = np.random.default_rng(7)
        ts = None
        while ts is None or not ts.last():
            ts = env.step(rng.uniform(-100, 100, size=2))
        finals.append(ts.observation["eta"])
    assert np.array_equal(finals[0], finals[1])


def test_unrepresentable_vehicle_raises():
    with pytest.raises(UnrepresentableParams):
        tasks.load("paper-s1", vehicle=PAPER_PRINTED_VEHICLE)


@pytest.mark.parametrize("plant", ["mujoco-4dof", "mujoco-6dof"])
def test_task_applies_the_ocean_current_as_the_plant_does(plant):
    # open loop: the current row of each physics step reaches the callback (P_CUR) as on the plant
    sc = replace(PAPER_SCENARIOS["paper-s2"], current=CURRENT, duration_s=1.0)
    env = tasks.load(sc, plant=plant)
    env.reset()
    twin = make_plant(plant, PAPER_CORRECTED_VEHICLE, sc)
    twin.reset(np.array(sc.eta0), np.array(sc.nu0))
    samples = sc.current_samples()
    for k in range(300):
        action = np.array([40.0 * np.sin(0.01 * k), -25.0])
        env.step(action)
        twin.advance(k * 0.001, action, 1, 0.001)
        assert np.array_equal(env.physics._binding.params[hy.P_CUR:hy.P_CUR + 2], samples[k])
    np.testing.assert_array_equal(env.physics.plant_state(), twin.x)
    # closed loop: the task's trajectory under the current is the plant's, bit for bit
    spec = _spec(plant, scenario="paper-s2", current=CURRENT)
    task = tasks.run_closed_loop(spec)
    _assert_same_trajectory(task, runner.run(spec, stepwise=True))
    assert task.status == "ok" and task.n == 5001
    still = tasks.run_closed_loop(_spec(plant, scenario="paper-s2"))
    # the current does act (the controller largely rejects it: ~5 mm, ~tens of N)
    assert np.abs(task.eta[:, 0:2] - still.eta[:, 0:2]).max() > 1e-3
    assert np.abs(task.tau - still.tau).max() > 1.0


@pytest.mark.parametrize("plant", ["mujoco-4dof", "mujoco-6dof"])
def test_closed_loop_through_the_task_equals_the_runner(plant):
    spec = _spec(plant)
    task = tasks.run_closed_loop(spec)
    assert task.status == "ok" and task.n == 5001
    _assert_same_trajectory(task, runner.run(spec, stepwise=True))
    _assert_same_trajectory(task, runner.run(spec))  # the compiled fast path
    assert set(task.extra) == ({"roll", "pitch"} if plant == "mujoco-6dof" else set())
    err = np.linalg.norm(task.eta[:, 0:3] - task.eta_d[:, 0:3], axis=1)
    assert err[-1] < 0.8 * err[0]  # and it is closing in on the reference


def test_pid_through_the_task_equals_the_runner():
    spec = _spec("mujoco-4dof", controller="pid")
    task = tasks.run_closed_loop(spec)
    assert task.status == "ok" and task.n == 5001
    _assert_same_trajectory(task, runner.run(spec))
    assert np.isnan(task.S).all() and np.abs(task.tau).max() > 1.0


def test_closed_loop_with_substeps_keeps_the_plant_clock():
    # 3 physics steps per control step, a current, the 6-DOF body: still bit for bit
    spec = _spec("mujoco-6dof", scenario="paper-s2", duration=2.1, current=CURRENT,
                 control_dt_s=0.003, sample_dt_s=0.003, controller="smc")
    task = tasks.run_closed_loop(spec)
    assert task.status == "ok" and task.n == 701
    _assert_same_trajectory(task, runner.run(spec))


def test_physics_error_is_a_divergence_keeping_the_data(monkeypatch, provoked_mujoco_warning):
    original = tasks.GliderPhysics.step
    calls = []

    def step_then_break(self, nstep=1):
        calls.append(nstep)
        if len(calls) == 101:  # the control step from t = 0.1 s
            self.data.qvel[0] = np.nan  # MuJoCo warns (BADQVEL): dm-control raises PhysicsError
        original(self, nstep)

    monkeypatch.setattr(tasks.GliderPhysics, "step", step_then_break)
    spec = _spec("mujoco-4dof", duration=1.0)
    task = tasks.run_closed_loop(spec)
    assert task.status == "diverged"
    assert task.cause.startswith("MuJoCo physics error: ")
    assert "mjWARN_BADQVEL" in task.cause and task.cause.endswith("at t = 0.101 s")
    assert task.n == 101 and task.t_end == pytest.approx(0.1)
    monkeypatch.undo()
    reference = runner.run(spec)
    for key in ARRAY_KEYS:
        assert np.array_equal(getattr(task, key), getattr(reference, key)[:101], equal_nan=True), key


def test_closed_loop_refuses_the_analytic_plant():
    with pytest.raises(ConfigError, match="mujoco-4dof, mujoco-6dof"):
        tasks.run_closed_loop(_spec("analytic"))


def test_a_mujoco_reset_is_a_divergence_not_a_silent_restart(provoked_mujoco_warning) -> None:
    """MuJoCo resets mjData after a bad-velocity warning; the plant must not carry on from qpos0."""
    from auv_mujoco.plants import make_plant

    plant = make_plant("mujoco-4dof", PAPER_CORRECTED_VEHICLE, PAPER_SCENARIOS["paper-s1"])
    plant.reset(np.array([1.0, 2.0, 0.0, 0.3]), np.zeros(4))
    plant.advance(0.0, np.array([10.0, 0.0]), 1, 0.001)
    assert np.all(np.isfinite(plant.eta()))
    plant.data.qvel[0] = np.nan
    plant.advance(0.001, np.array([10.0, 0.0]), 1, 0.001)
    assert np.all(np.isnan(plant.eta())) and np.all(np.isnan(plant.nu()))


def test_a_mujoco_reset_stops_the_run_as_diverged(monkeypatch, provoked_mujoco_warning) -> None:
    spec = _spec("mujoco-4dof", duration=1.0, controller="pid")
    original = hy.advance_plant
    calls = []

    def advance_then_break(row, par, x, work, tau, t0, n_steps, dt, current):
        calls.append(t0)
        if len(calls) == 101:
            hy._f64(row[hy.R_QVEL], 4)[0] = np.nan
        original(row, par, x, work, tau, t0, n_steps, dt, current)

    monkeypatch.setattr(hy, "advance_plant", advance_then_break)
    tr = runner.run(spec)  # pid: the stepwise path, through the plant's advance()
    assert tr.status == "diverged" and "non-finite" in tr.cause and tr.cause.endswith("t = 0.101 s")
    assert tr.n == 101 and np.all(np.isfinite(tr.eta))
