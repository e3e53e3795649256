"""What each loop needs from its sensors (thesis chapter 7), and the check of sensors.

Rules (``m`` = ``sizing.sensor_bandwidth_multiple``, 10; ``r`` =
``sizing.resolution_fraction``, 0.1):

* **Bandwidth** >= m x the fastest signal the sensor must follow faithfully: a first-order
  sensor at m = 10 lags atan(1/10) = 5.7 deg and loses 0.5 % of amplitude there.

  - gyroscope (rate) and accelerometer: the outer loop's feedback (7.1) and the
    vibration they measure: max(outer bandwidth, top of the vibration band 5 Hz);
  - inclinometer (angle): the levelling, following the lower frame below 0.5 Hz (4.2.1);
  - pressure: the force loop, ``control.inner_bandwidth_hz`` (15 Hz).

* **Sampling**: the loop samples at 1/T (outer 50 Hz, inner 500 Hz); a sensor whose
  bandwidth exceeds the Nyquist frequency 1/(2T) needs an anti-aliasing filter below it
  (a note, not a failure); a digital sensor's output rate must reach the loop's rate.
* **Resolution** <= r x the smallest signal the loop must resolve:

  - rate: the smallest vibration worth attenuating, angle amplitude θ_min at the band's
    low end f_lo: 2π f_lo θ_min;
  - acceleration: the smallest heave vibration amplitude;
  - angle: the levelling tolerance;
  - pressure: the force resolution ΔF of the force loop, the force coming from two
    independent pressures F = p_A A_A - p_B A_B: Δp = ΔF / sqrt(A_A² + A_B²).

  A data sheet without a resolution leaves that check open (verdict "unknown").
* **Accuracy** (if given) <= the smallest signal itself (a bias below what must be seen).
* **Range**: pressure up to the supply P_s; angle up to the largest roll between the
  frames (3.1). Rate and acceleration ranges are not checked (no stated bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from activecab.params.schema import ParameterSet
from activecab.sizing.catalogue import SENSOR_UNITS, SensorEntry

__all__ = ["SensorRequirement", "SensorCheck", "SensorVerdict", "sensor_requirements",
           "check_sensor"]


@dataclass(frozen=True)
class SensorRequirement:
    """What one kind of sensor must do, in the kind's unit (:data:`SENSOR_UNITS`)."""

    kind: str
    loop: str
    unit: str
    bandwidth_hz: float
    bandwidth_basis: str
    sample_rate_hz: float
    resolution: float
    resolution_basis: str
    range_max: float | None
    signal: float

    @property
    def accuracy(self) -> float:
        """The accuracy needed: the smallest signal itself."""
        return self.signal


def sensor_requirements(params: ParameterSet) -> dict[str, SensorRequirement]:
    """The requirement per sensor kind (rate, acceleration, angle, pressure)."""
    z, c, h = params.sizing, params.control, params.hydraulics
    m, r = z.sensor_bandwidth_multiple, z.resolution_fraction
    outer_hz = c.outer_bandwidth / (2 * math.pi)
    outer_fs, inner_fs = 1.0 / c.outer_ts, 1.0 / c.inner_ts
    vib = max(outer_hz, z.vibration_band_high)
    rate_min = 2 * math.pi * z.vibration_band_low * math.degrees(z.min_vibration_angle)
    dp = z.force_resolution / math.hypot(h.A_A, h.A_B) / 1e5
    return {
        "rate": SensorRequirement(
            "rate", "outer (roll, pitch)", SENSOR_UNITS["rate"], m * vib,
            f"{m:g} x max(outer bandwidth {outer_hz:.3g} Hz, vibration band top "
            f"{z.vibration_band_high:g} Hz)", outer_fs, r * rate_min,
            f"{r:g} x 2 pi {z.vibration_band_low:g} Hz x "
            f"{math.degrees(z.min_vibration_angle):g} deg", None, rate_min),
        "acceleration": SensorRequirement(
            "acceleration", "outer (heave)", SENSOR_UNITS["acceleration"], m * vib,
            f"{m:g} x max(outer bandwidth {outer_hz:.3g} Hz, vibration band top "
            f"{z.vibration_band_high:g} Hz)", outer_fs, r * z.min_vibration_accel,
            f"{r:g} x {z.min_vibration_accel:g} m/s^2 smallest heave vibration", None,
            z.min_vibration_accel),
        "angle": SensorRequirement(
            "angle", "levelling (follow the ground)", SENSOR_UNITS["angle"],
            m * z.follow_ground_freq, f"{m:g} x {z.follow_ground_freq:g} Hz ground "
            "following", outer_fs, r * math.degrees(z.levelling_tolerance),
            f"{r:g} x {math.degrees(z.levelling_tolerance):g} deg levelling tolerance",
            math.degrees(params.geometry.max_roll), math.degrees(z.levelling_tolerance)),
        "pressure": SensorRequirement(
            "pressure", "inner (force)", SENSOR_UNITS["pressure"],
            m * c.inner_bandwidth_hz, f"{m:g} x force-loop bandwidth "
            f"{c.inner_bandwidth_hz:g} Hz", inner_fs, dp,
            f"{z.force_resolution:g} N / sqrt(A_A^2 + A_B^2)", h.P_s / 1e5, dp / r),
    }


@dataclass(frozen=True)
class SensorCheck:
    """One criterion; ``ok`` is ``None`` when the data sheet gives no number for it."""

    name: str
    required: float
    available: float | None
    unit: str
    ok: bool | None
    reason: str


@dataclass(frozen=True)
class SensorVerdict:
    """A sensor against its kind's requirement.

    ``verdict`` is ``"pass"``, ``"fail"`` or ``"unknown"`` (nothing failed but some
    number is missing from the data sheet).
    """

    name: str
    kind: str
    verdict: str
    checks: tuple[SensorCheck, ...]
    notes: tuple[str, ...]


def _at_least(name, need, have, unit, what) -> SensorCheck:
    if have is None:
        return SensorCheck(name, need, None, unit, None, f"{what}: not given, need >= "
                           f"{need:.4g} {unit}")
    ok = have >= need
    return SensorCheck(name, need, have, unit, ok, f"{what}: {have:.4g} {unit} "
                       f"{'>=' if ok else '<'} {need:.4g} {unit} needed")


def _at_most(name, need, have, unit, what) -> SensorCheck:
    if have is None:
        return SensorCheck(name, need, None, unit, None, f"{what}: not given, need <= "
                           f"{need:.4g} {unit}")
    ok = have <= need
    return SensorCheck(name, need, have, unit, ok, f"{what}: {have:.4g} {unit} "
                       f"{'<=' if ok else '>'} {need:.4g} {unit} needed")


def check_sensor(sensor: SensorEntry, req: SensorRequirement) -> SensorVerdict:
    """Check a sensor against the requirement of its kind.

    Parameters
    ----------
    sensor : SensorEntry
        A catalogue entry.
    req : SensorRequirement
        The requirement of its kind.
    """
    checks = [_at_least("bandwidth", req.bandwidth_hz, sensor.bandwidth_hz, "Hz",
                        f"bandwidth ({req.bandwidth_basis})")]
    notes = []
    checks.append(_at_most("resolution", req.resolution, sensor.resolution, req.unit,
                           f"resolution ({req.resolution_basis})"))
    if sensor.accuracy is not None:
        checks.append(_at_most("accuracy", req.accuracy, sensor.accuracy, req.unit,
                               "accuracy (the smallest signal)"))
    if req.range_max is not None:
        checks.append(_at_least("range", req.range_max, sensor.range_max, req.unit,
                                "range"))
    if sensor.output_rate_hz is not None:
        checks.append(_at_least("output_rate", req.sample_rate_hz, sensor.output_rate_hz,
                                "Hz", f"output rate ({req.loop} loop samples at "
                                f"{req.sample_rate_hz:g} Hz)"))
    nyquist = req.sample_rate_hz / 2
    if sensor.bandwidth_hz is not None and sensor.bandwidth_hz > nyquist:
        notes.append(f"bandwidth {sensor.bandwidth_hz:g} Hz above the {req.loop} loop's "
                     f"Nyquist frequency {nyquist:g} Hz: filter below it before "
                     "sampling")
    states = [c.ok for c in checks]
    verdict = "fail" if False in states else ("unknown" if None in states else "pass")
    return SensorVerdict(sensor.name, sensor.kind, verdict, tuple(checks), tuple(notes))
