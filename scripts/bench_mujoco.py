"""Benchmark: paper-s1 (200 s, 1 kHz control) on mujoco-4dof with the adaptive HSMC in the loop,
against stepping the same model bare (same integrator, step and step count, no controller, no
callback). Target (issue 3): closed loop <= 3x bare.

    MUJOCO_GL=disable python scripts/bench_mujoco.py [--plant mujoco-4dof] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

import mujoco
import numpy as np

from auv_mujoco import mujoco_loop
from auv_mujoco.params import GAIN_PRESETS, OBSERVER_PRESETS, PAPER_CORRECTED_VEHICLE
from auv_mujoco.plants import make_plant
from auv_mujoco.runner import RunSpec, run
from auv_mujoco.scenarios import PAPER_SCENARIOS


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plant", default="mujoco-4dof", choices=["mujoco-4dof", "mujoco-6dof"])
    ap.add_argument("--scenario", default="paper-s1")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--stepwise", action="store_true", help="also time runner.run(stepwise=True)")
    ap.add_argument("--json", help="write the timings here")
    args = ap.parse_args()

    sc = PAPER_SCENARIOS[args.scenario]
    spec = RunSpec(scenario=sc, vehicle=PAPER_CORRECTED_VEHICLE, gains=GAIN_PRESETS["paper-text"],
                   observer=OBSERVER_PRESETS["paper-corrected"], plant=args.plant)
    plant = make_plant(args.plant, spec.vehicle, sc)
    n_physics = sc.n_control_steps * sc.n_substeps
    model = plant.model
    data = mujoco.MjData(model)

    mujoco_loop.run_fast(replace(spec, scenario=replace(sc, duration_s=0.01)))  # compile
    bare, loop = [], []
    for _ in range(args.repeat):
        mujoco.mj_resetData(model, data)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, n_physics)
        bare.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        traj = mujoco_loop.run_fast(spec, plant)
        loop.append(time.perf_counter() - t0)
        assert traj.status == "ok", traj.cause
    result = {
        "device": "CPU", "plant": args.plant, "scenario": args.scenario,
        "physics_steps": n_physics, "integrator": mujoco.mjtIntegrator(model.opt.integrator).name,
        "timestep_s": model.opt.timestep,
        "bare_s": min(bare), "closed_loop_s": min(loop), "ratio": min(loop) / min(bare),
        "bare_us_per_step": min(bare) / n_physics * 1e6,
        "closed_loop_us_per_step": min(loop) / n_physics * 1e6,
        "final_eta": [float(v) for v in traj.eta[-1]],
    }
    if args.stepwise:
        t0 = time.perf_counter()
        run(spec, stepwise=True)
        result["stepwise_s"] = time.perf_counter() - t0
        result["stepwise_ratio"] = result["stepwise_s"] / result["bare_s"]
    print(json.dumps(result, indent=2))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(result, fh, indent=2)
    assert np.isfinite(result["ratio"])


if __name__ == "__main__":
    main()
