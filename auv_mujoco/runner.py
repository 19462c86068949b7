"""Closed-loop runs: a scenario, a plant and a controller in, a :class:`Trajectory` out.

The controller is sampled with a zero-order hold at ``scenario.control_dt_s``; the plant is
advanced in ``scenario.n_substeps`` fixed physics steps per control step. A run whose state
becomes non-finite or leaves ``scenario.limits`` stops with status ``diverged``; the data up
to that point is kept and the cause and time are recorded.

Two paths give the same trajectory bit for bit: the compiled fast path
(:mod:`auv_mujoco.analytic_loop`) for the HSMC family on the analytic plant, and the stepwise
path (one Python iteration per control step) for every other combination.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from auv_mujoco import analytic_loop as fast
from auv_mujoco.errors import ConfigError
from auv_mujoco.model4dof import STATE_SIZE, PaperNominalModel, heave_invariant
from auv_mujoco.params import (
    BASELINE_PID,
    BASELINE_SMC,
    HsmcGains,
    ObserverParams,
    PidGains,
    SmcGains,
    VehicleParams,
)
from auv_mujoco.plants import make_plant
from auv_mujoco.plants.base import Plant, PlantFailure
from auv_mujoco.scenarios import Scenario
from auv_mujoco.trajectory import Trajectory
from controllers.baselines import BodyFramePID, ConventionalSMC
from controllers.hsmc import DIAG_SIZE, IdealHSMC
from controllers.nn_observer import AdaptiveHSMC, initial_state, observer_arrays
from controllers.protocols import Controller


@dataclass(frozen=True, kw_only=True)
class RunSpec:
    """Everything that determines a run (with where each part came from)."""

    scenario: Scenario
    vehicle: VehicleParams
    gains: HsmcGains
    observer: ObserverParams
    controller: str = "adaptive-hsmc"
    plant: str = "analytic"
    #: The controller's nominal model; None means the plant's own parameters (exact model).
    nominal_vehicle: VehicleParams | None = None
    plant_options: dict[str, Any] = field(default_factory=dict)
    pid_gains: PidGains = BASELINE_PID
    smc_gains: SmcGains = BASELINE_SMC
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def nominal(self) -> VehicleParams:
        """Parameters of the controller's nominal model."""
        return self.vehicle if self.nominal_vehicle is None else self.nominal_vehicle


def _make_adaptive(spec: RunSpec, nominal: PaperNominalModel) -> Controller:
    return AdaptiveHSMC(spec.gains, spec.observer, nominal, spec.scenario.control_dt_s,
                        spec.scenario.seed)


def _make_ideal(spec: RunSpec, nominal: PaperNominalModel) -> Controller:
    return IdealHSMC(spec.gains, nominal)


def _make_pid(spec: RunSpec, nominal: PaperNominalModel) -> Controller:
    return BodyFramePID(spec.pid_gains, spec.scenario.control_dt_s)


def _make_smc(spec: RunSpec, nominal: PaperNominalModel) -> Controller:
    return ConventionalSMC(spec.smc_gains, nominal)


#: controller name -> factory(spec, nominal model) -> Controller
CONTROLLERS: dict[str, Callable[[RunSpec, PaperNominalModel], Controller]] = {
    "adaptive-hsmc": _make_adaptive,
    "ideal-hsmc": _make_ideal,
    "pid": _make_pid,
    "smc": _make_smc,
}
HSMC_FAMILY = ("adaptive-hsmc", "ideal-hsmc")
#: MuJoCo plants with a compiled closed loop for the HSMC family (auv_mujoco.mujoco_loop).
MUJOCO_FAST_PLANTS = ("mujoco-4dof", "mujoco-6dof")


def nominal_model(spec: RunSpec) -> PaperNominalModel:
    """The controller's nominal model (E-F2-SIGN selects the f2 form)."""
    try:
        return PaperNominalModel(spec.nominal, f2_printed=spec.gains.f2_form == "eq14-printed")
    except np.linalg.LinAlgError as exc:
        raise ConfigError(f"nominal model is singular (M, M22 or Mbar): {exc}") from None


def run(spec: RunSpec, *, stepwise: bool = False, via_dm_control: bool = False) -> Trajectory:
    """Simulate ``spec``.

    ``stepwise`` forces the generic Python loop even where a compiled one exists;
    ``via_dm_control`` drives a MuJoCo plant through the dm-control task
    (:func:`auv_mujoco.tasks.run_closed_loop`). All paths give the same trajectory bit for bit
    (``tests/test_runner.py``, ``tests/test_mujoco_loop.py``, ``tests/test_tasks.py``).
    """
    if via_dm_control:
        from auv_mujoco.tasks import run_closed_loop

        result: Trajectory = run_closed_loop(spec)
        return result
    if spec.controller not in CONTROLLERS:
        raise ConfigError(
            f"unknown controller '{spec.controller}': expected one of {', '.join(CONTROLLERS)}"
        )
    if spec.controller in HSMC_FAMILY and not stepwise:
        if spec.plant == "analytic":
            return _run_fast(spec)
        if spec.plant in MUJOCO_FAST_PLANTS:
            from auv_mujoco.mujoco_loop import run_fast

            trajectory: Trajectory = run_fast(spec)
            return trajectory
    plant = make_plant(spec.plant, spec.vehicle, spec.scenario, **spec.plant_options)
    controller = CONTROLLERS[spec.controller](spec, nominal_model(spec))
    return run_stepwise(spec.scenario, plant, controller, spec.vehicle)


class Recorder:
    """Preallocated full-rate arrays of a run, shared by every closed-loop path."""

    def __init__(self, n: int) -> None:
        self.x = np.zeros((n, STATE_SIZE))
        self.tau = np.zeros((n, 2))
        self.diag = np.full((n, DIAG_SIZE), np.nan)
        self.ref = np.zeros((n, 8))
        self.dist = np.zeros((n, 2))

    def trajectory(self, scenario: Scenario, vehicle: VehicleParams, n: int, cause: int,
                   extra: dict[str, np.ndarray] | None = None, failure: str = "") -> Trajectory:
        """The first ``n`` samples as a :class:`Trajectory`.

        ``cause`` is a divergence code; ``failure`` (a plant's own message) overrides it.
        """
        x = self.x[:n]
        return Trajectory(
            t=np.arange(n) * scenario.control_dt_s,
            eta=x[:, 0:4].copy(),
            nu=x[:, 4:8].copy(),
            tau=self.tau[:n].copy(),
            eta_d=self.ref[:n, 0:4].copy(),
            eta_d_dot=self.ref[:n, 4:8].copy(),
            S=self.diag[:n, 0:2].copy(),
            s1=self.diag[:n, 2:4].copy(),
            s2=self.diag[:n, 4:6].copy(),
            w_norm=self.diag[:n, 6].copy(),
            phi=heave_invariant(vehicle, x[:, 2], x[:, 4], x[:, 6], x[:, 8]),
            disturbance=self.dist[:n].copy(),
            status="ok" if cause == fast.OK and not failure else "diverged",
            cause=failure or _cause_text(cause, n, scenario),
            extra={k: v[:n].copy() for k, v in (extra or {}).items()},
        )


def _cause_text(cause: int, n: int, scenario: Scenario) -> str:
    if cause == fast.OK:
        return ""
    return f"{fast.CAUSES[cause]} at t = {n * scenario.control_dt_s:.3f} s"


def _run_fast(spec: RunSpec) -> Trajectory:
    sc = spec.scenario
    nominal = nominal_model(spec)
    plant = make_plant("analytic", spec.vehicle, sc)
    plant.reset(np.array(sc.eta0), np.array(sc.nu0))
    use_observer = spec.controller == "adaptive-hsmc"
    controller = CONTROLLERS[spec.controller](spec, nominal)
    hsmc = controller.arrays  # type: ignore[attr-defined]
    oa = observer_arrays(spec.observer, nominal.g2)
    ost = initial_state(spec.observer, np.array(sc.nu0[2:4]), np.random.default_rng(sc.seed))
    n_steps = sc.n_control_steps
    rec = Recorder(n_steps + 1)
    limits = np.array([sc.limits.position_m, sc.limits.velocity, sc.limits.weight_norm])
    n, cause = fast.simulate_hsmc_analytic(
        plant.arrays, nominal.f2_printed, hsmc, oa, ost, use_observer,  # type: ignore[attr-defined]
        sc.reference_table(), plant.dist, plant.dist_body, plant.current,  # type: ignore[attr-defined]
        plant.x, sc.control_dt_s, sc.n_substeps, n_steps, limits,  # type: ignore[attr-defined]
        rec.x, rec.tau, rec.diag, rec.ref, rec.dist,
    )
    return rec.trajectory(sc, spec.vehicle, n, cause)


def run_stepwise(scenario: Scenario, plant: Plant, controller: Controller,
                 vehicle: VehicleParams) -> Trajectory:
    """The generic loop: one controller call and one ``plant.advance`` per control step."""
    sc = scenario
    n_steps = sc.n_control_steps
    rec = Recorder(n_steps + 1)
    limits = np.array([sc.limits.position_m, sc.limits.velocity, sc.limits.weight_norm])
    ref = sc.reference_table()
    eta_d = np.zeros(4)
    eta_d_dot = np.zeros(4)
    xbuf = np.zeros(STATE_SIZE)
    plant.reset(np.array(sc.eta0), np.array(sc.nu0))
    controller.reset(plant.eta(), plant.nu())
    extra_names = list(plant.extra_channels())
    extra = {name: np.zeros(n_steps + 1) for name in extra_names}
    dt_c, n_sub = sc.control_dt_s, sc.n_substeps
    h = dt_c / n_sub
    # bound methods, looked up once: this loop runs n_steps times
    eta_of, nu_of, work_of, advance = plant.eta, plant.nu, plant.heave_work, plant.advance
    step, diagnostics = controller.step, controller.diagnostics
    begin, record = fast.begin_step, fast.record_step
    n, cause, failure = n_steps + 1, fast.OK, ""
    for k in range(n_steps + 1):
        t = k * dt_c
        xbuf[0:4] = eta_of()
        xbuf[4:8] = nu_of()
        xbuf[8] = work_of()
        code = begin(t, xbuf, limits, ref, eta_d, eta_d_dot)
        if code == fast.OK:
            tau = step(t, xbuf[0:4], xbuf[4:8], eta_d, eta_d_dot)
            code = record(k, xbuf, tau, diagnostics(), eta_d, eta_d_dot, limits, rec.x, rec.tau,
                          rec.diag, rec.ref)
        if code != fast.OK:
            n, cause = k, code
            break
        if extra_names:
            for name, value in plant.extra_channels().items():
                extra[name][k] = value
        if k == n_steps:
            break
        try:
            advance(t, tau, n_sub, h)
        except PlantFailure as exc:
            n, failure = k + 1, f"{exc} at t = {(k + 1) * dt_c:.3f} s"
            break
    rec.dist[:n] = disturbance_samples(sc, np.arange(n) * dt_c, rec.x[:n, 3])
    return rec.trajectory(sc, vehicle, n, cause, extra, failure)


def disturbance_samples(scenario: Scenario, t: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """Body-frame disturbance (N) at times ``t`` and headings ``psi``, vectorised (E-DIST)."""
    d = scenario.disturbance_table()
    world = d[:, 0] * np.sin(np.outer(t, d[:, 1]) + d[:, 2])
    if scenario.disturbance.frame == "body":
        return world
    c, s = np.cos(psi), np.sin(psi)
    return np.column_stack([c * world[:, 0] + s * world[:, 1], -s * world[:, 0] + c * world[:, 1]])
