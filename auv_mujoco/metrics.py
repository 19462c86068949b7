"""Metrics of one run, computed in bulk from the full-rate trajectory (definitions: docs/metrics.md).

Per DOF, with error ``e(t) = y(t) - r(t)``:

* ``band``: the settling band, ``max(SETTLING_FRACTION * scale, BAND_FLOOR[dof])`` with
  ``scale = max_t |r(t) - y(0)|`` (the step size for a constant reference, the largest
  excursion of the reference from the start for a time-varying one).
* ``settling_time_s``: the first time after which ``|e|`` stays inside the band until the end;
  ``None`` when the last sample is outside it (never settles); 0 when it never leaves it.
* ``overshoot_pct``: for a constant reference with a step larger than the band floor,
  ``100 * max(0, max_t sign(step) (y - r)) / |step|``; ``None`` otherwise (a zero step or a
  time-varying reference has no overshoot; see ``max_abs_error`` for the excursion).
* ``final_error``: signed ``e`` at the last sample; ``max_abs_error``: ``max_t |e|``;
  ``rms_error_second_half``: RMS of ``e`` over the second half of the run.

Global: ``max_abs_tau`` and ``tau_tv_per_s`` (total variation ``sum |tau_k+1 - tau_k|`` divided
by the duration), per channel [X, Y]; ``s_sign_flips_per_s`` per component of S;
``w_norm_max`` / ``w_norm_final`` (None without an observer); ``heave_invariant_drift``
``= max_t |Phi(t) - Phi(0)|``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from auv_mujoco.scenarios import DOF_NAMES
from auv_mujoco.trajectory import Trajectory

SETTLING_FRACTION = 0.02
#: Absolute floor of the settling band per DOF (m, m, m, rad).
BAND_FLOOR = {"x": 0.01, "y": 0.01, "z": 0.01, "psi": 0.01}


def dof_metrics(t: np.ndarray, y: np.ndarray, r: np.ndarray, dof: str,
                constant_reference: bool) -> dict[str, float | None]:
    """Settling, overshoot and error metrics of one DOF (see the module docstring)."""
    e = y - r
    scale = float(np.max(np.abs(r - y[0])))
    band = max(SETTLING_FRACTION * scale, BAND_FLOOR[dof])
    outside = np.flatnonzero(np.abs(e) > band)
    if outside.size == 0:
        settling: float | None = 0.0
    elif outside[-1] == e.size - 1:
        settling = None
    else:
        settling = float(t[outside[-1] + 1])
    step = float(r[-1] - y[0])
    overshoot: float | None = None
    if constant_reference and abs(step) > BAND_FLOOR[dof]:
        overshoot = 100.0 * max(0.0, float(np.max(np.sign(step) * e))) / abs(step)
    half = e[e.size // 2:]
    return {
        "band": band,
        "final_error": float(e[-1]),
        "settling_time_s": settling,
        "overshoot_pct": overshoot,
        "max_abs_error": float(np.max(np.abs(e))),
        "rms_error_second_half": float(np.sqrt(np.mean(half * half))),
    }


def sign_flips(x: np.ndarray) -> int:
    """Number of sign changes along a signal, ignoring exact zeros."""
    s = np.sign(x)
    s = s[s != 0]
    return int(np.count_nonzero(s[1:] != s[:-1]))


def compute_metrics(tr: Trajectory, constant_reference: tuple[bool, ...]) -> dict[str, Any]:
    """All metrics of a run as plain JSON-ready data (NaN and infinity become None)."""
    duration = tr.t_end if tr.t_end > 0 else float("nan")
    dof = {
        name: dof_metrics(tr.t, tr.eta[:, i], tr.eta_d[:, i], name, constant_reference[i])
        for i, name in enumerate(DOF_NAMES)
    }
    dtau = np.abs(np.diff(tr.tau, axis=0))
    w_valid = not np.all(np.isnan(tr.w_norm))
    metrics: dict[str, Any] = {
        "status": tr.status,
        "cause": tr.cause or None,
        "t_end": tr.t_end,
        "dof": dof,
        "max_abs_tau": np.max(np.abs(tr.tau), axis=0).tolist(),
        "tau_tv_per_s": (np.sum(dtau, axis=0) / duration).tolist(),
        "s_sign_flips_per_s": [sign_flips(tr.S[:, j]) / duration for j in range(2)],
        "w_norm_max": float(np.nanmax(tr.w_norm)) if w_valid else None,
        "w_norm_final": float(tr.w_norm[-1]) if w_valid else None,
        "w_norm_mean_second_half": float(np.nanmean(tr.w_norm[tr.n // 2:])) if w_valid else None,
        "heave_invariant_initial": float(tr.phi[0]),
        "heave_invariant_drift": float(np.max(np.abs(tr.phi - tr.phi[0]))),
    }
    return clean_json(metrics)


def clean_json(value: Any) -> Any:
    """Replace NaN and infinities by None, recursively; numpy scalars by Python numbers."""
    if isinstance(value, dict):
        return {k: clean_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [clean_json(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
