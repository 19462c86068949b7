"""Errata ids (full text in ``docs/ERRATA.md``) and which of them a run relies on."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from auv_mujoco.runner import RunSpec

#: id -> one-line summary. ``tests/test_errata.py`` checks this against docs/ERRATA.md.
ERRATA: dict[str, str] = {
    "E-TABLE2-SYMBOLS": "Table 2 symbols resolved (s = v; Y_r, N_s read as Y_r_dot, N_v_dot)",
    "E-M22": "M21 printed twice, M22 missing: M22 = diag(m + Z_wdot, I_z + N_rdot)",
    "E-KP": "roll damping K_p in D(nu)'s yaw slot: yaw damping N_r + N_r|r| |r| used",
    "E-C-SYM": "'C(nu) = C^T(nu)' is false: eq. (5) is skew-symmetric",
    "E-A1A2": "a1, a2 of C(nu) undefined: a1 = X_udot u + X_wdot w, a2 = Y_vdot v + Y_rdot r",
    "E-C21": "C21 printed after eq. (7) contradicts eq. (5): eq. (5) used",
    "E-EQ9": "eq. (9) M12 M12^-1 read as M12 M22^-1",
    "E-F2-SIGN": "eqs. (13)/(14) +Cbar1 nu1 in f2 contradict eqs. (12)/(24): eq. (24) by default",
    "E-IZ": "I_z = -12.32 is a negative inertia: +12.32 in paper-corrected",
    "E-IZ-ORIGIN": "I_z taken about the body origin (eq. 1 has explicit m x_g, m y_g terms)",
    "E-DAMP-SIGN": "N_r, X_u|u|, Y_v|v| negative (anti-damping): positive in paper-corrected",
    "E-ADDED-SIGN": "Y_vdot, Z_wdot, N_rdot negative added mass: positive in paper-corrected",
    "E-M-SYM": "M not symmetric: X_wdot := Z_udot, Y_rdot := N_vdot in paper-corrected",
    "E-1E-6": "several coefficients of order 1e-6 look like unit errors: kept as printed",
    "E-GAINS": "Sec. 4 text and Table 2 give different HSMC gains: both kept",
    "E-AC": "A_c = [[4, 2], [1, 3]] is not Hurwitz: negated in the paper-corrected observer",
    "E-AC-SPLIT": "A and the injection gain C of eq. (28) not given: A = A_c + L, L = 0",
    "E-NN-INIT": "initial weights, centres and widths of the NN not given: seeded choices",
    "E-NN-DIMS": "W-hat in R^(N x n) read as 25 x 2 and H-hat as 2 x 25",
    "E-PHI": "phi of the H-hat law undefined: 1 - h^2 as printed; exact Gaussian optional",
    "E-NN-ENTRY": "where the NN enters is unstated: f2-hat replaces f2 in tau_eq2",
    "E-DIST": "frame of the disturbance unstated: body-frame surge/sway forces added to tau",
    "E-S-FRAMES": "s1 adds a world-frame position error to a body-frame velocity: as printed",
    "E-DT": "time steps unstated: 1 kHz control, zero-order hold, 1 ms RK4 physics",
    "E-OBS-INT": "observer integration unstated: forward Euler at the control step",
    "E-SGN0": "sgn(0) = 0",
}

_ALWAYS = ("E-TABLE2-SYMBOLS", "E-M22", "E-KP", "E-A1A2", "E-C21", "E-EQ9", "E-IZ-ORIGIN",
           "E-1E-6", "E-DIST", "E-S-FRAMES", "E-DT", "E-SGN0")
_OBSERVER = ("E-AC-SPLIT", "E-NN-INIT", "E-NN-DIMS", "E-PHI", "E-NN-ENTRY", "E-OBS-INT")
_BY_SOURCE = {
    ("vehicle", "preset:paper-corrected"): ("E-IZ", "E-DAMP-SIGN", "E-ADDED-SIGN", "E-M-SYM"),
    ("observer", "preset:paper-corrected"): ("E-AC",),
}


def errata_in_force(spec: RunSpec) -> list[str]:
    """Ids of the errata whose resolution the run depends on."""
    ids = list(_ALWAYS)
    if spec.controller == "adaptive-hsmc":
        ids += _OBSERVER
    if spec.gains.f2_form == "eq24":
        ids.append("E-F2-SIGN")
    for axis in ("vehicle", "observer"):
        ids += _BY_SOURCE.get((axis, spec.sources.get(axis, "")), ())
    return ids
