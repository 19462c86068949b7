"""The matched plant ``mujoco-4dof`` against the analytic model (acceptance of issue 3)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from auv_mujoco import crossval as cv
from auv_mujoco import hydrodynamics as hy
from auv_mujoco.model4dof import heave_invariant
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE
from auv_mujoco.plants import PLANT_FACTORIES, make_plant
from auv_mujoco.plants.mujoco4dof import Mujoco4DofPlant
from auv_mujoco.scenarios import PAPER_SCENARIOS

V = PAPER_CORRECTED_VEHICLE


def _open(scenario_name, duration=60.0, control_dt=0.001, physics_dt=0.001):
    sc = cv._open_scenario(PAPER_SCENARIOS[scenario_name], duration, control_dt, physics_dt)
    return sc, cv.open_loop_tau(np.arange(sc.n_control_steps) * control_dt)


def test_registered_under_its_name():
    assert PLANT_FACTORIES["mujoco-4dof"] == "auv_mujoco.plants.mujoco4dof:Mujoco4DofPlant"
    plant = make_plant("mujoco-4dof", V, PAPER_SCENARIOS["paper-s1"])
    assert isinstance(plant, Mujoco4DofPlant)
    assert (plant.model.nq, plant.model.nv, plant.model.nu) == (4, 4, 2)


@pytest.mark.parametrize("scenario_name", ["paper-s1", "paper-s2"])
def test_open_loop_agrees_with_analytic_within_1em6(scenario_name):
    """60 s of steps, sinusoids and chirps on both channels (paper-s2 adds the disturbance)."""
    sc, tau = _open(scenario_name)
    ref = cv.open_loop("analytic", V, sc, tau)
    run = cv.open_loop("mujoco-4dof", V, sc, tau)
    err = np.abs(run["x"] - ref["x"])
    assert np.max(np.abs(ref["x"][:, 0:2])) > 10.0  # the input moves the vehicle for real
    assert err[:, 0:3].max() < 1e-6, err[:, 0:3].max()
    assert err[:, 3].max() < 1e-6, err[:, 3].max()
    assert err[:, 4:8].max() < 1e-6
    # heave-work integral (trapezoid here, RK4 there) agrees too
    np.testing.assert_allclose(run["heave_work"], ref["heave_work"], rtol=0, atol=1e-9)


def test_error_shrinks_with_the_step():
    errs = []
    for h in (0.004, 0.002, 0.001):
        sc, tau = _open("paper-s1", duration=20.0, control_dt=0.004, physics_dt=h)
        a = cv.open_loop("analytic", V, sc, tau)["x"]
        m = cv.open_loop("mujoco-4dof", V, sc, tau)["x"]
        errs.append(np.abs(m[:, 0:4] - a[:, 0:4]).max())
    assert errs[0] > 4.0 * errs[1] > 16.0 * errs[2], errs  # RK4 in two coordinate sets: ~h^4


def test_heave_invariant_holds_on_the_matched_plant():
    sc, tau = _open("paper-s1", duration=30.0)
    run = cv.open_loop("mujoco-4dof", V, sc, tau)
    x = run["x"]
    phi = heave_invariant(V, x[:, 2], x[:, 4], x[:, 6], run["heave_work"])
    assert np.max(np.abs(x[:, 2])) > 1e-3  # heave is excited through Z_udot
    assert np.max(np.abs(phi - phi[0])) < 1e-9


def test_same_inputs_give_bit_identical_trajectories():
    sc, tau = _open("paper-s2", duration=5.0)
    a = cv.open_loop("mujoco-4dof", V, sc, tau)["x"]
    b = cv.open_loop("mujoco-4dof", V, sc, tau)["x"]
    assert np.array_equal(a, b)


def test_zero_warnings_and_clean_state():
    sc, tau = _open("paper-s2", duration=5.0)
    plant = Mujoco4DofPlant(V, sc)
    for k in range(tau.shape[0]):
        plant.advance(k * 0.001, tau[k], 1, 0.001)
    assert plant.warnings() == {}
    assert np.all(np.isfinite(plant.x))


def test_actuator_range_clamps_and_is_reported_by_the_model():
    sc = PAPER_SCENARIOS["paper-s1"]
    plant = Mujoco4DofPlant(V, sc, tau_max_n=10.0)
    plant.advance(0.0, np.array([1e4, 0.0]), 100, 0.001)
    free = Mujoco4DofPlant(V, sc)
    free.advance(0.0, np.array([10.0, 0.0]), 100, 0.001)
    np.testing.assert_array_equal(plant.eta(), free.eta())
    assert plant.data.ctrl[0] == 1e4  # the command is kept; MuJoCo clamps the force
    assert plant.data.actuator_force[0] == 10.0


def test_callback_is_scoped_and_has_no_side_effects():
    sc = PAPER_SCENARIOS["paper-s2"]
    plant = Mujoco4DofPlant(V, sc)
    plant.reset(np.array([1.0, 2.0, -1.0, 0.3]), np.array([0.5, -0.2, 0.1, 0.05]))
    m, d = plant.model, plant.data
    with hy.passive_forces():
        assert mujoco.get_mjcb_passive() is hy.PASSIVE_CALLBACK
        mujoco.mj_forward(m, d)
        first = d.qacc.copy()
        mujoco.mj_forward(m, d)  # fires again: same result, nothing accumulated
        assert np.array_equal(d.qacc, first)
    assert mujoco.get_mjcb_passive() is None
    # the callback's qacc equals the analytic model's acceleration (eq. 2, mapped by J)
    from auv_mujoco.model4dof import full_acceleration, model_arrays
    from auv_mujoco.signals import disturbance_force

    nu = plant.nu().copy()
    dx, dy = disturbance_force(sc.disturbance_table(), True, 0.0, 0.3)
    nud = np.zeros(4)
    full_acceleration(model_arrays(V), nu, dx, dy, np.zeros(12), nud)
    c, s, r = np.cos(0.3), np.sin(0.3), nu[3]
    xdd = c * (nud[0] - r * nu[1]) - s * (nud[1] + r * nu[0])
    np.testing.assert_allclose(first[0], xdd, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(first[3], nud[3], rtol=1e-12, atol=1e-12)
    # an unbound model is untouched by the installed callback
    other = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint type='slide'/><geom size='.1'/></body></worldbody></mujoco>")
    od = mujoco.MjData(other)
    od.qvel[0] = 1.0
    with hy.passive_forces():
        mujoco.mj_forward(other, od)
    assert od.qfrc_passive[0] == 0.0


def test_callback_restored_after_an_exception():
    before = mujoco.get_mjcb_passive()
    with pytest.raises(RuntimeError, match="boom"):
        with hy.passive_forces():
            raise RuntimeError("boom")
    assert mujoco.get_mjcb_passive() is before


def test_binding_released_with_the_plant():
    import gc

    n0 = hy.bound_count()
    plant = Mujoco4DofPlant(V, PAPER_SCENARIOS["paper-s1"])
    assert hy.bound_count() == n0 + 1
    del plant
    gc.collect()
    assert hy.bound_count() == n0


def test_dt_must_be_positive():
    plant = Mujoco4DofPlant(V, PAPER_SCENARIOS["paper-s1"])
    with pytest.raises(ValueError, match="dt"):
        plant.advance(0.0, np.zeros(2), 1, 0.0)


def test_disturbance_matches_analytic_plant():
    sc = PAPER_SCENARIOS["paper-s2"]
    m = Mujoco4DofPlant(V, sc)
    a = make_plant("analytic", V, sc)
    for t in (0.0, 50.0, 123.4):
        np.testing.assert_allclose(m.disturbance(t), a.disturbance(t), rtol=1e-15, atol=1e-15)


def test_closed_loop_paper_s1_within_1em3_over_200_s():
    from dataclasses import replace

    from auv_mujoco.params import GAIN_PRESETS, OBSERVER_PRESETS
    from auv_mujoco.runner import RunSpec, run

    spec = RunSpec(scenario=PAPER_SCENARIOS["paper-s1"], vehicle=V, gains=GAIN_PRESETS["paper-text"],
                   observer=OBSERVER_PRESETS["paper-corrected"])
    analytic = run(spec)
    matched = run(replace(spec, plant="mujoco-4dof"))
    assert matched.status == "ok" and len(matched.t) == 200_001
    assert np.max(np.abs(analytic.eta[:, 0:2] - 5.0)) > 3.0  # it does move to the targets
    assert np.max(np.abs(matched.eta[:, 0:3] - analytic.eta[:, 0:3])) < 1e-3
    assert np.max(np.abs(matched.eta[:, 3] - analytic.eta[:, 3])) < 1e-3


def test_a_mujoco_warning_is_detected():
    """The per-test warning check is live: a NaN state makes MuJoCo warn, and it is seen."""
    plant = Mujoco4DofPlant(V, PAPER_SCENARIOS["paper-s1"])
    seen = len(hy.warnings_seen())
    plant.data.qvel[0] = np.nan
    plant.advance(0.0, np.zeros(2), 1, 0.001)
    assert plant.warnings() != {}
    assert len(hy.warnings_seen()) > seen
    for i in range(int(mujoco.mjtWarning.mjNWARNING)):  # clean up for the fixture
        plant.data.warning[i].number = 0
