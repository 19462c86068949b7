"""Shared fixtures: short scenarios and run specs built from the presets."""

from __future__ import annotations

import gc
import os
import sys
from dataclasses import replace

import pytest

os.environ.setdefault("MUJOCO_GL", "disable")

from pathlib import Path  # noqa: E402

from auv_mujoco import params as P  # noqa: E402
from auv_mujoco import reproduce  # noqa: E402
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


def make_mini_reproduce(out: Path, scenarios: tuple[str, ...] = ("paper-s1",),
                        plants: tuple[str, ...] = ("analytic",), duration_s: float = 5.0) -> dict:
    """A reproduce output directory of shortened runs (claims.json, audit.json, runs/*)."""
    jobs = [replace(j, spec=replace(j.spec, scenario=replace(j.spec.scenario, duration_s=duration_s)))
            for j in reproduce.jobs(plants) if j.spec.scenario.name in scenarios]
    return reproduce.run_reproduce(out, only=jobs, workers=1, progress=False, artifacts=False)


#: The one MuJoCo warning a test may provoke on purpose (it requests ``provoked_mujoco_warning``).
PROVOKED_WARNING = "mjWARN_BADQVEL"


@pytest.fixture
def provoked_mujoco_warning() -> str:
    """Marks a test that makes MuJoCo warn on purpose: the check below expects that one warning."""
    return PROVOKED_WARNING


@pytest.fixture(autouse=True)
def _no_hook_leak_no_mujoco_warnings(request: pytest.FixtureRequest):
    """Every test: the passive callback is restored and MuJoCo raised no warning (STYLE 4, 8).

    Checked only once the MuJoCo hydrodynamics are loaded (analytic-only tests never load them).
    """
    hy = sys.modules.get("auv_mujoco.hydrodynamics")
    before = hy.hook_state() if hy else None
    seen = len(hy.warnings_seen()) if hy else 0
    yield
    hy = sys.modules.get("auv_mujoco.hydrodynamics")
    if hy is None:
        return
    if before is not None:
        assert hy.hook_state() == before
    gc.collect()  # warnings of released MjData are kept by hydrodynamics' registry
    new = hy.warnings_seen()[seen:]
    if "provoked_mujoco_warning" in request.fixturenames:
        assert [set(c) for c in new] == [{PROVOKED_WARNING}]
    else:
        assert new == []
