"""The lower frame's motion that drives every simulation (thesis 3.7, chapter 6).

- :mod:`~activecab.excitation.motion`: the :class:`LowerFrameMotion` type.
- :mod:`~activecab.excitation.signals`: sines, chirps, steps, bumps per axis.
- :mod:`~activecab.excitation.measured`: a measured CSV (heave acceleration, roll and
  pitch rates), checked, resampled and integrated with drift removal.
- :mod:`~activecab.excitation.terrain`: synthetic ISO 8608 wheel tracks with coherence
  and obstacles.
- :mod:`~activecab.excitation.machine`: the eight-wheel forwarder driving over them.
- :mod:`~activecab.excitation.scenarios`: :func:`build`, the default forest drive or a
  measured file.
"""

from activecab.excitation.motion import AXES, LowerFrameMotion
from activecab.excitation.scenarios import build, forest_drive

__all__ = ["AXES", "LowerFrameMotion", "build", "forest_drive"]
