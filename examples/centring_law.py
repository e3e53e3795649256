"""A Python outer-loop law: hold the static weight and centre each cylinder's stroke.

The :class:`activecab.OuterController` protocol is one method, ``update(t, measurements)
-> forces``: at every outer sample (50 Hz) it gets the sensor readings and returns the
four cylinder force references (N, cylinders 1 FL, 2 FR, 3 RL, 4 RR); the force loops,
valves and cylinders do the rest. Name it as ``law=CentringPD`` (a class taking the
parameter set), ``law=CentringPD(params)`` or ``law="centring_law:CentringPD"``::

    python examples/centring_law.py            # the thesis' law against this one
"""

import math
import os

import numpy as np

from activecab.mechanics.frame import static_forces


class CentringPD:
    """A spring and a damper per cylinder about mid-stroke, on top of the static weight.

    Parameters
    ----------
    params : ParameterSet
    freq_hz, damping : float
        The heave mode the four springs and dampers give the suspended mass (Hz, 1).
    """

    def __init__(self, params, freq_hz=1.0, damping=0.7):
        wn = 2 * math.pi * freq_hz
        self.k = params.mass * wn**2 / 4                # N/m per cylinder
        self.c = 2 * damping * wn * params.mass / 4     # N s/m per cylinder
        self.f0 = static_forces(params)                 # the four static forces (N)
        self.mid = 0.5 * params.geometry.stroke
        self.last = None
        self.v = np.zeros(4)

    def update(self, t, measurements):
        """The four force references (N) from the measured cylinder positions.

        Parameters
        ----------
        t : float
            Time of the sample (s).
        measurements : dict
            ``positions`` (four, m from retracted), ``gyro``, ``inclinometer``,
            ``accelerometer``, ``estimate``.
        """
        x = measurements["positions"] - self.mid        # strokes from mid (m)
        if self.last is not None:                       # filtered finite-difference rate
            t0, x0 = self.last
            self.v += 0.5 * ((x - x0) / (t - t0) - self.v)
        self.last = (t, x)
        return self.f0 - self.k * x - self.c * self.v


if __name__ == "__main__":
    import activecab

    duration = float(os.environ.get("ACTIVECAB_EXAMPLE_DURATION", "20"))
    thesis = activecab.simulate(duration=duration, seed=1, variants=["passive", "active"])
    mine = activecab.simulate(duration=duration, seed=1, variants=["active"],
                              law="centring_law:CentringPD")
    for label, r in (("passive", thesis["passive"]), ("thesis' cascade", thesis["active"]),
                     (mine.law, mine["active"])):
        s = r.summary
        print(f"{label:<22} a_w,z {s['comfort']['aw_z']:.3f} m/s^2, A(8) "
              f"{s['comfort']['a8']:.3f} m/s^2, max stroke {max(s['stroke']['max_abs_mm']):.0f} mm")
