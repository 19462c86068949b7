"""Hydrodynamic forces on the MuJoCo glider, applied by a compiled passive callback.

MuJoCo has no buoyancy and no acceleration-proportional added mass (its ellipsoid fluid model
applies only the velocity-dependent Kirchhoff terms, see ``/work/shared/ARCHITECTURE.md``).
This module supplies, in the body frame at the body origin (the paper's reference point):

=============================  ===============================================  ==========
term                           body wrench (force N, moment N m)                 source
=============================  ===============================================  ==========
added mass (acceleration)      ``-M_A nu_dot``, exact (see below)                eq. (4)
added-mass Coriolis            ``-[w x p ; v x p + w x h]``, ``[p; h] = M_A nu``  eq. (5), E-A1A2
damping                        ``-D(nu) nu``, eq. (6) plus roll/pitch ``K_p, M_q``  eq. (6), E-KP
buoyancy (6-DOF)               ``B R^T e_z`` at the centre of buoyancy r_B        README
buoyancy (4-DOF)               ``+B`` on the z slide (no roll, no pitch)          README
disturbance                    ``[Delta_X, Delta_Y]`` at the origin               E-DIST
=============================  ===============================================  ==========

``nu = [u, v, w, p, q, r]`` is the body twist of the origin.

Ocean current. The scenario's world-frame horizontal water velocity ``V = [V_x, V_y]``
(irrotational, held over each physics step, :meth:`Scenario.current_samples`) sits in the
parameter vector at ``P_CUR``; :func:`advance_plant` writes the step's row there (and into
``model.opt.wind`` for ``fluid="mujoco"``) before each ``mj_step``, so it is the same at all
four RK4 stages. Every hydrodynamic term above except buoyancy and the disturbance is
evaluated at the velocity relative to the water, ``nu_r = nu - nu_c``,
``nu_c = [R^T (V_x, V_y, 0); 0, 0, 0]``: damping ``D(nu_r) nu_r``, the Kirchhoff terms with
``[p; h] = M_A nu_r``, and the added-mass inertia ``-M_A nu_r_dot`` with
``nu_r_dot = nu_dot - nu_c_dot``, ``nu_c_dot = -(w x v_c)`` (the held current turning in the
body frame), so that ``h`` becomes ``-(w x v_r)``. MuJoCo's rigid body stays on the ground
velocity: with ``C_RB`` depending on the angular velocity only, ``M_RB nu_dot + C_RB nu =
M_RB nu_r_dot + C_RB nu_r`` (Fossen 2011, Property 8.1), which is the analytic model of
``model4dof.state_derivative``. With ``fluid="mujoco"`` MuJoCo's ellipsoid model subtracts
``opt.wind`` (the medium velocity) itself. In still water ``nu_r = nu`` is not even formed:
the arithmetic is that of the still-water code, bit for bit. On the 4-DOF chain (world slides
x, y, z and a yaw hinge) ``p = q = 0`` and the Kirchhoff terms reduce exactly to the paper's
``C_A`` with ``a1 = X_udot u + X_wdot w``, ``a2 = Y_vdot v + Y_rdot r``. With
``fluid="mujoco"`` the damping and the Coriolis rows are left to MuJoCo's ellipsoid model and
``M_A`` is the ellipsoid's own virtual mass and inertia, so no term is counted twice.

Exact added mass. With ``nu = T(q) qvel`` (T: 6 x nv) and ``nu_dot = T qacc + h``,
``h = [-w x v; 0]``, the added-mass force in joint space is ``-dM qacc - T^T M_A h`` with
``dM = T^T M_A T``. MuJoCo's joint armature ``A`` already carries a constant diagonal part, so
the callback solves ``(M + dM - A) qacc* = F`` with MuJoCo's own mass matrix ``M``
(``mj_fullM``) and total force ``F`` (passive, actuator, applied, minus ``mj_rne`` bias, plus
the hydrodynamic wrench), then adds ``Q_h - (dM - A) qacc*`` to ``qfrc_passive``. MuJoCo's
``qacc = M^-1 (...)`` then equals ``qacc*``: the acceleration term is exact at every RK4 stage,
not lagged. (Exact as long as no ``mjcb_control`` changes ``ctrl`` after the passive stage and
``xfrc_applied`` is zero; the plants here use neither.)

The callback is a ``numba.cfunc`` (~0.2-0.5 us per call, against ~6-8 us for a Python one)
installed by :func:`passive_forces` (a context manager that restores the previous callback in
``finally``) or, on the hot path, by :func:`step_scoped`, which swaps the C hook around the
steps in compiled code and restores it before returning. It looks the ``mjData`` it is called
with up in a registry of bound plants and does nothing for any other model; it writes only
``qfrc_passive`` (and recomputes ``qfrc_actuator``, which MuJoCo recomputes identically right
after), so it has no side effects: it may fire any number of times (RK4 stages,
``mj_forward``).
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import threading
import weakref
from collections.abc import Iterator

import mujoco
import numpy as np
from numba import carray, cfunc, njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from auv_mujoco.signals import disturbance_force

# --- raw access to MuJoCo from compiled code ------------------------------------------------

_LIB = ctypes.CDLL(os.path.join(os.path.dirname(mujoco.__file__), f"libmujoco.so.{mujoco.__version__}"))


def _c_function(name: str, argtypes: list[object]) -> object:
    fn = getattr(_LIB, name)
    fn.argtypes = argtypes
    fn.restype = None
    return fn


_VP = ctypes.c_void_p
_mj_fullM = _c_function("mj_fullM", [_VP, _VP, _VP])
_mj_rne = _c_function("mj_rne", [_VP, _VP, ctypes.c_int, _VP])
_mj_fwdActuation = _c_function("mj_fwdActuation", [_VP, _VP])
_mj_step = _c_function("mj_step", [_VP, _VP])
#: address of MuJoCo's process-wide ``mjcb_passive`` hook (a function pointer)
_MJCB_PASSIVE_ADDR = ctypes.addressof(ctypes.c_void_p.in_dll(_LIB, "mjcb_passive"))


@intrinsic
def _to_ptr(typingctx, src):  # type: ignore[no-untyped-def]
    sig = types.voidptr(types.int64)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.inttoptr(args[0], cgutils.voidptr_t)

    return sig, codegen


@intrinsic
def _to_int(typingctx, src):  # type: ignore[no-untyped-def]
    sig = types.int64(types.voidptr)

    def codegen(context, builder, signature, args):  # type: ignore[no-untyped-def]
        return builder.ptrtoint(args[0], cgutils.intp_t)

    return sig, codegen


@njit(inline="always")
def _f64(addr: int, n: int) -> np.ndarray:
    return carray(_to_ptr(addr), n, np.float64)  # type: ignore[call-arg, operator, var-annotated]


@njit(inline="always")
def _i64(addr: int, n: int) -> np.ndarray:
    return carray(_to_ptr(addr), n, np.int64)  # type: ignore[call-arg, operator, var-annotated]


def _time_offset() -> int:
    """Byte offset of ``mjData.time`` (mjdata.h of this MuJoCo), validated on a live mjData."""
    n_warn = int(mujoco.mjtWarning.mjNWARNING)
    n_timer = int(mujoco.mjtTimer.mjNTIMER)

    class _Solver(ctypes.Structure):
        _fields_ = [("a", ctypes.c_double * 3), ("b", ctypes.c_int * 4)]

    class _Warn(ctypes.Structure):
        _fields_ = [("a", ctypes.c_int * 2)]

    class _Timer(ctypes.Structure):
        _fields_ = [("a", ctypes.c_double), ("b", ctypes.c_int)]

    class _Head(ctypes.Structure):
        _fields_ = [
            ("narena", ctypes.c_int64), ("nbuffer", ctypes.c_int64), ("nplugin", ctypes.c_int),
            ("pstack", ctypes.c_size_t), ("pbase", ctypes.c_size_t), ("parena", ctypes.c_size_t),
            ("threadpool", ctypes.c_size_t), ("threadlock", ctypes.c_ubyte),
            ("maxuse_stack", ctypes.c_int64), ("maxuse_arena", ctypes.c_int64),
            ("maxuse_con", ctypes.c_int), ("maxuse_efc", ctypes.c_int),
            ("solver", _Solver * 4000), ("solver_niter", ctypes.c_int * 20),
            ("solver_nnz", ctypes.c_int * 20), ("solver_fwdinv", ctypes.c_double * 2),
            ("warning", _Warn * n_warn), ("timer", _Timer * n_timer),
            ("sizes", ctypes.c_int * 21), ("flags", ctypes.c_ubyte * 4), ("time", ctypes.c_double),
        ]

    offset = _Head.time.offset
    model = mujoco.MjModel.from_xml_string("<mujoco/>")
    data = mujoco.MjData(model)
    for value in (0.123456789, -7.25e3):
        data.time = value
        if ctypes.c_double.from_address(data._address + offset).value != value:
            raise RuntimeError("cannot locate mjData.time: this MuJoCo build has another layout")
    return offset


TIME_OFFSET = _time_offset()

# --- the parameter vector of one bound plant --------------------------------------------------
KIND4, KIND6 = 4, 6
P_KIND, P_NATIVE, P_B = 0, 1, 2  # scene kind (4 or 6); 1: MuJoCo ellipsoid fluid; buoyancy (N)
P_RB = 3  # (3) centre of buoyancy in the body frame (m)
P_MA = 6  # (36) added-mass matrix at the origin, body frame, row-major, [u v w p q r]
P_DAMP = 42  # (11) X_u, X_uu, Y_v, Y_vv, Z_w, Z_ww, Z_0, N_r, N_rr, K_p, M_q
P_DIST = 53  # (6) disturbance table (2, 3) of Scenario.disturbance_table()
P_DIST_BODY = 59  # 1.0: disturbance rows are body-frame forces; 0.0: world-frame
P_ARM = 60  # (6) joint armature of the model (subtracted from dM)
P_CUR = 66  # (2) world-frame current [V_x, V_y] (m/s) of the physics step being taken
P_SIZE = 68
D_XU, D_XUU, D_YV, D_YVV, D_ZW, D_ZWW, D_Z0, D_NR, D_NRR, D_KP, D_MQ = range(11)

S_SIZE = 256  # scratch per binding (float64)

# registry rows: [d, params, scratch, qpos, qvel, qfrc_passive, qfrc_actuator, qfrc_applied,
#                 time, nv, m, ctrl, &model.opt.wind, 0...]
R_D, R_PAR, R_SCR, R_QPOS, R_QVEL, R_QFP, R_QFA, R_QFAPP, R_TIME, R_NV, R_M, R_CTRL, R_WIND = range(13)
N_SLOTS, ROW = 64, 16
_REGISTRY = np.zeros((N_SLOTS, ROW), dtype=np.int64)
_REGISTRY_ADDR = _REGISTRY.ctypes.data
_REGISTRY_LOCK = threading.Lock()


# --- compiled physics ------------------------------------------------------------------------


@njit(cache=True)
def quat_to_rot(qw: float, qx: float, qy: float, qz: float, r: np.ndarray) -> None:
    """Rotation matrix (body to world) of a unit quaternion (w, x, y, z), into (3, 3) ``r``."""
    r[0, 0] = 1.0 - 2.0 * (qy * qy + qz * qz)
    r[0, 1] = 2.0 * (qx * qy - qw * qz)
    r[0, 2] = 2.0 * (qx * qz + qw * qy)
    r[1, 0] = 2.0 * (qx * qy + qw * qz)
    r[1, 1] = 1.0 - 2.0 * (qx * qx + qz * qz)
    r[1, 2] = 2.0 * (qy * qz - qw * qx)
    r[2, 0] = 2.0 * (qx * qz - qw * qy)
    r[2, 1] = 2.0 * (qy * qz + qw * qx)
    r[2, 2] = 1.0 - 2.0 * (qx * qx + qy * qy)


@njit(cache=True)
def body_map(kind: int, qpos: np.ndarray, qvel: np.ndarray, rot: np.ndarray, tmat: np.ndarray,
             nu: np.ndarray) -> None:
    """Rotation ``rot`` (3, 3), the map ``tmat`` (6, nv) with ``nu = T qvel``, and ``nu`` (6).

    4-DOF chain: ``qvel = [x_dot, y_dot, z_dot, psi_dot]``; 6-DOF free joint:
    ``qvel = [world velocity of the origin, body angular velocity]``.
    """
    tmat[:, :] = 0.0
    if kind == KIND4:
        c, s = math.cos(qpos[3]), math.sin(qpos[3])
        rot[:, :] = 0.0
        rot[0, 0], rot[0, 1], rot[1, 0], rot[1, 1], rot[2, 2] = c, -s, s, c, 1.0
        tmat[0, 0], tmat[0, 1], tmat[1, 0], tmat[1, 1] = c, s, -s, c
        tmat[2, 2] = 1.0
        tmat[5, 3] = 1.0
    else:
        quat_to_rot(qpos[3], qpos[4], qpos[5], qpos[6], rot)
        for i in range(3):
            for j in range(3):
                tmat[i, j] = rot[j, i]
            tmat[3 + i, 3 + i] = 1.0
    nv = tmat.shape[1]
    for i in range(6):
        acc = 0.0
        for j in range(nv):
            acc += tmat[i, j] * qvel[j]
        nu[i] = acc


@njit(cache=True)
def relative_velocity(par: np.ndarray, rot: np.ndarray, nu: np.ndarray, nu_r: np.ndarray) -> bool:
    """``nu_r = nu - nu_c``, ``nu_c = [R^T (V_x, V_y, 0); 0]`` with the current at ``P_CUR``.

    Returns False (and leaves ``nu_r`` alone) in still water, where ``nu_r = nu``.
    """
    vx, vy = par[P_CUR], par[P_CUR + 1]
    if vx == 0.0 and vy == 0.0:
        return False
    for i in range(3):
        nu_r[i] = nu[i] - (rot[0, i] * vx + rot[1, i] * vy)
    for i in range(3, 6):
        nu_r[i] = nu[i]
    return True


@njit(cache=True)
def hydro_wrench(par: np.ndarray, t: float, rot: np.ndarray, nu: np.ndarray, out: np.ndarray) -> None:
    """Body wrench at the origin of every term except ``-M_A T qacc`` (N, N m), into ``out`` (6).

    ``nu`` is the velocity relative to the water (the ground velocity in still water).
    Includes ``-M_A h`` with ``h = [-w x v; 0]``, the part of ``-M_A nu_r_dot`` that does not
    depend on ``qacc`` (with ``v`` relative, ``h`` carries ``-nu_c_dot`` of the held current).
    """
    u, v, w, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    ma = par[P_MA:P_MA + 36].reshape((6, 6))
    for i in range(6):  # out = [p_lin; h_ang] = M_A nu, for now
        acc = 0.0
        for j in range(6):
            acc += ma[i, j] * nu[j]
        out[i] = acc
    pl0, pl1, pl2, ha0, ha1, ha2 = out[0], out[1], out[2], out[3], out[4], out[5]
    for i in range(6):
        out[i] = 0.0
    # -M_A h, h = [-(w x v); 0] = [-(q w - r v), -(r u - p w), -(p v - q u), 0, 0, 0]
    h0, h1, h2 = -(q * w - r * v), -(r * u - p * w), -(p * v - q * u)
    for i in range(6):
        out[i] -= ma[i, 0] * h0 + ma[i, 1] * h1 + ma[i, 2] * h2
    if par[P_NATIVE] == 0.0:
        # Kirchhoff: -(w x p_lin), -(v x p_lin + w x h_ang)
        out[0] -= q * pl2 - r * pl1
        out[1] -= r * pl0 - p * pl2
        out[2] -= p * pl1 - q * pl0
        out[3] -= (v * pl2 - w * pl1) + (q * ha2 - r * ha1)
        out[4] -= (w * pl0 - u * pl2) + (r * ha0 - p * ha2)
        out[5] -= (u * pl1 - v * pl0) + (p * ha1 - q * ha0)
        dp = par[P_DAMP:P_DAMP + 11]
        out[0] -= (dp[D_XU] + dp[D_XUU] * abs(u)) * u
        out[1] -= (dp[D_YV] + dp[D_YVV] * abs(v)) * v
        out[2] -= dp[D_Z0] * abs(u) * u + (dp[D_ZW] + dp[D_ZWW] * abs(w)) * w
        out[3] -= dp[D_KP] * p
        out[4] -= dp[D_MQ] * q
        out[5] -= (dp[D_NR] + dp[D_NRR] * abs(r)) * r
    # buoyancy: world force (0, 0, B) at r_B; body components R^T e_z = third row of R
    b = par[P_B]
    fbx, fby, fbz = b * rot[2, 0], b * rot[2, 1], b * rot[2, 2]
    rbx, rby, rbz = par[P_RB], par[P_RB + 1], par[P_RB + 2]
    out[0] += fbx
    out[1] += fby
    out[2] += fbz
    if par[P_KIND] == KIND6:
        out[3] += rby * fbz - rbz * fby
        out[4] += rbz * fbx - rbx * fbz
        out[5] += rbx * fby - rby * fbx
    dx, dy = body_disturbance(par, t, rot)
    out[0] += dx
    out[1] += dy


@njit(cache=True)
def body_disturbance(par: np.ndarray, t: float, rot: np.ndarray) -> tuple[float, float]:
    """Disturbance as body-frame surge/sway force (N) at time t (E-DIST)."""
    dist = par[P_DIST:P_DIST + 6].reshape((2, 3))
    body = par[P_DIST_BODY] != 0.0
    if body or par[P_KIND] == KIND4:
        return disturbance_force(dist, body, t, math.atan2(rot[1, 0], rot[0, 0]))
    fx, fy = disturbance_force(dist, True, t, 0.0)  # world x/y components
    return rot[0, 0] * fx + rot[1, 0] * fy, rot[0, 1] * fx + rot[1, 1] * fy


@njit(cache=True)
def _solve_spd(a: np.ndarray, b: np.ndarray, x: np.ndarray) -> None:
    """Solve ``a x = b`` by Cholesky (a symmetric positive definite, small); ``a`` is overwritten."""
    n = b.shape[0]
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= a[j, k] * a[j, k]
        a[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= a[i, k] * a[j, k]
            a[i, j] = s / a[j, j]
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= a[i, k] * x[k]
        x[i] = s / a[i, i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, n):
            s -= a[k, i] * x[k]
        x[i] = s / a[i, i]


@njit  # not cached: calls MuJoCo through ctypes (addresses differ per process)
def _apply(m: object, d: object, row: np.ndarray) -> None:
    """Add the hydrodynamic joint force of one bound plant to ``qfrc_passive`` (see module doc)."""
    nv = row[R_NV]
    par = _f64(row[R_PAR], P_SIZE)
    scr = _f64(row[R_SCR], S_SIZE)
    qpos = _f64(row[R_QPOS], 7 if nv == 6 else 4)
    qvel = _f64(row[R_QVEL], nv)
    qfp = _f64(row[R_QFP], nv)
    qfa = _f64(row[R_QFA], nv)
    qfapp = _f64(row[R_QFAPP], nv)
    t = _f64(row[R_TIME], 1)[0]
    mfull = scr[0:36]
    bias = scr[36:42]
    rot = scr[42:51].reshape((3, 3))
    tmat = scr[51:51 + 6 * nv].reshape((6, nv))
    nu = scr[87:93]
    nu_r = scr[225:231]
    f6 = scr[93:99]
    force = scr[99:105]
    qh = scr[105:111]
    qacc = scr[111:117]
    _mj_fullM(m, d, _to_ptr(row[R_SCR]))  # type: ignore[call-arg, operator, var-annotated]
    _mj_rne(m, d, 0, _to_ptr(row[R_SCR] + 36 * 8))
    _mj_fwdActuation(m, d)
    kind = int(par[P_KIND])
    body_map(kind, qpos, qvel, rot, tmat, nu)
    if relative_velocity(par, rot, nu, nu_r):
        hydro_wrench(par, t, rot, nu_r, f6)
    else:
        hydro_wrench(par, t, rot, nu, f6)
    ma = par[P_MA:P_MA + 36].reshape((6, 6))
    # dM = T^T M_A T - diag(armature)
    mt = scr[117:117 + 6 * nv].reshape((6, nv))
    for k in range(6):
        for j in range(nv):
            acc = 0.0
            for el in range(6):
                acc += ma[k, el] * tmat[el, j]
            mt[k, j] = acc
    dmat = scr[153:153 + nv * nv].reshape((nv, nv))
    for i in range(nv):
        acc = 0.0
        for k in range(6):
            acc += tmat[k, i] * f6[k]
        qh[i] = acc
        for j in range(nv):
            acc = 0.0
            for k in range(6):
                acc += tmat[k, i] * mt[k, j]
            dmat[i, j] = acc
        dmat[i, i] -= par[P_ARM + i]
    mf = mfull[0:nv * nv].reshape((nv, nv))
    amat = scr[189:189 + nv * nv].reshape((nv, nv))
    rhs = force[0:nv]
    for i in range(nv):
        for j in range(nv):
            amat[i, j] = mf[i, j] + dmat[i, j]
        rhs[i] = qfp[i] + qfa[i] + qfapp[i] - bias[i] + qh[i]
    sol = qacc[0:nv]
    _solve_spd(amat, rhs, sol)
    for i in range(nv):
        acc = qh[i]
        for j in range(nv):
            acc -= dmat[i, j] * sol[j]
        qfp[i] += acc


@cfunc(types.void(types.voidptr, types.voidptr))
def _mjcb_passive(m, d):  # type: ignore[no-untyped-def]
    reg = carray(_to_ptr(_REGISTRY_ADDR), (N_SLOTS, ROW), np.int64)
    key = _to_int(d)
    for i in range(N_SLOTS):
        if reg[i, R_D] == key:
            _apply(m, d, reg[i])
            return


#: the callback as a ctypes function pointer, accepted by ``mujoco.set_mjcb_passive``
PASSIVE_CALLBACK = _mjcb_passive.ctypes
PASSIVE_CALLBACK_ADDR = int(_mjcb_passive.address)  # type: ignore[arg-type]


# --- Python side: bindings and scoping ------------------------------------------------------


class HydroBinding:
    """One ``MjData`` registered with the compiled callback, with its parameter vector.

    The registry row is freed when the binding is garbage-collected (or by :meth:`close`).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, params: np.ndarray) -> None:
        if params.shape != (P_SIZE,):
            raise ValueError(f"params must have shape ({P_SIZE},), got {params.shape}")
        if model.nv not in (4, 6) or model.nv != int(params[P_KIND]):
            raise ValueError(f"model has nv = {model.nv}, params are for kind {params[P_KIND]}")
        self.model = model
        self.data = data
        self.params = np.ascontiguousarray(params, dtype=np.float64)
        self.scratch = np.zeros(S_SIZE)
        row = np.zeros(ROW, dtype=np.int64)
        row[R_D] = data._address
        row[R_PAR] = self.params.ctypes.data
        row[R_SCR] = self.scratch.ctypes.data
        row[R_QPOS] = data.qpos.ctypes.data
        row[R_QVEL] = data.qvel.ctypes.data
        row[R_QFP] = data.qfrc_passive.ctypes.data
        row[R_QFA] = data.qfrc_actuator.ctypes.data
        row[R_QFAPP] = data.qfrc_applied.ctypes.data
        row[R_TIME] = data._address + TIME_OFFSET
        row[R_NV] = model.nv
        row[R_M] = model._address
        row[R_CTRL] = data.ctrl.ctypes.data
        row[R_WIND] = model.opt.wind.ctypes.data  # a view into mjModel.opt (stable address)
        self.row = row
        with _REGISTRY_LOCK:
            free = np.flatnonzero(_REGISTRY[:, R_D] == 0)
            if free.size == 0:
                raise RuntimeError(f"more than {N_SLOTS} MuJoCo plants bound at once")
            self.slot = int(free[0])
            _REGISTRY[self.slot, :] = row
        self._finalizer = weakref.finalize(self, _release, self.slot, int(row[R_D]), data)
        _LIVE.add(self)

    def close(self) -> None:
        """Unregister now (idempotent)."""
        self._finalizer()


def _release(slot: int, key: int, data: mujoco.MjData) -> None:
    with _REGISTRY_LOCK:
        if _REGISTRY[slot, R_D] == key:
            _REGISTRY[slot, :] = 0
    counts = _warning_counts(data)
    if counts:
        _WARNING_LOG.append(counts)


def _warning_counts(data: mujoco.MjData) -> dict[str, int]:
    out = {}
    for i in range(int(mujoco.mjtWarning.mjNWARNING)):
        n = int(data.warning[i].number)
        if n:
            out[mujoco.mjtWarning(i).name] = n
    return out


_LIVE: weakref.WeakSet[HydroBinding] = weakref.WeakSet()
_WARNING_LOG: list[dict[str, int]] = []


def warnings_seen() -> list[dict[str, int]]:
    """MuJoCo warnings of every bound ``MjData``, live or released, that had any (for tests)."""
    live = [c for c in (_warning_counts(b.data) for b in list(_LIVE)) if c]
    return list(_WARNING_LOG) + live


def bound_count() -> int:
    """Number of registered ``MjData`` (for tests)."""
    return int(np.count_nonzero(_REGISTRY[:, R_D]))


@contextlib.contextmanager
def passive_forces() -> Iterator[None]:
    """Install the compiled hydrodynamic callback; restore the previous one on exit (``finally``).

    Install it only around stepping or ``mj_forward``, never around model compilation
    (mujoco issue #1376). Models whose data is not bound (:class:`HydroBinding`) are untouched.
    """
    previous = mujoco.get_mjcb_passive()
    mujoco.set_mjcb_passive(PASSIVE_CALLBACK)
    try:
        yield
    finally:
        mujoco.set_mjcb_passive(previous)


@njit  # not cached: bakes the addresses of the hook and of the callback
def step_scoped(row: np.ndarray, n_steps: int, t0: float, dt: float) -> None:
    """``n_steps`` of ``mj_step`` with the hydrodynamic callback installed, then the old hook.

    The compiled equivalent of ``with passive_forces(): mj_step(...)``: the C hook is swapped
    and restored within this call (nothing in between can raise). Step j starts at
    ``t0 + j dt`` (``mjData.time`` is set to it, so stage times match the analytic RK4).
    """
    hook = _i64(_MJCB_PASSIVE_ADDR, 1)
    old = hook[0]
    hook[0] = PASSIVE_CALLBACK_ADDR
    time = _f64(row[R_TIME], 1)
    for j in range(n_steps):
        time[0] = t0 + j * dt
        _mj_step(_to_ptr(row[R_M]), _to_ptr(row[R_D]))  # type: ignore[call-arg, operator, var-annotated]
    hook[0] = old


# --- the plants' compiled state projection and stepping ---------------------------------------
#: plant state vector: [x, y, z, psi, u, v, w, r, heave_work, roll, pitch]
X_SIZE = 11
X_HEAVE, X_ROLL, X_PITCH = 8, 9, 10


@njit(cache=True)
def heave_work_rate(par: np.ndarray, u: float, w: float) -> float:
    """``Z_0 |u| u + Z_w|w| |w| w`` (N), the integrand of the heave invariant's work term."""
    dp = par[P_DAMP:P_DAMP + 11]
    return dp[D_Z0] * abs(u) * u + dp[D_ZWW] * abs(w) * w


@njit(cache=True)
def relative_heave_work_rate(par: np.ndarray, rot: np.ndarray, x: np.ndarray) -> float:
    """:func:`heave_work_rate` at the velocity relative to the water (current at ``P_CUR``).

    ``u_r = u - e_x^T R^T V``, ``w_r = w - e_z^T R^T V`` (``w_r = w`` on the 4-DOF chain), as in
    ``model4dof.state_derivative``; in still water exactly :func:`heave_work_rate` of ``u, w``.
    """
    vx, vy = par[P_CUR], par[P_CUR + 1]
    if vx == 0.0 and vy == 0.0:
        return heave_work_rate(par, x[4], x[6])
    return heave_work_rate(par, x[4] - (rot[0, 0] * vx + rot[1, 0] * vy),
                           x[6] - (rot[0, 2] * vx + rot[1, 2] * vy))


@njit(cache=True)
def pose_rotation(kind: int, qpos: np.ndarray, rot: np.ndarray) -> None:
    """Body-to-world rotation of the pose ``qpos`` (4-DOF: yaw only) into (3, 3) ``rot``."""
    if kind == KIND4:
        c, s = math.cos(qpos[3]), math.sin(qpos[3])
        rot[:, :] = 0.0
        rot[0, 0], rot[0, 1], rot[1, 0], rot[1, 1], rot[2, 2] = c, -s, s, c, 1.0
    else:
        quat_to_rot(qpos[3], qpos[4], qpos[5], qpos[6], rot)


@njit(cache=True)
def set_current(row: np.ndarray, par: np.ndarray, vx: float, vy: float) -> None:
    """Put the world-frame current of the next physics step where the physics reads it.

    ``par[P_CUR]`` for the callback and, with ``fluid="mujoco"``, ``model.opt.wind`` (x, y)
    for MuJoCo's ellipsoid model (the medium's velocity; its z stays 0).
    """
    par[P_CUR] = vx
    par[P_CUR + 1] = vy
    if par[P_NATIVE] != 0.0:
        wind = _f64(row[R_WIND], 3)
        wind[0] = vx
        wind[1] = vy


@njit(cache=True)
def project_state(kind: int, qpos: np.ndarray, qvel: np.ndarray, rot: np.ndarray,
                  tmat: np.ndarray, nu6: np.ndarray, x: np.ndarray) -> None:
    """Write the 4-DOF projection (eta, nu) and roll, pitch of the MuJoCo state into ``x``.

    psi stays continuous: on the 6-DOF body the new yaw is unwrapped against ``x[3]``.
    """
    body_map(kind, qpos, qvel, rot, tmat, nu6)
    x[0], x[1], x[2] = qpos[0], qpos[1], qpos[2]
    if kind == KIND4:
        x[3] = qpos[3]
        x[X_ROLL] = 0.0
        x[X_PITCH] = 0.0
    else:
        yaw = math.atan2(rot[1, 0], rot[0, 0])
        d = yaw - x[3]
        d -= 2.0 * math.pi * math.floor(d / (2.0 * math.pi) + 0.5)
        x[3] += d
        x[X_ROLL] = math.atan2(rot[2, 1], rot[2, 2])
        x[X_PITCH] = math.asin(min(1.0, max(-1.0, -rot[2, 0])))
    x[4], x[5], x[6], x[7] = nu6[0], nu6[1], nu6[2], nu6[5]


@njit  # not cached: steps MuJoCo through ctypes and bakes the hook's address
def advance_plant(row: np.ndarray, par: np.ndarray, x: np.ndarray, work: np.ndarray,
                  tau: np.ndarray, t0: float, n_steps: int, dt: float, current: np.ndarray) -> None:
    """Hold ``ctrl = tau``, take ``n_steps`` RK4 steps from ``t0``, update the projection ``x``.

    ``current`` is ``Scenario.current_samples()`` (n, 2): physics step j uses row
    ``min(round(t0 / dt) + j, n - 1)``, held over the step (:func:`set_current`), as
    ``AnalyticPlant.advance`` does. The heave-work integral (at the relative velocity) is
    advanced by the trapezoidal rule over each step, both ends with that step's current.
    ``work`` is a (64,) scratch array. The passive hook is swapped in and restored inside
    this call.
    """
    kind = int(par[P_KIND])
    nv = row[R_NV]
    qpos = _f64(row[R_QPOS], 7 if nv == 6 else 4)
    qvel = _f64(row[R_QVEL], nv)
    ctrl = _f64(row[R_CTRL], 2)
    time = _f64(row[R_TIME], 1)
    rot = work[0:9].reshape((3, 3))
    tmat = work[9:9 + 6 * nv].reshape((6, nv))
    nu6 = work[45:51]
    ctrl[0] = tau[0]
    ctrl[1] = tau[1]
    hook = _i64(_MJCB_PASSIVE_ADDR, 1)
    old = hook[0]
    hook[0] = PASSIVE_CALLBACK_ADDR
    m = _to_ptr(row[R_M])  # type: ignore[call-arg, operator, var-annotated]
    d = _to_ptr(row[R_D])
    first = round(t0 / dt)
    last = current.shape[0] - 1
    pose_rotation(kind, qpos, rot)  # then kept up to date by project_state
    for j in range(n_steps):
        time[0] = t0 + j * dt
        k = min(first + j, last)
        set_current(row, par, current[k, 0], current[k, 1])
        rate0 = relative_heave_work_rate(par, rot, x)
        _mj_step(m, d)
        if not time[0] > t0 + j * dt:
            # mj_step resets mjData (time = 0) after a bad qpos/qvel/qacc warning: the state is
            # no longer the vehicle's. Mark it non-finite so that the runner stops as diverged.
            for i in range(x.shape[0]):
                x[i] = np.nan
            break
        project_state(kind, qpos, qvel, rot, tmat, nu6, x)
        x[X_HEAVE] += 0.5 * dt * (rate0 + relative_heave_work_rate(par, rot, x))
    hook[0] = old


@njit(cache=True)
def plant_disturbance(kind: int, par: np.ndarray, qpos: np.ndarray, t: float) -> tuple[float, float]:
    """Body-frame disturbance (N) at time t in the pose ``qpos`` (what the callback applies)."""
    rot = np.zeros((3, 3))
    pose_rotation(kind, qpos, rot)
    return body_disturbance(par, t, rot)


def hook_state() -> tuple[object, int]:
    """(the Python-level passive callback, the raw C hook address): for leak checks in tests."""
    return mujoco.get_mjcb_passive(), int(_i64_host(_MJCB_PASSIVE_ADDR))


def _i64_host(addr: int) -> int:
    return int(ctypes.c_int64.from_address(addr).value)
