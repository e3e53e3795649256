"""The state estimate every law reads: one documented vector, in correct frames.

An estimator (:mod:`activecab.control.estimators`) turns the measurement vector
(:data:`activecab.sensors.channels.Meas`) into this vector at every outer sample; the
compiled laws (:mod:`activecab.control.laws`) and the Python controllers
(:class:`activecab.simulation.cascade.OuterController`) read the same one.

=========== ======= =========================================================================
name        unit    what (frame)
=========== ======= =========================================================================
Z_ABS       m       upper frame's heave of O, earth frame, about its slow mean (the
                    accelerometer integrated twice with drift removal: no content below
                    the estimator's drift corner)
V_ABS       m/s     its velocity, earth frame (absolute: what skyhook needs)
PHI, THETA  rad     upper frame's roll and pitch, earth frame (z-y-x Euler angles)
R, P        rad/s   upper frame's body roll and pitch rates
Z_REL       m       heave of the upper over the lower frame at O (from the strokes, 3.14)
PHI_D       rad     roll of the upper over the lower frame (from the strokes, 3.12)
THETA_D     rad     pitch of the upper over the lower frame (from the strokes, 3.13)
A_LOWER     m/s^2   lower frame's vertical acceleration (its accelerometer less g)
S1..S4      m       cylinder strokes from mid-stroke (+ extended), cylinders 1 FL .. 4 RR
SD1..SD4    m/s     stroke velocities (filtered differentiation of the positions, 9.2 item 1)
F1..F4      N       cylinder forces on the frame, P_A A_A - P_B A_B (pressure sensors)
=========== ======= =========================================================================
"""

from __future__ import annotations

from activecab.numerics.layout import layout

__all__ = ["Est", "ESTIMATE_UNITS"]

Est = layout("Est", [("Z_ABS", 1), ("V_ABS", 1), ("PHI", 1), ("THETA", 1), ("R", 1),
                     ("P", 1), ("Z_REL", 1), ("PHI_D", 1), ("THETA_D", 1), ("A_LOWER", 1),
                     ("S1", 4), ("SD1", 4), ("F1", 4)],
             "Index of each entry of the state estimate (see the module docstring).")

ESTIMATE_UNITS = {"Z_ABS": "m", "V_ABS": "m/s", "PHI": "rad", "THETA": "rad", "R": "rad/s",
                  "P": "rad/s", "Z_REL": "m", "PHI_D": "rad", "THETA_D": "rad",
                  "A_LOWER": "m/s^2", "S1": "m", "SD1": "m/s", "F1": "N"}
