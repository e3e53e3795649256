"""The linear heave loop of the integrated cascade, as python-control objects (ch. 4-6).

:mod:`activecab.control.design` designs the heave sPID on the ideal force actuator
1/(m s^2) (eq. 4.15). In the integrated simulation the same sPID drives four cylinders
through the allocation and the modal IMC force loops (:mod:`activecab.control.modal`,
5.6). Linearised at rest (level, mid-stroke, central CG), the heave pattern (1, 1, 1, 1)
of the four cylinders is one cylinder carrying a quarter of the suspended mass; here it
is written with the *relative* coordinates of the cylinder, so that the lower frame
enters only through its acceleration a_l:

    z_r' = v_r,   m_q v_r' = A_A P_L - d v_r - m_q a_l,   a_u = a_l + v_r'
    P_L' = C1 C4 v_r + C1 (C2 + C3) P_L + C1 C5 u_v                      (5.37-5.38)
    u_v'' = w_v^2 (U - u_v) - 2 zeta_v w_v u_v'                           (5.6)

(z_r = z_u - z_l the stroke, m_q = m / 4, d the seals' viscous friction of eq. 5.5, u_v
the spool in volts). The elements, each a python-control object:

- :func:`heave_plant`: the continuous plant above, inputs (U, a_l), outputs (F, z_r, a_u),
  F = A_A P_L the force the pressure sensors see (the friction d v_r is not in it);
- :func:`inner_loop`: the plant sampled at 500 Hz (zero-order hold on U; the lower
  frame's acceleration on a finer hold, see there), the pressure sensors' discrete
  low-pass and the heave IMC of :func:`activecab.control.modal.modal_designs`,
  U = Gc / (1 - Gc Gp) (F_ref - F) (5.6, saturation not active); inputs (F_ref, a_l);
- :func:`outer_blocks`: at 50 Hz the sPID feedback part C_y (:func:`activecab.control.
  design.design_axis`), the heave reference filter H (accelerometer to band-passed
  displacement, :func:`activecab.control.discrete.heave_reference_filter`) and the
  position and accelerometer sensors' discrete low-passes, and the centring feedback K_c
  (:func:`activecab.control.design.centring_feedback_tf`: the four stroke PDs of the
  ``frame`` configuration, none on heave with the cabin); U_z = -C_y (z_r + H a_l) -
  K_c z_r, the force reference U_z / 4 per cylinder held for 20 ms
  (:mod:`activecab.control.outer`).

Two closed loops are built from them (:func:`heave_loop`):

- ``L_outer``: the loop gain broken at the outer controller's output, *exact* at 50 Hz
  (the 500 Hz inner closed loop with its input held for ``outer_ts`` and its output
  read every ``outer_ts``: the lifted system); its margins are those of the sampled-data
  loop;
- ``T_heave``: the transmissibility a_u / a_l (= z_u / z_l) of the whole multi-rate loop
  as one 500 Hz LTI system: the 50 Hz blocks G(z) become G(z^10), the 50 Hz sampler and
  hold the mean of the 10 phases, (1 - z^-10) / (10 (1 - z^-1)). This is the response of
  the fundamental of a lower-frame sine; the images a 50 Hz hold makes about multiples
  of 50 Hz, and the aliasing of the accelerometer's content above 25 Hz (its 330 Hz
  sensor filter does not band-limit it for a 50 Hz sampler), are left out.
  :func:`simulate_sine` runs the exact multi-rate linear loop in time for comparison.

``force_loop="ideal"`` replaces the cylinder, valve and IMC by the design assumption
F = F_ref (no friction, no oil column), which isolates the force loop's share.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from activecab.control.design import (AxisDesign, centring_feedback_tf, design_axis,
                                      robust_pole_radius)
from activecab.control.discrete import chain_tf, heave_reference_filter
from activecab.control.heave_plant import (_lift, _sensor, heave_plant, inner_loop, lifted_plant,
                                           phase_average_hold, ss_response, upsample)
from activecab.params.schema import ParameterSet

__all__ = ["HeaveLoop", "heave_plant", "inner_loop", "outer_blocks", "heave_loop",
           "upsample", "phase_average_hold", "simulate_sine", "margins", "ss_response",
           "lifted_plant", "robust_pole_radius", "force_loop_gain", "force_loop_margins"]


def outer_blocks(params: ParameterSet, design: AxisDesign | None = None,
                 ) -> dict[str, control.TransferFunction]:
    """The 50 Hz heave blocks: sPID feedback part, reference filter and sensor filters.

    Returns ``C_y`` (N per m, acting on -(z_r + z_hat)), ``H`` (m per m/s^2, the
    accelerometer to band-passed displacement estimate), ``K_c`` (N per m, the net
    centring feedback on -z_r, zero with the cabin), ``S_pos`` and ``S_acc`` (the
    position and accelerometer low-passes sampled at ``outer_ts``).

    Parameters
    ----------
    params : ParameterSet
    design : AxisDesign, optional
        The heave design (default :func:`activecab.control.design.design_axis`).
    """
    ctl = params.control
    ts = ctl.outer_ts
    design = design_axis(params, "heave") if design is None else design
    sens = params.sensors
    on = sens.enabled
    return {"C_y": design.C_y, "K_c": centring_feedback_tf(params, "heave"),
            "H": chain_tf(heave_reference_filter(ctl.heave_hp_hz, ctl.heave_lp_hz, ts)),
            "S_pos": _sensor(sens.position_bandwidth_hz if on else math.inf, ts, "pos"),
            "S_acc": _sensor(sens.accel_bandwidth_hz if on else math.inf, ts, "acc")}


def margins(L: control.LTI, n: int = 20000) -> dict[str, float]:
    """Gain, phase and delay margins of a discrete loop gain L (negative feedback).

    From the frequency response on a dense log grid up to Nyquist (python-control 0.10's
    ``stability_margins`` misses the gain crossover of these high-order sampled loops):
    every crossing of |L| = 1 and of the phase -180 deg is located by linear
    interpolation; at the Nyquist frequency, where the response is real, a negative
    |L| < 1 is a phase crossover too. The PID loop on an integrating plant is
    conditionally stable: the phase is below -180 deg at low frequency, where |L| >> 1;
    only the crossings with |L| < 1 (upward margins) count as gain margins.

    Parameters
    ----------
    L : control.LTI
        SISO discrete loop gain.
    n : int
        Grid points.

    Returns
    -------
    dict
        ``gain_margin_db`` (the smallest upward margin; ``inf`` if none),
        ``phase_crossover_hz``, ``phase_margin_deg`` (the smallest over the gain
        crossovers), ``crossover_hz``, ``delay_margin_s``, ``stable`` (closed loop),
        ``peak_sensitivity_db`` and its frequency ``peak_sensitivity_hz``.
    """
    ts = L.dt
    w = np.logspace(-3, math.log10(0.9999 * math.pi / ts), n)
    r = np.atleast_1d(np.squeeze(L(np.exp(1j * w * ts))))
    mag = np.abs(r)
    ph = np.unwrap(np.angle(r))
    out: dict = {}
    # gain crossovers |L| = 1
    i = np.flatnonzero(np.diff(np.sign(mag - 1.0)))
    pms, wcs = [], []
    for j in i:
        t = (1.0 - mag[j]) / (mag[j + 1] - mag[j])
        phase = ph[j] + t * (ph[j + 1] - ph[j])
        pms.append((math.degrees(phase) + 180.0 + 180.0) % 360.0 - 180.0)
        wcs.append(w[j] + t * (w[j + 1] - w[j]))
    if pms:
        k = int(np.argmin(np.abs(pms)))
        out["phase_margin_deg"] = float(pms[k])
        out["crossover_hz"] = float(wcs[k] / (2 * math.pi))
        out["delay_margin_s"] = float(math.radians(pms[k]) / wcs[k]) if pms[k] > 0 else 0.0
    else:
        out["phase_margin_deg"], out["crossover_hz"] = math.inf, math.nan
        out["delay_margin_s"] = math.inf
    # phase crossovers at -180 deg (mod 360) with |L| < 1
    wrapped = (np.degrees(ph) + 180.0) % 360.0 - 180.0   # -180 deg maps to -180/180
    x = np.sign(np.sin(np.radians(wrapped)))              # sign change at 0 and 180
    cos = np.cos(np.radians(wrapped))
    gms, wps = [], []
    for j in np.flatnonzero(np.diff(x)):
        if cos[j] < 0 and mag[j] < 1.0:
            gms.append(-20 * math.log10(mag[j]))
            wps.append(w[j])
    # a sampled loop's response is real at the Nyquist frequency: negative there, the
    # phase sits on -180 deg at the grid's end without crossing it
    end = complex(np.squeeze(L(-1.0)))
    if end.real < 0 and abs(end) < 1.0 and abs(end.imag) <= 1e-9 * abs(end):
        gms.append(-20 * math.log10(abs(end)))
        wps.append(math.pi / ts)
    if gms:
        k = int(np.argmin(gms))
        out["gain_margin_db"] = float(gms[k])
        out["phase_crossover_hz"] = float(wps[k] / (2 * math.pi))
    else:
        out["gain_margin_db"], out["phase_crossover_hz"] = math.inf, math.nan
    s_mag = np.abs(1.0 / (1.0 + r))
    k = int(np.argmax(s_mag))
    out["peak_sensitivity_db"] = float(20 * math.log10(s_mag[k]))
    out["peak_sensitivity_hz"] = float(w[k] / (2 * math.pi))
    out["stable"] = bool(np.all(np.abs(control.feedback(L, 1).poles()) < 1.0))
    return out


def force_loop_gain(params: ParameterSet, mode: str = "heave",
                    x: float | None = None) -> control.StateSpace:
    """The 500 Hz force loop of one mode's pattern, broken at the valve command.

    L = Gc / (1 - Gc Gp) (the IMC as one controller, :func:`inner_loop`'s) times the
    sampled cylinder from command to force (valve, oil column, the pattern's mass and
    bushings, friction: :func:`heave_plant` with ``mode``), the pressure sensors' low-pass
    and ``sensors.compute_delay_steps`` samples of delay: the loop whose margins bound
    how fast the force loops can be (``control.inner_bandwidth_hz``).

    Parameters
    ----------
    params : ParameterSet
    mode : {"heave", "roll", "pitch"}
    x : float, optional
        Piston position of the cylinder's linearisation (m from retracted; default
        mid-stroke, where the IMC is designed): the loop as it is near an end.
    """
    from activecab.control.heave_plant import force_loop_blocks

    ts = params.control.inner_ts
    plant, C, sensor = force_loop_blocks(params, mode, True, x)
    P = control.ss(plant.A, plant.B[:, [0]], plant.C[[0], :], plant.D[[0], [0]], ts)
    L = control.series(P, sensor, C)
    delay = int(params.sensors.compute_delay_steps)
    if delay:
        L = control.series(L, control.tf([1.0], [1.0] + [0.0] * delay, ts))
    return control.ss(L)


def force_loop_margins(params: ParameterSet) -> dict[str, dict[str, float]]:
    """:func:`margins` of :func:`force_loop_gain` for heave, roll and pitch.

    The peak sensitivity ``peak_sensitivity_db`` is the robustness measure the tuner
    bounds (:data:`activecab.sweep.tune.FORCE_LOOP_PEAK_DB`): 1 / max |S| is the
    distance of the loop's Nyquist curve from -1.

    Parameters
    ----------
    params : ParameterSet
    """
    return {mode: margins(force_loop_gain(params, mode), n=4000)
            for mode in ("heave", "roll", "pitch")}


@dataclass(frozen=True)
class HeaveLoop:
    """The linear heave loop of the cascade (module docstring).

    Attributes
    ----------
    plant : control.StateSpace
        Continuous heave pattern of one cylinder (:func:`heave_plant`).
    inner : control.StateSpace
        The closed 500 Hz force loop (:func:`inner_loop`), (F_ref, a_l) -> (F, z_r, a_u).
    blocks : dict
        The 50 Hz blocks (:func:`outer_blocks`).
    L_outer : control.StateSpace
        The exact 50 Hz loop gain from U_z around to -U_z (lifted inner loop).
    P_outer : control.StateSpace
        The lifted plant U_z -> z_r at 50 Hz.
    T_heave : control.LTI
        500 Hz phase-averaged closed loop a_l -> a_u (the transmissibility z_u / z_l).
    force_loop : str
    """

    plant: control.StateSpace
    inner: control.StateSpace
    blocks: dict
    L_outer: control.StateSpace
    P_outer: control.StateSpace
    T_heave: control.LTI
    force_loop: str

    def transmissibility(self, f_hz) -> np.ndarray:
        """Complex z_u / z_l (= a_u / a_l) at ``f_hz`` (Hz) from ``T_heave``.

        Parameters
        ----------
        f_hz : array_like
            Frequencies (Hz), below the 250 Hz Nyquist frequency of the force loop.
        """
        w = 2 * np.pi * np.atleast_1d(np.asarray(f_hz, float))
        return np.atleast_1d(np.squeeze(self.T_heave(np.exp(1j * w * self.T_heave.dt))))

    def margins(self) -> dict[str, float]:
        """:func:`margins` of the exact sampled-data loop ``L_outer``."""
        return margins(self.L_outer)


def heave_loop(params: ParameterSet, force_loop: str = "imc", friction: bool = True,
               design: AxisDesign | None = None) -> HeaveLoop:
    """Build the heave loop of the module docstring.

    Parameters
    ----------
    params : ParameterSet
        Parameters of the cascade (``cabin`` or ``frame``).
    force_loop : {"imc", "ideal"}
        See :func:`inner_loop`.
    friction : bool
        Keep the seals' viscous friction (eq. 5.5).
    design : AxisDesign, optional
        The heave sPID (default :func:`activecab.control.design.design_axis`).
    """
    ctl = params.control
    n = int(round(ctl.outer_ts / ctl.inner_ts))
    ts_i = ctl.inner_ts
    inner = inner_loop(params, force_loop, friction)
    blocks = outer_blocks(params, design)
    # exact 50 Hz loop gain: U_z -> F_ref = U_z / 4 -> z_r (lifted) -> S_pos -> C_y + K_c
    lifted = _lift(inner, n)
    P_outer = control.ss(lifted.A, lifted.B / 4.0, lifted.C[1:2], lifted.D[1:2] / 4.0,
                         lifted.dt)
    L_outer = control.series(P_outer, control.ss(blocks["S_pos"]),
                             control.ss(control.parallel(blocks["C_y"], blocks["K_c"])))
    # phase-averaged 500 Hz model of the whole loop
    up = {k: control.ss(upsample(v, n)) for k, v in blocks.items()}
    hold = control.ss(phase_average_hold(n, ts_i))

    def named(sys, i, o, name):
        return control.ss(sys.A, sys.B, sys.C, sys.D, ts_i, inputs=i, outputs=o, name=name)

    parts = [
        named(inner, ["F_ref", "a_l"], ["F", "z_r", "a_u"], "inner"),
        named(up["S_pos"], "z_r", "z_m", "S_pos"),
        named(up["S_acc"], "a_l", "a_m", "S_acc"),
        named(up["H"], "a_m", "z_hat", "H"),
        control.summing_junction(inputs=["z_m", "z_hat"], output="y", dt=ts_i, name="sum"),
        named(-up["C_y"] * 0.25, "y", "f_y", "C_y"),    # per cylinder, U_z / 4
        named(-up["K_c"] * 0.25, "z_m", "f_c", "K_c"),
        control.summing_junction(inputs=["f_y", "f_c"], output="f_s", dt=ts_i,
                                 name="sum_f"),
        named(hold, "f_s", "F_ref", "hold"),
    ]
    T = control.interconnect(parts, inplist=["a_l"], outlist=["a_u"], dt=ts_i,
                             ignore_outputs=["F"], name="T_heave")
    return HeaveLoop(plant=heave_plant(params, friction), inner=inner, blocks=blocks,
                     L_outer=L_outer, P_outer=P_outer, T_heave=T, force_loop=force_loop)


def simulate_sine(loop: HeaveLoop, params: ParameterSet, f_hz: float,
                  periods: int = 20, settle_periods: int = 10) -> complex:
    """The exact multi-rate linear loop in time for a lower-frame sine; z_u / z_l fitted.

    The 500 Hz inner loop (``loop.inner``) runs every sample; the 50 Hz blocks sample
    z_r and a_l every ``outer_ts`` and hold their force reference. The fundamental of a_u
    over the last ``periods`` periods is fitted by least squares against a_l.

    Parameters
    ----------
    loop : HeaveLoop
    params : ParameterSet
    f_hz : float
        Frequency (Hz).
    periods, settle_periods : int
        Periods fitted, and periods let settle before.
    """
    ctl = params.control
    n = int(round(ctl.outer_ts / ctl.inner_ts))
    ts = ctl.inner_ts
    inner = loop.inner
    A, B, C, D = (np.asarray(m, float) for m in (inner.A, inner.B, inner.C, inner.D))
    blocks = {k: control.ss(v) for k, v in loop.blocks.items()}

    def mats(s):
        return [np.asarray(m, float) for m in (s.A, s.B, s.C, s.D)]

    def step(s, x, u):
        a, b, c, d = s
        y = (c @ x + d[:, 0] * u)[0]
        return a @ x + b[:, 0] * u, y

    bl = {k: mats(v) for k, v in blocks.items()}
    xs = {k: np.zeros(v[0].shape[0]) for k, v in bl.items()}
    w = 2 * math.pi * f_hz
    k_total = int(math.ceil((periods + settle_periods) / f_hz / ts))
    x = np.zeros(A.shape[0])
    f_ref = 0.0
    t = np.arange(k_total + 1) * ts
    a_l = np.sin(w * t)
    a_u = np.zeros(k_total)
    for k in range(k_total):
        y = C @ x + D @ np.array([f_ref, a_l[k]])
        if k % n == 0:
            xs["S_pos"], z_m = step(bl["S_pos"], xs["S_pos"], y[1])
            xs["S_acc"], a_m = step(bl["S_acc"], xs["S_acc"], a_l[k])
            xs["H"], z_hat = step(bl["H"], xs["H"], a_m)
            xs["C_y"], u = step(bl["C_y"], xs["C_y"], z_m + z_hat)
            xs["K_c"], u_c = step(bl["K_c"], xs["K_c"], z_m)
            f_ref = -0.25 * (u + u_c)
            y = C @ x + D @ np.array([f_ref, a_l[k]])
        a_u[k] = y[2]
        x = A @ x + B @ np.array([f_ref, a_l[k]])
    keep = t[:k_total] >= settle_periods / f_hz
    tt = t[:k_total][keep]
    basis = np.column_stack([np.sin(w * tt), np.cos(w * tt), np.ones_like(tt)])
    cu = np.linalg.lstsq(basis, a_u[keep], rcond=None)[0]
    return complex(cu[0], cu[1])  # a_l = sin: a_u = Re(h e^{jwt}) -> h = b_s + j b_c


