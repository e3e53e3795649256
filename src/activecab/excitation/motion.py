"""The lower frame's motion: the disturbance every simulation is driven by (thesis 3.7).

A :class:`LowerFrameMotion` is a sampled time series of the lower frame's heave, roll and
pitch in the earth frame with their first and second derivatives, plus a label saying
where it came from (measured file, or synthetic generator with its seed), so that every
result made from it can say so.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from activecab.mechanics.frame import Dist

__all__ = ["LowerFrameMotion", "AXES"]

AXES = ("heave", "roll", "pitch")


@dataclass(frozen=True)
class LowerFrameMotion:
    """Sampled lower-frame motion.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time (s), increasing, uniformly sampled.
    position, velocity, acceleration : ndarray, shape (N, 3)
        Heave (m), roll and pitch (rad) of the lower frame in the earth frame, and their
        first and second time derivatives, columns in the order of :data:`AXES`.
    label : str
        Provenance, e.g. ``"synthetic sine roll 0.035 rad 2 Hz"`` or ``"measured
        track.csv"``.
    meta : dict
        Machine-readable provenance (kind, seed, file, speed, ...).
    """

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    label: str
    meta: dict = field(default_factory=dict)

    @property
    def dt(self) -> float:
        """Sample time (s)."""
        return float(self.t[1] - self.t[0])

    def disturbance(self) -> np.ndarray:
        """The (N, 6) disturbance array of :class:`~activecab.mechanics.frame.Dist`."""
        w = np.empty((self.t.size, Dist.SIZE))
        w[:, Dist.Z_L], w[:, Dist.PHI_L], w[:, Dist.THETA_L] = self.position.T
        w[:, Dist.Z_L_DOT], w[:, Dist.PHI_L_DOT], w[:, Dist.THETA_L_DOT] = self.velocity.T
        return w

    def disturbance_at(self, t: float) -> np.ndarray:
        """The disturbance at time ``t`` (s), linearly interpolated."""
        w = self.disturbance()
        return np.array([np.interp(t, self.t, w[:, j]) for j in range(Dist.SIZE)])
