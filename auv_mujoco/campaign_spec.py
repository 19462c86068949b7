"""Campaign files: seeded Monte-Carlo draws and gain grids crossed with controllers and plants.

A campaign TOML file (format in ``docs/campaigns.md``) names a base scenario and base
parameter sets, the uncertain inputs with their distributions, an optional grid over HSMC
gains, the controllers and plants to cross them with, and the success criteria. Every run of
the campaign is a pure function of the file and its index, so runs can execute in any order,
on any worker, and an interrupted campaign resumes exactly.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from auv_mujoco import params as P
from auv_mujoco.errors import ConfigError, read_toml
from auv_mujoco.runner import CONTROLLERS, RunSpec
from auv_mujoco.scenarios import DOF_NAMES, DisturbanceAxis, Scenario, resolve_scenario

DISTRIBUTIONS = ("uniform", "normal")
#: Success criteria: name -> (description, unit). Thresholds are upper bounds ("max").
CRITERIA = {
    "final_xy_error_m": ("horizontal distance to the reference at the end", "m"),
    "final_depth_error_m": ("|z - z_d| at the end", "m"),
    "final_yaw_error_rad": ("|psi - psi_d| at the end", "rad"),
    "xy_settling_time_s": ("later of the x and y settling times (never settles fails)", "s"),
    "peak_thrust_n": ("largest |X| or |Y|", "N"),
}


@dataclass(frozen=True)
class Uncertain:
    """One uncertain input: ``value = nominal + spread * xi`` (absolute) or ``nominal (1 + spread xi)``.

    ``xi`` is uniform on [-1, 1] or standard normal; for a normal draw ``spread`` is the
    standard deviation (absolute or relative to the nominal).
    """

    target: str  # e.g. "vehicle.X_u", "vehicle.Z_udot,X_wdot" (tied), "current.vx", "initial.x"
    spread: float
    relative: bool
    distribution: str

    def apply(self, nominal: float, xi: float) -> float:
        """The drawn value for a standardised draw ``xi``."""
        return nominal * (1.0 + self.spread * xi) if self.relative else nominal + self.spread * xi


@dataclass(frozen=True)
class Task:
    """One run of a campaign: its key, indices and the inputs drawn for it."""

    key: str
    index: int
    draw: int
    grid_point: int
    controller: str
    plant: str
    inputs: dict[str, float]
    seed: int


@dataclass(frozen=True)
class CampaignSpec:
    """A parsed and validated campaign file."""

    name: str
    source: str
    scenario: Scenario
    vehicle: P.VehicleParams
    gains: P.HsmcGains
    observer: P.ObserverParams
    pid_gains: P.PidGains
    smc_gains: P.SmcGains
    controllers: tuple[str, ...]
    plants: tuple[str, ...]
    draws: int
    seed: int
    uncertain: tuple[Uncertain, ...]
    grid: tuple[tuple[str, tuple[float, ...]], ...]
    criteria: dict[str, float]
    raw: dict[str, Any]

    @property
    def grid_points(self) -> list[dict[str, float]]:
        """Every combination of the gain grid (one empty point without a grid)."""
        if not self.grid:
            return [{}]
        names = [name for name, _ in self.grid]
        return [dict(zip(names, values, strict=True))
                for values in itertools.product(*(v for _, v in self.grid))]

    @property
    def fingerprint(self) -> str:
        """Hash of the campaign's content: a resumed campaign must match it."""
        text = json.dumps(self.raw, sort_keys=True, default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def tasks(self) -> list[Task]:
        """All runs in a fixed order; draw d uses the same inputs for every controller and plant."""
        out: list[Task] = []
        points = self.grid_points
        for d in range(self.draws):
            inputs, seed = self.draw_inputs(d)
            for g, point in enumerate(points):
                for controller in self.controllers:
                    for plant in self.plants:
                        key = f"d{d:05d}-g{g:03d}-{controller}-{plant}"
                        merged = {**inputs, **{f"grid.{k}": v for k, v in point.items()}}
                        out.append(Task(key, len(out), d, g, controller, plant, merged, seed))
        return out

    def draw_inputs(self, d: int) -> tuple[dict[str, float], int]:
        """The inputs of draw ``d`` and its run seed, from ``SeedSequence([seed, d])`` alone."""
        ss = np.random.SeedSequence([self.seed, d])
        rng = np.random.default_rng(ss)
        values: dict[str, float] = {}
        for u in self.uncertain:
            xi = rng.uniform(-1.0, 1.0) if u.distribution == "uniform" else rng.standard_normal()
            group, names = u.target.split(".", 1)
            for name in names.split(","):  # a tied group shares one draw (e.g. symmetric added mass)
                target = f"{group}.{name}"
                values[target] = u.apply(self.nominal(target), float(xi))
        run_seed = int(ss.generate_state(1)[0])
        return values, run_seed

    def nominal(self, target: str) -> float:
        """Nominal value of an uncertain input."""
        group, name = target.split(".", 1)
        if group == "vehicle":
            return float(getattr(self.vehicle, name))
        sc = self.scenario
        if group == "disturbance":
            return 1.0  # amplitude and frequency are drawn as scale factors
        if group == "current":
            return float(sc.current.velocity_m_s[0 if name == "vx" else 1])
        if group == "initial":
            i = DOF_NAMES.index(name)
            return float(sc.eta0[i])
        raise AssertionError(target)

    def run_spec(self, task: Task) -> RunSpec:
        """The :class:`RunSpec` of one task (plant perturbed; nominal model unperturbed)."""
        vehicle_changes: dict[str, float] = {}
        sc = replace(self.scenario, seed=task.seed % (2**31))
        amp_scale = freq_scale = 1.0
        current = list(sc.current.velocity_m_s)
        eta0 = list(sc.eta0)
        gains = self.gains
        for target, value in task.inputs.items():
            group, name = target.split(".", 1)
            if group == "vehicle":
                vehicle_changes[name] = value
            elif group == "disturbance":
                if name == "amplitude":
                    amp_scale = value
                else:
                    freq_scale = value
            elif group == "current":
                current[0 if name == "vx" else 1] = value
            elif group == "initial":
                eta0[DOF_NAMES.index(name)] = value
            elif group == "grid":
                gains = replace(gains, **{name.split(".", 1)[1]: value})  # type: ignore[arg-type]
        dist = sc.disturbance
        dist = replace(dist, x=_scale_axis(dist.x, amp_scale, freq_scale),
                       y=_scale_axis(dist.y, amp_scale, freq_scale))
        sc = replace(sc, disturbance=dist, current=replace(sc.current, velocity_m_s=(current[0], current[1])),
                     eta0=(eta0[0], eta0[1], eta0[2], eta0[3]))
        try:
            vehicle = replace(self.vehicle, **vehicle_changes)
        except ValueError as exc:
            raise ConfigError(f"{self.source}: draw {task.draw} gives invalid parameters: {exc}") from None
        return RunSpec(scenario=sc, vehicle=vehicle, gains=gains, observer=self.observer,
                       controller=task.controller, plant=task.plant, nominal_vehicle=self.vehicle,
                       pid_gains=self.pid_gains, smc_gains=self.smc_gains,
                       sources={"campaign": self.source, "task": task.key})


def _scale_axis(axis: DisturbanceAxis, amp: float, freq: float) -> DisturbanceAxis:
    return replace(axis, amplitude_n=axis.amplitude_n * amp, omega_rad_s=axis.omega_rad_s * freq)


_TOP = {"name", "scenario", "params", "gains", "observer", "pid_gains", "smc_gains", "controllers",
        "plants", "draws", "seed",
        "duration_s", "parameters", "disturbance", "current", "initial", "grid", "criteria"}


def load_campaign(path: Path) -> CampaignSpec:
    """Read and validate a campaign file; every error names the file and the field."""
    where = str(path)
    raw = read_toml(path, "campaign")
    return campaign_from_mapping(raw, where)


def campaign_from_mapping(raw: dict[str, Any], where: str) -> CampaignSpec:
    """Build a campaign from parsed TOML (see :func:`load_campaign`)."""
    from auv_mujoco.plants import PLANT_FACTORIES

    unknown = sorted(set(raw) - _TOP)
    if unknown:
        raise ConfigError(f"{where}: unknown campaign field '{unknown[0]}'")
    scenario, _ = resolve_scenario(str(raw.get("scenario", "paper-s2")))
    if "duration_s" in raw:
        try:
            scenario = replace(scenario, duration_s=raw["duration_s"])
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{where}: duration_s: {exc}") from None
    vehicle, _ = P.resolve(P.VehicleParams, str(raw.get("params", "paper-corrected")))
    gains, _ = P.resolve(P.HsmcGains, str(raw.get("gains", "paper-text")))
    observer, _ = P.resolve(P.ObserverParams, str(raw.get("observer", P.DEFAULT_OBSERVER)))
    pid, _ = P.resolve(P.PidGains, str(raw.get("pid_gains", "baseline-pid")))
    smc, _ = P.resolve(P.SmcGains, str(raw.get("smc_gains", "baseline-smc")))
    controllers = tuple(_str_list(raw, "controllers", ["adaptive-hsmc"], where))
    for c in controllers:
        if c not in CONTROLLERS:
            raise ConfigError(f"{where}: unknown controller '{c}' (expected {', '.join(CONTROLLERS)})")
    plants = tuple(_str_list(raw, "plants", ["analytic"], where))
    for p in plants:
        if p not in PLANT_FACTORIES:
            raise ConfigError(f"{where}: unknown plant '{p}' (expected {', '.join(PLANT_FACTORIES)})")
    draws = raw.get("draws", 1)
    seed = raw.get("seed", 0)
    for key, value in (("draws", draws), ("seed", seed)):
        if not isinstance(value, int) or isinstance(value, bool) or value < (1 if key == "draws" else 0):
            raise ConfigError(f"{where}: {key} must be a {'positive' if key == 'draws' else 'non-negative'} "
                              f"integer, got {value!r}")
    uncertain = _uncertain(raw, vehicle, where)
    grid = _grid(raw.get("grid", {}), gains, where)
    criteria = _criteria(raw.get("criteria", {}), where)
    scenario = _apply_fixed_current(raw.get("current", {}), scenario, where)
    return CampaignSpec(name=str(raw.get("name", Path(where).stem)), source=where, scenario=scenario,
                        vehicle=vehicle, gains=gains, observer=observer, pid_gains=pid,
                        smc_gains=smc, controllers=controllers,
                        plants=plants, draws=draws, seed=seed, uncertain=uncertain, grid=grid,
                        criteria=criteria, raw=raw)


def _str_list(raw: dict[str, Any], key: str, default: list[str], where: str) -> list[str]:
    value = raw.get(key, default)
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        raise ConfigError(f"{where}: {key} must be a non-empty list of names")
    return value


def _spread(spec: Any, name: str, where: str) -> Uncertain:
    if not isinstance(spec, dict):
        raise ConfigError(f"{where}: {name} must be a table like {{ relative = 0.2 }}")
    extra = sorted(set(spec) - {"relative", "absolute", "distribution"})
    if extra:
        raise ConfigError(f"{where}: unknown field '{name}.{extra[0]}'")
    if ("relative" in spec) == ("absolute" in spec):
        raise ConfigError(f"{where}: {name} needs exactly one of 'relative' or 'absolute'")
    relative = "relative" in spec
    spread = spec["relative" if relative else "absolute"]
    if not isinstance(spread, int | float) or isinstance(spread, bool) or not math.isfinite(spread) \
            or spread < 0:
        raise ConfigError(f"{where}: {name} spread must be a non-negative finite number")
    dist = spec.get("distribution", "uniform")
    if dist not in DISTRIBUTIONS:
        raise ConfigError(f"{where}: {name}.distribution must be one of {', '.join(DISTRIBUTIONS)}")
    return Uncertain(name, float(spread), relative, dist)


def _uncertain(raw: dict[str, Any], vehicle: P.VehicleParams, where: str) -> tuple[Uncertain, ...]:
    out: list[Uncertain] = []
    vehicle_fields = {f.name for f in fields(vehicle)}
    for name, spec in raw.get("parameters", {}).items():
        for member in name.split(","):
            if member.strip() not in vehicle_fields:
                raise ConfigError(f"{where}: parameters.{member} is not a vehicle parameter")
        name = ",".join(m.strip() for m in name.split(","))
        u = _spread(spec, f"parameters.{name}", where)
        out.append(replace(u, target=f"vehicle.{name}"))
    groups = (("disturbance", ("amplitude", "omega")), ("current", ("vx", "vy")),
              ("initial", DOF_NAMES))
    for group, allowed in groups:
        table = raw.get(group, {})
        if not isinstance(table, dict):
            raise ConfigError(f"{where}: {group} must be a table")
        for name, spec in table.items():
            if group == "current" and name in ("gm_sigma_m_s", "gm_time_constant_s"):
                continue  # fixed settings, see _apply_fixed_current
            if name not in allowed:
                raise ConfigError(f"{where}: unknown field '{group}.{name}'")
            u = _spread(spec, f"{group}.{name}", where)
            out.append(replace(u, target=f"{group}.{name}"))
    return tuple(out)


def _apply_fixed_current(table: dict[str, Any], scenario: Scenario, where: str) -> Scenario:
    changes: dict[str, Any] = {}
    if "gm_sigma_m_s" in table:
        v = table["gm_sigma_m_s"]
        if not isinstance(v, list) or len(v) != 2:
            raise ConfigError(f"{where}: current.gm_sigma_m_s must be a list of 2 numbers")
        changes["gm_sigma_m_s"] = (float(v[0]), float(v[1]))
    if "gm_time_constant_s" in table:
        changes["gm_time_constant_s"] = float(table["gm_time_constant_s"])
    if not changes:
        return scenario
    try:
        return replace(scenario, current=replace(scenario.current, **changes))
    except ValueError as exc:
        raise ConfigError(f"{where}: {exc}") from None


def _grid(table: Any, gains: P.HsmcGains, where: str) -> tuple[tuple[str, tuple[float, ...]], ...]:
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: grid must be a table")
    out = []
    gain_fields = {f.name for f in fields(gains)} - {"f2_form"}
    for name, values in table.items():
        if not name.startswith("gains.") or name.split(".", 1)[1] not in gain_fields:
            raise ConfigError(f"{where}: grid key '{name}' must be gains.<{'|'.join(sorted(gain_fields))}>")
        if not isinstance(values, list) or not values or not all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in values):
            raise ConfigError(f"{where}: grid.{name} must be a non-empty list of numbers")
        try:
            for v in values:
                replace(gains, **{name.split(".", 1)[1]: float(v)})  # type: ignore[arg-type]
        except ValueError as exc:
            raise ConfigError(f"{where}: grid.{name}: {exc}") from None
        out.append((name, tuple(float(v) for v in values)))
    return tuple(out)


def _criteria(table: Any, where: str) -> dict[str, float]:
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: criteria must be a table")
    out = {}
    for name, spec in table.items():
        if name not in CRITERIA:
            raise ConfigError(f"{where}: unknown criterion '{name}' (expected {', '.join(CRITERIA)})")
        limit = spec.get("max") if isinstance(spec, dict) else spec
        if not isinstance(limit, int | float) or isinstance(limit, bool) or not math.isfinite(limit):
            raise ConfigError(f"{where}: criteria.{name} must be a number or {{ max = <number> }}")
        out[name] = float(limit)
    return out


def criterion_values(metrics: dict[str, Any]) -> dict[str, float | None]:
    """The measured value of every criterion (None when not measurable, e.g. never settles)."""
    dof = metrics["dof"]
    settle = [dof[d]["settling_time_s"] for d in ("x", "y")]
    return {
        "final_xy_error_m": math.hypot(dof["x"]["final_error"], dof["y"]["final_error"]),
        "final_depth_error_m": abs(dof["z"]["final_error"]),
        "final_yaw_error_rad": abs(dof["psi"]["final_error"]),
        "xy_settling_time_s": None if None in settle else max(s for s in settle if s is not None),
        "peak_thrust_n": max(metrics["max_abs_tau"]),
    }
