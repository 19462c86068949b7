"""The record of one closed-loop run: preallocated arrays, sampled at the control rate.

=============  ========  ===========================================================
key            shape     meaning (units)
=============  ========  ===========================================================
t              (n,)      time (s)
eta            (n, 4)    x, y, z (m, world, z up), psi (rad, continuous)
nu             (n, 4)    u, v, w (m/s, body), r (rad/s)
tau            (n, 2)    control force X, Y (N, body), held until the next sample
eta_d          (n, 4)    reference (m, rad)
eta_d_dot      (n, 4)    reference derivative (m/s, rad/s)
S              (n, 2)    second-level sliding surface, eq. (17)
s1, s2         (n, 2)    first-level surfaces, eq. (16)
w_norm         (n,)      ||W-hat||_F of the NN observer (NaN without an observer)
phi            (n,)      heave invariant Phi (N s), :func:`model4dof.heave_invariant`
disturbance    (n, 2)    Delta applied at the sample time, body frame (N)
extra_<name>   (n,)      plant-specific channels (e.g. ``extra_roll``, rad)
=============  ========  ===========================================================

``trajectory.npz`` also stores ``status`` ("ok" or "diverged") and ``cause``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from auv_mujoco.atomic import atomic_path

ARRAY_KEYS = ("t", "eta", "nu", "tau", "eta_d", "eta_d_dot", "S", "s1", "s2", "w_norm", "phi",
              "disturbance")


@dataclass
class Trajectory:
    """Arrays of one run (see the module table) plus how it ended."""

    t: np.ndarray
    eta: np.ndarray
    nu: np.ndarray
    tau: np.ndarray
    eta_d: np.ndarray
    eta_d_dot: np.ndarray
    S: np.ndarray
    s1: np.ndarray
    s2: np.ndarray
    w_norm: np.ndarray
    phi: np.ndarray
    disturbance: np.ndarray
    status: str = "ok"
    cause: str = ""
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of samples."""
        return int(self.t.shape[0])

    @property
    def t_end(self) -> float:
        """Time of the last sample (s); for a diverged run, the last finite sample."""
        return float(self.t[-1]) if self.n else 0.0

    def sampled(self, every: int) -> Trajectory:
        """Every ``every``-th sample, always keeping the last one."""
        idx = np.arange(0, self.n, every)
        if self.n and idx[-1] != self.n - 1:
            idx = np.append(idx, self.n - 1)
        arrays = {k: getattr(self, k)[idx] for k in ARRAY_KEYS}
        return Trajectory(**arrays, status=self.status, cause=self.cause,
                          extra={k: v[idx] for k, v in self.extra.items()})

    def save_npz(self, path: Path) -> None:
        """Write ``path`` atomically (temporary name, then rename)."""
        payload: dict[str, np.ndarray] = {k: getattr(self, k) for k in ARRAY_KEYS}
        payload.update({f"extra_{k}": v for k, v in self.extra.items()})
        payload["status"] = np.array(self.status)
        payload["cause"] = np.array(self.cause)
        with atomic_path(path) as tmp, tmp.open("wb") as fh:
            np.savez_compressed(fh, **payload)  # type: ignore[arg-type]

    @classmethod
    def load_npz(cls, path: Path) -> Trajectory:
        """Read a trajectory written by :meth:`save_npz`."""
        with np.load(path) as data:
            arrays = {k: data[k] for k in ARRAY_KEYS}
            extra = {k[len("extra_"):]: data[k] for k in data.files if k.startswith("extra_")}
            return cls(**arrays, status=str(data["status"]), cause=str(data["cause"]), extra=extra)

    def equal(self, other: Trajectory) -> bool:
        """Bit-for-bit equality of every array and of the status."""
        same_arrays = all(
            np.array_equal(getattr(self, f.name), getattr(other, f.name), equal_nan=True)
            for f in fields(self) if f.name in ARRAY_KEYS
        )
        same_extra = self.extra.keys() == other.extra.keys() and all(
            np.array_equal(self.extra[k], other.extra[k], equal_nan=True) for k in self.extra
        )
        return same_arrays and same_extra and (self.status, self.cause) == (other.status, other.cause)
