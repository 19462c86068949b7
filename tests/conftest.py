"""Shared fixtures: short scenarios and run specs built from the presets."""

from __future__ import annotations

import os
from dataclasses import replace

import pytest

os.environ.setdefault("MUJOCO_GL", "disable")

from auv_mujoco import params as P  # noqa: E402
from auv_mujoco.runner import RunSpec  # noqa: E402
from auv_mujoco.scenarios import PAPER_SCENARIOS, Scenario  # noqa: E402


def short(name: str, duration_s: float = 5.0) -> Scenario:
    """A paper scenario cut to ``duration_s``."""
    return replace(PAPER_SCENARIOS[name], duration_s=duration_s)


def make_spec(scenario: Scenario, vehicle: str = "paper-corrected", gains: str = "paper-text",
              observer: str = "paper-corrected", controller: str = "adaptive-hsmc") -> RunSpec:
    return RunSpec(scenario=scenario, vehicle=P.VEHICLE_PRESETS[vehicle], gains=P.GAIN_PRESETS[gains],
                   observer=P.OBSERVER_PRESETS[observer], controller=controller)


@pytest.fixture
def corrected() -> P.VehicleParams:
    return P.PAPER_CORRECTED_VEHICLE
