"""The independent plant ``mujoco-6dof``: closed-form checks (rest, roll period, terminal speed)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from auv_mujoco.mujoco_model import UnrepresentableParams
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE, PAPER_PRINTED_VEHICLE
from auv_mujoco.plants import PLANT_FACTORIES, make_plant
from auv_mujoco.plants.mujoco6dof import Mujoco6DofPlant
from auv_mujoco.scenarios import PAPER_SCENARIOS

V = PAPER_CORRECTED_VEHICLE
S1 = PAPER_SCENARIOS["paper-s1"]
G = 9.81
#: a hull with its centre of gravity at the body origin (pure roll about the origin)
CENTRED = replace(V, x_g_m=0.0, y_g_m=0.0, inertia_z_kgm2=3.07)


def test_registered_with_pinned_sizes():
    assert PLANT_FACTORIES["mujoco-6dof"] == "auv_mujoco.plants.mujoco6dof:Mujoco6DofPlant"
    plant = make_plant("mujoco-6dof", V, S1)
    assert (plant.model.nq, plant.model.nv, plant.model.nu) == (7, 6, 2)
    assert set(plant.extra_channels()) == {"roll", "pitch"}


@pytest.mark.parametrize("fluid", ["paper", "mujoco"])
def test_neutral_hull_at_rest_stays_at_rest(fluid):
    plant = Mujoco6DofPlant(V, S1, fluid=fluid)  # CG offset (0.5, 0.5, 0), CoB 0.02 m above
    plant.advance(0.0, np.zeros(2), 60_000, 0.001)
    drift = np.abs(plant.data.qpos[0:3]).max()
    assert drift < 1e-6, drift
    assert abs(plant.extra_channels()["roll"]) < 1e-9
    assert abs(plant.extra_channels()["pitch"]) < 1e-9
    assert plant.warnings() == {}


def test_heavy_hull_sinks_at_the_damping_law_speed():
    """Buoyancy is really applied: with B = 0.99 W the hull sinks, terminal w from Z_w."""
    plant = Mujoco6DofPlant(CENTRED, S1, buoyancy_ratio=0.99)
    plant.advance(0.0, np.zeros(2), 60_000, 0.001)  # 15 time constants (m + Z_wdot) / Z_w
    net = 0.01 * CENTRED.mass_kg * G
    # Z_w w + Z_ww |w| w = -net  (Z_ww = 1.15e-6 is negligible but kept)
    a, b = CENTRED.Z_ww, CENTRED.Z_w
    w_expected = -(-b + math.sqrt(b * b + 4 * a * net)) / (2 * a)
    assert plant.nu()[2] == pytest.approx(w_expected, rel=1e-3)


@pytest.mark.parametrize("added", [0.0, 0.0535])
def test_roll_period_from_metacentric_height_and_added_inertia(added):
    bg = 0.02
    plant = Mujoco6DofPlant(CENTRED, S1, bg_m=bg, roll_added_inertia_kgm2=added,
                            roll_pitch_damping_ratio=0.0)
    i_roll = plant.model.body_inertia[plant.model.body("glider/body").id][0]
    expected = 2.0 * math.pi * math.sqrt((i_roll + added) / (CENTRED.mass_kg * G * bg))
    phi0 = 0.05
    plant.data.qpos[3:7] = [math.cos(phi0 / 2), math.sin(phi0 / 2), 0.0, 0.0]
    dt, n = 0.001, 8_000
    roll = np.zeros(n)
    for k in range(n):
        plant.advance(k * dt, np.zeros(2), 1, dt)
        roll[k] = plant.extra_channels()["roll"]
    t = (np.arange(n) + 1) * dt
    up = np.flatnonzero((roll[:-1] < 0.0) & (roll[1:] >= 0.0))
    # linear interpolation of the upward zero crossings
    tz = t[up] - roll[up + 1] * dt / (roll[up + 1] - roll[up])
    period = float(np.mean(np.diff(tz)))
    assert len(tz) >= 4
    assert abs(period / expected - 1.0) < 0.01, (period, expected)  # issue asks 5 %
    assert roll.max() == pytest.approx(phi0, rel=1e-3)  # undamped


def test_terminal_surge_speed_matches_the_damping_law():
    force = 10.0
    plant = Mujoco6DofPlant(CENTRED, S1)
    plant.advance(0.0, np.array([force, 0.0]), 60_000, 0.001)
    a, b = CENTRED.X_uu, CENTRED.X_u  # X_u u + X_uu |u| u = X
    u_expected = (-b + math.sqrt(b * b + 4 * a * force)) / (2 * a)
    assert plant.nu()[0] == pytest.approx(u_expected, rel=0.01)
    assert plant.nu()[0] == pytest.approx(u_expected, rel=1e-4)  # in fact much closer
    # the Munk moment Z_udot u^2 pitches it: m g BG sin(theta) = Z_udot u^2 at equilibrium
    theta = math.asin(CENTRED.Z_udot * u_expected**2 / (CENTRED.mass_kg * G * 0.02))
    assert abs(plant.extra_channels()["pitch"]) == pytest.approx(theta, rel=1e-2)


def test_projection_and_continuous_yaw():
    plant = Mujoco6DofPlant(CENTRED, S1)
    plant.reset(np.array([1.0, -2.0, -3.0, 3.0]), np.array([0.2, 0.1, 0.0, 0.5]))
    np.testing.assert_allclose(plant.eta(), [1.0, -2.0, -3.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(plant.nu(), [0.2, 0.1, 0.0, 0.5], atol=1e-12)
    plant.advance(0.0, np.zeros(2), 3000, 0.001)  # yaw passes pi: psi must not wrap
    assert plant.eta()[3] > math.pi


def test_same_inputs_bit_identical():
    runs = []
    for _ in range(2):
        plant = Mujoco6DofPlant(V, PAPER_SCENARIOS["paper-s2"])
        for k in range(2000):
            plant.advance(k * 0.001, np.array([30.0 * math.sin(k * 1e-3), 10.0]), 1, 0.001)
        runs.append(plant.data.qpos.copy())
    assert np.array_equal(runs[0], runs[1])


def test_printed_vehicle_unrepresentable():
    with pytest.raises(UnrepresentableParams) as info:
        make_plant("mujoco-6dof", PAPER_PRINTED_VEHICLE, S1)
    assert info.value.plant == "mujoco-6dof"
