"""A forwarder driving over two wheel tracks: the synthetic lower-frame motion.

The thesis drove its model with motion measured on a forwarder (chapter 6). Without those
data this module makes the lower frame's motion from terrain: a mid-size eight-wheel
forwarder (parameters :class:`~activecab.params.schema.Forwarder`, all estimates) driving
at constant speed over :class:`~activecab.excitation.terrain.TrackProfiles`.

Model (seven degrees of freedom, small angles):

- The chassis is one rigid body, bogies' mass included, with heave z of its centre of
  gravity, roll phi (lifts the right side) and pitch theta (lifts the front). The tyres
  are taken as rigid sideways and fore-aft, so roll and pitch turn about axes in the ground
  plane under the CG, h = ``cg_height`` below it: the inertias are I_xx + m h^2 and
  I_yy + m h^2 and gravity adds the tipping moments m g h phi and m g h theta (h = 0: free
  rotation about the CG). This puts the roll and pitch modes near 2 and 2.6 Hz, where the
  thesis aims its attenuation (1-3 Hz), instead of 3.3 and 3 Hz about the CG. The articulation joint of a real forwarder (and its frame
  steering) is ignored: front and rear frames are taken as one rigid body driving straight.
  Surge, sway and yaw are not modelled (the lower-frame motion carries heave, roll and
  pitch only).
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
- The lower frame of the cabin suspension is fixed to the chassis at (x_c, y_c): its heave
  is z + y_c phi - x_c theta, its roll and pitch the chassis' phi and theta.

Integration: classical Runge-Kutta 4 with a fixed step dt in a compiled loop
(:func:`integrate`). The wheel-path inputs are arrays in time at half steps, made from the
profiles sampled in distance (s = v t): the ground under each wheel at the RK4 stages is
exact, not interpolated. The machine starts at rest in static equilibrium on the level
start of the tracks; ``settle`` seconds are driven and dropped before the output begins.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.excitation.motion import LowerFrameMotion
from activecab.excitation.terrain import TrackProfiles
from activecab.params.flat import Fwd, forwarder_array
from activecab.params.schema import ParameterSet

__all__ = [
    "Chassis",
    "ChassisResponse",
    "footprint_filter",
    "wheel_x",
    "wheel_paths",
    "wheel_forces",
    "chassis_rhs",
    "integrate",
    "respond",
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


def footprint_filter(h: np.ndarray, ds: float, contact_length: float) -> np.ndarray:
    """Ground height averaged over a tyre footprint centred on each point (enveloping).

    A moving average over ``round(contact_length / ds)`` samples (at least 1); at the ends
    the profile is continued with its end values. Its gain for wavelength lambda is
    |sinc(L / lambda)| (L the contact length): -3 dB near lambda = 2.3 L, zero at L.

    Parameters
    ----------
    h : ndarray
        Ground height along the track (m), uniformly sampled.
    ds : float
        Sample spacing (m).
    contact_length : float
        Tyre contact length (m).
    """
    m = max(1, int(round(contact_length / ds)))
    if m == 1:
        return np.array(h, dtype=float)
    lo, hi = m // 2, m - 1 - m // 2
    padded = np.concatenate([np.full(lo, h[0]), h, np.full(hi, h[-1])])
    c = np.concatenate([[0.0], np.cumsum(padded)])
    return (c[m:] - c[:-m]) / m


def wheel_x(params: ParameterSet) -> np.ndarray:
    """x of the eight wheel axles from the CG (m), in the wheel order of :class:`Fwd`."""
    f = params.forwarder
    x = np.empty(8)
    for w in range(8):
        pivot = f.rear_bogie_x if w // 2 >= 2 else f.front_bogie_x
        x[w] = pivot - f.bogie_half_length if w % 2 == 0 else pivot + f.bogie_half_length
    return x


def wheel_paths(params: ParameterSet, profiles: TrackProfiles, speed: float, dt: float,
                n_steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Enveloped ground height and rate under each wheel at half steps, (8, 2 n + 1) each.

    At t = 0 the rearmost axle is at s = 0 of the profiles; a wheel a distance d ahead of
    it is at s = d + speed t. The enveloped profile is sampled at these distances (linear
    interpolation between the profile samples) and its slope times the speed gives the
    rate.

    Parameters
    ----------
    params : ParameterSet
    profiles : TrackProfiles
        The two wheel tracks.
    speed : float
        Forward speed (m/s).
    dt : float
        Time step (s).
    n_steps : int
        Number of steps.
    """
    xw = wheel_x(params)
    lead = xw.max() - xw
    t_half = np.arange(2 * n_steps + 1) * (0.5 * dt)
    need = lead.max() + speed * t_half[-1]
    if need > profiles.length + 1e-9:
        raise InputError("profiles", f"{profiles.length:g} m", f"tracks of at least "
                         f"{need:.6g} m for {t_half[-1]:g} s at {speed:g} m/s (machine "
                         f"length {lead.max():g} m)")
    ds = profiles.ds
    contact = params.forwarder.contact_length
    u = np.empty((8, t_half.size))
    ud = np.empty((8, t_half.size))
    for side, track in ((0, profiles.left), (1, profiles.right)):
        env = footprint_filter(track, ds, contact)
        slope = np.gradient(env, ds)
        for w in range(8):
            if (w // 2) % 2 != side:
                continue
            s = lead[w] + speed * t_half
            u[w] = np.interp(s, profiles.s, env)
            ud[w] = speed * np.interp(s, profiles.s, slope)
    return u, ud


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


def forwarder_motion(params: ParameterSet, profiles: TrackProfiles, speed: float | None = None,
                     duration: float = 60.0, dt: float = 0.001,
                     settle: float = 10.0) -> LowerFrameMotion:
    """The lower frame's motion of a forwarder driving over ``profiles``.

    Parameters
    ----------
    params : ParameterSet
        ``params.forwarder`` (machine, cabin mount, default speed) and gravity.
    profiles : TrackProfiles
        From :func:`~activecab.excitation.terrain.track_profiles`; at least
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
        Heave (m), roll, pitch (rad) of the lower frame with their derivatives, labelled
        ``"synthetic forwarder ... seed N"``; ``meta`` has kind, seed, speed, duration,
        terrain class, and the lift-off share.
    """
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
    n_settle = int(round(settle / dt))
    n_out = int(round(duration / dt))
    u, ud = wheel_paths(params, profiles, speed, dt, n_settle + n_out)
    r = respond(params, u, ud, dt)
    st = r.states[n_settle:]
    dr = r.rates[n_settle:]
    xc, yc = f.cabin_x, f.cabin_y
    gain = np.array([1.0, yc, -xc])
    pos = np.column_stack([st[:, :3] @ gain, st[:, Chassis.PHI], st[:, Chassis.THETA]])
    vel = np.column_stack([st[:, 7:10] @ gain, st[:, Chassis.PHI_DOT],
                           st[:, Chassis.THETA_DOT]])
    acc = np.column_stack([dr[:, 7:10] @ gain, dr[:, Chassis.PHI_DOT],
                           dr[:, Chassis.THETA_DOT]])
    t = np.arange(pos.shape[0]) * dt
    meta = dict(profiles.meta)
    seed = meta.get("seed")
    meta.update({"kind": "synthetic", "generator": "forwarder", "seed": seed,
                 "speed_m_s": float(speed), "duration_s": float(t[-1]),
                 "settle_s": n_settle * dt, "dt_s": dt,
                 "terrain_class": meta.get("terrain_class"), "terrain": profiles.label,
                 "machine_mass_kg": f.mass, "cabin_x_m": xc, "cabin_y_m": yc,
                 "liftoff_fraction": r.liftoff_fraction,
                 "model": "rigid chassis on 4 balanced tandem bogies, 8 tyres with "
                          "footprint enveloping, RK4; articulation ignored"})
    name = meta.get("terrain_name", "terrain")
    return LowerFrameMotion(t, pos, vel, acc,
                            label=f"synthetic forwarder {f.mass / 1000:g} t {name} track "
                                  f"{speed:g} m/s seed {seed}", meta=meta)
