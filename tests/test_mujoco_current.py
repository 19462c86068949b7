"""The ocean current on the MuJoCo plants: the same physics as on the analytic plant.

The current acts through the velocity relative to the water (Fossen 2011, Property 8.1; see
``auv_mujoco/hydrodynamics.py`` and ``models/README.md``). Checked here: the matched plant
against the analytic one (open and closed loop), the compiled loop against the stepwise one,
and closed-form properties of the 6-DOF body (carried by the water, Galilean invariance).
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest

from auv_mujoco import crossval as cv
from auv_mujoco import hydrodynamics as hy
from auv_mujoco import runner
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE
from auv_mujoco.plants import make_plant
from auv_mujoco.scenarios import PAPER_SCENARIOS, Current, Scenario
from tests.conftest import make_spec, short

V = PAPER_CORRECTED_VEHICLE
#: constant part (0.3, -0.2) m/s plus Gauss-Markov, sigma 0.05 m/s, T = 20 s
CURRENT = Current(velocity_m_s=(0.3, -0.2), gm_sigma_m_s=(0.05, 0.05), gm_time_constant_s=20.0)
STEADY = Current(velocity_m_s=(0.3, -0.2))
VC = np.array(STEADY.velocity_m_s)
PLANTS = [("mujoco-4dof", "paper"), ("mujoco-4dof", "mujoco"), ("mujoco-6dof", "paper"),
          ("mujoco-6dof", "mujoco")]


def _open(scenario: Scenario, duration: float = 60.0) -> tuple[Scenario, np.ndarray]:
    sc = cv._open_scenario(scenario, duration, 0.001, 0.001)
    return sc, cv.open_loop_tau(np.arange(sc.n_control_steps) * sc.control_dt_s)


def _body(v_world: np.ndarray, psi: float) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    return np.array([c * v_world[0] + s * v_world[1], -s * v_world[0] + c * v_world[1]])


# --- (1) open loop: matched plant = analytic plant -------------------------------------------


@pytest.mark.parametrize("scenario_name", ["paper-s1", "paper-s2"])
def test_open_loop_in_a_current_agrees_with_analytic_within_1em6(scenario_name):
    """60 s of prescribed tau at the 1 ms step, constant + Gauss-Markov current."""
    sc, tau = _open(replace(PAPER_SCENARIOS[scenario_name], current=CURRENT))
    assert sc.current_samples().shape == (60_000, 2)
    ref = cv.open_loop("analytic", V, sc, tau)
    run = cv.open_loop("mujoco-4dof", V, sc, tau)
    still = cv.open_loop("analytic", V, replace(sc, current=Current()), tau)
    err = np.abs(run["x"] - ref["x"])
    assert np.abs(ref["x"][:, 0:2] - still["x"][:, 0:2]).max() > 5.0  # the current matters
    assert np.abs(ref["x"][:, 3] - still["x"][:, 3]).max() > 0.05
    assert err[:, 0:3].max() < 1e-6, err[:, 0:3].max()
    assert err[:, 3].max() < 1e-6, err[:, 3].max()
    assert err[:, 4:8].max() < 1e-6, err[:, 4:8].max()
    # heave work at the relative surge velocity: trapezoid here, RK4 there
    np.testing.assert_allclose(run["heave_work"], ref["heave_work"], rtol=0, atol=1e-9)


def test_gauss_markov_part_is_felt_and_held_per_physics_step():
    """Only the Gauss-Markov part differs: the runs differ, and each still matches analytic."""
    base = replace(PAPER_SCENARIOS["paper-s1"], current=STEADY)
    sc_a, tau = _open(base, duration=10.0)
    sc_b = replace(sc_a, current=CURRENT)
    a = cv.open_loop("mujoco-4dof", V, sc_a, tau)["x"]
    b = cv.open_loop("mujoco-4dof", V, sc_b, tau)["x"]
    ref = cv.open_loop("analytic", V, sc_b, tau)["x"]
    assert np.abs(a[:, 0:2] - b[:, 0:2]).max() > 1e-2
    assert np.abs(b - ref).max() < 1e-8


# --- (2) closed loop: fast = stepwise, matched = analytic -------------------------------------


def _same(a, b) -> None:
    for name in ("t", "eta", "nu", "tau", "eta_d", "eta_d_dot", "S", "s1", "s2", "w_norm", "phi",
                 "disturbance"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.array_equal(x, y, equal_nan=True), name
    assert a.extra.keys() == b.extra.keys()
    for name in a.extra:
        assert np.array_equal(a.extra[name], b.extra[name]), name
    assert (a.status, a.cause) == (b.status, b.cause)


@pytest.fixture(scope="module")
def closed_loop_spec():
    return make_spec(replace(short("paper-s2", 60.0), current=CURRENT))


@pytest.fixture(scope="module")
def analytic_run(closed_loop_spec):
    return runner.run(closed_loop_spec)


@pytest.mark.parametrize("plant", ["mujoco-4dof", "mujoco-6dof"])
def test_closed_loop_fast_path_equals_stepwise_in_a_current(closed_loop_spec, analytic_run, plant):
    spec = replace(closed_loop_spec, plant=plant)
    fast = runner.run(spec)
    slow = runner.run(spec, stepwise=True)
    assert fast.status == "ok", fast.cause
    _same(fast, slow)
    still = runner.run(replace(spec, scenario=replace(spec.scenario, current=Current())))
    assert np.abs(fast.eta[:, 3] - still.eta[:, 3]).max() > 0.05  # the current matters
    if plant == "mujoco-4dof":
        err = np.abs(fast.eta - analytic_run.eta)
        assert err[:, 0:3].max() < 1e-6, err[:, 0:3].max()
        assert err[:, 3].max() < 1e-6, err[:, 3].max()
        assert np.abs(fast.tau - analytic_run.tau).max() < 1e-3
    else:  # the independent plant tracks the same reference in the same current
        assert np.abs(fast.eta[-1, 0:2] - analytic_run.eta[-1, 0:2]).max() < 0.05


def test_closed_loop_fast_path_equals_stepwise_native_fluid(closed_loop_spec):
    sc = replace(closed_loop_spec.scenario, duration_s=10.0)
    spec = replace(closed_loop_spec, scenario=sc, plant="mujoco-6dof", plant_options={"fluid": "mujoco"})
    _same(runner.run(spec), runner.run(spec, stepwise=True))


# --- (3) closed-form properties ----------------------------------------------------------------


def _plant(name: str, fluid: str, current: Current, vehicle=V, duration: float = 1.0):
    sc = Scenario(name="current-test", duration_s=duration, current=current)
    return make_plant(name, vehicle, sc, fluid=fluid)


def _world_velocity(plant) -> np.ndarray:
    q = plant.data.qvel
    return np.array([q[0], q[1], q[2]])


@pytest.mark.parametrize(("name", "fluid"), PLANTS)
def test_hull_moving_with_the_water_stays_with_it(name, fluid):
    """Relative velocity zero: no hydrodynamic force, buoyancy = weight: zero acceleration."""
    psi0 = 0.7
    plant = _plant(name, fluid, STEADY, duration=60.0)
    uc, vc = _body(VC, psi0)
    plant.reset(np.array([1.0, -2.0, -3.0, psi0]), np.array([uc, vc, 0.0, 0.0]))
    assert np.abs(plant.data.qacc).max() < 1e-12  # after reset's mj_forward, in the current
    for k in range(60):
        plant.advance(float(k), np.zeros(2), 1000, 0.001)
    assert np.abs(_world_velocity(plant) - [VC[0], VC[1], 0.0]).max() < 1e-9
    assert np.abs(plant.data.qvel[3:]).max() < 1e-9  # angular rates (yaw rate on the chain)
    np.testing.assert_allclose(plant.eta(), [1.0 + 60.0 * VC[0], -2.0 + 60.0 * VC[1], -3.0, psi0],
                               rtol=0, atol=1e-8)
    assert np.abs(plant.data.qacc).max() < 1e-9
    # and the same hull at rest relative to the ground is pushed by the water
    plant.reset(np.array([0.0, 0.0, 0.0, psi0]), np.zeros(4))
    assert np.abs(plant.data.qacc[0:2]).max() > 1e-3


@pytest.mark.parametrize(("name", "fluid"), PLANTS)
def test_constant_current_is_a_galilean_shift_of_still_water(name, fluid):
    """In a uniform steady current V the motion is the still-water motion with the initial
    velocity relative to the water, carried along: ``x(t) = x_still(t) + V t`` (exactly)."""
    psi0 = 0.7
    nu0 = np.array([0.4, -0.1, 0.05, 0.02])
    base = replace(PAPER_SCENARIOS["paper-s2"], eta0=(1.0, 2.0, -3.0, psi0), nu0=tuple(nu0))
    still, tau = _open(base, duration=30.0)
    uc, vc = _body(VC, psi0)
    moving = replace(still, nu0=(nu0[0] + uc, nu0[1] + vc, nu0[2], nu0[3]), current=STEADY)
    a = cv.open_loop(name, V, still, tau, fluid=fluid)
    b = cv.open_loop(name, V, moving, tau, fluid=fluid)
    t = np.arange(still.n_control_steps + 1) * still.control_dt_s
    shifted = b["x"][:, 0:4] - np.column_stack([VC[0] * t, VC[1] * t, 0 * t, 0 * t])
    assert np.abs(a["x"][:, 0:2] - a["x"][0, 0:2]).max() > 2.0  # it moves
    assert np.abs(a["x"][:, 3] - a["x"][0, 3]).max() > 1.0  # and turns
    err = np.abs(shifted - a["x"][:, 0:4]).max(axis=0)
    assert err.max() < 1e-8, err
    for key in ("roll", "pitch"):
        if key in a:
            assert np.abs(a[key]).max() > 1e-3
            assert np.abs(a[key] - b[key]).max() < 1e-9
    # ignoring the current (no relative velocity) would not be a shift
    wrong = cv.open_loop(name, V, replace(moving, current=Current()), tau, fluid=fluid)["x"][:, 0:2]
    assert np.abs(wrong - np.column_stack([VC[0] * t, VC[1] * t]) - a["x"][:, 0:2]).max() > 0.1


@pytest.mark.parametrize("name", ["mujoco-4dof", "mujoco-6dof"])
def test_hull_at_rest_is_carried_by_the_current(name):
    """Zero thrust, neutrally buoyant, at rest: the ground velocity tends to the current.

    paper-corrected's sway damping (Y_v = 0.08 kg/s) makes this take ~1000 s (the slow test
    below); with Y_v = 5 kg/s it takes seconds.
    """
    vehicle = replace(V, Y_v=5.0)
    plant = _plant(name, "paper", STEADY, vehicle=vehicle)
    plant.reset(np.zeros(4), np.zeros(4))
    gaps = []
    for k in range(60):
        plant.advance(float(k), np.zeros(2), 1000, 0.001)
        gaps.append(np.abs(_world_velocity(plant) - [VC[0], VC[1], 0.0]).max())
    assert gaps[0] > 0.05
    assert gaps[-1] < 1e-5, gaps[-1]


@pytest.mark.slow
@pytest.mark.parametrize(("fluid", "duration"), [("paper", 1200), ("mujoco", 400)])
def test_hull_at_rest_is_carried_by_the_current_paper_corrected(fluid, duration):
    plant = _plant("mujoco-6dof", fluid, STEADY)
    plant.reset(np.zeros(4), np.zeros(4))
    for k in range(duration):
        plant.advance(float(k), np.zeros(2), 1000, 0.001)
    gap = np.abs(_world_velocity(plant) - [VC[0], VC[1], 0.0]).max()
    assert gap < 1e-3, gap


# --- plumbing -----------------------------------------------------------------------------------


def test_current_reaches_the_callback_and_the_native_wind_per_physics_step():
    sc = Scenario(name="current-test", duration_s=0.01, current=CURRENT)
    rows = sc.current_samples()
    plant = make_plant("mujoco-6dof", V, sc, fluid="mujoco")
    np.testing.assert_array_equal(plant.params[hy.P_CUR:hy.P_CUR + 2], rows[0])
    np.testing.assert_array_equal(plant.model.opt.wind, [rows[0, 0], rows[0, 1], 0.0])
    plant.advance(0.004, np.zeros(2), 3, 0.001)  # steps 4, 5, 6
    np.testing.assert_array_equal(plant.params[hy.P_CUR:hy.P_CUR + 2], rows[6])
    np.testing.assert_array_equal(plant.model.opt.wind, [rows[6, 0], rows[6, 1], 0.0])
    plant.advance(0.5, np.zeros(2), 2, 0.001)  # past the table: the last row is held
    np.testing.assert_array_equal(plant.params[hy.P_CUR:hy.P_CUR + 2], rows[-1])
    paper = make_plant("mujoco-6dof", V, sc)
    paper.advance(0.0, np.zeros(2), 1, 0.001)
    assert np.array_equal(paper.model.opt.wind, np.zeros(3))  # the paper forces use P_CUR only
    assert isinstance(paper.model, mujoco.MjModel)


def test_still_water_leaves_the_parameter_vector_at_zero_current():
    plant = make_plant("mujoco-4dof", V, PAPER_SCENARIOS["paper-s2"])
    plant.advance(0.0, np.array([10.0, -5.0]), 5, 0.001)
    assert np.array_equal(plant.params[hy.P_CUR:hy.P_CUR + 2], np.zeros(2))
    assert plant.current.shape == (1, 2)
