"""Generic model audit: structural checks of a parameter set, valid for any values.

Each check computes its verdict from the matrices of :mod:`auv_mujoco.model4dof` (never from
the paper's numbers) and carries the numbers behind it. The checks, in report order:

=================================  ========================================================  ======
check                              passes when                                                source
=================================  ========================================================  ======
``inertia_positive``               ``I_z > 0`` and ``I_cg = I_z - m (x_g^2 + y_g^2) > 0``       (1)
``mass_matrix_symmetric``          ``||M - M^T||_F / ||M||_F <= 1e-12``                         (4)
``mass_matrix_positive_definite``  eigenvalues of ``(M + M^T)/2`` all > 0                       (4)
``m22_positive_definite``          same for ``M22``                                             (9)
``mbar_positive_definite``         same for ``Mbar = M11 - M12 M22^-1 M21``                     (10)
``damping_dissipative``            ``nu^T D(nu) nu > 0`` on a velocity grid                     (6)
``coriolis_no_power``              ``nu^T C(nu) nu = 0`` on the same grid                       (5)
``observer_ac_hurwitz``            every eigenvalue of ``A_c`` has a negative real part         (29)
``observer_lyapunov_p``            ``A_c^T P + P A_c = -I`` has a symmetric PD solution         3.3
``observer_gain_conditions``       ``psi1 >= F1 alpha^2 / 4`` and ``psi2 >= F2``                (39)
``g2_invertible``                  ``cond(g2) <= 1e12``                                         (21)
``lam_g1_beta_g2_invertible``      ``cond(lam g1 + beta g2) <= 1e12``                           (21)
``heave_reachable``                the depth reference is a rest point the model can reach      (2)
``reaching_condition``             ``sigma > max_t ||(lam g1 + beta g2) Delta(t)||``            (22)
=================================  ========================================================  ======

A singular matrix never raises here: the check that needs it fails and says why.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from auv_mujoco.model4dof import (
    coriolis_matrix,
    damping_matrix,
    heave_invariant,
    mass_matrix,
    model_arrays,
)
from auv_mujoco.params import HsmcGains, ObserverParams, VehicleParams
from auv_mujoco.scenarios import Scenario

#: Relative asymmetry ``||A - A^T||_F / ||A||_F`` below which a matrix counts as symmetric.
SYMMETRY_TOL = 1e-12
#: Largest 2-norm condition number accepted for a matrix the control law inverts.
COND_LIMIT = 1e12
#: ``|nu^T C nu|`` must stay below this times ``max ||C(nu)||_F ||nu||^2`` on the grid.
POWER_TOL = 1e-9
#: Half-widths of the velocity box of the D and C checks: |u|, |v|, |w| (m/s), |r| (rad/s).
VELOCITY_BOX = (2.0, 2.0, 2.0, 2.0)
#: Grid points per velocity axis (odd, so that each axis contains 0).
GRID_POINTS = 9
#: Samples of the disturbance over the scenario's duration.
TIME_POINTS = 20001
#: Input matrix B of eq. (2): ``M nu_dot + C nu + D nu = B tau``, tau = [X, Y] on surge/sway.
INPUT_MATRIX = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]])
#: Index of heave (w, and z in eta) in the 4-DOF vectors.
HEAVE = 2
DOF = ("u", "v", "w", "r")
#: Number of entries of ``Check.numbers`` shown in the text and markdown tables.
KEY_NUMBERS = 3

Numbers = dict[str, float | list[Any] | None]


@dataclass(frozen=True)
class Check:
    """One audit check: a stable snake_case name, its verdict, its numbers and one sentence.

    ``numbers`` holds plain floats, lists and None only (NaN and inf are stored as None); the
    first :data:`KEY_NUMBERS` entries are the headline numbers shown in the tables.
    """

    name: str
    passed: bool
    numbers: Numbers
    detail: str


@dataclass(frozen=True)
class AuditReport:
    """The checks of one audit, in report order."""

    checks: tuple[Check, ...]

    @property
    def passed(self) -> bool:
        """True when every check passes."""
        return all(c.passed for c in self.checks)

    def check(self, name: str) -> Check:
        """Return the check called ``name``; raise ``KeyError`` listing the known names."""
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(f"no check '{name}'; known: {', '.join(c.name for c in self.checks)}")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form ``{"passed": bool, "checks": [...]}`` (no numpy types, no NaN)."""
        return {
            "passed": bool(self.passed),
            "checks": [
                {
                    "name": c.name,
                    "passed": bool(c.passed),
                    "numbers": {k: _plain(v) for k, v in c.numbers.items()},
                    "detail": c.detail,
                }
                for c in self.checks
            ],
        }


def run_audit(
    vehicle: VehicleParams, gains: HsmcGains, observer: ObserverParams, scenario: Scenario
) -> AuditReport:
    """Run every check on one (vehicle, gains, observer, scenario) combination."""
    a_c = np.array(observer.a_c, dtype=float)
    g_matrices = input_gains(vehicle)
    checks = (
        check_inertia(vehicle),
        check_symmetric(mass_matrix(vehicle)),
        check_positive_definite("mass_matrix_positive_definite", "M", mass_matrix(vehicle)),
        check_positive_definite("m22_positive_definite", "M22", mass_matrix(vehicle)[2:, 2:]),
        check_mbar(vehicle),
        check_dissipative(vehicle),
        check_coriolis_power(vehicle),
        check_hurwitz(a_c),
        check_lyapunov(a_c),
        check_observer_conditions(observer),
        check_g2(g_matrices),
        check_sliding_gain(g_matrices, gains),
        check_heave(vehicle, scenario),
        check_reaching(g_matrices, gains, scenario),
    )
    return AuditReport(checks=checks)


# --- rigid body and mass matrix, eqs. (1), (4), (9), (10) ------------------------------------


def check_inertia(p: VehicleParams) -> Check:
    """I_z (about the body origin) and I_cg = I_z - m (x_g^2 + y_g^2) both positive (kg m^2)."""
    i_cg = p.inertia_z_kgm2 - p.mass_kg * (p.x_g_m**2 + p.y_g_m**2)
    ok = p.inertia_z_kgm2 > 0.0 and i_cg > 0.0
    if ok:
        detail = f"I_z = {p.inertia_z_kgm2:.4g} kg m^2 and I_cg = {i_cg:.4g} kg m^2 are positive"
    else:
        bad = [f"I_z = {p.inertia_z_kgm2:.4g}"] if p.inertia_z_kgm2 <= 0.0 else []
        bad += [f"I_cg = I_z - m (x_g^2 + y_g^2) = {i_cg:.4g}"] if i_cg <= 0.0 else []
        detail = f"non-physical yaw inertia: {' and '.join(bad)} kg m^2 (must be > 0)"
    return _check(
        "inertia_positive", ok, detail, i_z=p.inertia_z_kgm2, i_cg=i_cg, mass=p.mass_kg,
        x_g=p.x_g_m, y_g=p.y_g_m,
    )


def relative_asymmetry(a: np.ndarray) -> float:
    """Return ``||A - A^T||_F / ||A||_F`` (0 for the zero matrix)."""
    norm = float(np.linalg.norm(a))
    return float(np.linalg.norm(a - a.T)) / norm if norm > 0.0 else 0.0


def check_symmetric(mass: np.ndarray) -> Check:
    """M of eq. (4) symmetric to :data:`SYMMETRY_TOL`; reports the largest asymmetric pair."""
    asym = relative_asymmetry(mass)
    diff = np.abs(mass - mass.T)
    upper = np.triu_indices(mass.shape[0], k=1)
    top = int(np.argmax(diff[upper]))
    i, j = int(upper[0][top]), int(upper[1][top])
    ok = asym <= SYMMETRY_TOL
    pair = f"M[{i + 1},{j + 1}] = {mass[i, j]:.4g} vs M[{j + 1},{i + 1}] = {mass[j, i]:.4g}"
    if ok:
        detail = f"M is symmetric (relative asymmetry {asym:.3g} <= {SYMMETRY_TOL:g})"
    else:
        detail = f"M is not symmetric (relative asymmetry {asym:.3g}); largest pair {pair}"
    return _check(
        "mass_matrix_symmetric", ok, detail, relative_asymmetry=asym,
        largest_pair=[i + 1, j + 1], largest_pair_values=[mass[i, j], mass[j, i]],
        matrix=mass,
    )


def check_positive_definite(name: str, label: str, a: np.ndarray | None,
                            missing: str = "") -> Check:
    """``x^T A x > 0`` for all x: the eigenvalues of the symmetric part all positive.

    Reports the eigenvalues of A itself too; ``missing`` is the reason when A is undefined.
    """
    if a is None or not np.all(np.isfinite(a)):
        return _check(name, False, f"{label} is undefined: {missing or 'non-finite entries'}",
                      min_sym_eig=None, sym_eig=None, eig_real=None, eig_imag=None)
    sym_eig = np.linalg.eigvalsh(0.5 * (a + a.T))
    eig = np.linalg.eigvals(a)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    asym = relative_asymmetry(a)
    ok = bool(sym_eig[0] > 0.0)
    sym_text = _fmt(sym_eig.tolist())
    if ok:
        detail = f"{label} is positive definite: symmetric-part eigenvalues {sym_text} all > 0"
    else:
        detail = (f"{label} is not positive definite: symmetric-part eigenvalue "
                  f"{sym_eig[0]:.4g} <= 0 (all: {sym_text})")
    if asym > SYMMETRY_TOL:
        detail += (f"; {label} is not symmetric (relative asymmetry {asym:.3g}), "
                   f"its own eigenvalues are {_fmt_eig(eig)}")
    return _check(name, ok, detail, min_sym_eig=sym_eig[0], sym_eig=sym_eig,
                  eig_real=eig.real, eig_imag=eig.imag, relative_asymmetry=asym)


def mbar_matrix(p: VehicleParams) -> np.ndarray:
    """``Mbar = M11 - M12 M22^-1 M21`` of eq. (10); raises ``LinAlgError`` if M22 is singular."""
    mass = mass_matrix(p)
    m11, m12, m21, m22 = mass[:2, :2], mass[:2, 2:], mass[2:, :2], mass[2:, 2:]
    _require_invertible(m22, "M22")
    return m11 - m12 @ np.linalg.solve(m22, m21)


def check_mbar(p: VehicleParams) -> Check:
    """Mbar of eq. (10) positive definite (the inertia the actuated subsystem sees)."""
    try:
        mbar: np.ndarray | None = mbar_matrix(p)
        reason = ""
    except np.linalg.LinAlgError as exc:
        mbar, reason = None, str(exc)
    return check_positive_definite("mbar_positive_definite", "Mbar", mbar, reason)


# --- damping and Coriolis over a velocity box, eqs. (5), (6) ---------------------------------


def velocity_grid(box: tuple[float, ...] = VELOCITY_BOX, n: int = GRID_POINTS) -> np.ndarray:
    """(N, 4) grid of nonzero nu = [u, v, w, r] on ``|nu_i| <= box_i`` with n points per axis."""
    axes = [np.linspace(-b, b, n) for b in box]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(box))
    return grid[np.any(grid != 0.0, axis=1)]


def matrices_on_grid(fn: Callable[[np.ndarray], np.ndarray], nus: np.ndarray,
                     feature: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Evaluate ``fn(nu)`` (4x4) at every row of ``nus``, vectorised when fn is affine.

    Assumes ``fn(nu) = fn(0) + sum_i feature(nu)_i (fn(e_i) - fn(0))`` (D is affine in |nu_i|,
    C linear in nu_i), verifies it at 16 grid points, and falls back to one call per point
    when the assumption fails.
    """
    zero = np.zeros(nus.shape[1])
    base = fn(zero)
    basis = np.array([fn(e) - base for e in np.eye(nus.shape[1])])
    stack = base + np.einsum("ni,ijk->njk", feature(nus), basis)
    probe = np.random.default_rng(0).choice(len(nus), size=min(16, len(nus)), replace=False)
    scale = max(1.0, float(np.max(np.abs(stack))))
    if all(np.allclose(stack[i], fn(nus[i]), rtol=0.0, atol=1e-12 * scale) for i in probe):
        return stack
    return np.array([fn(nu) for nu in nus])


def quadratic_form(mats: np.ndarray, nus: np.ndarray) -> np.ndarray:
    """``nu^T A(nu) nu`` for each grid point (W for D and C)."""
    return np.einsum("ni,nij,nj->n", nus, mats, nus)


def check_dissipative(p: VehicleParams) -> Check:
    """``nu^T D(nu) nu > 0`` for every nonzero nu of :func:`velocity_grid` (eq. 6)."""
    nus = velocity_grid()
    d = matrices_on_grid(lambda nu: damping_matrix(p, nu), nus, np.abs)
    power = quadratic_form(d, nus)
    rayleigh = power / np.einsum("ni,ni->n", nus, nus)
    k, kr = int(np.argmin(power)), int(np.argmin(rayleigh))
    diag = np.diagonal(d, axis1=1, axis2=2)
    diag_min = diag.min(axis=0)
    ok = bool(power[k] > 0.0)
    bad = [f"D_{name}{name} = {diag_min[i]:.4g}" for i, name in enumerate(DOF) if diag_min[i] <= 0]
    if ok:
        detail = (f"D(nu) dissipates on the {len(nus)}-point box: min nu^T D nu = "
                  f"{power[k]:.4g} W at nu = {_fmt(nus[k].tolist())}")
    else:
        detail = (f"D(nu) is not dissipative: nu^T D nu = {power[k]:.4g} W at nu = "
                  f"{_fmt(nus[k].tolist())}")
        detail += f" (diagonal minima {', '.join(bad)})" if bad else " (off-diagonal coupling)"
    return _check(
        "damping_dissipative", ok, detail, min_power=power[k], min_power_at=nus[k],
        diag_min=diag_min, min_rayleigh=rayleigh[kr], min_rayleigh_at=nus[kr],
        box=list(VELOCITY_BOX), n_points=float(len(nus)),
    )


def check_coriolis_power(p: VehicleParams) -> Check:
    """``nu^T C(nu) nu = 0`` on the velocity grid: C of eq. (5) does no work."""
    nus = velocity_grid()
    c = matrices_on_grid(lambda nu: coriolis_matrix(p, nu), nus, lambda x: x)
    power = np.abs(quadratic_form(c, nus))
    scale = float(np.max(np.linalg.norm(c, axis=(1, 2)) * np.einsum("ni,ni->n", nus, nus)))
    k = int(np.argmax(power))
    limit = POWER_TOL * scale
    ok = bool(power[k] <= limit)
    skew = float(np.max(np.linalg.norm(c + np.transpose(c, (0, 2, 1)), axis=(1, 2))))
    verdict = "does no work" if ok else "does work"
    detail = (f"C(nu) {verdict}: max |nu^T C nu| = {power[k]:.3g} W at nu = "
              f"{_fmt(nus[k].tolist())} (limit {limit:.3g}); max ||C + C^T||_F = {skew:.3g}")
    return _check("coriolis_no_power", ok, detail, max_abs_power=power[k], limit=limit,
                  max_skew_residual=skew, max_abs_power_at=nus[k])


# --- observer, Sec. 3.2-3.3 -----------------------------------------------------------------


def check_hurwitz(a_c: np.ndarray) -> Check:
    """Every eigenvalue of the observer error matrix A_c (eq. 29) in the open left half-plane."""
    eig = np.linalg.eigvals(a_c)
    eig = eig[np.lexsort((eig.imag, eig.real))]
    max_re = float(np.max(eig.real))
    ok = max_re < 0.0
    verdict = "Hurwitz" if ok else "not Hurwitz: the observer error does not decay"
    detail = f"A_c is {verdict} (eigenvalues {_fmt_eig(eig)}, max real part {max_re:.4g} 1/s)"
    return _check("observer_ac_hurwitz", ok, detail, max_real_part=max_re, eig_real=eig.real,
                  eig_imag=eig.imag)


def lyapunov_solution(a_c: np.ndarray) -> np.ndarray:
    """P with ``A_c^T P + P A_c = -I`` (Sec. 3.3, theta = 1); may be indefinite or non-finite."""
    return np.asarray(scipy.linalg.solve_continuous_lyapunov(a_c.T, -np.eye(a_c.shape[0])))


def check_lyapunov(a_c: np.ndarray) -> Check:
    """Check that the Lyapunov solution P is symmetric positive definite (iff A_c Hurwitz).

    The Lyapunov operator ``P -> A_c^T P + P A_c`` has eigenvalues ``lambda_i + lambda_j``; when
    one is (numerically) zero there is no unique P and the check fails without solving.
    """
    eig_a = np.linalg.eigvals(a_c)
    pair_sums = np.abs(eig_a[:, None] + eig_a[None, :])
    min_sum = float(np.min(pair_sums))
    problem = ""
    if min_sum <= 1e-10 * max(1.0, float(np.max(np.abs(eig_a)))):
        problem = f"two eigenvalues of A_c sum to zero (min |lambda_i + lambda_j| = {min_sum:.3g})"
    else:
        try:
            p = lyapunov_solution(a_c)
            problem = "" if np.all(np.isfinite(p)) else "the solver returned non-finite entries"
        except (np.linalg.LinAlgError, ValueError) as exc:
            problem = f"the solver failed ({exc})"
    if problem:
        detail = f"A_c^T P + P A_c = -I has no unique solution: {problem}"
        return _check("observer_lyapunov_p", False, detail, min_eig=None, eig=None, p=None,
                      residual=None, min_eig_pair_sum=min_sum)
    residual = float(np.linalg.norm(a_c.T @ p + p @ a_c + np.eye(a_c.shape[0])))
    asym = relative_asymmetry(p)
    eig = np.linalg.eigvalsh(0.5 * (p + p.T))
    ok = bool(eig[0] > 0.0 and asym <= 1e-9)
    kind = "symmetric positive definite" if ok else "not positive definite"
    detail = f"P solving A_c^T P + P A_c = -I is {kind}: eigenvalues {_fmt(eig.tolist())}"
    if asym > 1e-9:
        detail += f"; P is not symmetric (relative asymmetry {asym:.3g})"
    return _check("observer_lyapunov_p", ok, detail, min_eig=eig[0], eig=eig, p=p,
                  residual=residual, relative_asymmetry=asym)


def check_observer_conditions(obs: ObserverParams) -> Check:
    """Sec. 3.3 / eq. (39): ``psi1 >= F1 alpha^2 / 4`` and ``psi2 >= F2``, alpha = ||A_c^-1||_2."""
    a_c = np.array(obs.a_c, dtype=float)
    try:
        _require_invertible(a_c, "A_c")
        alpha: float | None = float(np.linalg.norm(np.linalg.inv(a_c), 2))
    except np.linalg.LinAlgError:
        alpha = None
    psi1_min = None if alpha is None else obs.F1 * alpha**2 / 4.0
    ok1 = psi1_min is not None and obs.psi1 >= psi1_min
    ok2 = obs.psi2 >= obs.F2
    parts = [
        f"psi1 = {obs.psi1:.4g} {'>=' if ok1 else '<'} F1 alpha^2/4 = {_fmt(psi1_min)}"
        if alpha is not None else "A_c is singular, so alpha = ||A_c^-1|| is unbounded",
        f"psi2 = {obs.psi2:.4g} {'>=' if ok2 else '<'} F2 = {obs.F2:.4g}",
    ]
    detail = (f"observer conditions {'hold' if ok1 and ok2 else 'fail'}: "
              f"alpha = {_fmt(alpha)}; " + "; ".join(parts))
    return _check("observer_gain_conditions", ok1 and ok2, detail, alpha=alpha,
                  psi1=obs.psi1, psi1_min=psi1_min, psi2=obs.psi2, psi2_min=obs.F2)


# --- input gains of the reduced model, eqs. (14), (21) --------------------------------------


@dataclass(frozen=True)
class InputGains:
    """g1, g2 of eq. (14) from :func:`model4dof.model_arrays`, or why they are undefined."""

    g1: np.ndarray | None
    g2: np.ndarray | None
    reason: str = ""


def input_gains(p: VehicleParams) -> InputGains:
    """g1 = Mbar^-1 and g2 = -M22^-1 M21 Mbar^-1 (eq. 14); never raises."""
    try:
        mass = mass_matrix(p)
        _require_invertible(mass[2:, 2:], "M22")
        _require_invertible(mbar_matrix(p), "Mbar")
        arrays = model_arrays(p)
    except np.linalg.LinAlgError as exc:
        return InputGains(None, None, str(exc))
    return InputGains(arrays.g1, arrays.g2)


def check_condition(name: str, label: str, a: np.ndarray | None, missing: str) -> Check:
    """Check a matrix the law inverts: 2-norm condition number finite and <= COND_LIMIT."""
    if a is None:
        return _check(name, False, f"{label} is undefined: {missing}", cond=None,
                      min_singular_value=None, singular_values=None)
    sv = np.linalg.svd(a, compute_uv=False)
    cond = float(sv[0] / sv[-1]) if sv[-1] > 0.0 else math.inf
    ok = math.isfinite(cond) and cond <= COND_LIMIT
    if ok:
        detail = f"{label} is invertible: condition number {cond:.4g}"
    elif math.isfinite(cond):
        detail = f"{label} is numerically singular: condition number {cond:.4g} > {COND_LIMIT:g}"
    else:
        detail = f"{label} is singular (smallest singular value 0)"
    return _check(name, ok, detail, cond=cond, min_singular_value=sv[-1], singular_values=sv,
                  matrix=a)


def check_g2(gm: InputGains) -> Check:
    """g2 of eq. (14) invertible, as tau_eq2 = -g2^-1 (...) of eq. (21) requires."""
    return check_condition("g2_invertible", "g2", gm.g2, gm.reason)


def sliding_gain(gm: InputGains, gains: HsmcGains) -> np.ndarray | None:
    """``lam g1 + beta g2``: how tau (and the disturbance) enters S_dot (eqs. 17, 21)."""
    if gm.g1 is None or gm.g2 is None:
        return None
    return gains.lam * gm.g1 + gains.beta * gm.g2


def check_sliding_gain(gm: InputGains, gains: HsmcGains) -> Check:
    """``lam g1 + beta g2`` invertible, as tau_sw of eq. (21) requires."""
    return check_condition("lam_g1_beta_g2_invertible", "lam g1 + beta g2",
                           sliding_gain(gm, gains), gm.reason)


# --- heave, eq. (2) row 3 ------------------------------------------------------------------


def heave_row_coupling(p: VehicleParams) -> float:
    """Largest dependence of the heave row on v and r (N, or kg for M), over the velocity grid.

    Zero when the heave equation involves only u and w, the precondition of the invariant of
    :func:`model4dof.heave_invariant`.
    """
    nus = velocity_grid()
    mass_row = mass_matrix(p)[HEAVE]
    uw_only = nus * np.array([1.0, 0.0, 1.0, 0.0])
    rows = []
    for fn, feature in ((lambda nu: damping_matrix(p, nu), np.abs),
                        (lambda nu: coriolis_matrix(p, nu), lambda x: x)):
        full = np.einsum("nj,nj->n", matrices_on_grid(fn, nus, feature)[:, HEAVE], nus)
        part = np.einsum("nj,nj->n", matrices_on_grid(fn, uw_only, feature)[:, HEAVE], uw_only)
        rows.append(float(np.max(np.abs(full - part))))
    return max([*rows, abs(mass_row[1]), abs(mass_row[3])])


def check_heave(p: VehicleParams, scenario: Scenario) -> Check:
    """Can the scenario's depth reference be held at rest? (the invariant Phi of eq. 2, row 3).

    With no heave input and heave forces depending on u and w only, the heave row integrates to
    ``Phi = Z_udot u + (m + Z_wdot) w + Z_w z + int(Z_0|u|u + Z_w|w| |w| w) dt = Phi0``. At rest
    (u = w = 0, work term neglected) ``z = Phi0 / Z_w``; holding ``z_d`` at w = 0 in steady
    state needs surge ``u = (Phi0 - Z_w z_d) / Z_udot`` (when Z_0 = 0). What is computed: the
    heave row of :data:`INPUT_MATRIX` and the v/r coupling of the heave row of M, C and D
    (:func:`heave_row_coupling`); z enters only through ``Z_w w = Z_w z_dot`` because no force
    of eq. (2) depends on eta (the model has no restoring vector g(eta)).
    """
    ref = scenario.reference[HEAVE]
    z0, u0, w0 = scenario.eta0[HEAVE], scenario.nu0[0], scenario.nu0[HEAVE]
    z_d = float(ref.value(0.0)) if ref.is_constant else float(ref.offset)
    phi0 = float(heave_invariant(p, np.asarray(z0), np.asarray(u0), np.asarray(w0),
                                 np.asarray(0.0)))
    input_row = float(np.max(np.abs(INPUT_MATRIX[HEAVE])))
    coupling = heave_row_coupling(p)
    nums: dict[str, Any] = dict(z_d=z_d, z_rest=None, u_hold=None, phi0=phi0, z0=z0,
                                Z_w=p.Z_w, Z_udot=p.Z_udot, Z_0=p.Z_0, Z_ww=p.Z_ww,
                                heave_input_row=input_row, heave_row_vr_coupling=coupling,
                                impulse_needed=phi0 - p.Z_w * z_d)
    if input_row > 0.0:
        return _check("heave_reachable", True, "heave has a direct actuator (input row 3 is "
                      f"nonzero, max {input_row:.4g})", **nums)
    if coupling > 0.0:
        return _check("heave_reachable", False, "heave has no actuator and its row couples v "
                      f"or r (max {coupling:.4g}): the invariant does not apply; reachability "
                      "not established", **nums)
    if not ref.is_constant:
        nums["impulse_needed"] = None
    if p.Z_w == 0.0:
        return _heave_neutral(p, scenario, phi0, nums)
    z_rest = phi0 / p.Z_w
    u_hold = (phi0 - p.Z_w * z_d) / p.Z_udot if p.Z_udot != 0.0 and p.Z_0 == 0.0 else None
    nums.update(z_rest=z_rest, u_hold=u_hold)
    lead = (f"heave has no actuator and no restoring force: Phi is conserved (Phi0 = "
            f"{phi0:.4g} N s), so at rest z = Phi0/Z_w = {z_rest:.4g} m (z0 = {z0:.4g} m)")
    if p.Z_0 != 0.0:
        return _check("heave_reachable", True, f"{lead}, but the surge-drag term Z_0|u|u "
                      f"(Z_0 = {p.Z_0:.4g}) lets surge motion shift it: an impulse "
                      f"int(Z_0|u|u) dt = {_fmt(nums['impulse_needed'])} N s is needed", **nums)
    tol = 1e-9 * max(1.0, abs(z_d), abs(z_rest))
    ok = ref.is_constant and abs(z_d - z_rest) <= tol
    work = (f" (neglecting the Z_w|w| work term, Z_ww = {p.Z_ww:.3g})" if p.Z_ww != 0.0 else "")
    if ok:
        return _check("heave_reachable", True, f"{lead}{work}, which is the scenario's "
                      f"z_d = {z_d:.4g} m", **nums)
    what = (f"the scenario's z_d = {z_d:.4g} m cannot be held at rest" if ref.is_constant
            else f"the scenario's z_d varies in time (offset {z_d:.4g} m) and cannot be tracked")
    hold = ""
    if ref.is_constant:
        hold = (f"; holding it in steady state needs surge u = {u_hold:.4g} m/s"
                if u_hold is not None else "; no steady surge speed holds it (Z_udot = 0)")
    return _check("heave_reachable", False, f"{lead}{work}; {what}{hold}", **nums)


def _heave_neutral(p: VehicleParams, scenario: Scenario, phi0: float,
                   nums: dict[str, Any]) -> Check:
    """Z_w = 0: Phi has no z term, so z is neutral and w = (Phi0 - Z_udot u - work)/(m + Z_wdot)."""
    ref = scenario.reference[HEAVE]
    heave_mass = mass_matrix(p)[HEAVE, HEAVE]
    drift = phi0 / heave_mass if heave_mass != 0.0 else math.inf
    nums.update(u_hold=phi0 / p.Z_udot if p.Z_udot != 0.0 else None, w_rest=drift)
    if drift != 0.0:
        return _check("heave_reachable", False, "heave is neutral (Z_w = 0, any depth drifts): "
                      f"at rest u = 0 the heave speed stays w = Phi0/(m + Z_wdot) = "
                      f"{_fmt(drift)} m/s, so no depth is held", **nums)
    if p.Z_udot != 0.0 or p.Z_0 != 0.0:
        return _check("heave_reachable", True, "heave is neutral (Z_w = 0, any depth drifts): "
                      "every depth is a rest point and surge transients move z "
                      "(w = -Z_udot u/(m + Z_wdot))", **nums)
    ok = ref.is_constant and scenario.eta0[HEAVE] == ref.offset
    return _check("heave_reachable", ok, "heave is neutral (Z_w = 0) and decoupled from surge "
                  f"(Z_udot = Z_0 = 0): z stays at z0 = {scenario.eta0[HEAVE]:.4g} m "
                  f"{'= z_d' if ok else '!= z_d'}", **nums)


# --- reaching condition under disturbance, eq. (22) ----------------------------------------


def disturbance_samples(scenario: Scenario, n: int = TIME_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Sample times (s) and Delta(t) (N, shape (n, 2)) from ``scenario.disturbance_table()``."""
    table = scenario.disturbance_table()
    t = np.linspace(0.0, scenario.duration_s, n)
    delta = table[:, 0] * np.sin(np.outer(t, table[:, 1]) + table[:, 2])
    return t, delta


def check_reaching(gm: InputGains, gains: HsmcGains, scenario: Scenario) -> Check:
    """Check ``sigma > max_t ||(lam g1 + beta g2) Delta(t)||_2``, so S still reaches 0 (eq. 22).

    With Delta added to tau, ``S_dot = -k S - sigma sgn(S) + G Delta`` with
    ``G = lam g1 + beta g2``, and ``sigma > ||G Delta||_2`` makes ``S^T S_dot < 0`` for every
    S != 0; otherwise only ``||S|| <= (max ||G Delta|| - sigma) / k`` is guaranteed
    (``s_ultimate_bound``). Delta is sampled on :data:`TIME_POINTS` times. A body-frame Delta
    enters as is. A world-frame one enters as ``R(psi)^T Delta``: same norm, but its direction
    depends on the heading, so the worst case over heading, ``||G||_2 ||Delta(t)||``, is used.
    ``max_inf_norm`` is the largest component of G Delta (the demand on each component of S).
    """
    g = sliding_gain(gm, gains)
    if g is None:
        return _check("reaching_condition", False, f"lam g1 + beta g2 is undefined: {gm.reason}",
                      sigma=gains.sigma, max_norm=None, margin=None)
    t, delta = disturbance_samples(scenario)
    body = delta @ g.T
    world = scenario.disturbance.frame == "world"
    norms = (np.linalg.norm(g, 2) * np.linalg.norm(delta, axis=1) if world
             else np.linalg.norm(body, axis=1))
    k = int(np.argmax(norms))
    worst = float(norms[k])
    ok = gains.sigma > worst
    frame = "world frame, worst heading" if world else "body frame"
    rel = ">" if ok else "<="
    detail = (f"sigma = {gains.sigma:.4g} {rel} max_t ||(lam g1 + beta g2) Delta(t)|| = "
              f"{worst:.4g} (at t = {t[k]:.4g} s, {frame})")
    bound = max(0.0, worst - gains.sigma) / gains.k if gains.k > 0.0 else None
    if not ok:
        detail += (": the disturbance can hold S away from 0, only ||S|| <= (max - sigma)/k = "
                   f"{_fmt(bound)} is guaranteed")
    return _check(
        "reaching_condition", ok, detail, sigma=gains.sigma, max_norm=worst,
        margin=gains.sigma - worst, s_ultimate_bound=bound, at_time=t[k],
        max_inf_norm=float(np.max(np.abs(body))),
        max_delta_norm=float(np.max(np.linalg.norm(delta, axis=1))),
        gain_norm=float(np.linalg.norm(g, 2)), n_samples=float(len(t)),
    )


# --- tables ---------------------------------------------------------------------------------


def format_table(report: AuditReport) -> str:
    """Fixed-width text table: check | PASS/FAIL | key numbers, then one detail line per check.

    The key numbers are the first :data:`KEY_NUMBERS` entries of each check's ``numbers``.
    """
    rows = [(c.name, "PASS" if c.passed else "FAIL", _key_numbers(c)) for c in report.checks]
    w0 = max(len("check"), *(len(r[0]) for r in rows))
    w2 = max(len("key numbers"), *(len(r[2]) for r in rows))
    rule = f"{'-' * w0}  ------  {'-' * w2}"
    lines = [f"{'check':<{w0}}  result  key numbers", rule]
    lines += [f"{n:<{w0}}  {r:<6}  {k}" for n, r, k in rows]
    lines += [rule, f"{sum(c.passed for c in report.checks)}/{len(rows)} checks pass", ""]
    lines += [f"{c.name}: {c.detail}" for c in report.checks]
    return "\n".join(lines)


def format_markdown(report: AuditReport) -> str:
    """Markdown table: check | result | key numbers | detail."""
    lines = ["| check | result | key numbers | detail |", "|---|---|---|---|"]
    for c in report.checks:
        cells = [f"`{c.name}`", "PASS" if c.passed else "**FAIL**", _key_numbers(c), c.detail]
        lines.append("| " + " | ".join(s.replace("|", "\\|") for s in cells) + " |")
    return "\n".join(lines)


def _key_numbers(c: Check) -> str:
    items = list(c.numbers.items())[:KEY_NUMBERS]
    return ", ".join(f"{k}={_fmt(v)}" for k, v in items)


# --- helpers --------------------------------------------------------------------------------


def _require_invertible(a: np.ndarray, label: str) -> None:
    """Raise ``LinAlgError`` when ``a`` is singular or its condition number exceeds the limit."""
    sv = np.linalg.svd(a, compute_uv=False)
    if not np.all(np.isfinite(sv)) or sv[-1] == 0.0 or sv[0] / sv[-1] > COND_LIMIT:
        cond = sv[0] / sv[-1] if sv[-1] > 0.0 else math.inf
        raise np.linalg.LinAlgError(f"{label} is singular (condition number {cond:.3g})")


def _check(name: str, passed: bool, detail: str, **numbers: Any) -> Check:
    return Check(name=name, passed=bool(passed), numbers={k: _plain(v) for k, v in numbers.items()},
                 detail=detail)


def _plain(value: Any) -> Any:
    """Plain-Python copy: numpy arrays and scalars become lists and floats, NaN/inf None."""
    if value is None:
        return None
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, bool | np.bool_):
        return float(bool(value))
    x = float(value)
    return x if math.isfinite(x) else None


def _fmt(value: Any) -> str:
    """Compact text for a number, a (nested) list or None."""
    if value is None:
        return "n/a"
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return f"{float(value):.4g}"


def _fmt_eig(eig: np.ndarray) -> str:
    """Eigenvalues as text, complex ones as ``a+bj``."""
    parts = [f"{e.real:.4g}" if abs(e.imag) <= 1e-12 * max(1.0, abs(e)) else
             f"{e.real:.4g}{e.imag:+.4g}j" for e in eig]
    return "[" + ", ".join(parts) + "]"
