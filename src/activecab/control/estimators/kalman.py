"""A steady-state discrete Kalman filter of heave, roll and pitch (thesis 7.1, 9.2 item 1).

The design model (sample time T_s, the outer loop's) has ten states in three decoupled
blocks, the accelerometers and gyros as known inputs u (their noise as process noise),
and six measurements y:

============ =============================================== ==========================
block        states x                                        measurements y
============ =============================================== ==========================
heave        z_u, v_u (upper frame, earth frame, absolute),  z_rel = z_u - z_l (strokes),
             z_l, v_l (lower frame)                          0 = z_l (pseudo-measurement)
roll         phi (upper frame), phi_l, w_l (lower frame's    phi (inclinometer),
             roll and its rate)                              phi_d = phi - phi_l (strokes)
pitch        theta, theta_l, q_l (likewise)                  theta, theta_d
============ =============================================== ==========================

Inputs u = (a_u, a_l, r, p): the upper frame's vertical acceleration a_u = f_u cos(phi)
cos(theta) - g from its accelerometer's specific force f_u (the tilt from the previous
estimate), the lower frame's a_l = f_l - g, and the gyros' body rates (phi' = r, theta' = p
at small angles). Per block, with zero-order hold of u over a sample:

- heave: z+ = z + T_s v + T_s^2 / 2 a, v+ = v + T_s a for each frame; the noise of a_u and
  a_l enters through the same columns. The absolute heave is unobservable at low
  frequency from accelerometers; the pseudo-measurement "z_l = 0 with r.m.s.
  ``sigma_z_lower``" (the lower frame's heave stays within the terrain's spread) makes it
  detectable and acts as a second-order drift removal whose corner the filter sets from
  the noise ratio;
- roll (and pitch): phi+ = phi + T_s r (gyro noise on it); the lower frame's roll is an
  integrated-noise model, phi_l+ = phi_l + T_s w_l + T_s^2 / 2 alpha, w_l+ = w_l + T_s
  alpha, alpha white with r.m.s. ``sigma_alpha_lower`` (there is no gyro on the lower
  frame).

Noise covariances from ``params.sensors``: each reading's variance is noise_rms^2 +
resolution^2 / 12 (quantisation), floored (``VARIANCE_FLOOR``) so that ideal sensors
(``sensors.enabled = false``) still give a well-posed Riccati equation. The relative pose
is the linearised map of :func:`~activecab.mechanics.kinematics.pose_from_strokes`: var
z_rel = sigma_x^2 / 4, var phi_d = sigma_x^2 / l_w^2, var theta_d = sigma_x^2 / l_l^2
(their small cross-covariances neglected). The acceleration inputs carry an extra white
term ``sigma_accel_model`` for the sampling of a continuous acceleration (zero-order hold,
and the tilt and horizontal terms of the vertical acceleration), the gyro inputs
``sigma_rate_model`` likewise. Neglected: the sensors' bandwidths (330 Hz gyro and
accelerometer, 1 kHz position: far above the 25 Hz Nyquist rate; the inclinometer's
18 Hz, a 9 ms lag, is covered by the gyro at the frequencies where it would matter) and
delays (none is modelled in the measurement chain).

The gain is the steady-state one of :func:`control.dlqe` (the a-priori covariance P of
the Riccati equation); the filter runs in measurement-update form at every sample:
x- = A x + B u_prev, x = x- + K (y - C x-), K = P C^T (C P C^T + R)^-1, with the a
posteriori covariance (I - K C) P. By default (``KalmanTuning.input = "mean"``) the
input over the interval is the mean of its end samples (trapezoidal integration, better
for a continuous acceleration; the design then takes half the input variance and
neglects the correlation this makes).

The estimate (:data:`~activecab.control.estimate.Est`): Z_ABS = z_u, V_ABS = v_u, PHI,
THETA, the relative pose from the filter, the stroke velocities from the filtered
relative rates (v_u - v_l, r - w_l, p - q_l) through
:func:`~activecab.mechanics.kinematics.stroke_rates`; the rates R, P are the gyros'
readings, the strokes, forces and A_LOWER as the complementary estimator makes them
(the positions, pressures and lower accelerometer directly).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from activecab.control.estimate import Est
from activecab.control.estimators.readings import direct_readings
from activecab.control.interface import ESTIMATOR_STEP, Estimator
from activecab.mechanics.kinematics import stroke_rates
from activecab.numerics.layout import layout
from activecab.params.flat import Mech
from activecab.params.schema import ParameterSet
from activecab.sensors.channels import Meas

__all__ = ["ESTIMATOR", "KalmanTuning", "KalmanDesign", "design", "design_model",
           "Coef", "St", "NX", "NU", "NY", "INPUTS", "build", "reset", "step", "filter_update"]

NX, NU, NY = 10, 4, 6
#: the input over a sample (:class:`KalmanTuning`), in the order of its coefficient
INPUTS = ("previous", "mean", "current")
#: floor of each measurement or input variance (units squared): ideal sensors
VARIANCE_FLOOR = 1e-12

#: the layouts' fields (the time-varying filter's layouts begin with them)
COEF_FIELDS = [("TS", 1), ("MID", 1), ("A_A", 1), ("A_B", 1), ("INPUT", 1),
               ("A", NX * NX), ("B", NX * NU), ("C", NY * NX), ("K", NX * NY)]
ST_FIELDS = [("X", NX), ("U", NU), ("XP", NX), ("Y", NY), ("UW", NU)]
Coef = layout("Coef", COEF_FIELDS, "Coefficients of the Kalman estimator (matrices row-major).")
St = layout("St", ST_FIELDS,
            "State of the Kalman estimator: estimate, previous input, work arrays.")


@dataclass(frozen=True)
class KalmanTuning:
    """The model-error terms of the design model (not sensor data: our estimates).

    Attributes
    ----------
    sigma_z_lower : float
        R.m.s. of the pseudo-measurement z_l = 0 (m): the lower frame's heave about its
        mean on the terrain.
    sigma_alpha_lower : float
        R.m.s. per sample of the lower frame's roll and pitch acceleration (rad/s^2),
        the white noise of its integrated-noise model.
    sigma_accel_model : float
        Extra r.m.s. of the acceleration inputs (m/s^2): sampling and tilt terms.
    sigma_rate_model : float
        Extra r.m.s. of the gyro inputs (rad/s).
    input : {"mean", "current", "previous"}
        The input over a sample: the mean of its end samples (trapezoidal integration),
        the current sample's (forward, as the complementary filter integrates the gyro)
        or the previous one's (zero-order hold: exact on the design model).

    The defaults were chosen on the default drive (cabin, forest, seed 0) from a few
    values each: sigma_z_lower 0.02-1 m and sigma_accel_model 0.03-0.3 m/s^2 change the
    absolute heave velocity's error (47-58 % of its r.m.s.), hardly the stroke velocities'
    (3.9-4.3 %); the previous-sample input made the thesis' loop on this estimate far
    worse (its half-sample lag). The current-sample input (a half-sample lead, as the
    complementary filter's forward integration of the gyro) doubles the roll error (2.2
    against 1.3 %) and quadruples the heave velocity's above 0.5 Hz (22.8 against 5.8
    %), but gives the thesis' law back its roll (seat a_w,y 0.26 against 0.33 m/s^2):
    that loop needs the lead for its phase margin, skyhook and hybrid do not.
    """

    sigma_z_lower: float = 0.2
    sigma_alpha_lower: float = 2.0
    sigma_accel_model: float = 0.05
    sigma_rate_model: float = 0.002
    input: str = "mean"


@dataclass(frozen=True)
class KalmanDesign:
    """The design model and its steady-state Kalman filter.

    Attributes
    ----------
    ts : float
        Sample time (s).
    A, B, G, C : ndarray
        x+ = A x + B u + G w, y = C x + v (shapes (10, 10), (10, 4), (10, 7), (6, 10)).
    Q, R : ndarray
        Covariances of w (7, 7) and v (6, 6).
    L : ndarray
        Predictor gain of :func:`control.dlqe`, A P C^T (C P C^T + R)^-1.
    P : ndarray
        A-priori steady-state error covariance (the Riccati solution).
    K : ndarray
        Filter gain P C^T (C P C^T + R)^-1.
    P_post : ndarray
        A-posteriori error covariance (I - K C) P.
    """

    ts: float
    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    C: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    L: np.ndarray
    P: np.ndarray
    K: np.ndarray
    P_post: np.ndarray


def _var(noise: float, resolution: float) -> float:
    return max(noise**2 + resolution**2 / 12.0, VARIANCE_FLOOR)


def design_model(params: ParameterSet, tuning: KalmanTuning | None = None):
    """The design model's matrices and noise covariances (see the module docstring).

    Parameters
    ----------
    params : ParameterSet
    tuning : KalmanTuning, optional

    Returns
    -------
    ts, A, B, G, C, Q, R : float and ndarray
    """
    tuning = KalmanTuning() if tuning is None else tuning
    k = params.control
    ts = k.inner_ts * round(k.outer_ts / k.inner_ts)  # as the kernel's schedule
    se = params.sensors
    on = se.enabled
    var_acc = _var(se.accel_noise_rms, se.accel_resolution) if on else VARIANCE_FLOOR
    var_gyro = _var(se.gyro_noise_rms, se.gyro_resolution) if on else VARIANCE_FLOOR
    var_incl = _var(se.incl_noise_rms, se.incl_resolution) if on else VARIANCE_FLOOR
    var_pos = _var(se.position_noise_rms, se.position_resolution) if on else VARIANCE_FLOOR
    if tuning.input not in INPUTS:
        raise ValueError(f"KalmanTuning.input = {tuning.input!r}: one of {', '.join(INPUTS)}")
    share = 0.5 if tuning.input == "mean" else 1.0  # variance of the mean of two samples
    var_a = share * var_acc + tuning.sigma_accel_model**2
    var_r = share * var_gyro + tuning.sigma_rate_model**2
    x, y = params.geometry.joints()
    l_length, l_width = x[2] - x[0], y[1] - y[0]

    A = np.zeros((NX, NX))
    B = np.zeros((NX, NU))
    G = np.zeros((NX, 7))
    C = np.zeros((NY, NX))
    dbl = np.array([[1.0, ts], [0.0, 1.0]])
    col = np.array([0.5 * ts**2, ts])
    for j, i0 in enumerate((0, 2)):          # heave: upper (0, 1), lower (2, 3)
        A[i0:i0 + 2, i0:i0 + 2] = dbl
        B[i0:i0 + 2, j] = col
        G[i0:i0 + 2, j] = col
    for j, i0 in enumerate((4, 7)):          # roll (4, 5, 6), pitch (7, 8, 9)
        A[i0, i0] = 1.0
        B[i0, 2 + j] = ts
        G[i0, 2 + j] = ts
        A[i0 + 1:i0 + 3, i0 + 1:i0 + 3] = dbl
        G[i0 + 1:i0 + 3, 4 + j] = col
    C[0, 0], C[0, 2] = 1.0, -1.0             # z_rel
    C[1, 2] = 1.0                            # pseudo-measurement z_l = 0
    C[2, 4] = 1.0                            # inclinometer roll
    C[3, 4], C[3, 5] = 1.0, -1.0             # phi_d
    C[4, 7] = 1.0
    C[5, 7], C[5, 8] = 1.0, -1.0
    # the seventh noise column is unused (a spare for the estimators of other designs)
    Q = np.diag([var_a, var_a, var_r, var_r, tuning.sigma_alpha_lower**2,
                 tuning.sigma_alpha_lower**2, 0.0])
    R = np.diag([var_pos / 4.0, tuning.sigma_z_lower**2, var_incl, var_pos / l_width**2,
                 var_incl, var_pos / l_length**2])
    return ts, A, B, G[:, :6].copy(), C, Q[:6, :6].copy(), R


def design(params: ParameterSet, tuning: KalmanTuning | None = None) -> KalmanDesign:
    """The steady-state Kalman filter of the design model (python-control's ``dlqe``).

    Parameters
    ----------
    params : ParameterSet
    tuning : KalmanTuning, optional

    Returns
    -------
    KalmanDesign
    """
    import control

    ts, A, B, G, C, Q, R = design_model(params, tuning)
    L, P, _ = control.dlqe(A, G, C, Q, R)
    L, P = np.asarray(L), np.asarray(P)
    K = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
    P_post = (np.eye(NX) - K @ C) @ P
    return KalmanDesign(ts, A, B, G, C, Q, R, L, P, K, P_post)


def build(params: ParameterSet, options, tuning: KalmanTuning | None = None
          ) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (the design's matrices and gain) and a zero state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        Not read (the design is the parameter set's and ``tuning``'s).
    tuning : KalmanTuning, optional
    """
    tuning = KalmanTuning() if tuning is None else tuning
    d = design(params, tuning)
    c = np.zeros(Coef.SIZE)
    c[Coef.TS] = d.ts
    c[Coef.MID] = 0.5 * params.geometry.stroke
    c[Coef.A_A], c[Coef.A_B] = params.hydraulics.A_A, params.hydraulics.A_B
    c[Coef.INPUT] = float(INPUTS.index(tuning.input))
    c[Coef.A:Coef.A + NX * NX] = d.A.ravel()
    c[Coef.B:Coef.B + NX * NU] = d.B.ravel()
    c[Coef.C:Coef.C + NY * NX] = d.C.ravel()
    c[Coef.K:Coef.K + NX * NY] = d.K.ravel()
    return c, np.zeros(St.SIZE)


@njit(cache=True)
def filter_update(c, x, u, y, xp):
    """One predict-and-correct step of the filter on the inputs ``u`` and readings ``y``.

    Parameters
    ----------
    c : ndarray
        Coefficients (:data:`Coef`).
    x : ndarray, shape (10,)
        The estimate, updated in place.
    u : ndarray, shape (4,)
        The inputs over the interval (a_u, a_l, r, p).
    y : ndarray, shape (6,)
        The measurements (z_rel, 0, phi, phi_d, theta, theta_d).
    xp : ndarray, shape (10,)
        Work array (receives the prediction).
    """
    a0, b0, c0, k0 = Coef.A, Coef.B, Coef.C, Coef.K
    for i in range(NX):
        acc = 0.0
        for j in range(NX):
            acc += c[a0 + i * NX + j] * x[j]
        for j in range(NU):
            acc += c[b0 + i * NU + j] * u[j]
        xp[i] = acc
    for i in range(NX):
        x[i] = xp[i]
    for m in range(NY):
        innov = y[m]
        for j in range(NX):
            innov -= c[c0 + m * NX + j] * xp[j]
        for i in range(NX):
            x[i] += c[k0 + i * NY + m] * innov


@njit(cache=True)
def _inputs(s, meas, pm, u):
    """The inputs (a_u, a_l, r, p) of this sample; tilt from the current estimate."""
    x = s[St.X:St.X + NX]
    g = pm[Mech.G]
    u[0] = meas[Meas.ACC_UPPER] * math.cos(x[4]) * math.cos(x[7]) - g
    u[1] = meas[Meas.ACC_LOWER] - g
    u[2] = meas[Meas.GYRO_R]
    u[3] = meas[Meas.GYRO_P]


@njit(cache=True)
def _readings(c, meas, pm, est, y):
    """Strokes, relative pose readings, forces, lower acceleration; the vector y."""
    direct_readings(c[Coef.MID], c[Coef.A_A], c[Coef.A_B], meas, pm, est)
    y[0] = est[Est.Z_REL]
    y[1] = 0.0
    y[2] = meas[Meas.INCL_PHI]
    y[3] = est[Est.PHI_D]
    y[4] = meas[Meas.INCL_THETA]
    y[5] = est[Est.THETA_D]


@njit(cache=True)
def _write(s, pm, est):
    x = s[St.X:St.X + NX]
    est[Est.Z_ABS] = x[0]
    est[Est.V_ABS] = x[1]
    est[Est.PHI] = x[4]
    est[Est.THETA] = x[7]
    est[Est.Z_REL] = x[0] - x[2]
    est[Est.PHI_D] = x[4] - x[5]
    est[Est.THETA_D] = x[7] - x[8]
    stroke_rates(est[Est.PHI_D], est[Est.THETA_D], x[1] - x[3], est[Est.R] - x[6],
                 est[Est.P] - x[9], pm[Mech.X1:Mech.X1 + 4], pm[Mech.Y1:Mech.Y1 + 4],
                 est[Est.SD1:Est.SD1 + 4])


@njit(cache=True)
def reset(c, s, meas, pm, est):
    """Settle the estimator on the measurement ``meas`` of a suspension at rest.

    Parameters
    ----------
    c, s : ndarray
        Coefficients and state (reset in place).
    meas : ndarray
        Measurement vector (:data:`~activecab.sensors.channels.Meas`).
    pm : ndarray
        Mechanical parameters.
    est : ndarray
        Receives the estimate (:data:`~activecab.control.estimate.Est`).
    """
    y = s[St.Y:St.Y + NY]
    _readings(c, meas, pm, est, y)
    x = s[St.X:St.X + NX]
    x[:] = 0.0
    x[0] = y[0]                  # z_u = z_rel, z_l = 0, at rest
    x[4] = y[2]
    x[5] = y[2] - y[3]
    x[7] = y[4]
    x[8] = y[4] - y[5]
    _inputs(s, meas, pm, s[St.U:St.U + NU])
    s[St.U] = 0.0                # at rest: no acceleration
    s[St.U + 1] = 0.0
    _write(s, pm, est)


@njit(ESTIMATOR_STEP, cache=True)
def step(c, s, meas, pm, est):
    """One outer sample: predict with the inputs, correct with the readings.

    Parameters
    ----------
    c, s : ndarray
        Coefficients and state.
    meas : ndarray
        Measurement vector (:data:`~activecab.sensors.channels.Meas`).
    pm : ndarray
        Mechanical parameters.
    est : ndarray
        Receives the estimate (:data:`~activecab.control.estimate.Est`).
    """
    u_prev = s[St.U:St.U + NU]
    u = s[St.UW:St.UW + NU]
    _inputs(s, meas, pm, u)
    mode = c[Coef.INPUT]
    if mode > 1.5:               # current
        for j in range(NU):
            u_prev[j] = u[j]
    elif mode > 0.5:             # mean
        for j in range(NU):
            u_now = u[j]
            u[j] = 0.5 * (u_prev[j] + u_now)
            u_prev[j] = u_now
    else:                        # previous
        for j in range(NU):
            u_now = u[j]
            u[j] = u_prev[j]
            u_prev[j] = u_now
    y = s[St.Y:St.Y + NY]
    _readings(c, meas, pm, est, y)
    filter_update(c, s[St.X:St.X + NX], u, y, s[St.XP:St.XP + NX])
    _write(s, pm, est)


ESTIMATOR = Estimator(
    name="kalman",
    description="steady-state discrete Kalman filter (python-control dlqe) of heave, roll "
                "and pitch: accelerometers and gyros as inputs, inclinometer and cylinder "
                "positions as measurements (7.1, 9.2 item 1)",
    build=build, reset=reset, step=step)
