"""One experiment end to end: simulate a :class:`RunSpec`, compute metrics, write the run directory.

A run directory holds ``trajectory.npz`` (sampled every ``scenario.sample_dt_s``),
``config.json`` (the fully resolved configuration, seed, errata in force, package versions,
git revision) and ``metrics.json`` (computed from the full-rate trajectory).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from auv_mujoco import params as P
from auv_mujoco.atomic import write_json
from auv_mujoco.errata import errata_in_force
from auv_mujoco.metrics import clean_json, compute_metrics
from auv_mujoco.provenance import git_revision, package_versions
from auv_mujoco.runner import RunSpec, run
from auv_mujoco.trajectory import Trajectory


@dataclass
class RunResult:
    """A finished run: its trajectory (full rate), metrics and wall time."""

    spec: RunSpec
    trajectory: Trajectory
    metrics: dict[str, Any]
    wall_s: float


def execute(spec: RunSpec, *, via_dm_control: bool = False) -> RunResult:
    """Simulate ``spec`` (through the dm-control task if asked) and compute its metrics."""
    start = time.perf_counter()
    trajectory = run(spec, via_dm_control=via_dm_control)
    wall = time.perf_counter() - start
    constant = tuple(r.is_constant for r in spec.scenario.reference)
    metrics = compute_metrics(trajectory, constant)
    return RunResult(spec, trajectory, metrics, wall)


def resolved_config(spec: RunSpec) -> dict[str, Any]:
    """Everything needed to rerun ``spec``, with provenance."""
    return clean_json({
        "scenario": spec.scenario.to_dict(),
        "vehicle": P.to_dict(spec.vehicle),
        "nominal_vehicle": None if spec.nominal_vehicle is None else P.to_dict(spec.nominal_vehicle),
        "gains": P.to_dict(spec.gains),
        "observer": P.to_dict(spec.observer),
        "controller": spec.controller,
        "pid_gains": P.to_dict(spec.pid_gains) if spec.controller == "pid" else None,
        "smc_gains": P.to_dict(spec.smc_gains) if spec.controller == "smc" else None,
        "plant": spec.plant,
        "plant_options": {k: repr(v) for k, v in spec.plant_options.items()},
        "seed": spec.scenario.seed,
        "sources": dict(spec.sources),
        "errata_in_force": errata_in_force(spec),
        "versions": package_versions(),
        "git_revision": git_revision(),
    })


def write_run(directory: Path, result: RunResult, *, recording: Path | None = None,
              figures: bool = False) -> None:
    """Write the files of a run into an existing directory (each atomically).

    Always ``trajectory.npz``, ``metrics.json``, ``config.json``; with ``recording`` the Rerun
    recording of the stored samples at that path; with ``figures`` the per-run figures in
    ``directory/figures``.
    """
    sampled = result.trajectory.sampled(result.spec.scenario.sample_every)
    config = resolved_config(result.spec)
    sampled.save_npz(directory / "trajectory.npz")
    write_json(directory / "metrics.json", result.metrics)
    if recording is not None:
        from auv_mujoco.recording import record_run

        record_run(recording, sampled, config)
    if figures:
        from auv_mujoco.figures import run_figures

        run_figures(directory / "figures", sampled, result.metrics, run_title(result.spec), config=config)
    write_json(directory / "config.json", config)


def run_title(spec: RunSpec) -> str:
    """A short title: scenario, controller, plant and the preset names."""
    src = {k: v.removeprefix("preset:").removeprefix("file:") for k, v in spec.sources.items()}
    return (f"{spec.scenario.name}, {spec.controller} on {spec.plant}, "
            f"{src.get('vehicle', '?')}/{src.get('gains', '?')}")
