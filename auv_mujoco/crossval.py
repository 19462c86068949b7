"""Cross-validation of the analytic plant against the MuJoCo plants (``auv-testbed crossval``).

=====  ==========================================================================  ==========
part   what                                                                         asserted
=====  ==========================================================================  ==========
(a)    open loop: the same prescribed tau(t) (steps, sinusoids, a chirp on both     yes (tests)
       channels) on ``analytic`` and ``mujoco-4dof``; per-DOF max and RMS error
(b)    closed loop: the scenario with the controller on both plants                 yes (tests)
(c)    (a) and (b) against ``mujoco-6dof`` (independent physics)                     reported
(d)    time-step convergence: (a) at three physics steps, each plant against a       yes (tests)
       reference (the analytic plant at a quarter of the finest step)
=====  ==========================================================================  ==========

:func:`run_crossval` returns a plain dict (numbers, lists, strings: JSON-ready) plus the time
series under ``"series"`` (numpy arrays) for :func:`write_crossval_figures`; use
:func:`summary` to drop the arrays before writing JSON.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from auv_mujoco.mujoco_model import UnrepresentableParams
from auv_mujoco.params import VehicleParams
from auv_mujoco.plants import make_plant
from auv_mujoco.scenarios import Scenario

STATE_NAMES = ("x", "y", "z", "psi", "u", "v", "w", "r")
DEFAULT_STEPS = (0.004, 0.002, 0.001)


def open_loop_tau(t: np.ndarray) -> np.ndarray:
    """Prescribed body-frame force (N), shape (len(t), 2): steps + sinusoids + a chirp per channel.

    ``X = 20 [t >= 1] - 30 [t >= 20] + 15 sin(0.5 t) + 10 chirp(0.01 -> 1 Hz over 60 s)``,
    ``Y = -15 [t >= 2] + 25 [t >= 30] + 10 cos(0.3 t) + 8 chirp(0.02 -> 0.8 Hz)``.
    """
    t = np.asarray(t, dtype=float)

    def chirp(f0: float, f1: float, span: float) -> np.ndarray:
        return np.sin(2.0 * math.pi * (f0 * t + 0.5 * (f1 - f0) / span * t * t))

    x = 20.0 * (t >= 1.0) - 30.0 * (t >= 20.0) + 15.0 * np.sin(0.5 * t) + 10.0 * chirp(0.01, 1.0, 60.0)
    y = -15.0 * (t >= 2.0) + 25.0 * (t >= 30.0) + 10.0 * np.cos(0.3 * t) + 8.0 * chirp(0.02, 0.8, 60.0)
    return np.stack([x, y], axis=1)


def open_loop(plant_name: str, vehicle: VehicleParams, scenario: Scenario, tau: np.ndarray,
              **plant_options: Any) -> dict[str, np.ndarray]:
    """Drive a plant with ``tau`` (one row per control step, zero-order hold); sample each step.

    Returns ``x`` (n+1, 8) = [eta, nu] at the control instants, ``heave_work`` (n+1,) and any
    extra channels. The scenario's disturbance applies.
    """
    plant = make_plant(plant_name, vehicle, scenario, **plant_options)
    n = tau.shape[0]
    dt_c, n_sub = scenario.control_dt_s, scenario.n_substeps
    h = dt_c / n_sub
    plant.reset(np.array(scenario.eta0), np.array(scenario.nu0))
    names = list(plant.extra_channels())
    out = {"x": np.zeros((n + 1, 8)), "heave_work": np.zeros(n + 1)}
    extra = {k: np.zeros(n + 1) for k in names}
    row = np.zeros(2)
    for k in range(n + 1):
        out["x"][k, 0:4] = plant.eta()
        out["x"][k, 4:8] = plant.nu()
        out["heave_work"][k] = plant.heave_work()
        for key, value in plant.extra_channels().items():
            extra[key][k] = value
        if k == n:
            break
        row[:] = tau[k]
        plant.advance(k * dt_c, row, n_sub, h)
    out.update(extra)
    return out


def errors(a: np.ndarray, b: np.ndarray) -> dict[str, Any]:
    """Per-DOF max and RMS of ``a - b`` (columns as :data:`STATE_NAMES`)."""
    d = a - b
    return {
        "max_abs": {n: float(np.max(np.abs(d[:, i]))) for i, n in enumerate(STATE_NAMES)},
        "rms": {n: float(np.sqrt(np.mean(d[:, i] ** 2))) for i, n in enumerate(STATE_NAMES)},
    }


def _open_scenario(scenario: Scenario, duration: float, control_dt: float, physics_dt: float) -> Scenario:
    return replace(scenario, duration_s=duration, control_dt_s=control_dt, physics_dt_s=physics_dt,
                   sample_dt_s=control_dt)


def run_crossval(scenario: Scenario, vehicle: VehicleParams, *, gains: Any = None,
                 observer: Any = None, controller: str = "adaptive-hsmc",
                 open_loop_duration_s: float = 60.0, steps: tuple[float, float, float] = DEFAULT_STEPS,
                 closed_loop: bool = True, include_6dof: bool = True,
                 plant_options: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run parts (a)-(d) (see the module table) and return the results.

    ``gains`` / ``observer`` (``HsmcGains`` / ``ObserverParams``) are needed for the closed
    loop (b); without them (b) is skipped. ``plant_options`` go to the 6-DOF plant (e.g.
    ``{"fluid": "mujoco"}``). A plant that cannot represent ``vehicle`` is reported under
    ``"unrepresentable"`` (plant -> reasons) and its parts are skipped.
    """
    opts6 = dict(plant_options or {})
    result: dict[str, Any] = {
        "scenario": scenario.name, "open_loop": {}, "closed_loop": {}, "convergence": [],
        "unrepresentable": {}, "series": {},
    }
    mujoco_plants = ["mujoco-4dof"] + (["mujoco-6dof"] if include_6dof else [])

    # (a), (c): open loop at the scenario's physics step
    sc = _open_scenario(scenario, open_loop_duration_s, scenario.control_dt_s, scenario.physics_dt_s)
    t = np.arange(sc.n_control_steps) * sc.control_dt_s
    tau = open_loop_tau(t)
    ref = open_loop("analytic", vehicle, sc, tau)
    result["series"]["open_t"] = np.arange(sc.n_control_steps + 1) * sc.control_dt_s
    result["series"]["open_tau"] = tau
    result["series"]["open_analytic"] = ref["x"]
    for name in mujoco_plants:
        try:
            run = open_loop(name, vehicle, sc, tau, **(opts6 if name == "mujoco-6dof" else {}))
        except UnrepresentableParams as exc:
            result["unrepresentable"][name] = exc.reasons
            continue
        entry = errors(run["x"], ref["x"])
        entry["asserted"] = name == "mujoco-4dof"
        if "roll" in run:
            entry["max_abs_roll"] = float(np.max(np.abs(run["roll"])))
            entry["max_abs_pitch"] = float(np.max(np.abs(run["pitch"])))
        result["open_loop"][name] = entry
        result["series"][f"open_{name}"] = run["x"]

    # (b), (c): closed loop
    if closed_loop and gains is not None and observer is not None:
        from auv_mujoco import mujoco_loop
        from auv_mujoco.runner import HSMC_FAMILY, RunSpec
        from auv_mujoco.runner import run as run_spec

        base = RunSpec(scenario=scenario, vehicle=vehicle, gains=gains, observer=observer,
                       controller=controller)
        analytic = run_spec(base)
        result["series"]["closed_t"] = analytic.t
        result["series"]["closed_analytic"] = np.hstack([analytic.eta, analytic.nu])
        for name in mujoco_plants:
            if name in result["unrepresentable"]:
                continue
            spec = replace(base, plant=name, plant_options=opts6 if name == "mujoco-6dof" else {})
            traj = mujoco_loop.run_fast(spec) if controller in HSMC_FAMILY else run_spec(spec)
            n = min(len(traj.t), len(analytic.t))
            mx = np.hstack([traj.eta, traj.nu])[:n]
            entry = errors(mx, result["series"]["closed_analytic"][:n])
            entry.update(status=traj.status, cause=traj.cause, asserted=name == "mujoco-4dof",
                         final_eta=[float(v) for v in traj.eta[n - 1]])
            result["closed_loop"][name] = entry
            result["series"][f"closed_{name}"] = mx

    # (d): time-step convergence of the open loop against a fine analytic reference
    if "mujoco-4dof" not in result["unrepresentable"]:
        control_dt = max(steps)
        fine = min(steps) / 4.0
        scf = _open_scenario(scenario, open_loop_duration_s, control_dt, fine)
        tf = np.arange(scf.n_control_steps) * control_dt
        tau_c = open_loop_tau(tf)
        reference = open_loop("analytic", vehicle, scf, tau_c)["x"]
        for h in sorted(steps, reverse=True):
            sch = _open_scenario(scenario, open_loop_duration_s, control_dt, h)
            xa = open_loop("analytic", vehicle, sch, tau_c)["x"]
            xm = open_loop("mujoco-4dof", vehicle, sch, tau_c)["x"]
            result["convergence"].append({
                "physics_dt_s": h,
                "mujoco_vs_reference_pos_m": float(np.max(np.abs(xm[:, 0:3] - reference[:, 0:3]))),
                "mujoco_vs_reference_yaw_rad": float(np.max(np.abs(xm[:, 3] - reference[:, 3]))),
                "analytic_vs_reference_pos_m": float(np.max(np.abs(xa[:, 0:3] - reference[:, 0:3]))),
                "mujoco_vs_analytic_pos_m": float(np.max(np.abs(xm[:, 0:3] - xa[:, 0:3]))),
            })
    return result


def summary(result: dict[str, Any]) -> dict[str, Any]:
    """``result`` without the numpy time series (JSON-ready)."""
    return {k: v for k, v in result.items() if k != "series"}


def write_crossval_figures(result: dict[str, Any], out_dir: Path | str) -> list[Path]:
    """Write the cross-validation figures (PNG) into ``out_dir``; returns their paths.

    ``crossval_open_loop.png``: eta of each plant under the open-loop tau and the error of each
    MuJoCo plant against the analytic one (log scale). ``crossval_closed_loop.png``: the same
    for the closed loop, when run. ``crossval_convergence.png``: error against physics step.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    series = result["series"]
    paths = []
    labels = ("x (m)", "y (m)", "z (m)", "psi (rad)")
    for part in ("open", "closed"):
        key_t = f"{part}_t"
        if key_t not in series:
            continue
        t = series[key_t]
        ref = series[f"{part}_analytic"]
        others = [k for k in series if k.startswith(f"{part}_mujoco")]
        fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True)
        for i, label in enumerate(labels):
            ax, ax_err = axes[i, 0], axes[i, 1]
            ax.plot(t[: len(ref)], ref[:, i], "k-", lw=1.5, label="analytic")
            for key in others:
                x = series[key]
                n = min(len(x), len(ref))
                ax.plot(t[:n], x[:n, i], "--", lw=1.0, label=key.removeprefix(f"{part}_"))
                err = np.abs(x[:n, i] - ref[:n, i]) + 1e-18
                ax_err.semilogy(t[:n], err, lw=1.0, label=key.removeprefix(f"{part}_"))
            ax.set_ylabel(label)
            ax_err.set_ylabel(f"|error| {label.split()[1]}")
            ax.grid(True, alpha=0.3)
            ax_err.grid(True, which="both", alpha=0.3)
        for ax in (axes[0, 0], axes[0, 1]):
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        axes[-1, 0].set_xlabel("t (s)")
        axes[-1, 1].set_xlabel("t (s)")
        fig.suptitle(f"{result['scenario']}: {part} loop, analytic vs MuJoCo plants")
        fig.tight_layout()
        path = out / f"crossval_{part}_loop.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    if result["convergence"]:
        conv = result["convergence"]
        h = [c["physics_dt_s"] for c in conv]
        fig, ax = plt.subplots(figsize=(6, 4.5))
        for key, label in (("mujoco_vs_reference_pos_m", "mujoco-4dof vs reference"),
                           ("analytic_vs_reference_pos_m", "analytic vs reference"),
                           ("mujoco_vs_analytic_pos_m", "mujoco-4dof vs analytic")):
            ax.loglog(h, [max(c[key], 1e-18) for c in conv], "o-", label=label)
        ax.set_xlabel("physics step (s)")
        ax.set_ylabel("max position error (m)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title("time-step convergence (open loop)")
        fig.tight_layout()
        path = out / "crossval_convergence.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
