"""The complementary estimator: gyro with inclinometer, accelerometer with drift removal.

At every outer sample (T_s):

- roll and pitch: phi_hat <- alpha (phi_hat + r T_s) + (1 - alpha) phi_incl (and theta
  alike), alpha = tau / (tau + T_s): the integrated gyro above 1 / (2 pi tau), the
  inclinometer below (``Settings.estimator_tau_s``); with ideal sensors alpha = 0 (the
  inclinometer is exact). Rates are the gyros' readings.
- absolute heave: the upper frame's accelerometer reads the specific force along its
  body z, a_z + g cos(phi) cos(theta); its vertical acceleration a = f cos(phi_hat)
  cos(theta_hat) - g is integrated twice through leaky integrators,
  v <- c v + T_s a, z <- c z + T_s v with c = exp(-2 pi f_d T_s), which removes the
  drift of bias and tilt errors below the corner f_d (``Settings.heave_drift_hz``):
  each integrator is 1 / (s + 2 pi f_d), an integrator above f_d.
- the pose relative to the lower frame from the four positions (3.12-3.14,
  :func:`activecab.mechanics.kinematics.pose_from_strokes`), the strokes from mid-stroke,
  and the stroke velocities by the filtered differentiator s / (T_f s + 1), T_f =
  1 / (2 pi f_s) with f_s = ``Settings.stroke_rate_hz`` (9.2 item 1);
- the cylinder forces P_A A_A - P_B A_B from the latest pressure readings;
- the lower frame's vertical acceleration, its accelerometer less g.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.control.discrete import chain_reset, chain_step, section
from activecab.control.estimate import Est
from activecab.control.estimators.readings import direct_readings
from activecab.control.interface import ESTIMATOR_STEP, Estimator
from activecab.numerics.layout import layout
from activecab.params.flat import Mech
from activecab.params.schema import ParameterSet
from activecab.sensors.channels import Meas

__all__ = ["ESTIMATOR", "Coef", "St", "build", "reset", "step"]

Coef = layout("Coef", [("ALPHA", 1), ("TS", 1), ("DRIFT", 1), ("MID", 1), ("A_A", 1),
                       ("A_B", 1), ("D_FILT", 4)], "Coefficients of the complementary estimator.")
St = layout("St", [("PHI", 1), ("THETA", 1), ("V", 1), ("Z", 1), ("D_STROKE", 8)],
            "State of the complementary estimator.")


def build(params: ParameterSet, options) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients and a zero state from a parameter set and the run's settings.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        ``estimator_tau_s``, ``heave_drift_hz`` and ``stroke_rate_hz`` are read.
    """
    k = params.control
    ts = k.outer_ts
    c = np.zeros(Coef.SIZE)
    tau = options.estimator_tau_s
    c[Coef.ALPHA] = tau / (tau + ts) if params.sensors.enabled else 0.0
    c[Coef.TS] = k.inner_ts * round(k.outer_ts / k.inner_ts)  # as the kernel's schedule
    c[Coef.DRIFT] = math.exp(-2.0 * math.pi * options.heave_drift_hz * ts)
    c[Coef.MID] = 0.5 * params.geometry.stroke
    c[Coef.A_A], c[Coef.A_B] = params.hydraulics.A_A, params.hydraulics.A_B
    t_f = 1.0 / (2.0 * math.pi * options.stroke_rate_hz)
    c[Coef.D_FILT:Coef.D_FILT + 4] = section(t_f, 1.0, 0.0, ts)
    return c, np.zeros(St.SIZE)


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
    s[St.PHI] = meas[Meas.INCL_PHI]
    s[St.THETA] = meas[Meas.INCL_THETA]
    s[St.V] = 0.0
    s[St.Z] = 0.0
    direct_readings(c[Coef.MID], c[Coef.A_A], c[Coef.A_B], meas, pm, est)
    d = c[Coef.D_FILT:Coef.D_FILT + 4]
    for i in range(4):
        chain_reset(d, s[St.D_STROKE + 2 * i:St.D_STROKE + 2 * i + 2], est[Est.S1 + i])
        est[Est.SD1 + i] = 0.0
    est[Est.PHI] = s[St.PHI]
    est[Est.THETA] = s[St.THETA]
    est[Est.Z_ABS] = 0.0
    est[Est.V_ABS] = 0.0


@njit(ESTIMATOR_STEP, cache=True)
def step(c, s, meas, pm, est):
    """One outer sample (see the module docstring).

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
    alpha, ts = c[Coef.ALPHA], c[Coef.TS]
    s[St.PHI] = alpha * (s[St.PHI] + meas[Meas.GYRO_R] * ts) + (1.0 - alpha) * meas[Meas.INCL_PHI]
    s[St.THETA] = (alpha * (s[St.THETA] + meas[Meas.GYRO_P] * ts)
                   + (1.0 - alpha) * meas[Meas.INCL_THETA])
    direct_readings(c[Coef.MID], c[Coef.A_A], c[Coef.A_B], meas, pm, est)
    est[Est.PHI] = s[St.PHI]
    est[Est.THETA] = s[St.THETA]
    a_v = meas[Meas.ACC_UPPER] * math.cos(s[St.PHI]) * math.cos(s[St.THETA]) - pm[Mech.G]
    s[St.V] = c[Coef.DRIFT] * s[St.V] + ts * a_v
    s[St.Z] = c[Coef.DRIFT] * s[St.Z] + ts * s[St.V]
    est[Est.V_ABS] = s[St.V]
    est[Est.Z_ABS] = s[St.Z]
    d = c[Coef.D_FILT:Coef.D_FILT + 4]
    for i in range(4):
        est[Est.SD1 + i] = chain_step(d, s[St.D_STROKE + 2 * i:St.D_STROKE + 2 * i + 2],
                                      est[Est.S1 + i])


ESTIMATOR = Estimator(
    name="complementary",
    description="complementary roll/pitch filter (gyro, inclinometer), accelerometer "
                "integrated twice with drift removal, stroke differentiation",
    build=build, reset=reset, step=step)
