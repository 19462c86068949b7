"""The HSMC-family closed loop on a MuJoCo plant, compiled end to end (the fast path).

The mirror of :mod:`auv_mujoco.analytic_loop` for ``mujoco-4dof`` and ``mujoco-6dof``: the same
kernels the stepwise runner calls one at a time (reference, nominal model, control law and
observer, :func:`auv_mujoco.hydrodynamics.advance_plant`), composed in one numba loop, so no
Python runs per control step. ``mj_step`` is called through ctypes with the compiled
hydrodynamic callback swapped in around the steps. It gives the stepwise runner's trajectory
bit for bit (``tests/test_mujoco_loop.py``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from auv_mujoco import hydrodynamics as hy
from auv_mujoco.analytic_loop import OK, hsmc_sample
from auv_mujoco.model4dof import ModelArrays
from controllers.hsmc import HsmcArrays
from controllers.nn_observer import ObserverArrays, ObserverState


@njit  # not cached: advance_plant bakes process addresses
def simulate_hsmc_mujoco(row: np.ndarray, par: np.ndarray, x: np.ndarray, work: np.ndarray,
                         nominal: ModelArrays, f2_printed: bool, ca: HsmcArrays,
                         oa: ObserverArrays, ost: ObserverState, use_observer: bool,
                         ref: np.ndarray, dt_c: float, n_sub: int, n_steps: int,
                         limits: np.ndarray, out_x: np.ndarray, out_tau: np.ndarray,
                         out_diag: np.ndarray, out_ref: np.ndarray, out_dist: np.ndarray,
                         current: np.ndarray) -> tuple[int, int]:
    """Run the loop on the plant bound to ``row`` / ``par`` with projected state ``x``.

    Same sampling, bookkeeping and outputs as ``analytic_loop.simulate_hsmc_analytic``;
    ``out_x`` has ``hy.X_SIZE`` columns (``[eta, nu, heave_work, roll, pitch]``).
    ``current`` is the world-frame current per physics step (``Scenario.current_samples()``),
    handed to :func:`hy.advance_plant` exactly as the stepwise plant's ``advance`` does.
    """
    nwork = np.zeros(12)
    f1 = np.zeros(2)
    f2 = np.zeros(2)
    tau = np.zeros(2)
    diag = np.full(out_diag.shape[1], np.nan)
    eta_d = np.zeros(4)
    eta_d_dot = np.zeros(4)
    h = dt_c / n_sub
    kind = int(par[hy.P_KIND])
    qpos = hy._f64(row[hy.R_QPOS], 7 if kind == hy.KIND6 else 4)
    for k in range(n_steps + 1):
        t = k * dt_c
        code = hsmc_sample(k, t, x, limits, ref, nominal, f2_printed, ca, oa, ost, use_observer, dt_c,
                           nwork, f1, f2, tau, diag, eta_d, eta_d_dot, out_x, out_tau, out_diag, out_ref)
        if code != OK:
            return k, code
        dx, dy = hy.plant_disturbance(kind, par, qpos, t)
        out_dist[k, 0] = dx
        out_dist[k, 1] = dy
        if k == n_steps:
            break
        hy.advance_plant(row, par, x, work, tau, t, n_sub, h, current)
    return n_steps + 1, OK


def run_fast(spec, plant=None):  # type: ignore[no-untyped-def]
    """Fast path of ``runner.run`` for a MuJoCo plant and an HSMC-family controller.

    ``spec`` is a ``runner.RunSpec`` with ``plant`` ``mujoco-4dof`` or ``mujoco-6dof``;
    returns a ``Trajectory`` equal to ``runner.run(spec, stepwise=True)`` (extra channels
    ``roll``, ``pitch`` on the 6-DOF plant). ``plant`` may pass an already built plant.
    """
    from auv_mujoco import runner
    from auv_mujoco.plants import make_plant
    from controllers.nn_observer import initial_state, observer_arrays

    sc = spec.scenario
    nominal = runner.nominal_model(spec)
    if plant is None:
        plant = make_plant(spec.plant, spec.vehicle, sc, **spec.plant_options)
    plant.reset(np.array(sc.eta0), np.array(sc.nu0))
    use_observer = spec.controller == "adaptive-hsmc"
    controller = runner.CONTROLLERS[spec.controller](spec, nominal)
    oa = observer_arrays(spec.observer, nominal.g2)
    ost = initial_state(spec.observer, np.array(sc.nu0[2:4]), np.random.default_rng(sc.seed))
    n_steps = sc.n_control_steps
    rec = runner.Recorder(n_steps + 1)
    out_x = np.zeros((n_steps + 1, hy.X_SIZE))
    limits = np.array([sc.limits.position_m, sc.limits.velocity, sc.limits.weight_norm])
    n, cause = simulate_hsmc_mujoco(
        plant._row, plant.params, plant.x, plant._work, nominal.arrays, nominal.f2_printed,
        controller.arrays, oa, ost, use_observer, sc.reference_table(), sc.control_dt_s,
        sc.n_substeps, n_steps, limits, out_x, rec.tau, rec.diag, rec.ref, rec.dist, plant.current)
    rec.x[:, :] = out_x[:, : rec.x.shape[1]]
    extra = {}
    if plant.extra_channels():
        extra = {"roll": out_x[:, hy.X_ROLL], "pitch": out_x[:, hy.X_PITCH]}
    return rec.trajectory(sc, spec.vehicle, n, cause, extra)
