"""The lower frame's motion that drives every simulation (thesis 3.7, chapter 6).

- :mod:`~activecab.excitation.motion`: the :class:`LowerFrameMotion` type (heave, roll,
  pitch, and the mount's horizontal motion, :data:`HORIZONTAL_AXES`), and
  :class:`MotionSource`, the segments a run reads its drive through.
- :mod:`~activecab.excitation.signals`: sines, chirps, steps, bumps per axis.
- :mod:`~activecab.excitation.measured`: a measured CSV (heave acceleration, roll and
  pitch rates; optionally longitudinal and lateral accelerations and the yaw rate),
  checked, resampled and integrated with drift removal.
- :mod:`~activecab.excitation.terrain`: synthetic ISO 8608 wheel tracks with coherence
  and obstacles, made for any range of samples.
- :mod:`~activecab.excitation.machine`: the eight-wheel forwarder driving over them,
  segment by segment (:class:`~activecab.excitation.machine.ForwarderDrive`).
- :mod:`~activecab.excitation.scenarios`: :func:`build`, the default forest drive or a
  measured file.
"""

from activecab.excitation.motion import AXES, HORIZONTAL_AXES, LowerFrameMotion, MotionSource
from activecab.excitation.scenarios import build, forest_drive

__all__ = ["AXES", "HORIZONTAL_AXES", "LowerFrameMotion", "MotionSource", "build",
           "forest_drive"]
