"""LQ-optimal control of heave, roll and pitch with an ISO 2631-1 weighted cost (LQG).

Per axis, on the design model of :mod:`activecab.control.axis_model` (the body on its
bushings, the force loops' lag G_f = 1/(lambda s + 1)^n, the lower frame's coloured-noise
motion and the seat's Wk and Wd weighting filters) sampled at the outer loop's T_s, the
gain K minimises

    J = sum_k  |a_w,k|^2 / a_0^2 + q_r,k^2 / s_0^2 + U_k^2 / F_0^2

with a_w the weighted seat accelerations (times the directive's factors 1.4 on x and y),
q_r the relative pose and U the net force or torque, scaled by Bryson's rule:
a_0 = ``control.lqg_accel_rms``, s_0 = ``control.lqg_stroke_rms_mm`` converted to the
axis (:func:`~activecab.control.axis_model.stroke_scale`), F_0 = ``control.lqg_force_rms_kn``
per cylinder times :func:`~activecab.control.axis_model.force_scale`. K from
python-control's ``dlqr`` (the discrete Riccati equation); U = -K x.

The design reads the force loops' lambda, which follows ``control.inner_bandwidth_hz``;
it is among the law's design keys, so ``activecab tune --law lqg`` searches it too (15 to
30 Hz: at 30 Hz the IMC loop with the 70 Hz valve keeps 8 dB of gain and 47 deg of phase
margin, peak sensitivity 6 dB). It sets the force loops of the whole run: above the force
loop's bandwidth the cylinders pass the lower frame's motion through their oil columns,
which no outer law at 50 Hz can undo (heave transmissibility 0.63 at 5 Hz with 15 Hz,
0.29 with 25 Hz, measured).

The law reads the measured states (q_r, v_u, [q_l,] v_l) from the state estimate
(:mod:`activecab.control.estimate`: the relative pose from the strokes, the absolute
heave velocity and the body rates, the lower frame's rate v_u - q_r' through the
strokes' rates, its roll and pitch as PHI - PHI_D, THETA - THETA_D) and propagates the
rest, the force loop's lag and the weighting filters, through the sampled model
(x_{k+1} = A_d x_k + B_d U_k, their rows): deterministic states of known inputs, an
observer of zero error on the model. With the Kalman estimator
(``Settings.estimator = "kalman"``) the whole is an LQG controller; the separation
principle holds on the model, not on the plant (the estimate's lags are not in the
design). The net force and torques go through the shared feedback linearisation and
allocation (:func:`activecab.control.outer.linearised_allocation`).

:func:`design` returns the gains, the closed-loop poles and the margins of each axis's
loop broken at the actuators' input as the law is built (:func:`loop_gain`: its model
states run on its own commands);
:func:`transmissibility` the linear prediction of upper over lower frame motion with
the sampled law on the force loop's plant of each axis (oil column, valve, IMC: what
passes the lower frame's motion above the force loops' bandwidth) or on the design model
(images of the 50 Hz hold neglected, as :func:`activecab.control.design.transmissibility`); :func:`reference_step` the law in
NumPy, against which the compiled :func:`step` is tested sample for sample.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numba import njit

from activecab.control.axis_model import (AXES, AxisModel, axis_models, force_scale,
                                          stroke_scale)
from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.control.laws.skyhook import relative_rates
from activecab.control.outer import linearised_allocation
from activecab.params.memo import by_params
from activecab.params.schema import ParameterSet

__all__ = ["LAW", "NMAX", "AxisGain", "LqgDesign", "design", "build", "reset", "step",
           "measured_states", "reference_step", "transmissibility", "loop_gain",
           "closed_loop_poles"]

#: largest state dimension of an axis the compiled law holds
NMAX = 24
# coefficient layout: FL flag, then per axis [n, n_measured, K (NMAX), A (NMAX^2), B (NMAX)]
_AX = 2 + NMAX + NMAX * NMAX + NMAX
_HEAD = 1


@dataclass(frozen=True)
class AxisGain:
    """One axis's LQ design.

    Attributes
    ----------
    model : AxisModel
    A, B : ndarray
        The sampled model.
    K : ndarray, shape (n,)
        State feedback, U = -K x.
    Q, R : ndarray
        Weights of the sampled cost.
    poles : ndarray
        Closed-loop eigenvalues of A - B K.
    margins : dict
        ``gain_margin_db``, ``phase_margin_deg``, ``crossover_hz`` of :func:`loop_gain`
        (:func:`activecab.control.heave_loop.margins`) and ``max_pole_abs`` of
        :func:`closed_loop_poles`.
    """

    model: AxisModel
    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    poles: np.ndarray
    margins: dict


@dataclass(frozen=True)
class LqgDesign:
    """The three axes' designs (:class:`AxisGain` by axis name)."""

    axes: dict

    def info(self) -> dict:
        """Gains and margins for the provenance (plain numbers)."""
        return {ax: {"gain": [float(v) for v in g.K], "states": list(g.model.states),
                     **{k: float(v) for k, v in g.margins.items()}}
                for ax, g in self.axes.items()}


def loop_gain(g: "AxisGain"):
    """The loop broken at the plant's input U, as the law is built (python-control).

    The law reads the measured states and runs its model states (force lag, weighting
    filters) on its own, from the U it commands: the controller is x_i+ = (A_ii - B_i
    K_i) x_i + (A_im - B_i K_m) x_m, U = -K_i x_i - K_m x_m, the plant the sampled model
    from U to x_m. Returns L with U = -L U' (negative feedback), whose margins are those
    of a gain or phase error of the actuators.

    Parameters
    ----------
    g : AxisGain
    """
    import control

    n, n_m = g.model.n, g.model.n_measured
    A, B, K = g.A, g.B, g.K.reshape(1, -1)
    ii = slice(n_m, n)
    ctrl = control.ss(A[ii, ii] - B[ii] @ K[:, ii], A[ii, :n_m] - B[ii] @ K[:, :n_m],
                      -K[:, ii], -K[:, :n_m], g.model.ts)
    plant = control.ss(A, B, np.eye(n)[:n_m], np.zeros((n_m, 1)), g.model.ts)
    return -control.series(plant, ctrl)


def closed_loop_poles(g: "AxisGain", plant_gain: float = 1.0) -> np.ndarray:
    """Eigenvalues of the law on the sampled model with the actuators' gain scaled.

    Parameters
    ----------
    g : AxisGain
    plant_gain : float
        Factor on the U the plant receives (the law's own model gets U itself).
    """
    n, n_m = g.model.n, g.model.n_measured
    A, B, K = g.A, g.B, g.K.reshape(1, -1)
    # states: the plant's n, then the law's model states
    ni = n - n_m
    big = np.zeros((n + ni, n + ni))
    Kx = np.zeros((1, n + ni))
    Kx[:, :n_m] = K[:, :n_m]
    Kx[:, n:] = K[:, n_m:]
    big[:n, :n] = A
    big[:n] += plant_gain * B @ -Kx
    big[n:, :n_m] = A[n_m:, :n_m]
    big[n:, n:] = A[n_m:, n_m:]
    big[n:] += B[n_m:] @ -Kx
    return np.linalg.eigvals(big)


def _margins(g: "AxisGain") -> dict:
    from activecab.control.heave_loop import margins

    m = margins(loop_gain(g))
    return {"gain_margin_db": m["gain_margin_db"], "phase_margin_deg": m["phase_margin_deg"],
            "crossover_hz": m["crossover_hz"],
            "max_pole_abs": float(np.abs(closed_loop_poles(g)).max())}


@by_params(maxsize=32)
def design(params: ParameterSet, lam: float | None = None) -> LqgDesign:
    """The LQ gains of heave, roll and pitch (module docstring).

    Computed once per distinct parameter set and ``lam`` within a process
    (:func:`activecab.params.memo.by_params`; treat the result as read-only).

    Parameters
    ----------
    params : ParameterSet
    lam : float, optional
        Force-loop time constant (s); default
        :func:`activecab.control.force.default_lambda`.

    Returns
    -------
    LqgDesign
    """
    import control

    ctl = params.control
    out = {}
    for axis, m in axis_models(params, lam).items():
        A, B = m.discrete()
        s0 = 1e-3 * ctl.lqg_stroke_rms_mm * stroke_scale(params, axis)
        f0 = 1e3 * ctl.lqg_force_rms_kn * force_scale(params, axis)
        Q = m.C_cost.T @ m.C_cost / ctl.lqg_accel_rms**2 + m.C_stroke.T @ m.C_stroke / s0**2
        R = np.array([[1.0 / f0**2]])
        K, _, poles = control.dlqr(A, B, Q, R)
        K = np.asarray(K, float).ravel()
        g = AxisGain(model=m, A=A, B=B, K=K, Q=Q, R=R, poles=np.asarray(poles), margins={})
        out[axis] = dataclasses.replace(g, margins=_margins(g))
    return LqgDesign(out)


def build(params: ParameterSet, options) -> BuiltLaw:
    """The coefficients (gains and sampled models, packed) and a zero state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``feedback_linearisation`` is read.
    """
    d = design(params)
    fl = bool(getattr(options, "feedback_linearisation", True))
    c = np.zeros(_HEAD + 3 * _AX)
    c[0] = 1.0 if fl else 0.0
    for i, axis in enumerate(AXES):
        g = d.axes[axis]
        n = g.model.n
        if n > NMAX:
            raise ValueError(f"{axis}: {n} states, the compiled law holds {NMAX}")
        o = _HEAD + i * _AX
        c[o], c[o + 1] = n, g.model.n_measured
        c[o + 2:o + 2 + n] = g.K
        a = np.zeros((NMAX, NMAX))
        a[:n, :n] = g.A
        c[o + 2 + NMAX:o + 2 + NMAX + NMAX * NMAX] = a.ravel()
        c[o + 2 + NMAX + NMAX * NMAX:o + 2 + NMAX + NMAX * NMAX + n] = g.B[:, 0]
    return BuiltLaw(c, np.zeros(4 * NMAX + 12), {"axes": d.info(),
                                                    "feedback_linearisation": fl})


@njit(cache=True)
def measured_states(est, pm, out):
    """The measured states of the three axes from the estimate, (3, 4) rows.

    Rows heave, roll, pitch; heave (z_rel, v_u, v_l, -), roll and pitch (q_r, v_u, q_l,
    v_l) as :mod:`activecab.control.axis_model` orders them.

    Parameters
    ----------
    est : ndarray
        State estimate.
    pm : ndarray
        Mechanical parameters.
    out : ndarray, shape (3, 4)
    """
    z_dot, phi_dot, theta_dot = relative_rates(est, pm)
    out[0, 0] = est[Est.Z_REL]
    out[0, 1] = est[Est.V_ABS]
    out[0, 2] = est[Est.V_ABS] - z_dot
    out[0, 3] = 0.0
    out[1, 0] = est[Est.PHI_D]
    out[1, 1] = est[Est.R]
    out[1, 2] = est[Est.PHI] - est[Est.PHI_D]
    out[1, 3] = est[Est.R] - phi_dot
    out[2, 0] = est[Est.THETA_D]
    out[2, 1] = est[Est.P]
    out[2, 2] = est[Est.THETA] - est[Est.THETA_D]
    out[2, 3] = est[Est.P] - theta_dot


@njit(cache=True)
def reset(coef, state, meas, est, pm):
    """At rest: the force lags and weighting filters at zero.

    Parameters
    ----------
    coef, state : ndarray
        Coefficients and state (zeroed).
    meas, est, pm : ndarray
        Measurement vector, estimate and mechanical parameters (unused).
    """
    for i in range(state.size):
        state[i] = 0.0


@njit(LAW_STEP, cache=True)
def step(coef, state, meas, est, pm, forces):
    """One outer sample: U = -K x per axis, the model states advanced, the forces allocated.

    Parameters
    ----------
    coef, state : ndarray
        Coefficients (:func:`build`) and state (three axes' x, NMAX each, then scratch:
        the next model states and the measured states).
    meas : ndarray
        Measurement vector (unused: the law reads the estimate).
    est : ndarray
        State estimate.
    pm : ndarray
        Mechanical parameters.
    forces : ndarray, shape (4,)
        Receives the force references (N).
    """
    ms = state[4 * NMAX:4 * NMAX + 12].reshape((3, 4))
    measured_states(est, pm, ms)
    work = state[3 * NMAX:4 * NMAX]
    u0 = 0.0
    u1 = 0.0
    u2 = 0.0
    for i in range(3):
        o = _HEAD + i * _AX
        n = int(coef[o])
        n_m = int(coef[o + 1])
        x = state[i * NMAX:(i + 1) * NMAX]
        if i == 0:
            x[0], x[1], x[2] = ms[0, 0], ms[0, 1], ms[0, 2]
        else:
            for j in range(4):
                x[j] = ms[i, j]
        u = 0.0
        for j in range(n):
            u -= coef[o + 2 + j] * x[j]
        a0 = o + 2 + NMAX
        b0 = a0 + NMAX * NMAX
        for r in range(n_m, n):
            acc = coef[b0 + r] * u
            for j in range(n):
                acc += coef[a0 + r * NMAX + j] * x[j]
            work[r] = acc
        for r in range(n_m, n):
            x[r] = work[r]
        if i == 0:
            u0 = u
        elif i == 1:
            u1 = u
        else:
            u2 = u
    linearised_allocation(coef[0] > 0.5, u0, u1, u2, est[Est.PHI], est[Est.THETA],
                          est[Est.R], est[Est.P], est[Est.PHI_D], est[Est.THETA_D], pm, forces)


def reference_step(d: LqgDesign, x: dict, measured: np.ndarray) -> np.ndarray:
    """The law's net force and torques in NumPy, for testing :func:`step`.

    Parameters
    ----------
    d : LqgDesign
    x : dict of ndarray
        Each axis's state, advanced in place.
    measured : ndarray, shape (3, 4)
        :func:`measured_states` of this sample.

    Returns
    -------
    ndarray, shape (3,)
        U of heave, roll and pitch.
    """
    out = np.empty(3)
    for i, axis in enumerate(AXES):
        g = d.axes[axis]
        n_m = g.model.n_measured
        xi = x[axis]
        xi[:n_m] = measured[i, :n_m]
        u = -float(g.K @ xi)
        nxt = g.A @ xi + g.B[:, 0] * u
        xi[n_m:] = nxt[n_m:]
        out[i] = u
    return out


def transmissibility(params: ParameterSet, axis: str, f_hz, lq: LqgDesign | None = None,
                     plant: str = "cascade") -> np.ndarray:
    """Linear prediction of upper over lower frame motion (complex) at ``f_hz`` (Hz).

    The law sampled at T_s: it reads the measured states (the estimator's dynamics
    neglected), runs its model states through the sampled model's rows and holds U for
    T_s; the lower frame's pose is q_l = e^{j w t} (v_l = j w q_l); the images of the
    hold about multiples of 1/T_s are neglected. The plant is

    - ``"cascade"`` (default): the axis's pattern of one cylinder under its 500 Hz IMC
      force loop, valve, oil column, friction and pressure sensor
      (:func:`activecab.control.heave_plant.inner_loop` with ``mode = axis``), the force
      reference U / (force scale) held over the ten force-loop samples of an outer one
      (their phase average); what passes the lower frame's motion above the force loop's
      bandwidth is in it;
    - ``"model"``: the design model's (the body and the force loop as a lag,
      zero-order hold (1 - e^{-j w T_s}) / (j w T_s)), which has none of that.

    Returns (q_r + q_l) / q_l.

    Parameters
    ----------
    params : ParameterSet
    axis : {"heave", "roll", "pitch"}
    f_hz : float or array_like
    lq : LqgDesign, optional
        Default :func:`design` of ``params``.
    plant : {"cascade", "model"}
    """
    if plant == "cascade":
        return _cascade_transmissibility(params, axis, f_hz, lq)
    if plant != "model":
        raise ValueError(f"plant must be 'cascade' or 'model', not {plant!r}")
    g = (design(params) if lq is None else lq).axes[axis]
    m = g.model
    n, n_m, n_f = m.n, m.n_measured, m.n_force
    ts = m.ts
    rot = axis != "heave"
    il = 2 if rot else None
    ivl = n_m - 1
    # plant states: q_r, v_u and the force lag (continuous, the model's rows)
    plant = [0, 1] + list(range(n_m, n_m + n_f))
    npl = len(plant)
    Ap = m.A[np.ix_(plant, plant)]
    Bp = m.B[plant, 0]
    Ed = m.A[np.ix_(plant, [ivl])][:, 0]     # the lower frame's rate enters here
    inner = list(range(n_m, n))               # the law's model states
    ni = len(inner)
    Ai = g.A[np.ix_(inner, inner)]
    Am = g.A[np.ix_(inner, list(range(n_m)))]
    Bi = g.B[inner, 0]
    K_m, K_i = g.K[:n_m], g.K[n_m:]
    f = np.atleast_1d(np.asarray(f_hz, float))
    out = np.empty(f.size, complex)
    for k, fk in enumerate(f):
        w = 2 * np.pi * fk
        s = 1j * w
        z = np.exp(s * ts)
        zoh = (1 - 1 / z) / (s * ts)
        # unknowns: plant states P (npl), law states X (ni), U (1); q_l = 1
        dim = npl + ni + 1
        M = np.zeros((dim, dim), complex)
        rhs = np.zeros(dim, complex)
        M[:npl, :npl] = s * np.eye(npl) - Ap
        M[:npl, -1] = -Bp * zoh
        rhs[:npl] = Ed * s
        # measured states as a function of P and q_l: (q_r, v_u, [q_l,] v_l)
        Sm = np.zeros((n_m, npl), complex)
        cm = np.zeros(n_m, complex)
        Sm[0, 0], Sm[1, 1] = 1.0, 1.0
        if rot:
            cm[il] = 1.0
        cm[ivl] = s
        # law: z X = Ai X + Am xm + Bi U ; U = -K_m xm - K_i X
        M[npl:npl + ni, npl:npl + ni] = z * np.eye(ni) - Ai
        M[npl:npl + ni, :npl] = -Am @ Sm
        M[npl:npl + ni, -1] = -Bi
        rhs[npl:npl + ni] = Am @ cm
        M[-1, :npl] = K_m @ Sm
        M[-1, npl:npl + ni] = K_i
        M[-1, -1] = 1.0
        rhs[-1] = -K_m @ cm
        sol = np.linalg.solve(M, rhs)
        out[k] = sol[0] + 1.0
    return out if np.ndim(f_hz) else complex(out[0])


def _cascade_transmissibility(params: ParameterSet, axis: str, f_hz,
                              lq: LqgDesign | None = None) -> np.ndarray:
    """:func:`transmissibility` on the force loop's plant (its ``"cascade"`` case)."""
    from activecab.control.axis_model import force_scale, stroke_scale
    from activecab.control.heave_plant import inner_loop

    g = (design(params) if lq is None else lq).axes[axis]
    m = g.model
    n, n_m = m.n, m.n_measured
    rot = axis != "heave"
    ctl = params.control
    n_in = int(round(ctl.outer_ts / ctl.inner_ts))
    loop = inner_loop(params, mode=axis)          # (F_ref, a_l) -> (F, z_r, a_u), 500 Hz
    Ai, Bi, Ci, Di = (np.asarray(x, float) for x in (loop.A, loop.B, loop.C, loop.D))
    t_f = float(loop.dt)
    inner = list(range(n_m, n))
    Ac = g.A[np.ix_(inner, inner)]
    Am = g.A[np.ix_(inner, list(range(n_m)))]
    Bc = g.B[inner, 0]
    K_m, K_i = g.K[:n_m], g.K[n_m:]
    scale, fscale = stroke_scale(params, axis), force_scale(params, axis)
    f = np.atleast_1d(np.asarray(f_hz, float))
    out = np.empty(f.size, complex)
    eye = np.eye(Ai.shape[0])
    for k, fk in enumerate(f):
        w = 2 * np.pi * fk
        s = 1j * w
        zf, zs = np.exp(s * t_f), np.exp(s * m.ts)
        resp = np.linalg.solve(zf * eye - Ai, Bi)
        G = Ci @ resp + Di                          # (3, 2): rows F, z_r, a_u
        hold = np.mean(zf ** -np.arange(n_in))      # the outer sample's hold, phase-averaged
        a_l = s * s / scale                          # q_l = 1 along the cylinder
        # z_r = c0 + cU U (U the axis's net force or torque)
        c0 = G[1, 1] * a_l
        cU = G[1, 0] * hold / fscale
        # measured states (q_r, v_u, [q_l,] v_l) = x0 + xU U
        x0 = np.zeros(n_m, complex)
        xU = np.zeros(n_m, complex)
        x0[0], xU[0] = c0 * scale, cU * scale
        x0[1], xU[1] = s * c0 * scale + s, s * cU * scale
        if rot:
            x0[2] = 1.0
        x0[n_m - 1] = s
        # law: (zs I - Ac) X = Am xm + Bc U;  U = -K_m xm - K_i X
        ni = len(inner)
        M = np.zeros((ni + 1, ni + 1), complex)
        rhs = np.zeros(ni + 1, complex)
        M[:ni, :ni] = zs * np.eye(ni) - Ac
        M[:ni, -1] = -(Am @ xU) - Bc
        rhs[:ni] = Am @ x0
        M[-1, :ni] = K_i
        M[-1, -1] = 1.0 + K_m @ xU
        rhs[-1] = -(K_m @ x0)
        U = np.linalg.solve(M, rhs)[-1]
        out[k] = (c0 + cU * U) * scale + 1.0
    return out if np.ndim(f_hz) else complex(out[0])


LAW = Law(
    name="lqg",
    description="LQ-optimal state feedback per axis on the design model with the force "
                "loops' lag and ISO 2631-1 Wk/Wd weighted seat accelerations in the cost "
                "(python-control dlqr), on the state estimate (with the Kalman estimator: "
                "LQG), feedback linearisation, closed-form allocation",
    build=build, reset=reset, step=step,
    design_keys=("control.lqg_accel_rms", "control.lqg_stroke_rms_mm",
                 "control.lqg_force_rms_kn", "control.lqg_drift_hz",
                 "control.inner_bandwidth_hz"),
    transmissibility=transmissibility,
    design_space={"lqg_accel_rms": (0.02, 1.0, True), "lqg_stroke_rms_mm": (5.0, 60.0, True),
                  "lqg_force_rms_kn": (0.5, 20.0, True), "lqg_drift_hz": (0.05, 1.5, True),
                  # up to where the force loops' margins run out (the tuner bounds
                  # their peak sensitivity): faster loops isolate better above 5 Hz
                  "inner_bandwidth_hz": (15.0, 50.0, False)})
