"""Scenarios: references, disturbance, duration, initial state, time steps and seed.

The paper's three experiments (Sec. 4) are ``paper-s1``, ``paper-s2``, ``paper-s3``; user
scenarios come from TOML files (format in ``docs/scenarios.md``), optionally starting from
one of them with ``base = "paper-s1"``.

Depth is ``-z`` (world z up): the paper's "sink 5 m" is ``z_d = -5``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from auv_mujoco.errors import ConfigError, read_toml

DOF_NAMES = ("x", "y", "z", "psi")
HALF_PI = math.pi / 2.0


@dataclass(frozen=True, kw_only=True)
class Reference:
    """One DOF's reference ``offset + amplitude sin(omega t + phase)`` (m or rad, rad/s, rad)."""

    offset: float = 0.0
    amplitude: float = 0.0
    omega_rad_s: float = 0.0
    phase_rad: float = 0.0

    @property
    def is_constant(self) -> bool:
        """True when the reference does not change with time."""
        return self.amplitude == 0.0 or self.omega_rad_s == 0.0

    def value(self, t: np.ndarray | float) -> np.ndarray | float:
        """Reference at time(s) t (s)."""
        return self.offset + self.amplitude * np.sin(self.omega_rad_s * np.asarray(t) + self.phase_rad)


@dataclass(frozen=True, kw_only=True)
class DisturbanceAxis:
    """``amplitude_n sin(omega_rad_s t + phase_rad)`` (N)."""

    amplitude_n: float = 0.0
    omega_rad_s: float = 0.0
    phase_rad: float = 0.0


@dataclass(frozen=True, kw_only=True)
class Disturbance:
    """The external force Delta of Sec. 4, added to tau (E-DIST: frame ``body`` by default)."""

    enabled: bool = False
    frame: str = "body"
    x: DisturbanceAxis = field(default_factory=DisturbanceAxis)
    y: DisturbanceAxis = field(default_factory=DisturbanceAxis)


@dataclass(frozen=True, kw_only=True)
class Current:
    """Horizontal ocean current in the world frame: constant part plus first-order Gauss-Markov.

    ``V(t) = velocity_m_s + b(t)``, ``db = -b / T dt + sqrt(2 / T) sigma dW`` per axis, with the
    stationary standard deviation ``gm_sigma_m_s`` and correlation time ``T =
    gm_time_constant_s`` (autocorrelation ``sigma^2 exp(-|tau| / T)``). It acts through the
    relative velocity in the damping and added-mass terms (see ``model4dof.state_derivative``).
    """

    velocity_m_s: tuple[float, float] = (0.0, 0.0)
    gm_sigma_m_s: tuple[float, float] = (0.0, 0.0)
    gm_time_constant_s: float = 100.0

    @property
    def enabled(self) -> bool:
        """True when any part of the current is non-zero."""
        return any(v != 0.0 for v in (*self.velocity_m_s, *self.gm_sigma_m_s))


@dataclass(frozen=True, kw_only=True)
class DivergenceLimits:
    """A run stops as ``diverged`` when a state leaves these bounds (or becomes non-finite)."""

    position_m: float = 1.0e4
    velocity: float = 1.0e3  # m/s and rad/s
    weight_norm: float = 1.0e6  # ||W-hat||_F


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A closed-loop experiment. Times in seconds; eta0/nu0 as in :mod:`auv_mujoco.model4dof`."""

    name: str
    duration_s: float = 200.0
    control_dt_s: float = 0.001
    physics_dt_s: float = 0.001
    sample_dt_s: float = 0.01
    seed: int = 0
    eta0: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    nu0: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    reference: tuple[Reference, Reference, Reference, Reference] = (
        Reference(), Reference(), Reference(), Reference()
    )
    disturbance: Disturbance = field(default_factory=Disturbance)
    current: Current = field(default_factory=Current)
    limits: DivergenceLimits = field(default_factory=DivergenceLimits)

    def __post_init__(self) -> None:
        _check_scenario(self)

    @property
    def n_substeps(self) -> int:
        """Physics steps per control step."""
        return _ratio(self.control_dt_s, self.physics_dt_s, "control_dt_s", "physics_dt_s")

    @property
    def n_control_steps(self) -> int:
        """Control steps in the run."""
        return _ratio(self.duration_s, self.control_dt_s, "duration_s", "control_dt_s")

    @property
    def sample_every(self) -> int:
        """Control steps per stored sample."""
        return _ratio(self.sample_dt_s, self.control_dt_s, "sample_dt_s", "control_dt_s")

    def reference_table(self) -> np.ndarray:
        """(4, 4) rows ``[offset, amplitude, omega, phase]`` for the compiled loop."""
        return np.array([[r.offset, r.amplitude, r.omega_rad_s, r.phase_rad] for r in self.reference])

    def disturbance_table(self) -> np.ndarray:
        """(2, 3) rows ``[amplitude, omega, phase]``; zeros when disabled."""
        d = self.disturbance
        if not d.enabled:
            return np.zeros((2, 3))
        return np.array([[a.amplitude_n, a.omega_rad_s, a.phase_rad] for a in (d.x, d.y)])

    def current_samples(self) -> np.ndarray:
        """World-frame current ``[V_x, V_y]`` (m/s) held over each physics step, (n_physics, 2).

        The Gauss-Markov part is sampled exactly on the physics step ``h``:
        ``b_(k+1) = phi b_k + sigma sqrt(1 - phi^2) xi_k``, ``phi = exp(-h / T)``, ``b_0 ~ N(0, sigma^2)``
        (stationary from the start), from a generator seeded by ``(seed, 1)``, a stream
        independent of the NN's initial weights. Still water gives one row of zeros.
        """
        c = self.current
        if not c.enabled:
            return np.zeros((1, 2))
        n = self.n_control_steps * self.n_substeps
        base = np.broadcast_to(np.array(c.velocity_m_s, dtype=float), (n, 2))
        sigma = np.array(c.gm_sigma_m_s, dtype=float)
        if not np.any(sigma):
            return base.copy()
        rng = np.random.default_rng([self.seed, 1])
        phi = math.exp(-self.physics_dt_s / c.gm_time_constant_s)
        xi = rng.standard_normal((n, 2))
        b = np.empty((n, 2))
        b[0] = sigma * xi[0]
        gain = sigma * math.sqrt(1.0 - phi * phi)
        for k in range(1, n):  # a first-order recursion; n is at most a few 1e5
            b[k] = phi * b[k - 1] + gain * xi[k]
        return base + b

    def to_dict(self) -> dict[str, Any]:
        """Plain data for ``config.json``."""
        return asdict(self)


def _ratio(a: float, b: float, name_a: str, name_b: str) -> int:
    n = round(a / b)
    if n < 1 or abs(n * b - a) > 1e-9 * a:
        raise ValueError(f"{name_a} = {a} is not an integer multiple of {name_b} = {b}")
    return int(n)


def _check_scenario(s: Scenario) -> None:
    for name in ("duration_s", "control_dt_s", "physics_dt_s", "sample_dt_s"):
        value = getattr(s, name)
        if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number, got {value!r}")
        if value <= 0.0:
            raise ValueError(f"{name} must be positive, got {value!r}")
    if not isinstance(s.seed, int) or isinstance(s.seed, bool) or s.seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {s.seed!r}")
    for name in ("eta0", "nu0"):
        vec = getattr(s, name)
        if len(vec) != 4 or not all(_finite(x) for x in vec):
            raise ValueError(f"{name} must be 4 finite numbers, got {vec!r}")
    for dof, ref in zip(DOF_NAMES, s.reference, strict=True):
        for key, value in asdict(ref).items():
            if not _finite(value):
                raise ValueError(f"reference.{dof}.{key} must be a finite number, got {value!r}")
    d = s.disturbance
    if d.frame not in ("body", "world"):
        raise ValueError(f"disturbance.frame must be 'body' or 'world', got {d.frame!r}")
    for axis, comp in (("x", d.x), ("y", d.y)):
        for key, value in asdict(comp).items():
            if not _finite(value):
                raise ValueError(f"disturbance.{axis}.{key} must be a finite number, got {value!r}")
    c = s.current
    for key in ("velocity_m_s", "gm_sigma_m_s"):
        vec = getattr(c, key)
        if len(vec) != 2 or not all(_finite(x) for x in vec):
            raise ValueError(f"current.{key} must be 2 finite numbers, got {vec!r}")
    if any(x < 0.0 for x in c.gm_sigma_m_s):
        raise ValueError(f"current.gm_sigma_m_s must be non-negative, got {c.gm_sigma_m_s!r}")
    if not _finite(c.gm_time_constant_s) or c.gm_time_constant_s <= 0.0:
        raise ValueError(f"current.gm_time_constant_s must be positive, got {c.gm_time_constant_s!r}")
    for key, value in asdict(s.limits).items():
        if not _finite(value) or value <= 0.0:
            raise ValueError(f"limits.{key} must be a positive finite number, got {value!r}")
    lim = s.limits
    if max(abs(x) for x in s.eta0[:3]) > lim.position_m or max(abs(x) for x in s.nu0) > lim.velocity:
        raise ValueError("the initial state (initial.eta, initial.nu) lies outside limits.position_m / "
                         "limits.velocity")
    # time-step relations (raise ValueError when they do not divide)
    _ratio(s.control_dt_s, s.physics_dt_s, "control_dt_s", "physics_dt_s")
    _ratio(s.duration_s, s.control_dt_s, "duration_s", "control_dt_s")
    _ratio(s.sample_dt_s, s.control_dt_s, "sample_dt_s", "control_dt_s")


def _finite(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


# --- the paper's experiments (Sec. 4) --------------------------------------------------------

PAPER_DISTURBANCE = Disturbance(
    enabled=True,
    frame="body",
    x=DisturbanceAxis(amplitude_n=20.0, omega_rad_s=0.01, phase_rad=0.0),  # 20 sin(0.01 t)
    y=DisturbanceAxis(amplitude_n=10.0, omega_rad_s=0.01, phase_rad=HALF_PI),  # 10 cos(0.01 t)
)


def _const(*values: float) -> tuple[Reference, Reference, Reference, Reference]:
    a, b, c, d = (Reference(offset=v) for v in values)
    return (a, b, c, d)


PAPER_SCENARIOS: dict[str, Scenario] = {
    # Sec. 4.1: x = 11, y = 8, sink 5 m, psi = 0.6 rad, no disturbance.
    "paper-s1": Scenario(name="paper-s1", reference=_const(11.0, 8.0, -5.0, 0.6)),
    # Sec. 4.2: x = 8, y = 5, sink 12 m, psi = 0, with the disturbance of Figure 1.
    "paper-s2": Scenario(
        name="paper-s2", reference=_const(8.0, 5.0, -12.0, 0.0), disturbance=PAPER_DISTURBANCE
    ),
    # Sec. 4.3: x = 3 sin(0.01 t), y = 2 cos(0.01 t), z = -10, psi = 0, with the disturbance.
    "paper-s3": Scenario(
        name="paper-s3",
        reference=(
            Reference(amplitude=3.0, omega_rad_s=0.01),
            Reference(amplitude=2.0, omega_rad_s=0.01, phase_rad=HALF_PI),
            Reference(offset=-10.0),
            Reference(offset=0.0),
        ),
        disturbance=PAPER_DISTURBANCE,
    ),
}


def resolve_scenario(name_or_path: str) -> tuple[Scenario, str]:
    """Return a paper scenario by name or a user scenario from a TOML file, with provenance."""
    if name_or_path in PAPER_SCENARIOS:
        return PAPER_SCENARIOS[name_or_path], f"preset:{name_or_path}"
    path = Path(name_or_path)
    if path.suffix != ".toml" and not path.exists():
        raise ConfigError(
            f"unknown scenario '{name_or_path}': expected one of "
            f"{', '.join(PAPER_SCENARIOS)} or a .toml file"
        )
    table = read_toml(path, "scenario")
    return scenario_from_mapping(table, where=str(path), default_name=path.stem), f"file:{path}"


_TOP_KEYS = {"base", "name", "duration_s", "control_dt_s", "physics_dt_s", "sample_dt_s", "seed",
             "initial", "reference", "disturbance", "current", "limits"}


def scenario_from_mapping(table: dict[str, Any], where: str, default_name: str = "custom") -> Scenario:
    """Build a scenario from parsed TOML; every error names ``where`` and the field."""
    unknown = sorted(set(table) - _TOP_KEYS)
    if unknown:
        raise ConfigError(f"{where}: unknown scenario field '{unknown[0]}'")
    base_name = table.get("base")
    if base_name is None:
        base = Scenario(name=default_name)
    elif base_name in PAPER_SCENARIOS:
        base = PAPER_SCENARIOS[base_name]
    else:
        raise ConfigError(f"{where}: unknown base scenario '{base_name}'")
    changes: dict[str, Any] = {"name": table.get("name", default_name if base_name is None else base.name)}
    for key in ("duration_s", "control_dt_s", "physics_dt_s", "sample_dt_s", "seed"):
        if key in table:
            changes[key] = table[key]
    try:
        if "initial" in table:
            initial = _table(table["initial"], "initial", where)
            _no_unknown(initial, {"eta", "nu"}, "initial", where)
            for key, target in (("eta", "eta0"), ("nu", "nu0")):
                if key in initial:
                    changes[target] = _vector4(initial[key], f"initial.{key}", where)
        if "reference" in table:
            refs = list(base.reference)
            reference = _table(table["reference"], "reference", where)
            _no_unknown(reference, set(DOF_NAMES), "reference", where)
            for i, dof in enumerate(DOF_NAMES):
                if dof in reference:
                    refs[i] = _reference(reference[dof], f"reference.{dof}", where)
            changes["reference"] = tuple(refs)
        if "disturbance" in table:
            changes["disturbance"] = _disturbance(table["disturbance"], base.disturbance, where)
        if "current" in table:
            current = dict(_table(table["current"], "current", where))
            _no_unknown(current, {"velocity_m_s", "gm_sigma_m_s", "gm_time_constant_s"}, "current", where)
            for key in ("velocity_m_s", "gm_sigma_m_s"):
                if key in current:
                    value = current[key]
                    if not isinstance(value, list) or len(value) != 2 or not all(_finite(x) for x in value):
                        raise ConfigError(f"{where}: current.{key} must be a list of 2 finite numbers")
                    current[key] = (float(value[0]), float(value[1]))
            changes["current"] = replace(base.current, **current)
        if "limits" in table:
            limits = _table(table["limits"], "limits", where)
            _no_unknown(limits, set(asdict(DivergenceLimits())), "limits", where)
            changes["limits"] = replace(base.limits, **limits)
        return replace(base, **changes)
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(f"{where}: {exc}") from None


def _table(value: Any, name: str, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: {name} must be a table")
    return value


def _no_unknown(table: dict[str, Any], allowed: set[str], name: str, where: str) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ConfigError(f"{where}: unknown field '{name}.{unknown[0]}'")


def _vector4(value: Any, name: str, where: str) -> tuple[float, float, float, float]:
    if not isinstance(value, list) or len(value) != 4 or not all(_finite(x) for x in value):
        raise ConfigError(f"{where}: {name} must be a list of 4 finite numbers")
    a, b, c, d = (float(x) for x in value)
    return (a, b, c, d)


def _reference(value: Any, name: str, where: str) -> Reference:
    if _finite(value):
        return Reference(offset=float(value))
    table = _table(value, name, where)
    _no_unknown(table, {"offset", "amplitude", "omega_rad_s", "phase_rad"}, name, where)
    for key, x in table.items():
        if not _finite(x):
            raise ConfigError(f"{where}: {name}.{key} must be a finite number")
    return Reference(**{k: float(x) for k, x in table.items()})


def _disturbance(value: Any, base: Disturbance, where: str) -> Disturbance:
    table = _table(value, "disturbance", where)
    _no_unknown(table, {"enabled", "frame", "x", "y"}, "disturbance", where)
    changes: dict[str, Any] = {}
    if "enabled" in table:
        if not isinstance(table["enabled"], bool):
            raise ConfigError(f"{where}: disturbance.enabled must be true or false")
        changes["enabled"] = table["enabled"]
    if "frame" in table:
        changes["frame"] = table["frame"]
    for axis in ("x", "y"):
        if axis in table:
            comp = _table(table[axis], f"disturbance.{axis}", where)
            _no_unknown(comp, {"amplitude_n", "omega_rad_s", "phase_rad"}, f"disturbance.{axis}", where)
            for key, x in comp.items():
                if not _finite(x):
                    raise ConfigError(f"{where}: disturbance.{axis}.{key} must be a finite number")
            changes[axis] = replace(getattr(base, axis), **{k: float(x) for k, x in comp.items()})
    return replace(base, **changes)
