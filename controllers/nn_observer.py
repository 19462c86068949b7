"""Neural-network observer of f2 (Vu et al. 2021, Sec. 3.2-3.3; form of Abdollahi et al. 2006).

==============  =======================================================================  ======
quantity        definition                                                               source
==============  =======================================================================  ======
h(z)            ``h_i = exp(-((z_i - c_i) / width)^2)``, z = H-hat^T v2-hat (n neurons)  (25)
f2-hat          ``A v2hat + W-hat^T h``                                                   (26)
v2hat_dot       ``A v2hat + W-hat^T h + g2 tau + L v2tilde``, ``A = A_c + L``              (28)
W-hat_dot       ``-F1 h v2tilde^T A_c^-1 - psi1 ||v2tilde|| W-hat``                       3.3
H-hat_dot       ``-F2 sgn(v2hat) v2tilde^T A_c^-1 W-hat^T [I - phi] - psi2 ||v2tilde|| H``  3.3
==============  =======================================================================  ======

``v2tilde = v2 - v2hat``. ``[I - phi]`` is undefined in the paper (E-PHI): ``as-printed`` takes
the source observer's sigmoid form ``diag(1 - h_i^2)``; ``exact-gaussian`` uses the derivative
of the Gaussian, ``diag(dh_i/dz_i)``. The observer is integrated by forward Euler at the
control step, with tau held (the controller is sampled).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from numba import njit

from controllers.hsmc import DIAG_SIZE, GainsLike, hsmc_arrays, hsmc_law
from controllers.protocols import NominalModel

O_F1, O_F2, O_PSI1, O_PSI2, O_WIDTH, O_EXACT = 0, 1, 2, 3, 4, 5


class ObserverLike(Protocol):
    """Anything with the observer's fields (e.g. :class:`auv_mujoco.params.ObserverParams`)."""

    @property
    def a_c(self) -> tuple[tuple[float, float], tuple[float, float]]: ...  # noqa: D102
    @property
    def injection_gain(self) -> tuple[tuple[float, float], tuple[float, float]]: ...  # noqa: D102
    @property
    def F1(self) -> float: ...  # noqa: D102
    @property
    def F2(self) -> float: ...  # noqa: D102
    @property
    def psi1(self) -> float: ...  # noqa: D102
    @property
    def psi2(self) -> float: ...  # noqa: D102
    @property
    def n_neurons(self) -> int: ...  # noqa: D102
    @property
    def centre_span(self) -> float: ...  # noqa: D102
    @property
    def width(self) -> float: ...  # noqa: D102
    @property
    def init_std_w(self) -> float: ...  # noqa: D102
    @property
    def init_std_h(self) -> float: ...  # noqa: D102
    @property
    def activation_derivative(self) -> str: ...  # noqa: D102


class ObserverArrays(NamedTuple):
    """Constant matrices of the observer."""

    a: np.ndarray  # (2, 2) A = A_c + L
    ac_inv: np.ndarray  # (2, 2) A_c^-1
    inj: np.ndarray  # (2, 2) L
    g2: np.ndarray  # (2, 2)
    centres: np.ndarray  # (n,)
    consts: np.ndarray  # (6,) indices O_*


class ObserverState(NamedTuple):
    """Mutable state (v2hat, W-hat, H-hat) and scratch of the observer."""

    v2hat: np.ndarray  # (2,)
    w: np.ndarray  # (n, 2) W-hat
    h: np.ndarray  # (2, n) H-hat
    act: np.ndarray  # (n,) h(z)
    dact: np.ndarray  # (n,) [I - phi] diagonal
    wdot: np.ndarray  # (n, 2)
    hdot: np.ndarray  # (2, n)
    f2hat: np.ndarray  # (2,)
    v2tilde: np.ndarray  # (2,)


def observer_arrays(obs: ObserverLike, g2: np.ndarray) -> ObserverArrays:
    """Precompute the observer's constants; raises ``LinAlgError`` when A_c is singular."""
    a_c = np.array(obs.a_c, dtype=float)
    inj = np.array(obs.injection_gain, dtype=float)
    exact = 1.0 if obs.activation_derivative == "exact-gaussian" else 0.0
    return ObserverArrays(
        a=a_c + inj,
        ac_inv=np.linalg.inv(a_c),
        inj=inj,
        g2=np.asarray(g2, dtype=float).copy(),
        centres=np.linspace(-obs.centre_span, obs.centre_span, obs.n_neurons),
        consts=np.array([obs.F1, obs.F2, obs.psi1, obs.psi2, obs.width, exact]),
    )


def initial_state(obs: ObserverLike, v2: np.ndarray, rng: np.random.Generator) -> ObserverState:
    """Observer state at the start of a run: v2hat = v2, weights drawn from ``rng`` (E-NN-INIT)."""
    n = obs.n_neurons
    w = rng.normal(0.0, obs.init_std_w, size=(n, 2))
    h = rng.normal(0.0, obs.init_std_h, size=(2, n))
    return ObserverState(
        v2hat=np.array(v2, dtype=float),
        w=w,
        h=h,
        act=np.zeros(n),
        dact=np.zeros(n),
        wdot=np.zeros((n, 2)),
        hdot=np.zeros((2, n)),
        f2hat=np.zeros(2),
        v2tilde=np.zeros(2),
    )


@njit(cache=True)
def observer_estimate(oa: ObserverArrays, st: ObserverState, v2: np.ndarray) -> None:
    """Evaluate f2-hat and the weight derivatives at the measured v2 (rad/s, m/s)."""
    n = st.w.shape[0]
    width = oa.consts[O_WIDTH]
    exact = oa.consts[O_EXACT] != 0.0
    vh0, vh1 = st.v2hat[0], st.v2hat[1]
    fx = oa.a[0, 0] * vh0 + oa.a[0, 1] * vh1
    fy = oa.a[1, 0] * vh0 + oa.a[1, 1] * vh1
    for i in range(n):
        z = st.h[0, i] * vh0 + st.h[1, i] * vh1
        d = (z - oa.centres[i]) / width
        hi = np.exp(-d * d)
        st.act[i] = hi
        st.dact[i] = -2.0 * d / width * hi if exact else 1.0 - hi * hi
        fx += st.w[i, 0] * hi
        fy += st.w[i, 1] * hi
    st.f2hat[0] = fx
    st.f2hat[1] = fy
    e0 = v2[0] - vh0
    e1 = v2[1] - vh1
    st.v2tilde[0] = e0
    st.v2tilde[1] = e1
    enorm = np.sqrt(e0 * e0 + e1 * e1)
    # q^T = v2tilde^T A_c^-1
    q0 = e0 * oa.ac_inv[0, 0] + e1 * oa.ac_inv[1, 0]
    q1 = e0 * oa.ac_inv[0, 1] + e1 * oa.ac_inv[1, 1]
    f1g, f2g, p1, p2 = oa.consts[O_F1], oa.consts[O_F2], oa.consts[O_PSI1], oa.consts[O_PSI2]
    sg0, sg1 = np.sign(vh0), np.sign(vh1)
    for i in range(n):
        st.wdot[i, 0] = -f1g * st.act[i] * q0 - p1 * enorm * st.w[i, 0]
        st.wdot[i, 1] = -f1g * st.act[i] * q1 - p1 * enorm * st.w[i, 1]
        back = (q0 * st.w[i, 0] + q1 * st.w[i, 1]) * st.dact[i]
        st.hdot[0, i] = -f2g * sg0 * back - p2 * enorm * st.h[0, i]
        st.hdot[1, i] = -f2g * sg1 * back - p2 * enorm * st.h[1, i]


@njit(cache=True)
def observer_advance(oa: ObserverArrays, st: ObserverState, tau: np.ndarray, dt: float) -> None:
    """Forward-Euler step of eq. (28) and the weight laws over one control step (s)."""
    g2 = oa.g2
    e0, e1 = st.v2tilde[0], st.v2tilde[1]
    d0 = st.f2hat[0] + g2[0, 0] * tau[0] + g2[0, 1] * tau[1] + oa.inj[0, 0] * e0 + oa.inj[0, 1] * e1
    d1 = st.f2hat[1] + g2[1, 0] * tau[0] + g2[1, 1] * tau[1] + oa.inj[1, 0] * e0 + oa.inj[1, 1] * e1
    st.v2hat[0] += dt * d0
    st.v2hat[1] += dt * d1
    w, wdot, h, hdot = st.w, st.wdot, st.h, st.hdot
    for i in range(w.shape[0]):
        w[i, 0] += dt * wdot[i, 0]
        w[i, 1] += dt * wdot[i, 1]
        h[0, i] += dt * hdot[0, i]
        h[1, i] += dt * hdot[1, i]


@njit(cache=True)
def adaptive_hsmc_step(ca, oa: ObserverArrays, st: ObserverState, dt: float, eta: np.ndarray,
                       nu: np.ndarray, eta_d: np.ndarray, eta_d_dot: np.ndarray, f1: np.ndarray,
                       tau: np.ndarray, diag: np.ndarray) -> None:
    """One sampled step of the adaptive HSMC: f2-hat replaces f2 in tau_eq2 (E-NN-ENTRY)."""
    observer_estimate(oa, st, nu[2:4])
    hsmc_law(ca, eta, nu, eta_d, eta_d_dot, f1, st.f2hat, tau, diag)
    observer_advance(oa, st, tau, dt)
    acc = 0.0
    for i in range(st.w.shape[0]):
        acc += st.w[i, 0] * st.w[i, 0] + st.w[i, 1] * st.w[i, 1]
    diag[6] = np.sqrt(acc)


class AdaptiveHSMC:
    """``adaptive-hsmc``: HSMC with the NN observer's estimate of f2 in tau_eq2."""

    name = "adaptive-hsmc"

    def __init__(self, gains: GainsLike, observer: ObserverLike, nominal: NominalModel,
                 control_dt: float, seed: int) -> None:
        self.nominal = nominal
        self.observer = observer
        self.control_dt = control_dt
        self.seed = seed
        self.arrays = hsmc_arrays(gains, nominal.g1, nominal.g2)
        self.observer_arrays = observer_arrays(observer, nominal.g2)
        self.state = initial_state(observer, np.zeros(2), np.random.default_rng(seed))
        self._f1 = np.zeros(2)
        self._f2 = np.zeros(2)
        self._tau = np.zeros(2)
        self._diag = np.full(DIAG_SIZE, np.nan)

    def reset(self, eta: np.ndarray, nu: np.ndarray) -> None:
        """Draw the initial weights from the seed and start v2hat at the measured v2."""
        self.state = initial_state(self.observer, nu[2:4], np.random.default_rng(self.seed))
        self._diag[:] = np.nan

    def step(self, t: float, eta: np.ndarray, nu: np.ndarray, eta_d: np.ndarray,
             eta_d_dot: np.ndarray) -> np.ndarray:
        """Return tau (N); advances the observer by one control step."""
        self.nominal.f1_f2(nu, self._f1, self._f2)
        adaptive_hsmc_step(self.arrays, self.observer_arrays, self.state, self.control_dt, eta, nu,
                           eta_d, eta_d_dot, self._f1, self._tau, self._diag)
        return self._tau

    def diagnostics(self) -> np.ndarray:
        """[S, s1, s2, ||W-hat||_F] of the last step."""
        return self._diag
