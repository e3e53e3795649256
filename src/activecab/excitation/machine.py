"""A forwarder driving over two wheel tracks: the synthetic lower-frame motion.

The thesis drove its model with motion measured on a forwarder (chapter 6). Without those
data this module makes the lower frame's motion from terrain: a mid-size eight-wheel
forwarder (parameters :class:`~activecab.params.schema.Forwarder`, all estimates) driving
at constant speed over the tracks of :mod:`~activecab.excitation.terrain`.

Model (seven degrees of freedom, small angles):

- The chassis is one rigid body, bogies' mass included, with heave z of its centre of
  gravity, roll phi (lifts the right side) and pitch theta (lifts the front). The tyres
  are taken as rigid sideways and fore-aft, so roll and pitch turn about axes in the ground
  plane under the CG, h = ``cg_height`` below it: the inertias are I_xx + m h^2 and
  I_yy + m h^2 and gravity adds the tipping moments m g h phi and m g h theta (h = 0: free
  rotation about the CG). This puts the roll and pitch modes near 2 and 2.6 Hz, where the
  thesis aims its attenuation (1-3 Hz), instead of 3.3 and 3 Hz about the CG. The articulation joint of a real forwarder (and its frame
  steering) is ignored: front and rear frames are taken as one rigid body driving straight.
  The chassis' own surge, sway and yaw are not modelled (the ground point under the CG
  moves only vertically): the mount's horizontal motion is that of its height over the
  roll and pitch axes (below).
- Four balanced tandem bogies (front-left, front-right, rear-left, rear-right), each a
  beam pivoting freely about a pin on the chassis at (x_i, +/-B/2) with pitch angle beta_i
  (earth frame, positive lifts its front wheel) and inertia J_b about the pin; the wheels sit
  b fore and aft of the pin. The pin transmits force, no moment. There is no primary
  suspension: the tyres are the only springs.
- Wheel w of bogie i: z_w = z + y_w phi - x_i theta + s_w b beta_i (s_w = +1 front wheel,
  -1 rear). Tyre force, unilateral (the wheel can lift off), with the static deflection
  delta_w of :func:`~activecab.params.flat.forwarder_array`:

      F_w = max(0, k_t (u_w - z_w + delta_w) + c_t (u_w' - z_w'))

- Equations of motion (Lagrange with the small-angle kinematics above):

      m z''          = sum F_w - m g
      (I_xx + m h^2) phi''     = sum y_w F_w + m g h phi
      (I_yy + m h^2) theta''   = sum -x_i F_w + m g h theta
      J_b beta_i''   = b (F_front(i) - F_rear(i))

- Wheel enveloping: u_w is the ground under the tyre averaged over its contact length (a
  moving-average footprint filter, :func:`footprint_filter`): it attenuates wavelengths
  near and below the footprint (first zero at wavelength = contact length) and rounds
  stones and stump edges, as a tyre's envelope does.
- The lower frame of the cabin suspension is fixed to the chassis at (x_c, y_c) from the
  CG and h_m = ``cabin_height`` above the ground, i.e. above the roll and pitch axes. A
  small rotation (phi, theta, psi) about those axes moves it by omega x r, r = (x_c, y_c,
  h_m) (axes x backward, y right, z up, :mod:`~activecab.excitation.motion`); with the
  heave z (:func:`mount_rows`):

      longitudinal  x_m = h_m theta - y_c psi  =  h_m theta
      lateral       y_m = x_c psi - h_m phi    = -h_m phi
      heave         z_m = z + y_c phi - x_c theta

  its roll and pitch the chassis' phi and theta, its yaw psi = 0 (the machine drives
  straight); velocities and accelerations are the same sums of the states' rates and
  their derivatives (h_m theta', -h_m phi', h_m theta'', -h_m phi''). Positive pitch
  (front up) moves the mount backward, positive roll (right side up) to the left. The
  offsets x_c, y_c enter the horizontal motion only through yaw (or at second order in
  the angles).

Integration: classical Runge-Kutta 4 with a fixed step dt in a compiled loop
(:func:`integrate`). The wheel-path inputs are arrays in time at half steps, made from the
profiles sampled in distance (s = v t, linear interpolation between the samples); the
drive's tracks are sampled at s = v dt / 2, so the ground under each wheel at the RK4
stages lies on or next to a sample. The machine starts at rest in static equilibrium on
the level start of the tracks; ``settle`` seconds are driven and dropped before the output
begins.

Segments: :class:`ForwarderDrive` integrates in blocks of steps, the RK4 state carried from
one block to the next, each block sampling the tracks only over the stretch its wheels
cross (the footprint average carried across blocks, :class:`_Envelope`); so an 8-hour
drive holds a block, not the 28.8 million samples of its record, and every sample is the
same bit for bit whatever the blocks or the segments asked for
(``tests/excitation/test_segments.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.excitation.motion import LowerFrameMotion
from activecab.params.flat import Fwd, forwarder_array
from activecab.params.schema import ParameterSet

__all__ = [
    "Chassis",
    "ChassisResponse",
    "footprint_filter",
    "wheel_x",
    "wheel_forces",
    "chassis_rhs",
    "integrate",
    "respond",
    "mount_rows",
    "mount_motion",
    "ForwarderDrive",
    "forwarder_motion",
]


class Chassis(IntEnum):
    """Indices of the chassis model's state: positions, then their rates."""

    Z = 0
    PHI = 1
    THETA = 2
    BETA1 = 3           # bogies front-left, front-right, rear-left, rear-right: BETA1 + i
    Z_DOT = 7
    PHI_DOT = 8
    THETA_DOT = 9
    BETA1_DOT = 10
    SIZE = 14


@njit(cache=True)
def wheel_forces(y, u, ud, p, f):
    """Tyre forces F_w (N, upward on the wheel) into ``f`` (8,); returns wheels in contact.

    Parameters
    ----------
    y : ndarray (14,)
        State, :class:`Chassis`.
    u, ud : ndarray (8,)
        Enveloped ground height (m) and its time rate (m/s) under each wheel.
    p : ndarray
        :func:`~activecab.params.flat.forwarder_array`.
    f : ndarray (8,)
        Output.
    """
    k, c, half = p[Fwd.K_TYRE], p[Fwd.C_TYRE], p[Fwd.HALF]
    contact = 0
    for w in range(8):
        bogie = w // 2
        sgn = 1.0 if w % 2 == 0 else -1.0
        xi = p[Fwd.PIVOT_X + w]
        yw = p[Fwd.WHEEL_Y + w]
        zw = y[Chassis.Z] + yw * y[Chassis.PHI] - xi * y[Chassis.THETA] \
            + sgn * half * y[Chassis.BETA1 + bogie]
        vw = y[Chassis.Z_DOT] + yw * y[Chassis.PHI_DOT] - xi * y[Chassis.THETA_DOT] \
            + sgn * half * y[Chassis.BETA1_DOT + bogie]
        force = k * (u[w] - zw + p[Fwd.DEFLECT0 + w]) + c * (ud[w] - vw)
        if force > 0.0:
            f[w] = force
            contact += 1
        else:
            f[w] = 0.0
    return contact


@njit(cache=True)
def chassis_rhs(y, u, ud, p, f, dy):
    """Time derivative ``dy`` (14,) of the chassis state (equations of the module doc).

    ``f`` (8,) is scratch for the tyre forces and holds them on return; the return value
    is the number of wheels in contact.

    Parameters
    ----------
    y : ndarray, shape (14,)
        Chassis state.
    u, ud : ndarray, shape (8,)
        Enveloped ground height (m) and rate (m/s) under each wheel.
    p : ndarray
        Forwarder parameters (:func:`activecab.params.flat.forwarder_array`).
    f : ndarray, shape (8,)
        Scratch; receives the tyre forces (N).
    dy : ndarray, shape (14,)
        Receives the time derivative.
    """
    contact = wheel_forces(y, u, ud, p, f)
    half = p[Fwd.HALF]
    fz = 0.0
    mx = 0.0
    my = 0.0
    for w in range(8):
        fz += f[w]
        mx += p[Fwd.WHEEL_Y + w] * f[w]
        my -= p[Fwd.PIVOT_X + w] * f[w]
    for j in range(7):
        dy[j] = y[7 + j]
    dy[Chassis.Z_DOT] = fz / p[Fwd.MASS] - p[Fwd.G]
    dy[Chassis.PHI_DOT] = (mx + p[Fwd.TIP] * y[Chassis.PHI]) / p[Fwd.I_XX]
    dy[Chassis.THETA_DOT] = (my + p[Fwd.TIP] * y[Chassis.THETA]) / p[Fwd.I_YY]
    for i in range(4):
        dy[Chassis.BETA1_DOT + i] = half * (f[2 * i] - f[2 * i + 1]) / p[Fwd.J_BOGIE]
    return contact


@njit(cache=True)
def integrate(y0, u_half, ud_half, dt, p, states, rates):
    """RK4 over ``n = states.shape[0] - 1`` steps of ``dt``; returns lift-off wheel-samples.

    Parameters
    ----------
    y0 : ndarray (14,)
        Initial state.
    u_half, ud_half : ndarray (8, 2 n + 1)
        Ground height and rate under each wheel at t = j dt / 2.
    dt : float
        Step (s).
    p : ndarray
        :func:`~activecab.params.flat.forwarder_array`.
    states, rates : ndarray (n + 1, 14)
        Output: the state and its derivative at t = k dt.
    """
    n = states.shape[0] - 1
    y = y0.copy()
    k1 = np.empty(14)
    k2 = np.empty(14)
    k3 = np.empty(14)
    k4 = np.empty(14)
    tmp = np.empty(14)
    f = np.empty(8)
    u0 = np.empty(8)
    d0 = np.empty(8)
    um = np.empty(8)
    dm = np.empty(8)
    u1 = np.empty(8)
    d1 = np.empty(8)
    lifted = 0
    for k in range(n + 1):
        for w in range(8):
            u0[w] = u_half[w, 2 * k]
            d0[w] = ud_half[w, 2 * k]
        lifted += 8 - chassis_rhs(y, u0, d0, p, f, k1)
        for j in range(14):
            states[k, j] = y[j]
            rates[k, j] = k1[j]
        if k == n:
            break
        for w in range(8):
            um[w] = u_half[w, 2 * k + 1]
            dm[w] = ud_half[w, 2 * k + 1]
            u1[w] = u_half[w, 2 * k + 2]
            d1[w] = ud_half[w, 2 * k + 2]
        for j in range(14):
            tmp[j] = y[j] + 0.5 * dt * k1[j]
        chassis_rhs(tmp, um, dm, p, f, k2)
        for j in range(14):
            tmp[j] = y[j] + 0.5 * dt * k2[j]
        chassis_rhs(tmp, um, dm, p, f, k3)
        for j in range(14):
            tmp[j] = y[j] + dt * k3[j]
        chassis_rhs(tmp, u1, d1, p, f, k4)
        for j in range(14):
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return lifted


class _Envelope:
    """The footprint average of :func:`footprint_filter`, made forward in segments.

    The moving sum over m samples is the difference of one running sum c of the profile
    (continued with its end values), c_0 = 0 and c_{q+1} = c_q + h_{clip(q - m // 2)}; c is
    carried from one segment to the next and kept only from the first sample asked for
    on, so every value equals that of the whole record at once, bit for bit.

    Parameters
    ----------
    ground : callable
        ``ground(i0, i1)``: the profiles' rows (r, i1 - i0) at samples i0 <= i < i1.
    rows : int
        r.
    n_total : int
        Samples of the profiles.
    ds, contact_length : float
        Sample spacing and footprint length (m).
    """

    def __init__(self, ground, rows: int, n_total: int, ds: float, contact_length: float):
        self.ground, self.n = ground, int(n_total)
        self.m = max(1, int(round(contact_length / ds)))
        self.lo = self.m // 2
        self.c = np.zeros((rows, 1))   # c_q for q = c_start .. c_start + c.shape[1] - 1
        self.c_start = 0

    def at(self, i0: int, i1: int) -> np.ndarray:
        """The averaged rows (r, i1 - i0) at samples i0 <= i < i1, i0 never decreasing.

        Parameters
        ----------
        i0, i1 : int
            Sample range within the profiles.
        """
        if self.m == 1:
            return np.array(self.ground(i0, i1), dtype=float)
        if i0 < self.c_start:
            raise ValueError(f"the envelope has moved past sample {i0}")
        m = self.m
        end = self.c_start + self.c.shape[1]
        if i1 + m > end:  # c up to q = i1 + m - 1 from the profile at q - 1 - lo
            idx = np.clip(np.arange(end - 1, i1 + m - 1) - self.lo, 0, self.n - 1)
            g = self.ground(int(idx[0]), int(idx[-1]) + 1)[:, idx - idx[0]]
            new = np.cumsum(np.concatenate([self.c[:, -1:], g], axis=1), axis=1)[:, 1:]
            self.c = np.concatenate([self.c[:, i0 - self.c_start:], new], axis=1)
        else:
            self.c = self.c[:, i0 - self.c_start:]
        self.c_start = i0
        n = i1 - i0
        return (self.c[:, m:m + n] - self.c[:, :n]) / m


def footprint_filter(h: np.ndarray, ds: float, contact_length: float) -> np.ndarray:
    """Ground height averaged over a tyre footprint centred on each point (enveloping).

    A moving average over ``round(contact_length / ds)`` samples (at least 1); at the ends
    the profile is continued with its end values. Its gain for wavelength lambda is
    |sinc(L / lambda)| (L the contact length): -3 dB near lambda = 2.3 L, zero at L.
    (The whole record of what :class:`ForwarderDrive` makes segment by segment.)

    Parameters
    ----------
    h : ndarray
        Ground height along the track (m), uniformly sampled.
    ds : float
        Sample spacing (m).
    contact_length : float
        Tyre contact length (m).
    """
    h = np.asarray(h, dtype=float)
    env = _Envelope(lambda a, b: h[None, a:b], 1, h.size, ds, contact_length)
    return env.at(0, h.size)[0]


def wheel_x(params: ParameterSet) -> np.ndarray:
    """x of the eight wheel axles from the CG (m), in the wheel order of :class:`Fwd`."""
    f = params.forwarder
    x = np.empty(8)
    for w in range(8):
        pivot = f.rear_bogie_x if w // 2 >= 2 else f.front_bogie_x
        x[w] = pivot - f.bogie_half_length if w % 2 == 0 else pivot + f.bogie_half_length
    return x


@dataclass(frozen=True)
class ChassisResponse:
    """The chassis model's response.

    Attributes
    ----------
    t : ndarray (N,)
        Time (s).
    states, rates : ndarray (N, 14)
        State (:class:`Chassis`) and its derivative.
    liftoff_fraction : float
        Share of wheel-samples with the tyre off the ground.
    """

    t: np.ndarray
    states: np.ndarray
    rates: np.ndarray
    liftoff_fraction: float


def respond(params: ParameterSet, u_half: np.ndarray, ud_half: np.ndarray,
            dt: float) -> ChassisResponse:
    """Integrate the chassis from static equilibrium for given wheel inputs.

    Parameters
    ----------
    params : ParameterSet
        Uses ``params.forwarder`` and ``params.environment``.
    u_half, ud_half : ndarray (8, 2 n + 1)
        Ground height (m) and rate (m/s) under each wheel at half steps (:func:`wheel_paths`
        or any other, e.g. a single-wheel sine).
    dt : float
        Step (s).
    """
    u_half = np.ascontiguousarray(u_half, dtype=float)
    ud_half = np.ascontiguousarray(ud_half, dtype=float)
    if u_half.shape != ud_half.shape or u_half.ndim != 2 or u_half.shape[0] != 8 \
            or u_half.shape[1] % 2 != 1 or u_half.shape[1] < 3:
        raise InputError("u_half", u_half.shape, "arrays of shape (8, 2 n + 1), n >= 1")
    if not dt > 0:
        raise InputError("dt", dt, "a time step > 0 s")
    n = (u_half.shape[1] - 1) // 2
    p = forwarder_array(params)
    states = np.empty((n + 1, Chassis.SIZE))
    rates = np.empty((n + 1, Chassis.SIZE))
    lifted = integrate(np.zeros(Chassis.SIZE), u_half, ud_half, float(dt), p, states, rates)
    return ChassisResponse(np.arange(n + 1) * dt, states, rates, lifted / (8.0 * (n + 1)))


_ROWS = 18
"""Columns of :func:`mount_rows`: the six arrays of a LowerFrameMotion, three each."""


def mount_rows(states: np.ndarray, rates: np.ndarray, x_c: float, y_c: float,
               h_m: float) -> np.ndarray:
    """The cabin mount's motion from the chassis states (kinematics of the module doc).

    Parameters
    ----------
    states, rates : ndarray (r, 14)
        Chassis state (:class:`Chassis`) and its time derivative.
    x_c, y_c : float
        The mount's offsets from the CG (m), x backward, y to the right.
    h_m : float
        The mount's height above the ground, the plane of the roll and pitch axes (m).

    Returns
    -------
    ndarray (r, 18)
        Columns 0-8: heave z + y_c phi - x_c theta (m), roll phi, pitch theta (rad), then
        their rates, then their accelerations (the rows of
        :attr:`~activecab.excitation.motion.LowerFrameMotion.position`, ``velocity``,
        ``acceleration``); columns 9-17: longitudinal h_m theta, lateral -h_m phi (m),
        yaw 0 (rad), then their rates and accelerations (``horizontal_position``, ...).
    """
    out = np.zeros((states.shape[0], _ROWS))
    for col, src in ((0, states), (3, states[:, 7:]), (6, rates[:, 7:])):
        out[:, col] = src[:, 0] + y_c * src[:, 1] + (-x_c) * src[:, 2]
        out[:, col + 1] = src[:, Chassis.PHI]
        out[:, col + 2] = src[:, Chassis.THETA]
        out[:, 9 + col] = h_m * src[:, Chassis.THETA]
        out[:, 9 + col + 1] = (-h_m) * src[:, Chassis.PHI]
    return out


def _motion(t: np.ndarray, rows: np.ndarray, label: str, meta: dict,
            check_finite: bool = True) -> LowerFrameMotion:
    """A LowerFrameMotion of :func:`mount_rows` (views of ``rows``)."""
    return LowerFrameMotion(t, rows[:, 0:3], rows[:, 3:6], rows[:, 6:9], label=label,
                            meta=meta, horizontal_position=rows[:, 9:12],
                            horizontal_velocity=rows[:, 12:15],
                            horizontal_acceleration=rows[:, 15:18],
                            check_finite=check_finite)


def mount_motion(params: ParameterSet, response: ChassisResponse,
                 label: str = "forwarder chassis response") -> LowerFrameMotion:
    """The cabin mount's six-axis motion of a chassis response (:func:`mount_rows`).

    Parameters
    ----------
    params : ParameterSet
        ``params.forwarder``: the mount's ``cabin_x``, ``cabin_y`` and ``cabin_height``.
    response : ChassisResponse
        From :func:`respond`.
    label : str
        Provenance.
    """
    f = params.forwarder
    rows = mount_rows(response.states, response.rates, f.cabin_x, f.cabin_y, f.cabin_height)
    return _motion(response.t, rows, label, {"kind": "synthetic", "generator": "chassis",
                                             "seed": None})


def _slope(env: np.ndarray, a: int, e0: int, e1: int, n: int, ds: float) -> np.ndarray:
    """d env / ds at samples e0 <= i < e1 from ``env`` at a <= i < a + env.shape[1], as
    :func:`numpy.gradient` gives it on the whole record (central inside, one-sided at the
    record's ends)."""
    out = np.empty((env.shape[0], e1 - e0))
    lo, hi = max(e0, 1), min(e1, n - 1)
    out[:, lo - e0:hi - e0] = (env[:, lo + 1 - a:hi + 1 - a] - env[:, lo - 1 - a:hi - 1 - a]) \
        / (2.0 * ds)
    if e0 == 0:
        out[:, 0] = (env[:, 1 - a] - env[:, 0 - a]) / ds
    if e1 == n:
        out[:, -1] = (env[:, n - 1 - a] - env[:, n - 2 - a]) / ds
    return out


class _Pass:
    """One pass of the drive from its start: the chassis state, the envelope, the counts."""

    def __init__(self, drive: ForwarderDrive):
        t = drive.tracks
        self.env = _Envelope(t.ground, 2, t.n_samples, t.ds, drive.contact_length)
        self.y = np.zeros(Chassis.SIZE)
        self.k = 0                       # next chassis sample
        self.lifted = 0
        self.f = np.empty(8)


class ForwarderDrive:
    """The lower frame's motion of a forwarder driving over two tracks, made in segments.

    The model of the module doc, integrated block by block (``block`` steps at a time,
    the RK4 state carried from one block to the next): each block samples the enveloped
    tracks under the wheels over its own stretch of track (:class:`_Envelope`), so what is
    held does not grow with the duration. :meth:`segment` gives any range of samples
    (made as it is asked for, kept ``retain_s`` behind the furthest asked for; a range
    before that starts the drive again); :meth:`whole` gives all of it as one
    :class:`~activecab.excitation.motion.LowerFrameMotion`. Every sample is the same,
    bit for bit, whatever the blocks and the segments asked for.

    Parameters
    ----------
    params : ParameterSet
        ``params.forwarder`` (machine, cabin mount, default speed) and gravity.
    tracks : Tracks or TrackProfiles
        The two wheel tracks (:func:`~activecab.excitation.terrain.tracks`, or whole
        profiles): ``ground(i0, i1)``, ``n_samples``, ``ds``, ``length``, ``label``,
        ``meta``; at least ``machine length + speed (settle + duration)`` long.
    speed : float, optional
        Forward speed (m/s), default ``params.forwarder.speed``.
    duration : float
        Length of the output (s), > 0.
    dt : float
        Integration and output step (s).
    settle : float
        Driving time (s) before the output starts, dropped (the start transient).
    block : int
        Chassis steps per block.
    retain_s : float
        How far (s) behind the furthest segment asked for the made samples are kept.

    Attributes
    ----------
    label : str
        ``"synthetic forwarder ... seed N"``.
    meta : dict
        Kind, seed, speed, duration, terrain class, ...; the lift-off share is known once
        the drive has been made to its end (:attr:`liftoff_fraction`).
    """

    def __init__(self, params: ParameterSet, tracks, speed: float | None = None,
                 duration: float = 60.0, dt: float = 0.001, settle: float = 10.0,
                 block: int = 8192, retain_s: float = 30.0):
        f = params.forwarder
        speed = f.speed if speed is None else speed
        if not (isinstance(speed, (int, float)) and 0 < speed <= 10.0):
            raise InputError("speed", speed, "a forward speed > 0 and <= 10 m/s")
        if not duration > 0:
            raise InputError("duration", duration, "a duration > 0 s")
        if not settle >= 0:
            raise InputError("settle", settle, "a time >= 0 s")
        if not 0 < dt <= 0.01:
            raise InputError("dt", dt, "a time step > 0 and <= 0.01 s")
        self.tracks, self.speed, self._dt = tracks, float(speed), float(dt)
        self.n_settle = int(round(settle / dt))
        self.n_out = int(round(duration / dt))
        self.n_steps = self.n_settle + self.n_out
        xw = wheel_x(params)
        self._lead = xw.max() - xw
        need = self._lead.max() + speed * (2 * self.n_steps * (0.5 * dt))
        if need > tracks.length + 1e-9:
            raise InputError("profiles", f"{tracks.length:g} m", f"tracks of at least "
                             f"{need:.6g} m for {self.n_steps * dt:g} s at {speed:g} m/s "
                             f"(machine length {self._lead.max():g} m)")
        self.contact_length = f.contact_length
        self.block = max(1, int(block))
        self._retain = int(round(retain_s / dt))
        self._p = forwarder_array(params)
        self._mount = (f.cabin_x, f.cabin_y, f.cabin_height)
        meta = dict(tracks.meta)
        seed = meta.get("seed")
        meta.update({"kind": "synthetic", "generator": "forwarder", "seed": seed,
                     "speed_m_s": float(speed), "duration_s": float(self.n_out * dt),
                     "settle_s": self.n_settle * dt, "dt_s": dt,
                     "terrain_class": meta.get("terrain_class"), "terrain": tracks.label,
                     "machine_mass_kg": f.mass, "cabin_x_m": f.cabin_x,
                     "cabin_y_m": f.cabin_y, "cabin_height_m": f.cabin_height,
                     "model": "rigid chassis on 4 balanced tandem bogies, 8 tyres with "
                              "footprint enveloping, RK4; articulation ignored"})
        self.meta = meta
        name = meta.get("terrain_name", "terrain")
        self.label = (f"synthetic forwarder {f.mass / 1000:g} t {name} track {speed:g} m/s "
                      f"seed {seed}")
        self.liftoff_fraction: float | None = None
        self._pass: _Pass | None = None
        self._kept: list[tuple[int, np.ndarray]] = []  # (first sample, (r, 18) rows)
        self._kept_from = 0   # the first sample still kept
        self._furthest = 0    # the furthest first sample asked for

    @property
    def dt(self) -> float:
        """Sample time (s)."""
        return self._dt

    @property
    def n_samples(self) -> int:
        """Samples of the motion (from t = 0 to the duration)."""
        return self.n_out + 1

    @property
    def duration(self) -> float:
        """Time of the last sample (s)."""
        return float(self.n_out * self._dt)

    def _step_block(self, run: _Pass) -> np.ndarray:
        """Integrate the next block of ``run``; its output rows (r, 18) of
        :func:`mount_rows`, from output sample ``k0 - n_settle`` on."""
        k0 = run.k
        k1 = min(k0 + self.block, self.n_steps)
        n = k1 - k0
        dt, speed, ds = self._dt, self.speed, self.tracks.ds
        t_half = np.arange(2 * k0, 2 * k1 + 1) * (0.5 * dt)
        s = self._lead[:, None] + speed * t_half[None, :]
        n_tr = self.tracks.n_samples
        e0 = max(0, int(np.floor(s.min() / ds)) - 1)
        e1 = min(n_tr, int(np.floor(s.max() / ds)) + 3)
        a, b = max(e0 - 1, 0), min(e1 + 1, n_tr)
        env = run.env.at(a, b)
        slope = _slope(env, a, e0, e1, n_tr, ds)
        xp = np.arange(e0, e1) * ds
        u = np.empty((8, t_half.size))
        ud = np.empty((8, t_half.size))
        for w in range(8):
            side = (w // 2) % 2
            u[w] = np.interp(s[w], xp, env[side, e0 - a:e1 - a])
            ud[w] = speed * np.interp(s[w], xp, slope[side])
        states = np.empty((n + 1, Chassis.SIZE))
        rates = np.empty((n + 1, Chassis.SIZE))
        run.lifted += integrate(run.y, u, ud, dt, self._p, states, rates)
        last = k1 == self.n_steps
        if not last:  # the block's last sample is the next one's first
            run.lifted -= 8 - wheel_forces(states[-1], np.ascontiguousarray(u[:, -1]),
                                           np.ascontiguousarray(ud[:, -1]), self._p, run.f)
        run.y = states[-1].copy()
        run.k = k1
        if last:
            self.liftoff_fraction = run.lifted / (8.0 * (self.n_steps + 1))
        r0 = max(0, self.n_settle - k0)
        st = states[r0:n + 1 if last else n]
        dr = rates[r0:n + 1 if last else n]
        return mount_rows(st, dr, *self._mount)

    def _made(self, run: _Pass) -> int:
        """Output samples ``run`` has made (those before the next block's first row)."""
        return self.n_samples if run.k >= self.n_steps else max(0, run.k - self.n_settle)

    def segment(self, i0: int, i1: int) -> LowerFrameMotion:
        """Samples i0 <= i < i1 (clipped to the motion) as a :class:`LowerFrameMotion`.

        Parameters
        ----------
        i0, i1 : int
            Sample range; ``t = i dt``.
        """
        i0 = min(max(0, int(i0)), self.n_samples)
        i1 = min(max(i0, int(i1)), self.n_samples)
        if self._pass is None or i0 < self._kept_from:  # (again) from the start
            self._pass, self._kept, self._kept_from, self._furthest = _Pass(self), [], 0, 0
        run = self._pass
        while self._made(run) < i1:
            first = self._made(run)
            rows = self._step_block(run)
            if rows.shape[0]:
                self._kept.append((first, rows))
        self._furthest = max(self._furthest, i0)
        keep = min(i0, self._furthest - self._retain)
        while len(self._kept) > 1 and self._kept[0][0] + self._kept[0][1].shape[0] <= keep:
            self._kept.pop(0)
            self._kept_from = self._kept[0][0]
        parts = [rows[max(i0 - f0, 0):max(i1 - f0, 0)] for f0, rows in self._kept
                 if f0 < i1 and f0 + rows.shape[0] > i0]
        rows = np.concatenate(parts) if parts else np.empty((0, _ROWS))
        # made by the model, not read from a user: unchecked (a preview asks a segment per
        # outer step); whole() checks every value
        return _motion(np.arange(i0, i0 + rows.shape[0]) * self._dt, rows, self.label,
                       self.meta, check_finite=False)

    def whole(self) -> LowerFrameMotion:
        """All samples, as one :class:`LowerFrameMotion` (a pass of its own)."""
        run = _Pass(self)
        out = np.empty((self.n_samples, _ROWS))
        while run.k < self.n_steps:
            first = self._made(run)
            rows = self._step_block(run)
            out[first:first + rows.shape[0]] = rows
        meta = dict(self.meta, liftoff_fraction=self.liftoff_fraction)
        return _motion(np.arange(self.n_samples) * self._dt, out, self.label, meta)


def forwarder_motion(params: ParameterSet, profiles, speed: float | None = None,
                     duration: float = 60.0, dt: float = 0.001,
                     settle: float = 10.0) -> LowerFrameMotion:
    """The lower frame's motion of a forwarder driving over ``profiles``, whole.

    :meth:`ForwarderDrive.whole`.

    Parameters
    ----------
    params : ParameterSet
        ``params.forwarder`` (machine, cabin mount, default speed) and gravity.
    profiles : TrackProfiles or Tracks
        From :func:`~activecab.excitation.terrain.track_profiles` (or
        :func:`~activecab.excitation.terrain.tracks`); at least
        ``machine length + speed (settle + duration)`` long.
    speed : float, optional
        Forward speed (m/s), default ``params.forwarder.speed``.
    duration : float
        Length of the output (s), > 0.
    dt : float
        Integration and output step (s).
    settle : float
        Driving time (s) before the output starts, dropped (the start transient).

    Returns
    -------
    LowerFrameMotion
        Heave (m), roll, pitch (rad) of the lower frame and the mount's longitudinal and
        lateral displacement (m) and yaw (zero), with their derivatives, labelled
        ``"synthetic forwarder ... seed N"``; ``meta`` has kind, seed, speed, duration,
        terrain class, and the lift-off share.
    """
    return ForwarderDrive(params, profiles, speed, duration, dt, settle).whole()
