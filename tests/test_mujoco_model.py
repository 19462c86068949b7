"""MJCF files and the MjSpec builder: sizes, names, derived numbers, unrepresentable sets."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.errors import ConfigError
from auv_mujoco.mujoco_model import (
    MODELS_DIR,
    SIZES,
    GliderOptions,
    UnrepresentableParams,
    build_glider,
    representability,
)
from auv_mujoco.params import PAPER_CORRECTED_VEHICLE, PAPER_PRINTED_VEHICLE

V = PAPER_CORRECTED_VEHICLE


@pytest.mark.parametrize("scene", ["4dof", "6dof"])
def test_scene_files_load_with_pinned_sizes(scene):
    model = mujoco.MjModel.from_xml_path(str(MODELS_DIR / f"scene_{scene}.xml"))
    assert (model.nq, model.nv, model.nu) == SIZES[scene]
    built = build_glider(V, scene).model
    assert (built.nq, built.nv, built.nu) == SIZES[scene]


@pytest.mark.parametrize("scene", ["4dof", "6dof"])
def test_all_elements_named(scene):
    model = build_glider(V, scene).model
    kinds = {
        mujoco.mjtObj.mjOBJ_BODY: model.nbody, mujoco.mjtObj.mjOBJ_JOINT: model.njnt,
        mujoco.mjtObj.mjOBJ_GEOM: model.ngeom, mujoco.mjtObj.mjOBJ_SITE: model.nsite,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nu, mujoco.mjtObj.mjOBJ_SENSOR: model.nsensor,
        mujoco.mjtObj.mjOBJ_KEY: model.nkey,
    }
    for obj, n in kinds.items():
        assert n > 0
        for i in range(n):
            assert mujoco.mj_id2name(model, obj, i), f"unnamed {obj.name} {i}"


def test_derived_numbers_from_parameters():
    b = build_glider(V, "4dof")
    m = b.model
    body = m.body("glider/body").id
    assert m.body_mass[body] == pytest.approx(18.5, rel=1e-12)
    np.testing.assert_allclose(m.body_ipos[body], [0.5, 0.5, 0.0], atol=1e-12)
    # I_cg = I_z - m (x_g^2 + y_g^2) = 12.32 - 18.5 * 0.5 = 3.07
    assert m.body_inertia[body][2] == pytest.approx(3.07, rel=1e-12)
    # yaw inertia about the origin seen by the hinge (qM without armature) = I_z
    data = mujoco.MjData(m)
    mujoco.mj_forward(m, data)
    full = np.zeros((4, 4))
    mujoco.mj_fullM(m, data, full)
    assert full[3, 3] - m.dof_armature[3] == pytest.approx(12.32, rel=1e-12)
    assert full[0, 3] == pytest.approx(-18.5 * 0.5, rel=1e-12)  # -m y_g, eq. (4)
    assert full[1, 3] == pytest.approx(18.5 * 0.5, rel=1e-12)  # +m x_g
    a, r, _ = m.geom_size[m.geom("glider/hull").id]
    volume = 4.0 / 3.0 * math.pi * a * r * r
    assert volume == pytest.approx(18.5 / 1025.0, rel=1e-12)  # neutral: V = m / rho
    assert a / r == pytest.approx(7.0, rel=1e-12)
    np.testing.assert_allclose(m.actuator_ctrlrange, [[-5000, 5000], [-5000, 5000]])
    np.testing.assert_allclose(m.dof_armature, [6.83e-6, 6.83e-6, 0.32e-6, 2.15], rtol=1e-12)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert b.params[hy.P_B] == pytest.approx(18.5 * 9.81, rel=1e-15)


def test_any_vehicle_params_builds():
    heavy = replace(V, mass_kg=25.0, inertia_z_kgm2=20.0, x_g_m=0.1, y_g_m=-0.2)
    m = build_glider(heavy, "6dof", options=GliderOptions(tau_max_n=100.0)).model
    body = m.body("glider/body").id
    assert m.body_mass[body] == 25.0
    assert m.body_inertia[body][2] == pytest.approx(20.0 - 25.0 * 0.05)
    np.testing.assert_allclose(m.actuator_ctrlrange[0], [-100.0, 100.0])


def test_printed_vehicle_is_unrepresentable_with_reasons():
    reasons = representability(PAPER_PRINTED_VEHICLE)
    assert any("inertia" in r and "-21.57" in r for r in reasons)
    assert sum("not symmetric" in r for r in reasons) == 2
    with pytest.raises(UnrepresentableParams) as info:
        build_glider(PAPER_PRINTED_VEHICLE, "4dof", plant_name="mujoco-4dof")
    assert info.value.plant == "mujoco-4dof"
    assert isinstance(info.value, ConfigError)
    assert len(info.value.reasons) == 3
    assert representability(V) == []


def test_non_positive_definite_mass_is_unrepresentable():
    bad = replace(V, X_udot=-18.4999, X_wdot=0.0, Z_udot=0.0)
    with pytest.raises(UnrepresentableParams, match="positive definite"):
        build_glider(bad, "4dof")


def test_options_are_validated():
    with pytest.raises(ConfigError, match="fluid"):
        GliderOptions(fluid="water")
    with pytest.raises(ConfigError, match="tau_max_n"):
        GliderOptions(tau_max_n=0.0)
    with pytest.raises(ConfigError, match="bg_m"):
        GliderOptions(bg_m=-1.0)


def test_native_fluid_uses_ellipsoid_and_no_paper_damping():
    b = build_glider(V, "6dof", options=GliderOptions(fluid="mujoco"))
    m = b.model
    hull = m.geom("glider/hull").id
    assert m.geom_fluid[hull, 0] == 1.0
    assert m.opt.density == 1025.0
    assert b.params[hy.P_NATIVE] == 1.0
    # M_A at the hull centre is the ellipsoid's virtual mass times the density
    vm = m.geom_fluid[hull, 6:9] * 1025.0
    np.testing.assert_allclose(np.diag(b.added_mass)[:3], vm, rtol=1e-12)
    paper = build_glider(V, "6dof")
    assert paper.model.opt.density == 0.0  # no inertia-box drag in paper mode
    assert paper.model.geom_fluid[hull, 0] == 0.0
