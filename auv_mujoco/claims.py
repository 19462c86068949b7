"""The quantitative claims of Sec. 4 of the paper, and the rule that judges each one.

Rules (also in ``docs/metrics.md``): "about T s" holds when the measured settling time lies in
``[T / APPROX_FACTOR, T * APPROX_FACTOR]``; "about P %" likewise for the overshoot; "no
overshoot" holds when the overshoot is at most ``NO_OVERSHOOT_PCT``; "weight norm reaches
zero" holds when the final norm is at most ``ZERO_FRACTION`` of its maximum; "tracks the
sinusoid" holds when the RMS error over the second half is at most ``TRACK_FRACTION`` of the
amplitude; "negligible fluctuation" holds when that RMS is at most ``NEGLIGIBLE_RAD``.
A claim on a run that diverged is ``not measured``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

APPROX_FACTOR = 1.5
NO_OVERSHOOT_PCT = 2.0
ZERO_FRACTION = 0.05
TRACK_FRACTION = 0.05
NEGLIGIBLE_RAD = 0.05

HOLDS, FAILS, NOT_MEASURED = "holds", "fails", "not measured"


@dataclass(frozen=True)
class Claim:
    """One sentence of the paper and how it is measured on a run's metrics."""

    id: str
    scenario: str
    text: str
    claimed: str
    measure: Callable[[dict[str, Any]], float | None]
    unit: str
    judge: Callable[[float | None], bool]


def _dof(dof: str, key: str) -> Callable[[dict[str, Any]], float | None]:
    return lambda m: m["dof"][dof][key]


def _about(target: float) -> Callable[[float | None], bool]:
    return lambda v: v is not None and target / APPROX_FACTOR <= v <= target * APPROX_FACTOR


def _at_most(limit: float) -> Callable[[float | None], bool]:
    return lambda v: v is not None and v <= limit


def _max_of(dofs: tuple[str, ...], key: str) -> Callable[[dict[str, Any]], float | None]:
    def measure(m: dict[str, Any]) -> float | None:
        values = [m["dof"][d][key] for d in dofs]
        return None if any(v is None for v in values) else max(values)
    return measure


def _w_final_fraction(m: dict[str, Any]) -> float | None:
    if m["w_norm_max"] in (None, 0.0) or m["w_norm_final"] is None:
        return None
    return m["w_norm_final"] / m["w_norm_max"]


def _psi_fluctuates(m: dict[str, Any]) -> float | None:
    psi = m["dof"]["psi"]
    return psi["rms_error_second_half"] if psi["max_abs_error"] > psi["band"] else None


def _track(dof: str, amplitude: float) -> Callable[[dict[str, Any]], float | None]:
    return lambda m: m["dof"][dof]["rms_error_second_half"] / amplitude


CLAIMS: tuple[Claim, ...] = (
    Claim("s1-x-settling", "paper-s1", "x reaches 11 m after about 30 s", "~30 s",
          _dof("x", "settling_time_s"), "s", _about(30.0)),
    Claim("s1-y-settling", "paper-s1", "y reaches 8 m after about 50 s", "~50 s",
          _dof("y", "settling_time_s"), "s", _about(50.0)),
    Claim("s1-z-settling", "paper-s1", "sinks to 5 m after about 15 s", "~15 s",
          _dof("z", "settling_time_s"), "s", _about(15.0)),
    Claim("s1-psi-settling", "paper-s1", "rotates to 0.6 rad after about 40 s", "~40 s",
          _dof("psi", "settling_time_s"), "s", _about(40.0)),
    Claim("s1-x-no-overshoot", "paper-s1", "no overshoot in x", "0 %",
          _dof("x", "overshoot_pct"), "%", _at_most(NO_OVERSHOOT_PCT)),
    Claim("s1-z-no-overshoot", "paper-s1", "no overshoot in z", "0 %",
          _dof("z", "overshoot_pct"), "%", _at_most(NO_OVERSHOOT_PCT)),
    Claim("s1-y-overshoot", "paper-s1", "overshoot of about 11 % in y", "~11 %",
          _dof("y", "overshoot_pct"), "%", _about(11.0)),
    Claim("s1-psi-overshoot", "paper-s1", "overshoot of about 21 % in psi", "~21 %",
          _dof("psi", "overshoot_pct"), "%", _about(21.0)),
    Claim("s1-weights-to-zero", "paper-s1", "weight norm reaches zero at the references",
          "final/max -> 0", _w_final_fraction, "-", _at_most(ZERO_FRACTION)),
    Claim("s2-xyz-settling", "paper-s2", "reaches x, y, z targets in less than 40 s", "< 40 s",
          _max_of(("x", "y", "z"), "settling_time_s"), "s", _at_most(40.0)),
    Claim("s2-xyz-no-overshoot", "paper-s2", "no overshoot in x, y, z", "0 %",
          _max_of(("x", "y", "z"), "overshoot_pct"), "%", _at_most(NO_OVERSHOOT_PCT)),
    Claim("s2-psi-fluctuation", "paper-s2",
          "psi overshoots, then fluctuates negligibly under the disturbance", "negligible",
          _psi_fluctuates, "rad", _at_most(NEGLIGIBLE_RAD)),
    Claim("s2-weights-to-zero", "paper-s2", "weight norm reaches zero", "final/max -> 0",
          _w_final_fraction, "-", _at_most(ZERO_FRACTION)),
    Claim("s3-z-settling", "paper-s3", "z reaches -10 m within 20 s", "<= 20 s",
          _dof("z", "settling_time_s"), "s", _at_most(20.0)),
    Claim("s3-z-no-overshoot", "paper-s3", "z without overshoot", "0 %",
          _dof("z", "overshoot_pct"), "%", _at_most(NO_OVERSHOOT_PCT)),
    Claim("s3-x-tracking", "paper-s3", "x tracks 3 sin(0.01 t) very well", "small error",
          _track("x", 3.0), "RMS/amplitude", _at_most(TRACK_FRACTION)),
    Claim("s3-y-tracking", "paper-s3", "y tracks 2 cos(0.01 t) very well", "small error",
          _track("y", 2.0), "RMS/amplitude", _at_most(TRACK_FRACTION)),
    Claim("s3-weights-around-2", "paper-s3", "weight norm maintained around 2", "~2",
          lambda m: m["w_norm_mean_second_half"], "-", _about(2.0)),
)


def judge(claim: Claim, metrics: dict[str, Any]) -> dict[str, Any]:
    """Measured value and verdict of ``claim`` on one run's metrics."""
    if metrics["status"] != "ok":
        return {"measured": None, "verdict": NOT_MEASURED,
                "note": f"{metrics['status']}: {metrics.get('cause')}"}
    value = claim.measure(metrics)
    return {"measured": value, "verdict": HOLDS if claim.judge(value) else FAILS, "note": None}
