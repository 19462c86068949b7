"""Typed, frozen parameter sets with units and provenance, their named presets and TOML files.

Three independent axes (see ``docs/ERRATA.md`` for every id cited here):

========== ========================================= =========================================
axis       presets                                   what differs
========== ========================================= =========================================
vehicle    ``paper-printed``, ``paper-corrected``     Table 2 as printed / E-IZ, E-DAMP-SIGN,
                                                      E-ADDED-SIGN, E-M-SYM applied
gains      ``paper-text``, ``paper-table``            Sec. 4 text / Table 2 (E-GAINS)
observer   ``paper-printed``, ``paper-corrected``     A_c as printed / A_c negated (E-AC)
========== ========================================= =========================================

Sign convention of the added-mass coefficients is the paper's: the inertia matrix holds
``m + X_udot`` (eq. 4), so a *positive* ``X_udot`` is a positive added mass. Damping enters as
``+D(nu) nu`` on the left of eq. (2), so positive damping coefficients dissipate.

A user set is a TOML file with the same field names as the dataclass; an optional
``base = "<preset>"`` key starts from a preset and overrides only the fields given.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any, TypeVar

from auv_mujoco.errors import ConfigError, read_toml


def _p(unit: str, source: str, **extra: Any) -> Any:
    """Declare a parameter field with its SI unit and its source (table row, equation, errata)."""
    return field(metadata={"unit": unit, "source": source, **extra})


@dataclass(frozen=True, kw_only=True)
class VehicleParams:
    """Rigid-body and hydrodynamic coefficients of the 4-DOF glider model, eqs. (1)-(6).

    Positions of the centre of gravity are in the body frame, relative to the body origin.
    ``inertia_z_kgm2`` is the yaw inertia about the body origin (E-IZ-ORIGIN): eq. (1) writes
    the yaw equation about the origin with the ``m x_g`` and ``m y_g`` couplings explicit.
    """

    mass_kg: float = _p("kg", "Table 2: m")
    x_g_m: float = _p("m", "Table 2: x_g")
    y_g_m: float = _p("m", "Table 2: y_g")
    inertia_z_kgm2: float = _p("kg m^2", "Table 2: I_z (E-IZ)")
    X_u: float = _p("N s/m", "Table 2: X_u, D(1,1) of eq. (6)")
    X_uu: float = _p("N s^2/m^2", "Table 2: X_u|u| (E-DAMP-SIGN)")
    X_udot: float = _p("kg", "Table 2: X_u_dot, M(1,1) = m + X_udot")
    X_wdot: float = _p("kg", "Table 2: X_w_dot, M(1,3) (E-M-SYM)")
    Y_v: float = _p("N s/m", "Table 2: Y_v ('Y_s')")
    Y_vv: float = _p("N s^2/m^2", "Table 2: Y_v|v| (E-DAMP-SIGN)")
    Y_vdot: float = _p("kg", "Table 2: Y_v_dot (E-ADDED-SIGN)")
    Y_rdot: float = _p("kg m", "Table 2: Y_r_dot, M(2,4) = Y_rdot + m x_g (E-M-SYM)")
    Z_w: float = _p("N s/m", "Table 2: Z_w")
    Z_ww: float = _p("N s^2/m^2", "Table 2: Z_w|w| (E-1E-6)")
    Z_udot: float = _p("kg", "Table 2: Z_u_dot, M(3,1)")
    Z_wdot: float = _p("kg", "Table 2: Z_w_dot (E-ADDED-SIGN, E-1E-6)")
    Z_0: float = _p("N s^2/m^2", "Table 2: Z_0, D(3,1) = Z_0 |u|")
    N_r: float = _p("N m s/rad", "Table 2: N_r (E-DAMP-SIGN, E-KP)")
    N_rr: float = _p("N m s^2/rad^2", "Table 2: N_r|r| (E-KP, E-1E-6)")
    N_vdot: float = _p("kg m", "Table 2: N_v_dot, M(4,2) = m x_g + N_vdot")
    N_rdot: float = _p("kg m^2", "Table 2: N_r_dot (E-ADDED-SIGN)")

    def __post_init__(self) -> None:
        _require_finite(self)
        if self.mass_kg <= 0.0:
            raise ValueError(f"mass_kg must be positive, got {self.mass_kg!r}")


@dataclass(frozen=True, kw_only=True)
class HsmcGains:
    """Gains of the hierarchical sliding-mode law, eqs. (16), (17), (21).

    ``s1 = k1 e1 + e2``, ``s2 = k2 e3 + e4``, ``S = lam s1 + beta s2``, and the reaching law
    ``S_dot = -k S - sigma sgn(S)`` (eq. 22). ``f2_form`` selects the nominal f2 the law uses:
    ``"eq24"`` (the derivation's sign) or ``"eq14-printed"`` (the sign typo of eqs. 13/14,
    E-F2-SIGN), kept runnable.
    """

    k1: float = _p("1/s", "eq. (16)")
    k2: float = _p("1/s", "eq. (16)")
    lam: float = _p("-", "eq. (17): lambda")
    beta: float = _p("-", "eq. (17)")
    k: float = _p("1/s", "eq. (21)")
    sigma: float = _p("m/s^2 (mixed: S mixes m/s and rad/s)", "eq. (21)")
    f2_form: str = _p("-", "E-F2-SIGN", choices=("eq24", "eq14-printed"))

    def __post_init__(self) -> None:
        _require_finite(self)
        for name in ("k1", "k2", "lam", "beta"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"{name} must be positive (eqs. 16-17), got {getattr(self, name)!r}")
        for name in ("k", "sigma"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)!r}")
        _require_choice(self, "f2_form")


@dataclass(frozen=True, kw_only=True)
class ObserverParams:
    """Neural-network observer of Sec. 3.2-3.3, eqs. (25)-(29) and the W-hat / H-hat laws.

    The observer is ``v2hat_dot = A v2hat + W^T h(H^T v2hat) + g2 tau + L v2tilde`` (eq. 28),
    with ``A_c = A - L`` given by the paper and the split chosen here as ``A = A_c + L`` with
    ``L = injection_gain`` (E-AC-SPLIT). The estimate of f2 is ``A v2hat + W^T h(H^T v2hat)``
    (eq. 26 at the observer's state, E-NN-ENTRY). ``h_i(z) = exp(-((z_i - c_i)/width)^2)``
    with centres ``c_i`` evenly spaced on ``[-centre_span, centre_span]`` (E-NN-INIT).
    """

    a_c: tuple[tuple[float, float], tuple[float, float]] = _p("1/s", "Sec. 4: A_c (E-AC)")
    injection_gain: tuple[tuple[float, float], tuple[float, float]] = _p(
        "1/s", "eq. (28): C, not given (E-AC-SPLIT)"
    )
    F1: float = _p("-", "Sec. 4: F1")
    F2: float = _p("-", "Sec. 4: F2")
    psi1: float = _p("-", "Sec. 4: psi1")
    psi2: float = _p("-", "Sec. 4: psi2")
    n_neurons: int = _p("-", "Sec. 4: 25 neural components")
    centre_span: float = _p("-", "not given (E-NN-INIT)")
    width: float = _p("-", "not given (E-NN-INIT)")
    init_std_w: float = _p("-", "not given (E-NN-INIT): W-hat(0) ~ N(0, init_std_w^2)")
    init_std_h: float = _p("-", "not given (E-NN-INIT): H-hat(0) ~ N(0, init_std_h^2)")
    activation_derivative: str = _p(
        "-", "E-PHI", choices=("as-printed", "exact-gaussian")
    )

    def __post_init__(self) -> None:
        _require_finite(self)
        for name in ("a_c", "injection_gain"):
            matrix = getattr(self, name)
            if len(matrix) != 2 or any(len(row) != 2 for row in matrix):
                raise ValueError(f"{name} must be a 2x2 matrix, got {matrix!r}")
        for name in ("F1", "F2", "psi1", "psi2", "init_std_w", "init_std_h", "centre_span"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name)!r}")
        if self.width <= 0.0:
            raise ValueError(f"width must be positive, got {self.width!r}")
        if not isinstance(self.n_neurons, int) or self.n_neurons < 1:
            raise ValueError(f"n_neurons must be a positive integer, got {self.n_neurons!r}")
        _require_choice(self, "activation_derivative")


@dataclass(frozen=True, kw_only=True)
class PidGains:
    """Gains of the body-frame PID baseline (:class:`controllers.baselines.BodyFramePID`)."""

    kp: tuple[float, float] = _p("N/m", "baseline; pole placement, see BASELINE_PID")
    ki: tuple[float, float] = _p("N/(m s)", "baseline")
    kd: tuple[float, float] = _p("N s/m", "baseline")
    integral_limit: float = _p("m s", "anti-windup clamp of the integral")

    def __post_init__(self) -> None:
        _require_finite(self)
        if min(*self.kp, *self.ki, *self.kd) < 0.0 or self.integral_limit <= 0.0:
            raise ValueError("PID gains must be non-negative and integral_limit positive")


@dataclass(frozen=True, kw_only=True)
class SmcGains:
    """Gains of the conventional SMC baseline (:class:`controllers.baselines.ConventionalSMC`)."""

    lam: tuple[float, float] = _p("1/s", "sliding-surface slope, Slotine & Li eq. 7.3")
    k: tuple[float, float] = _p("1/s", "proportional reaching gain")
    eta: tuple[float, float] = _p("m/s^2", "switching gain")
    boundary_layer: float = _p("m/s", "0 = sgn; > 0 = sat(s / phi)")

    def __post_init__(self) -> None:
        _require_finite(self)
        if min(*self.lam, *self.k, *self.eta) <= 0.0 or self.boundary_layer < 0.0:
            raise ValueError("SMC gains must be positive and boundary_layer non-negative")


def _require_finite(obj: Any) -> None:
    for f in fields(obj):
        if "choices" in f.metadata:
            continue
        value = getattr(obj, f.name)
        for x in _flatten(value):
            if isinstance(x, bool) or not isinstance(x, int | float):
                raise ValueError(f"{f.name} must be a number, got {value!r}")
            if not math.isfinite(x):
                raise ValueError(f"{f.name} must be finite, got {value!r}")


def _flatten(value: Any) -> list[Any]:
    if isinstance(value, tuple | list):
        return [x for item in value for x in _flatten(item)]
    return [value]


def _require_choice(obj: Any, name: str) -> None:
    choices = next(f.metadata["choices"] for f in fields(obj) if f.name == name)
    if getattr(obj, name) not in choices:
        raise ValueError(f"{name} must be one of {', '.join(choices)}; got {getattr(obj, name)!r}")


# --- presets -------------------------------------------------------------------------------

#: Table 2 exactly as printed (symbols resolved as in the errata, E-TABLE2-SYMBOLS).
PAPER_PRINTED_VEHICLE = VehicleParams(
    mass_kg=18.5,
    x_g_m=0.5,
    y_g_m=0.5,
    inertia_z_kgm2=-12.32,
    X_u=6.53,
    X_uu=-0.58,
    X_udot=6.83e-6,
    X_wdot=-1.13e-6,
    Y_v=0.08,
    Y_vv=-0.62,
    Y_vdot=-0.85,
    Y_rdot=-1.03,
    Z_w=4.57,
    Z_ww=1.15e-6,
    Z_udot=0.32,
    Z_wdot=-0.32e-6,
    Z_0=0.0,
    N_r=-12.32,
    N_rr=0.5e-6,
    N_vdot=0.32,
    N_rdot=-2.15,
)

#: Table 2 with only the changes of E-IZ, E-DAMP-SIGN, E-ADDED-SIGN and E-M-SYM.
PAPER_CORRECTED_VEHICLE = replace(
    PAPER_PRINTED_VEHICLE,
    inertia_z_kgm2=12.32,  # E-IZ
    N_r=12.32,  # E-DAMP-SIGN
    X_uu=0.58,  # E-DAMP-SIGN
    Y_vv=0.62,  # E-DAMP-SIGN
    Y_vdot=0.85,  # E-ADDED-SIGN
    Z_wdot=0.32e-6,  # E-ADDED-SIGN
    N_rdot=2.15,  # E-ADDED-SIGN
    X_wdot=0.32,  # E-M-SYM: X_wdot := Z_udot
    Y_rdot=0.32,  # E-M-SYM: Y_rdot := N_vdot
)

#: Sec. 4 text: lambda = 600, beta = 2.5, k = 100, sigma = 5, k1 = 0.1, k2 = 0.05 (E-GAINS).
PAPER_TEXT_GAINS = HsmcGains(k1=0.1, k2=0.05, lam=600.0, beta=2.5, k=100.0, sigma=5.0, f2_form="eq24")
#: Table 2: lambda = 500, beta = 2.5, k = 100, sigma = 5, k1 = 0.05, k2 = 5 (E-GAINS).
PAPER_TABLE_GAINS = HsmcGains(k1=0.05, k2=5.0, lam=500.0, beta=2.5, k=100.0, sigma=5.0, f2_form="eq24")

#: Sec. 4 observer as printed: A_c = [[4, 2], [1, 3]], eigenvalues +5, +2 (E-AC).
PAPER_PRINTED_OBSERVER = ObserverParams(
    a_c=((4.0, 2.0), (1.0, 3.0)),
    injection_gain=((0.0, 0.0), (0.0, 0.0)),
    F1=2.0,
    F2=0.2,
    psi1=1.0,
    psi2=0.3,
    n_neurons=25,
    centre_span=1.0,
    width=1.0,
    init_std_w=0.1,
    init_std_h=1.0,
    activation_derivative="as-printed",
)
#: Only A_c differs: A_c = -[[4, 2], [1, 3]], eigenvalues -5, -2 (E-AC).
PAPER_CORRECTED_OBSERVER = replace(PAPER_PRINTED_OBSERVER, a_c=((-4.0, -2.0), (-1.0, -3.0)))

#: Pole placement on the nominal surge/sway dynamics (m + X_udot) s^2 + (X_u + kd) s + kp with a
#: double pole at 0.5 rad/s: kp = m omega^2 ~ 5 N/m, kd = 2 m omega - X_u (surge 12, sway 19 N s/m),
#: ki = kp omega / 10 (a slow integral), integral clamp 400 m s (100 N of integral authority).
#: Not tuned on any scenario.
BASELINE_PID = PidGains(kp=(5.0, 5.0), ki=(0.25, 0.25), kd=(12.0, 19.0), integral_limit=400.0)
#: Sliding slope 0.5 1/s (the same bandwidth as the PID), reaching gain 1 1/s, switching gain
#: 1.5 m/s^2 (above the paper's disturbance bound over the nominal mass, 20 N / 18.5 kg = 1.08 m/s^2)
#: and a 0.05 m/s boundary layer. Not tuned on any scenario.
BASELINE_SMC = SmcGains(lam=(0.5, 0.5), k=(1.0, 1.0), eta=(1.5, 1.5), boundary_layer=0.05)

VEHICLE_PRESETS: dict[str, VehicleParams] = {
    "paper-printed": PAPER_PRINTED_VEHICLE,
    "paper-corrected": PAPER_CORRECTED_VEHICLE,
}
GAIN_PRESETS: dict[str, HsmcGains] = {
    "paper-text": PAPER_TEXT_GAINS,
    "paper-table": PAPER_TABLE_GAINS,
}
OBSERVER_PRESETS: dict[str, ObserverParams] = {
    "paper-printed": PAPER_PRINTED_OBSERVER,
    "paper-corrected": PAPER_CORRECTED_OBSERVER,
}
DEFAULT_OBSERVER = "paper-corrected"  # E-AC: the printed A_c diverges within seconds
PID_PRESETS: dict[str, PidGains] = {"baseline-pid": BASELINE_PID}
SMC_PRESETS: dict[str, SmcGains] = {"baseline-smc": BASELINE_SMC}

T = TypeVar("T", VehicleParams, HsmcGains, ObserverParams, PidGains, SmcGains)


def resolve(kind: type[T], name_or_path: str) -> tuple[T, str]:
    """Return the parameter set named ``name_or_path`` (a preset name or a TOML file).

    Returns the set and a provenance string (``preset:<name>`` or ``file:<path>``).
    Raises :class:`ConfigError` naming the unknown preset, the file, or the bad field.
    """
    presets = _presets_for(kind)
    if name_or_path in presets:
        return presets[name_or_path], f"preset:{name_or_path}"
    path = Path(name_or_path)
    if path.suffix != ".toml" and not path.exists():
        raise ConfigError(
            f"unknown {_label(kind)} '{name_or_path}': expected one of "
            f"{', '.join(sorted(presets))} or a .toml file"
        )
    return from_toml(kind, path), f"file:{path}"


def from_toml(kind: type[T], path: Path) -> T:
    """Read a parameter set from a TOML file (same field names, optional ``base`` preset)."""
    table = read_toml(path, _label(kind))
    return from_mapping(kind, table, where=str(path))


def from_mapping(kind: type[T], table: dict[str, Any], where: str) -> T:
    """Build a parameter set from a mapping; ``where`` names the source in error messages."""
    table = dict(table)
    presets = _presets_for(kind)
    base_name = table.pop("base", None)
    names = {f.name for f in fields(kind)}
    unknown = sorted(set(table) - names)
    if unknown:
        raise ConfigError(f"{where}: unknown {_label(kind)} field '{unknown[0]}'")
    values: dict[str, Any]
    if base_name is not None:
        if base_name not in presets:
            raise ConfigError(
                f"{where}: unknown base preset '{base_name}' (expected {', '.join(sorted(presets))})"
            )
        values = asdict(presets[base_name])
    else:
        missing = sorted(names - set(table))
        if missing:
            raise ConfigError(
                f"{where}: missing {_label(kind)} field '{missing[0]}' (or give base = \"<preset>\")"
            )
        values = {}
    values.update({k: _tuplify(v) for k, v in table.items()})
    try:
        return kind(**values)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{where}: {exc}") from None


def to_dict(params: Any) -> dict[str, Any]:
    """Plain-data form (for ``config.json``); tuples become lists."""
    return asdict(params)


def _tuplify(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_tuplify(v) for v in value)
    return value


def _presets_for(kind: type[Any]) -> dict[str, Any]:
    presets: dict[type[Any], dict[str, Any]] = {
        VehicleParams: VEHICLE_PRESETS, HsmcGains: GAIN_PRESETS, ObserverParams: OBSERVER_PRESETS,
        PidGains: PID_PRESETS, SmcGains: SMC_PRESETS}
    return presets[kind]


def _label(kind: type[Any]) -> str:
    labels: dict[type[Any], str] = {
        VehicleParams: "vehicle parameter set", HsmcGains: "gain set", ObserverParams: "observer set",
        PidGains: "PID gain set", SmcGains: "SMC gain set"}
    return labels[kind]
