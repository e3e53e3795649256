"""The measurement vector: every channel the controllers can read, with unit and sensor.

One flat vector (:data:`Meas`) holds the latest measurement of every channel; the
estimators (:mod:`activecab.control.estimators`) and the laws
(:mod:`activecab.control.laws`) read it by these names. It is filled by three sensor
banks (:data:`BANKS`), each read at its own rate and drawing its noise from its own
stream (:class:`~activecab.sensors.models.SensorNoise`):

``outer``    gyros, inclinometer, cylinder positions and the lower frame's
             accelerometer, read at every outer sample (50 Hz);
``pressure`` the eight chamber pressures, read at every force-loop sample (500 Hz);
``upper``    the upper frame's accelerometer, read at every outer sample. It has a
             stream of its own so that adding it left the noise of every earlier channel,
             and so the results of the thesis' law, unchanged.

A new sensor is a channel here (with the plant's true value of it in
:func:`activecab.simulation.plant.truth_3dof` and the detailed plant's
counterpart) and, if it is a new kind, a row of
:func:`~activecab.sensors.models.channel_bank`'s table.

Signs and frames as in the README: x backward, y to the machine's right, z up; body
rates about the upper frame's body axes; positions from fully retracted.
"""

from __future__ import annotations

from dataclasses import dataclass

from activecab.numerics.layout import layout
from activecab.sensors.models import SensorKind

__all__ = ["Channel", "CHANNELS", "BANKS", "Meas", "bank_channels", "channel_table"]


@dataclass(frozen=True)
class Channel:
    """One measured channel.

    Attributes
    ----------
    name : str
        Name in :data:`Meas` (upper case).
    kind : SensorKind
        The sensor model it goes through.
    unit : str
    description : str
        What it measures, in which frame.
    bank : str
        The bank (:data:`BANKS`) that reads it.
    """

    name: str
    kind: SensorKind
    unit: str
    description: str
    bank: str


_G, _I, _X, _A, _P = (SensorKind.GYRO, SensorKind.INCLINATION, SensorKind.POSITION,
                      SensorKind.ACCEL, SensorKind.PRESSURE)
_CORNERS = ("front-left", "front-right", "rear-left", "rear-right")

CHANNELS: tuple[Channel, ...] = (
    Channel("GYRO_R", _G, "rad/s", "upper frame's body roll rate r (gyro, 7.1)", "outer"),
    Channel("GYRO_P", _G, "rad/s", "upper frame's body pitch rate p (gyro, 7.1)", "outer"),
    Channel("INCL_PHI", _I, "rad", "upper frame's roll angle phi (inclinometer, 7.2)",
            "outer"),
    Channel("INCL_THETA", _I, "rad", "upper frame's pitch angle theta (inclinometer, 7.2)",
            "outer"),
    *(Channel(f"POS_{i + 1}", _X, "m", f"cylinder {i + 1} ({c}) position from fully "
              "retracted (in-cylinder sensor, 1.4.2)", "outer") for i, c in enumerate(_CORNERS)),
    Channel("ACC_LOWER", _A, "m/s^2", "lower frame's vertical specific force (acceleration "
            "plus g; accelerometer on the lower frame, 7.1)", "outer"),
    Channel("ACC_UPPER", _A, "m/s^2", "upper frame's specific force along its body z axis "
            "at O (acceleration plus g cos(phi) cos(theta); accelerometer of the upper "
            "frame's IMU, 7.1)", "upper"),
    *(Channel(f"P_{side}{i + 1}", _P, "Pa", f"cylinder {i + 1} {'piston' if side == 'A' else 'rod'}"
              f"-side pressure (7.3)", "pressure") for i in range(4) for side in "AB"),
)

BANKS = ("outer", "pressure", "upper")

Meas = layout("Meas", [(c.name, 1) for c in CHANNELS],
              "Index of each channel in the measurement vector (:data:`CHANNELS`).")


def bank_channels(bank: str) -> tuple[int, int]:
    """First index and number of the channels of ``bank`` (contiguous in :data:`Meas`).

    Parameters
    ----------
    bank : str
        One of :data:`BANKS`.
    """
    idx = [i for i, c in enumerate(CHANNELS) if c.bank == bank]
    if not idx or idx != list(range(idx[0], idx[0] + len(idx))):
        raise ValueError(f"bank {bank!r} has no contiguous channels")
    return idx[0], len(idx)


def channel_table() -> list[dict]:
    """Name, unit, sensor, bank and description of every channel, in vector order."""
    return [{"index": i, "name": c.name, "unit": c.unit, "sensor": c.kind.name.lower(),
             "bank": c.bank, "description": c.description} for i, c in enumerate(CHANNELS)]
