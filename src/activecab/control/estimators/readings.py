"""The parts of the estimate every estimator takes straight from the measurements.

Strokes from mid-stroke (positions less half the stroke), the pose relative to the lower
frame from them (3.12-3.14, :func:`activecab.mechanics.kinematics.pose_from_strokes`),
the body rates (gyros), the lower frame's vertical acceleration (its accelerometer less
g) and the cylinder forces P_A A_A - P_B A_B (pressure sensors). An estimator that
filters some of them (the relative pose, say) overwrites them afterwards.
"""

from __future__ import annotations

from numba import njit

from activecab.control.estimate import Est
from activecab.mechanics.kinematics import pose_from_strokes
from activecab.params.flat import Mech
from activecab.sensors.channels import Meas

__all__ = ["direct_readings"]


@njit(cache=True)
def direct_readings(mid, a_a, a_b, meas, pm, est):
    """Write the directly measured entries of the estimate (see the module docstring).

    Parameters
    ----------
    mid : float
        Half the stroke (m).
    a_a, a_b : float
        Piston and annulus areas (m^2).
    meas : ndarray
        Measurement vector (:data:`~activecab.sensors.channels.Meas`).
    pm : ndarray
        Mechanical parameters.
    est : ndarray
        Receives S1..S4, Z_REL, PHI_D, THETA_D, R, P, A_LOWER and F1..F4
        (:data:`~activecab.control.estimate.Est`).
    """
    for i in range(4):
        est[Est.S1 + i] = meas[Meas.POS_1 + i] - mid
    z_d, phi_d, theta_d = pose_from_strokes(est[Est.S1:Est.S1 + 4], pm[Mech.X1:Mech.X1 + 4],
                                            pm[Mech.Y1:Mech.Y1 + 4])
    est[Est.Z_REL] = z_d
    est[Est.PHI_D] = phi_d
    est[Est.THETA_D] = theta_d
    est[Est.R] = meas[Meas.GYRO_R]
    est[Est.P] = meas[Meas.GYRO_P]
    est[Est.A_LOWER] = meas[Meas.ACC_LOWER] - pm[Mech.G]
    for i in range(4):
        est[Est.F1 + i] = meas[Meas.P_A1 + 2 * i] * a_a - meas[Meas.P_B1 + 2 * i] * a_b
