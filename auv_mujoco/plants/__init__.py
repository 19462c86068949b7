"""Plants: the vehicle models a controller can be closed around.

``analytic`` is the paper's own 4-DOF model (:mod:`auv_mujoco.plants.analytic`). MuJoCo
plants are imported only when asked for, so the analytic path never imports MuJoCo.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from auv_mujoco.errors import ConfigError

if TYPE_CHECKING:
    from auv_mujoco.params import VehicleParams
    from auv_mujoco.plants.base import Plant
    from auv_mujoco.scenarios import Scenario

#: plant name -> "module:factory"; a factory is ``f(vehicle, scenario, **options) -> Plant``.
PLANT_FACTORIES: dict[str, str] = {
    "analytic": "auv_mujoco.plants.analytic:AnalyticPlant",
    "mujoco-4dof": "auv_mujoco.plants.mujoco4dof:Mujoco4DofPlant",
    "mujoco-6dof": "auv_mujoco.plants.mujoco6dof:Mujoco6DofPlant",
}


def make_plant(name: str, vehicle: VehicleParams, scenario: Scenario, **options: object) -> Plant:
    """Build the plant called ``name``; raises :class:`ConfigError` for an unknown name."""
    if name not in PLANT_FACTORIES:
        raise ConfigError(f"unknown plant '{name}': expected one of {', '.join(PLANT_FACTORIES)}")
    module_name, attr = PLANT_FACTORIES[name].split(":")
    factory = getattr(importlib.import_module(module_name), attr)
    plant: Plant = factory(vehicle, scenario, **options)
    return plant
