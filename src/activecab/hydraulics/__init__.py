"""The hydraulic actuators (thesis chapter 5).

- :mod:`~activecab.hydraulics.valve`: spool dynamics (5.6) and the valve's flows,
- :mod:`~activecab.hydraulics.orifice`: the orifice law of 5.2-5.4, leakage,
- :mod:`~activecab.hydraulics.real_valve`: the near-to-reality valve of 5.5.1,
- :mod:`~activecab.hydraulics.cylinder`: chamber volumes, pressure build-up (5.7-5.8),
  force (5.5), pressure floor, end stops,
- :mod:`~activecab.hydraulics.single`: one cylinder carrying a mass, its ROS2 stepper,
- :mod:`~activecab.hydraulics.simplified`: the steady-flow model (5.10-5.31),
- :mod:`~activecab.hydraulics.linear`: its linearisation (5.32-5.38), python-control.
"""
