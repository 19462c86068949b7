"""Build the MuJoCo glider from any :class:`VehicleParams` through ``MjSpec`` (no XML strings).

The MJCF files in ``models/`` carry the structure (bodies, joints, sites, actuators, sensors,
keyframes); this module writes the numbers derived from the parameters into the spec and
compiles it. Every derivation is in ``models/README.md``:

===========================  ==================================================  =========
model element                value                                                unit
===========================  ==================================================  =========
body mass, ``ipos``          ``m``, ``(x_g, y_g, 0)``                              kg, m
inertia about the CG         ``diag(m (2 b^2)/5, I_cg, I_cg)``,                     kg m^2
                             ``I_cg = I_z - m (x_g^2 + y_g^2)``
hull (ellipsoid)             semi-axes ``(f b, b, b)``, volume ``B / (rho g)``      m
hull / CoB position          ``(x_g, y_g, BG)``                                     m
armature (4-DOF)             x, y: ``min(X_udot, Y_vdot)``; z: ``Z_wdot``;         kg, kg m^2
                             yaw: ``N_rdot`` (each clipped at 0); 6-DOF: 0
actuator ``ctrlrange``       ``+-tau_max``                                          N
===========================  ==================================================  =========

A parameter set that MuJoCo cannot represent raises :class:`UnrepresentableParams`.

The parameter vector leaves the ocean current (``hy.P_CUR``) at zero, still water; the plants
write the scenario's current there (and, for ``fluid="mujoco"``, into ``model.opt.wind``) per
physics step (:func:`auv_mujoco.hydrodynamics.advance_plant`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, NamedTuple

import mujoco
import numpy as np

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.errors import ConfigError, UnrepresentableParams
from auv_mujoco.model4dof import mass_matrix
from auv_mujoco.params import VehicleParams

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
SCENES = {"4dof": MODELS_DIR / "scene_4dof.xml", "6dof": MODELS_DIR / "scene_6dof.xml"}
GRAVITY = 9.81  # m/s^2, the scenes' <option gravity>

#: names resolved once by the plants (STYLE 3)
BODY, HULL, COB_SITE = "glider/body", "glider/hull", "glider/cob"
ACTUATORS = ("glider/surge", "glider/sway")
JOINTS_4DOF = ("x", "y", "z", "yaw")
JOINT_6DOF = "root"
#: pinned model sizes (nq, nv, nu) per scene
SIZES = {"4dof": (4, 4, 2), "6dof": (7, 6, 2)}


def _o(default: float, unit: str, source: str) -> Any:
    return field(default=default, metadata={"unit": unit, "source": source})


@dataclass(frozen=True, kw_only=True)
class GliderOptions:
    """Modelling choices of the MuJoCo glider that the paper does not give (models/README.md)."""

    fluid: str = field(default="paper", metadata={
        "unit": "-", "source": "paper: eq. (5)-(6) forces; mujoco: ellipsoid fluid model"})
    water_density_kg_m3: float = _o(1025.0, "kg/m^3", "sea water (not in the paper)")
    water_viscosity_pa_s: float = _o(1.08e-3, "Pa s", "sea water, 15 C; fluid='mujoco' only")
    fineness_ratio: float = _o(7.0, "-", "hull length / diameter, typical glider (README)")
    bg_m: float = _o(0.02, "m", "CoB above CG = metacentric height when submerged (README)")
    buoyancy_ratio: float = _o(1.0, "-", "B / (m g); 1 = neutral, as the paper's heave row implies")
    tau_max_n: float = _o(5000.0, "N", "actuator ctrlrange; > max |tau| of paper-s1..s3 (1872 N)")
    roll_added_inertia_kgm2: float = _o(0.0, "kg m^2", "K_pdot (6-DOF, fluid='paper')")
    pitch_added_inertia_kgm2: float = _o(0.0, "kg m^2", "M_qdot (6-DOF, fluid='paper')")
    roll_pitch_damping_ratio: float = _o(0.1, "-", "zeta of K_p, M_q (6-DOF, fluid='paper')")

    def __post_init__(self) -> None:
        if self.fluid not in ("paper", "mujoco"):
            raise ConfigError(f"fluid must be 'paper' or 'mujoco', got {self.fluid!r}")
        for f in fields(self):
            if f.name == "fluid":
                continue
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise ConfigError(f"{f.name} must be a finite number, got {value!r}")
            positive = f.name in ("water_density_kg_m3", "fineness_ratio", "tau_max_n",
                                  "buoyancy_ratio")
            if (positive and value <= 0.0) or value < 0.0:
                raise ConfigError(f"{f.name} must be {'positive' if positive else 'non-negative'}, "
                                  f"got {value!r}")


class GliderBuild(NamedTuple):
    """A compiled glider and what the hydrodynamic callback needs to know about it."""

    model: mujoco.MjModel
    scene: str
    params: np.ndarray  # (hy.P_SIZE,) the callback's parameter vector
    added_mass: np.ndarray  # (6, 6) M_A at the body origin, body frame [u v w p q r]
    armature: np.ndarray  # (nv,)
    options: GliderOptions


def representability(vehicle: VehicleParams) -> list[str]:
    """Reasons why a MuJoCo plant cannot represent ``vehicle`` (empty when it can)."""
    p = vehicle
    reasons = []
    i_cg = p.inertia_z_kgm2 - p.mass_kg * (p.x_g_m**2 + p.y_g_m**2)
    if not i_cg > 0.0:
        reasons.append(
            f"yaw inertia about the centre of gravity I_z - m (x_g^2 + y_g^2) = {i_cg:.6g} "
            f"kg m^2 is not positive (I_z = {p.inertia_z_kgm2:g}); MuJoCo needs positive inertia"
        )
    for a, b, na, nb in ((p.X_wdot, p.Z_udot, "X_wdot", "Z_udot"),
                         (p.Y_rdot, p.N_vdot, "Y_rdot", "N_vdot")):
        if not math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0):
            reasons.append(f"added mass is not symmetric ({na} = {a:g} != {nb} = {b:g}); "
                           "a physical inertia matrix is symmetric")
    mass = mass_matrix(p)
    if np.allclose(mass, mass.T, rtol=1e-12, atol=0.0):
        eig = np.linalg.eigvalsh(mass)
        if not eig.min() > 0.0:
            reasons.append(f"M of eq. (4) is not positive definite (eigenvalues {np.round(eig, 6)})")
    return reasons


def added_mass_6(vehicle: VehicleParams, options: GliderOptions) -> np.ndarray:
    """Paper's added mass (the ``M - M_RB`` of eq. 4) embedded in 6-DOF, plus K_pdot, M_qdot."""
    p = vehicle
    ma = np.zeros((6, 6))
    idx = (0, 1, 2, 5)
    m4 = np.array([
        [p.X_udot, 0.0, p.X_wdot, 0.0],
        [0.0, p.Y_vdot, 0.0, p.Y_rdot],
        [p.Z_udot, 0.0, p.Z_wdot, 0.0],
        [0.0, p.N_vdot, 0.0, p.N_rdot],
    ])
    for a, i in enumerate(idx):
        for b, j in enumerate(idx):
            ma[i, j] = m4[a, b]
    ma[3, 3] = options.roll_added_inertia_kgm2
    ma[4, 4] = options.pitch_added_inertia_kgm2
    return ma


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def hull_semi_axes(vehicle: VehicleParams, options: GliderOptions) -> tuple[float, float]:
    """(a, b): prolate ellipsoid of volume ``buoyancy_ratio m / rho`` and ratio ``a / b = f``."""
    volume = options.buoyancy_ratio * vehicle.mass_kg / options.water_density_kg_m3
    b = (3.0 * volume / (4.0 * math.pi * options.fineness_ratio)) ** (1.0 / 3.0)
    return options.fineness_ratio * b, b


def build_glider(vehicle: VehicleParams, scene: str, *, options: GliderOptions | None = None,
                 timestep: float = 0.001, disturbance: np.ndarray | None = None,
                 disturbance_body: bool = True, plant_name: str | None = None) -> GliderBuild:
    """Compile ``scene`` ("4dof" or "6dof") for ``vehicle``; see the module table.

    Raises :class:`UnrepresentableParams` (before touching MuJoCo) when the vehicle cannot be
    represented, ``ValueError`` for an unknown scene or a non-positive time step.
    """
    if scene not in SCENES:
        raise ValueError(f"unknown scene {scene!r}: expected one of {', '.join(SCENES)}")
    if not (math.isfinite(timestep) and timestep > 0.0):
        raise ValueError(f"timestep must be positive, got {timestep!r}")
    opts = options or GliderOptions()
    reasons = representability(vehicle)
    if reasons:
        raise UnrepresentableParams(plant_name or f"mujoco-{scene}", reasons)
    p = vehicle
    m = p.mass_kg
    xg, yg = p.x_g_m, p.y_g_m
    i_cg = p.inertia_z_kgm2 - m * (xg**2 + yg**2)
    a, b = hull_semi_axes(p, opts)
    i_roll = m * (2.0 * b * b) / 5.0
    native = opts.fluid == "mujoco"

    spec = mujoco.MjSpec.from_file(str(SCENES[scene]))
    spec.option.timestep = timestep
    spec.option.density = opts.water_density_kg_m3 if native else 0.0
    spec.option.viscosity = opts.water_viscosity_pa_s if native else 0.0
    body = spec.body(BODY)
    body.mass = m
    body.ipos = [xg, yg, 0.0]
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.inertia = [i_roll, i_cg, i_cg]
    cob = np.array([xg, yg, opts.bg_m])
    hull = spec.geom(HULL)
    hull.size = [a, b, b]
    hull.pos = cob
    hull.fluid_ellipsoid = 1.0 if native else 0.0
    spec.site(COB_SITE).pos = cob
    for name in ACTUATORS:
        spec.actuator(name).ctrlrange = [-opts.tau_max_n, opts.tau_max_n]
    if scene == "4dof" and not native:
        armature = np.array([max(min(p.X_udot, p.Y_vdot), 0.0), max(min(p.X_udot, p.Y_vdot), 0.0),
                             max(p.Z_wdot, 0.0), max(p.N_rdot, 0.0)])
        for name, value in zip(JOINTS_4DOF, armature, strict=True):
            spec.joint(name).armature = float(value)
    elif scene == "4dof":
        armature = np.zeros(4)
        for name in JOINTS_4DOF:
            spec.joint(name).armature = 0.0
    else:
        armature = np.zeros(6)
        spec.joint(JOINT_6DOF).armature = 0.0
    try:
        model = spec.compile()
    except ValueError as exc:  # MuJoCo's compiler rejects what the checks above missed
        raise UnrepresentableParams(plant_name or f"mujoco-{scene}", [str(exc)]) from None
    if (model.nq, model.nv, model.nu) != SIZES[scene]:
        raise RuntimeError(f"{SCENES[scene]}: sizes {(model.nq, model.nv, model.nu)} "
                           f"!= pinned {SIZES[scene]}")

    if native:
        gid = model.geom(HULL).id
        vm = model.geom_fluid[gid, 6:12] * opts.water_density_kg_m3
        transport = np.eye(6)
        transport[0:3, 3:6] = -_skew(cob)  # hull-centre twist = H (origin twist)
        ma = transport.T @ np.diag(vm) @ transport
    else:
        ma = added_mass_6(p, opts)
    weight = m * GRAVITY
    zeta = opts.roll_pitch_damping_ratio
    k_rest = weight * opts.bg_m
    k_p = 2.0 * zeta * math.sqrt(k_rest * (i_roll + ma[3, 3]))
    m_q = 2.0 * zeta * math.sqrt(k_rest * (i_cg + ma[4, 4]))

    par = np.zeros(hy.P_SIZE)
    par[hy.P_KIND] = hy.KIND4 if scene == "4dof" else hy.KIND6
    par[hy.P_NATIVE] = 1.0 if native else 0.0
    par[hy.P_B] = opts.buoyancy_ratio * weight
    par[hy.P_RB:hy.P_RB + 3] = cob
    par[hy.P_MA:hy.P_MA + 36] = ma.ravel()
    par[hy.P_DAMP:hy.P_DAMP + 11] = [p.X_u, p.X_uu, p.Y_v, p.Y_vv, p.Z_w, p.Z_ww, p.Z_0,
                                     p.N_r, p.N_rr, k_p, m_q]
    if disturbance is not None:
        par[hy.P_DIST:hy.P_DIST + 6] = np.asarray(disturbance, dtype=float).reshape(6)
    par[hy.P_DIST_BODY] = 1.0 if disturbance_body else 0.0
    par[hy.P_ARM:hy.P_ARM + armature.size] = armature
    par[hy.P_CUR:hy.P_CUR + 2] = 0.0  # still water until a plant sets the step's current
    return GliderBuild(model=model, scene=scene, params=par, added_mass=ma, armature=armature,
                       options=opts)
