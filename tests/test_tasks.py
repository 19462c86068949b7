"""The dm-control tracking task: dm_env conformance, specs, and physics equal to the plant's."""

from __future__ import annotations

import numpy as np
import pytest
from absl.testing import absltest
from dm_env import test_utils

from auv_mujoco import hydrodynamics as hy
from auv_mujoco import tasks
from auv_mujoco.mujoco_model import UnrepresentableParams
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE, PAPER_PRINTED_VEHICLE
from auv_mujoco.plants.mujoco4dof import Mujoco4DofPlant
from auv_mujoco.scenarios import PAPER_SCENARIOS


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


@pytest.fixture(autouse=True)
def _no_hook_leak_no_warnings():
    before = hy.hook_state()
    seen = len(hy.warnings_seen())
    yield
    assert hy.hook_state() == before
    assert hy.warnings_seen()[seen:] == []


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
    np.testing.assert_allclose(ts.observation["eta"], plant.eta(), rtol=0, atol=1e-12)
    np.testing.assert_allclose(ts.observation["nu"], plant.nu(), rtol=0, atol=1e-12)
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


def test_task_refuses_a_current_it_does_not_model() -> None:
    from dataclasses import replace as _replace

    from auv_mujoco.errors import ConfigError
    from auv_mujoco.scenarios import PAPER_SCENARIOS, Current
    from auv_mujoco.tasks import load

    sc = _replace(PAPER_SCENARIOS["paper-s1"], current=Current(velocity_m_s=(0.2, 0.0)))
    with pytest.raises(ConfigError, match="does not model an ocean current"):
        load(sc)
