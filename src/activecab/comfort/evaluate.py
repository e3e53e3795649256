"""One call from the upper frame's motion to every comfort number of a run.

:func:`evaluate` takes the upper frame's heave, roll and pitch time series, forms the seat
accelerations (:mod:`activecab.comfort.seat`), weights them (Wd on x and y, Wk on z, We on
the rotations: ISO 2631-1 Annex A, :mod:`activecab.comfort.iso2631`) and returns a
:class:`ComfortResult`: weighted r.m.s. per axis, vibration total value, VDV, crest
factors, MTVV, A(8) and daily VDV against Directive 2002/44/EC
(:mod:`activecab.comfort.directive`), and band r.m.s. of the *unweighted* seat
accelerations (:mod:`activecab.comfort.spectra`). :meth:`ComfortResult.summary` gives the
flat ``comfort.*`` / ``band_rms.*`` keys of the simulation's ``summary.json``
(units in :data:`SUMMARY_UNITS`).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import activecab.comfort.directive as directive
import activecab.comfort.iso2631 as iso2631
import activecab.comfort.spectra as spectra
from activecab.comfort.seat import SeatMotion, seat_motion, seat_point
from activecab.errors import InputError
from activecab.params.schema import Comfort, Environment

_G = Environment().g
_EXPOSURE = Comfort().daily_exposure
_SEGMENT = Comfort().psd_segment

__all__ = ["AXIS_WEIGHTING", "SUMMARY_UNITS", "ComfortResult", "evaluate", "evaluate_seat"]

# result axis -> (SeatMotion attribute, weighting)
AXIS_WEIGHTING: dict[str, tuple[str, str]] = {
    "x": ("x", "Wd"), "y": ("y", "Wd"), "z": ("z", "Wk"),
    "roll": ("rx", "We"), "pitch": ("ry", "We"), "yaw": ("rz", "We"),
}
_ROT_K = {"roll": "rx", "pitch": "ry", "yaw": "rz"}

SUMMARY_UNITS: dict[str, str] = {
    "comfort.aw_x": "m/s^2", "comfort.aw_y": "m/s^2", "comfort.aw_z": "m/s^2",
    "comfort.aw_roll": "rad/s^2", "comfort.aw_pitch": "rad/s^2", "comfort.aw_yaw": "rad/s^2",
    "comfort.vtv": "m/s^2", "comfort.vtv_health": "m/s^2",
    "comfort.vdv_x": "m/s^1.75", "comfort.vdv_y": "m/s^1.75", "comfort.vdv_z": "m/s^1.75",
    "comfort.mtvv_z": "m/s^2", "comfort.crest_z": "1",
    "comfort.a8": "m/s^2", "comfort.vdv_day": "m/s^1.75",
    "comfort.exposure_s": "s", "comfort.duration_s": "s", "band_rms.*": "m/s^2 (x, y, z) or rad/s^2 (roll, pitch)",
}


@dataclass(frozen=True)
class ComfortResult:
    """Comfort metrics of one run (SI units; see :data:`SUMMARY_UNITS`).

    ``aw_*`` are weighted r.m.s. values without multiplying factors (k = 1): m/s^2 on the
    seat's ISO axes x (forward), y (left), z (up), rad/s^2 about them (roll = rx,
    pitch = ry, yaw = rz). ``vtv`` is the comfort vibration total value on the seat surface
    (k = 1 on x, y, z; 0.63, 0.4, 0.2 m/rad on rx, ry, rz), ``vtv_health`` the health one
    (1.4, 1.4, 1). ``vdv_*`` are over the record (m/s^1.75), ``crest_*`` peak over r.m.s.
    of the weighted signal, ``mtvv_*`` the maxima of the 1 s linear running r.m.s.
    ``a8`` and ``vdv_day`` rate the stated daily exposure ``exposure_s``.
    ``band_rms`` holds the unweighted seat accelerations' r.m.s. per band, keys like
    ``z_1_3hz``. :attr:`assessment` is the directive's verdict
    (:func:`activecab.comfort.directive.assess`): both verdicts, the combined one and the
    ISO 2631-1 6.3 criteria (crest factor, MTVV/a_w, VDV ratio) the run exceeds;
    :attr:`basic_method_ok` is False when it exceeds one (the r.m.s. method may then
    underestimate; read the daily VDV).
    """

    duration_s: float
    fs: float
    seat_point: tuple[float, float, float]
    method: str
    aw_x: float
    aw_y: float
    aw_z: float
    aw_roll: float
    aw_pitch: float
    aw_yaw: float
    vtv: float
    vtv_health: float
    vdv_x: float
    vdv_y: float
    vdv_z: float
    crest: dict[str, float]
    mtvv: dict[str, float]
    exposure_s: float
    a8: float
    a8_axis: str
    a8_verdict: str
    vdv_day: float
    vdv_axis: str
    vdv_verdict: str
    band_rms: dict[str, float] = field(default_factory=dict)

    @property
    def assessment(self) -> directive.Assessment:
        """The directive's verdict on this run (:func:`activecab.comfort.directive.assess`)."""
        return directive.assess(self._numbers())

    @property
    def verdict(self) -> str:
        """The directive's combined verdict: the worse of A(8)'s and the daily VDV's."""
        return self.assessment.verdict

    @property
    def basic_method_ok(self) -> bool:
        """False when a crest factor, MTVV/a_w or the VDV ratio exceeds its ISO 2631-1
        6.3 bound on x, y or z (:mod:`activecab.comfort.methods`)."""
        return self.assessment.basic_method_ok

    @property
    def crest_z(self) -> float:
        return self.crest["z"]

    @property
    def mtvv_z(self) -> float:
        return self.mtvv["z"]

    def _numbers(self) -> dict:
        """The comfort numbers by their summary names (without ``comfort.``)."""
        out: dict = {name: getattr(self, name) for name in (
            "aw_x", "aw_y", "aw_z", "aw_roll", "aw_pitch", "aw_yaw", "vtv", "vtv_health",
            "vdv_x", "vdv_y", "vdv_z", "a8", "a8_axis", "vdv_day", "vdv_axis",
            "exposure_s", "duration_s")}
        out.update({f"crest_{axis}": value for axis, value in self.crest.items()})
        out.update({f"mtvv_{axis}": value for axis, value in self.mtvv.items()})
        return out

    def summary(self) -> dict[str, float | str | list]:
        """Flat keys for ``summary.json``: ``comfort.<name>`` and ``band_rms.<key>``.

        The directive's verdicts (``a8_verdict``, ``vdv_verdict``, ``verdict``) and
        ``additional_methods`` come from :attr:`assessment`.
        """
        numbers = self._numbers()
        numbers.update(self.assessment.summary())
        out: dict[str, float | str | list] = {f"comfort.{k}": v for k, v in numbers.items()}
        for key, value in self.band_rms.items():
            out[f"band_rms.{key}"] = value
        return out

    def to_dict(self) -> dict:
        """All fields as plain Python values."""
        return asdict(self)


def evaluate_seat(seat: SeatMotion, exposure_s: float = _EXPOSURE,
                  method: str = "matched", segment_s: float = _SEGMENT,
                  bands=spectra.BANDS) -> ComfortResult:
    """All comfort metrics of a :class:`~activecab.comfort.seat.SeatMotion`.

    Parameters
    ----------
    seat : SeatMotion
    exposure_s : float
        Daily exposure time for A(8) and the daily VDV (s).
    method : {"matched", "bilinear"}
        Digital weighting design (:func:`~activecab.comfort.iso2631.weighting_sos`).
    segment_s : float
        Welch segment length of the band r.m.s. (s).
    bands : sequence of (low, high)
        Frequency bands (Hz) of the band r.m.s.

    Returns
    -------
    ComfortResult
    """
    fs = seat.fs
    if seat.t.size < 2 * fs:
        raise InputError("seat motion", f"{seat.t.size / fs:g} s", "a record of at least "
                         "2 s (the running r.m.s. integrates over 1 s)")
    aw, vd, crest, mt = {}, {}, {}, {}
    raw = {}
    for axis, (attr, wname) in AXIS_WEIGHTING.items():
        raw[axis] = getattr(seat, attr)
        weighted = iso2631.weight(raw[axis], fs, wname, method)
        aw[axis] = iso2631.rms(weighted)
        vd[axis] = iso2631.vdv(weighted, fs)
        crest[axis] = iso2631.crest_factor(weighted)
        mt[axis] = iso2631.mtvv(weighted, fs)
    comfort_axes = {"x": aw["x"], "y": aw["y"], "z": aw["z"],
                    **{_ROT_K[a]: aw[a] for a in _ROT_K}}
    vtv = iso2631.vibration_total_value(comfort_axes, iso2631.K_COMFORT)
    vtv_h = iso2631.vibration_total_value({a: aw[a] for a in "xyz"}, iso2631.K_HEALTH)
    exp = directive.exposure({a: aw[a] for a in "xyz"}, {a: vd[a] for a in "xyz"},
                             seat.duration, exposure_s)
    bands_out: dict[str, float] = {}
    for axis in ("x", "y", "z", "roll", "pitch"):
        for band, value in zip(bands, spectra.band_rms(raw[axis], fs, bands, segment_s)):
            bands_out[spectra.band_key(axis, band)] = value
    return ComfortResult(
        duration_s=seat.duration, fs=fs, seat_point=seat.point, method=method,
        aw_x=aw["x"], aw_y=aw["y"], aw_z=aw["z"], aw_roll=aw["roll"],
        aw_pitch=aw["pitch"], aw_yaw=aw["yaw"], vtv=vtv, vtv_health=vtv_h,
        vdv_x=vd["x"], vdv_y=vd["y"], vdv_z=vd["z"], crest=crest, mtvv=mt,
        exposure_s=exp.exposure_s, a8=exp.a8, a8_axis=exp.a8_axis,
        a8_verdict=exp.a8_verdict, vdv_day=exp.vdv_day, vdv_axis=exp.vdv_axis,
        vdv_verdict=exp.vdv_verdict, band_rms=bands_out)


def evaluate(t, position, velocity, acceleration, params=None, *, point=None,
             g: float | None = None, exposure_s: float | None = None,
             method: str = "matched", segment_s: float | None = None,
             base=None) -> ComfortResult:
    """Comfort metrics from the upper frame's heave, roll and pitch time series.

    Parameters
    ----------
    t : array_like, shape (N,)
        Time (s), uniformly sampled (at least 2 s; 200 Hz or faster for the weightings).
    position, velocity, acceleration : array_like, shape (N, 3)
        Upper frame heave (m, earth frame, of O), roll, pitch (rad) and their derivatives.
    params : ParameterSet, optional
        Supplies the seat point (``cabin.seat_*``), ``environment.g``,
        ``comfort.daily_exposure`` and ``comfort.psd_segment``; keywords override.
    point : array_like, shape (3,), optional
        Seat point in body axes (m); required without ``params``.
    g, exposure_s, segment_s : float, optional
        Gravity (m/s^2), daily exposure (s), Welch segment (s); defaults from
        :class:`~activecab.params.schema.Environment` and
        :class:`~activecab.params.schema.Comfort`.
    method : {"matched", "bilinear"}
        Digital weighting design.
    base : array_like, shape (N, 2), optional
        The lower frame's horizontal acceleration at the mount (a_x, a_y; earth frame,
        m/s^2), carried to O by the rods (:func:`~activecab.comfort.seat.seat_motion`).

    Returns
    -------
    ComfortResult
    """
    if params is not None:
        point = seat_point(params) if point is None else point
        g = params.environment.g if g is None else g
        exposure_s = params.comfort.daily_exposure if exposure_s is None else exposure_s
        segment_s = params.comfort.psd_segment if segment_s is None else segment_s
    if point is None:
        raise InputError("point", None, "the seat point (m, body axes) or a parameter set")
    seat = seat_motion(t, position, velocity, acceleration, point, _G if g is None else g,
                       base)
    return evaluate_seat(seat, _EXPOSURE if exposure_s is None else exposure_s, method,
                         _SEGMENT if segment_s is None else segment_s)

