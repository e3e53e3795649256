"""Wiring the cascade: plant, sensors and controllers around the compiled loop.

:class:`Cascade` builds every flat array once from a parameter set and a lower-frame motion
(:mod:`activecab.excitation`), then advances the compiled loop
(:func:`activecab.simulation.kernel.run_segment`) batch-wise (:meth:`Cascade.run`, with
progress) or one outer sample at a time with a controller of the caller's
(:meth:`Cascade.step`, :func:`run_with_controller`). :func:`simulate` is the one-call
form. The result is a :class:`~activecab.simulation.results.TimeSeries` with units and
provenance.

Controllers (``controller``):

``active``
    The thesis' cascade: outer loops and allocation at 50 Hz (chapter 4), IMC force loops
    at 500 Hz (5.6), second-order valves, nonlinear cylinders with variable volumes and
    end stops (chapter 5).
``locked``
    Every valve closed: sealed chambers (3.10.1); the cabin follows the lower frame.
``passive``
    A spring and a damper at each cylinder (:mod:`activecab.mechanics.passive`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np

from activecab import __version__
from activecab.control.force import new_controller_state
from activecab.control.outer import controller_array, controller_reset, controller_state
from activecab.control.modal import modal_designs, warp_gains
from activecab.errors import InputError
from activecab.excitation.motion import LowerFrameMotion
from activecab.hydraulics.linear import operating_point
from activecab.hydraulics.locked import holding_pressures
from activecab.hydraulics.single import static_pressures
from activecab.hydraulics.valve import valve_step_matrices
from activecab.mechanics.frame import Dist, State, cylinder_displacements, static_forces
from activecab.mechanics.passive import passive_elements
from activecab.params.flat import cylinder_array, hydraulics_array, mechanics_array
from activecab.params.schema import ParameterSet
from activecab.simulation.kernel import (INNER_CHANNELS, OUTER_CHANNELS, STOP_REFINE, Log, Opt,
                                         Work, lower_frame_at, run_segment)
from activecab.simulation.plant import Mode, Plant, cylinder_index
from activecab.simulation.results import TimeSeries
from activecab.simulation.sensors import (SensorKind, SensorNoise, channel_bank,
                                          sensors_init)

__all__ = ["CONTROLLERS", "Settings", "Cascade", "OuterController", "simulate",
           "run_with_controller", "MODEL"]

CONTROLLERS = ("active", "passive", "locked")

MODEL = ("3-DOF nonlinear frame (3.15-3.36) on four nonlinear cylinders (variable volumes, "
         "end stops, 5.5-5.7) with second-order valves (5.6); ROS2 integration")


@dataclass(frozen=True)
class Settings:
    """Numerical and structural choices of a run (not physical parameters).

    Attributes
    ----------
    n_sub : int
        ROS2 steps per force-loop sample (the default 1 gives 2 ms steps; the spools move
        exactly in between). The integration is second order, the stiff pressure rows
        included: against 0.25 ms steps, 2 ms steps keep the seat's a_w within about
        1.7 % on the forest track, 1 ms steps within 0.8 %.
    locked_n_sub : int
        ROS2 steps per force-loop sample of the ``locked`` baseline (8: 0.25 ms). The
        sealed cabin rings on its oil columns at about 20 Hz with 1.6 % damping (the
        cylinder friction); ROS2's numerical damping ratio at omega h = 0.25 (2 ms) is
        0.046, three times that, at 0.03 (0.25 ms) 1e-4: its a_w,z is then within 0.6 %
        of the converged value, against 13 % low at 2 ms.
    jac_every : int
        Force-loop samples between Jacobian refreshes (50: every 0.1 s; near an end stop
        the kernel takes finer steps with a fresh Jacobian each). ROS2 is second order
        with any iteration matrix; a fresher Jacobian changed the seat's a_w by less than
        the sensors' quantisation does.
    log_every : int
        Force-loop samples between logged rows (2: 250 Hz, enough for the ISO 2631
        weightings up to 80 Hz).
    settle_s : float
        Time the suspension settles before t = 0 (s): the lower frame rests for the first
        half, then ramps into the motion's first rates
        (:func:`~activecab.simulation.kernel.lower_frame_at`).
    estimator_tau_s : float
        Time constant of the complementary roll/pitch estimate (s): below 1/(2 pi tau)
        the inclinometer dominates, above it the integrated gyro.
    feedback_linearisation : bool
        Outer-loop feedback linearisation (3.6, 3.9).
    """

    n_sub: int = 1
    locked_n_sub: int = 8
    jac_every: int = 50
    log_every: int = 2
    settle_s: float = 2.0
    estimator_tau_s: float = 1.0
    feedback_linearisation: bool = True


class OuterController(Protocol):
    """A caller's outer-loop controller for :func:`run_with_controller`."""

    def update(self, t: float, measurements: dict) -> np.ndarray:
        """Return the four cylinder force references (N) for the next outer sample.

        Parameters
        ----------
        t : float
            Time of the outer sample (s).
        measurements : dict
            ``gyro`` (r, p in rad/s), ``inclinometer`` (phi, theta in rad), ``positions``
            (four cylinder positions in m from fully retracted), ``accelerometer`` (the
            lower frame's vertical specific force, m/s^2), and ``estimate`` (the state
            estimate of :class:`~activecab.mechanics.frame.State` the built-in loops use).
        """
        ...


@dataclass
class _Arrays:
    y: np.ndarray
    opt: np.ndarray
    pm: np.ndarray
    pc: np.ndarray
    ph: np.ndarray
    pb: np.ndarray
    w: np.ndarray
    a: np.ndarray
    ctl: np.ndarray
    cs: np.ndarray
    imc: np.ndarray
    imc_s: np.ndarray
    bank_o: np.ndarray
    st_o: np.ndarray
    bank_i: np.ndarray
    st_i: np.ndarray
    work: np.ndarray
    mat: np.ndarray
    piv: np.ndarray
    jw: np.ndarray
    f_ref_in: np.ndarray = field(default_factory=lambda: np.zeros(4))


class Cascade:
    """The integrated simulation, ready to run.

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
        The lower frame's motion from t = 0.
    controller : {"active", "passive", "locked"}
    seed : int
        Seed of the sensor noise.
    settings : Settings, optional
    """

    def __init__(self, params: ParameterSet, motion: LowerFrameMotion,
                 controller: str = "active", seed: int = 0,
                 settings: Settings | None = None):
        if controller not in CONTROLLERS:
            raise InputError("--controller", controller, f"one of {', '.join(CONTROLLERS)}")
        self.params, self.motion, self.controller = params, motion, controller
        self.seed = int(seed)
        self.settings = s = settings or Settings()
        ctl = params.control
        self.ts = ctl.inner_ts
        ratio = ctl.outer_ts / ctl.inner_ts
        if abs(ratio - round(ratio)) > 1e-9:
            raise InputError("control.outer_ts", ctl.outer_ts, "a whole multiple of "
                             f"control.inner_ts = {ctl.inner_ts:g} s")
        self.inner_per_outer = int(round(ratio))
        self.n_settle = int(round(s.settle_s / self.ts))
        self.n_total = int(math.floor(motion.t[-1] / self.ts + 1e-9)) + 1
        self.k = 0  # next force-loop sample, counted from the start of settling
        self._build()
        n_rows = (self.n_total + s.log_every - 1) // s.log_every
        self.log = np.zeros((n_rows, Log.SIZE))
        self.n_log = 0
        self.wall_time_s = 0.0

    # ---- construction ---------------------------------------------------------------
    def _build(self) -> None:
        p, s = self.params, self.settings
        mode = {"active": Mode.ACTIVE, "locked": Mode.LOCKED, "passive": Mode.PASSIVE}[
            self.controller]
        pm, pc, ph = mechanics_array(p), cylinder_array(p), hydraulics_array(p)
        f0 = static_forces(p)
        pb = np.zeros(16)
        pb[0], pb[1] = p.hydraulics.stop_stiffness, p.hydraulics.stop_damping
        if mode == Mode.PASSIVE:
            pb[2], pb[3], pb[4:8] = passive_elements(p)
        pa0, pb0 = holding_pressures(f0, 0.5 * p.hydraulics.P_s, pc)
        pb[8:12], pb[12:16] = pa0, pb0

        w = np.ascontiguousarray(self.motion.disturbance())
        a = np.ascontiguousarray(self.motion.acceleration[:, 0])
        t_settle = self.n_settle * self.ts
        w_start = np.empty(Dist.SIZE)  # where the lower frame rests at the start of settling
        lower_frame_at(-t_settle, t_settle, w, a, self.motion.dt, w_start)
        y = np.zeros(Plant.SIZE)
        y[State.Z_E], y[State.PHI], y[State.THETA] = (w_start[Dist.Z_L], w_start[Dist.PHI_L],
                                                      w_start[Dist.THETA_L])
        op = operating_point(p)
        for i in range(4):
            if mode == Mode.ACTIVE:
                y[cylinder_index(i, Plant.PA)], y[cylinder_index(i, Plant.PB)] = \
                    static_pressures(p, f0[i] / p.hydraulics.A_A)
            else:
                y[cylinder_index(i, Plant.PA)], y[cylinder_index(i, Plant.PB)] = pa0[i], pb0[i]

        opt = np.zeros(Opt.SIZE, dtype=np.int64)
        opt[Opt.MODE] = int(mode)
        opt[Opt.INNER_PER_OUTER] = self.inner_per_outer
        n_sub = s.locked_n_sub if mode == Mode.LOCKED else s.n_sub
        opt[Opt.N_SUB] = n_sub
        opt[Opt.JAC_EVERY] = s.jac_every
        opt[Opt.DELAY] = p.sensors.compute_delay_steps
        opt[Opt.LOG_EVERY] = s.log_every
        opt[Opt.BUILTIN_OUTER] = 1
        opt[Opt.SENSORS] = 1 if p.sensors.enabled else 0

        ctl_arr = controller_array(p, s.feedback_linearisation)
        cs = controller_state()
        z = np.empty(4)
        cylinder_displacements(y[:State.SIZE], w_start, pm, z)
        controller_reset(ctl_arr, cs, y[:State.SIZE], w_start, pm, z)
        designs = modal_designs(p)  # the IMC filter of control.imc_lambda_default
        self.imc_design = designs[0]
        imc = np.vstack([d.packed for d in designs])
        imc_s = np.vstack([new_controller_state(d, 1) for d in designs])

        ts_o = p.control.outer_ts
        bank_o = channel_bank(p, [SensorKind.GYRO] * 2 + [SensorKind.INCLINATION] * 2
                              + [SensorKind.POSITION] * 4 + [SensorKind.ACCEL], ts_o)
        bank_i = channel_bank(p, [SensorKind.PRESSURE] * INNER_CHANNELS, self.ts)
        truth_o = np.array([0.0, 0.0, y[State.PHI], y[State.THETA], *(0.5 * p.geometry.stroke
                            + z), p.environment.g])
        st_o, st_i = np.empty(OUTER_CHANNELS), np.empty(INNER_CHANNELS)
        sensors_init(bank_o, truth_o, st_o)
        sensors_init(bank_i, y[Plant.CYL:].copy(), st_i)
        work = np.zeros(Work.SIZE)
        work[Work.U:Work.U + 4] = op.u
        work[Work.UBUF:Work.UBUF + 44] = op.u
        work[Work.F_REF:Work.F_REF + 4] = f0
        work[Work.PHI_HAT], work[Work.THETA_HAT] = y[State.PHI], y[State.THETA]
        work[Work.KP_W], work[Work.KI_W] = warp_gains(p)
        work[Work.SPOOL:Work.SPOOL + 8:2] = p.hydraulics.K_v * op.u
        self._vstep = valve_step_matrices(ph, self.ts / n_sub)
        self._vstep_fine = valve_step_matrices(ph, self.ts / (n_sub * STOP_REFINE))
        self.arrays = _Arrays(y=y, opt=opt, pm=pm, pc=pc, ph=ph, pb=pb, w=w, a=a,
                              ctl=ctl_arr, cs=cs, imc=imc, imc_s=imc_s,
                              bank_o=bank_o, st_o=st_o, bank_i=bank_i, st_i=st_i, work=work,
                              mat=np.zeros((Plant.SIZE, Plant.SIZE)),
                              piv=np.zeros(Plant.SIZE),
                              jw=np.zeros((Plant.SIZE, Dist.SIZE)))
        self._alpha = s.estimator_tau_s / (s.estimator_tau_s + ts_o)
        self._noise = SensorNoise(self.seed, OUTER_CHANNELS, INNER_CHANNELS,
                                  self.inner_per_outer)

    # ---- running --------------------------------------------------------------------
    @property
    def samples(self) -> int:
        """Force-loop samples of the whole run, settling included."""
        return self.n_settle + self.n_total

    @property
    def time(self) -> float:
        """Time of the next force-loop sample (s); negative while settling."""
        return (self.k - self.n_settle) * self.ts

    def _advance(self, k_end: int) -> None:
        noise_o, noise_i = self._noise.block(self.k, k_end)
        a = self.arrays
        t0 = time.perf_counter()
        self.n_log = run_segment(self.k, k_end, -self.n_settle * self.ts, a.y, a.opt, a.pm,
                                 a.pc, a.ph, a.pb, self._vstep, self._vstep_fine, a.w, a.a,
                                 self.motion.dt,
                                 self.ts, a.ctl, a.cs, a.imc, a.imc_s, a.bank_o, a.st_o,
                                 a.bank_i, a.st_i, noise_o, noise_i, self._alpha,
                                 a.f_ref_in, a.work, a.mat, a.piv, a.jw, self.log,
                                 self.n_log)
        self.wall_time_s += time.perf_counter() - t0
        self.k = k_end
        if not np.all(np.isfinite(a.y)):
            raise FloatingPointError(f"the simulation diverged before t = {self.time:.3f} s")

    def run(self, until: float | None = None,
            progress: Callable[[float, float], None] | None = None,
            chunk_s: float = 5.0) -> Cascade:
        """Run to time ``until`` (s; default the end of the motion) in chunks.

        Parameters
        ----------
        until : float, optional
            End time (s).
        progress : callable, optional
            Called as ``progress(t, t_end)`` after each chunk.
        chunk_s : float
            Simulated seconds per compiled call.
        """
        k_end = self.samples if until is None else min(
            self.samples, self.n_settle + int(round(until / self.ts)) + 1)
        step = max(self.inner_per_outer, int(round(chunk_s / self.ts)))
        while self.k < k_end:
            self._advance(min(self.k + step, k_end))
            if progress is not None:
                progress(self.time, self.motion.t[-1])
        return self

    def measurements(self) -> dict:
        """The outer-loop measurements of the last outer sample (see :class:`OuterController`)."""
        m = self.arrays.work[Work.MEAS:Work.MEAS + OUTER_CHANNELS]
        return {"gyro": m[0:2].copy(), "inclinometer": m[2:4].copy(),
                "positions": m[4:8].copy(), "accelerometer": float(m[8]),
                "estimate": self.arrays.work[Work.XMEAS:Work.XMEAS + State.SIZE].copy()}

    def step(self, forces=None) -> Cascade:
        """Advance one outer sample; ``forces`` (N, four) replace the built-in outer loops.

        Parameters
        ----------
        forces : array_like, shape (4,), optional
            Force references for this outer sample; ``None`` keeps the built-in loops.
        """
        a = self.arrays
        if forces is not None:
            f = np.asarray(forces, float)
            if f.shape != (4,) or not np.all(np.isfinite(f)):
                raise InputError("forces", forces, "four finite cylinder forces (N)")
            a.f_ref_in[:] = f
            a.opt[Opt.BUILTIN_OUTER] = 0
        else:
            a.opt[Opt.BUILTIN_OUTER] = 1
        self._advance(min(self.k + self.inner_per_outer, self.samples))
        return self

    @property
    def done(self) -> bool:
        """Whether the run has reached the end of the motion."""
        return self.k >= self.samples

    # ---- results --------------------------------------------------------------------
    def result(self) -> TimeSeries:
        """The logged time series with units and provenance."""
        L = self.log[:self.n_log]
        ts = TimeSeries(L[:, Log.T].copy(), attrs=self.provenance())
        f = lambda i: L[:, Log.FRAME + i]  # noqa: E731
        d = lambda i: L[:, Log.DFRAME + i]  # noqa: E731
        ts.add("z_e", f(State.Z_E), "m", "upper-frame heave of O, earth frame")
        ts.add("v_bz", f(State.V_BZ), "m/s", "upper-frame heave velocity, body frame")
        ts.add("phi", f(State.PHI), "rad", "upper-frame roll")
        ts.add("r", f(State.R), "rad/s", "upper-frame body roll rate")
        ts.add("theta", f(State.THETA), "rad", "upper-frame pitch")
        ts.add("p", f(State.P), "rad/s", "upper-frame body pitch rate")
        ts.add("phi_delta", f(State.PHI_D), "rad", "roll of upper over lower frame")
        ts.add("theta_delta", f(State.THETA_D), "rad", "pitch of upper over lower frame")
        ts.add("v_bz_dot", d(State.V_BZ), "m/s^2", "body heave acceleration")
        ts.add("r_dot", d(State.R), "rad/s^2", "body roll acceleration")
        ts.add("p_dot", d(State.P), "rad/s^2", "body pitch acceleration")
        w = L[:, Log.W:Log.W + Dist.SIZE]
        ts.add("z_l", w[:, Dist.Z_L], "m", "lower-frame heave")
        ts.add("z_l_dot", w[:, Dist.Z_L_DOT], "m/s", "lower-frame heave velocity")
        ts.add("phi_l", w[:, Dist.PHI_L], "rad", "lower-frame roll")
        ts.add("phi_l_dot", w[:, Dist.PHI_L_DOT], "rad/s", "lower-frame roll rate")
        ts.add("theta_l", w[:, Dist.THETA_L], "rad", "lower-frame pitch")
        ts.add("theta_l_dot", w[:, Dist.THETA_L_DOT], "rad/s", "lower-frame pitch rate")
        ts.add("z_l_ddot", L[:, Log.A_L], "m/s^2", "lower-frame heave acceleration")
        four = "cylinders 1 FL, 2 FR, 3 RL, 4 RR"
        ts.add("x_cyl", L[:, Log.X:Log.X + 4], "m", f"cylinder positions from retracted; {four}")
        ts.add("force", L[:, Log.F:Log.F + 4], "N", f"cylinder forces on the frame; {four}")
        ts.add("force_ref", L[:, Log.F_REF:Log.F_REF + 4], "N", f"force references; {four}")
        ts.add("u_valve", L[:, Log.U:Log.U + 4], "V", f"valve commands; {four}")
        ts.add("p_a", L[:, Log.PA:Log.PA + 4], "Pa", f"piston-side pressures; {four}")
        ts.add("p_b", L[:, Log.PB:Log.PB + 4], "Pa", f"rod-side pressures; {four}")
        ts.add("q_a", L[:, Log.Q_A:Log.Q_A + 4], "m^3/s", f"flows into A; {four}")
        ts.add("q_supply", L[:, Log.Q_SUP:Log.Q_SUP + 4], "m^3/s",
               f"flows drawn from the supply; {four}")
        return ts

    def provenance(self) -> dict:
        """Parameter set, excitation, model, controller and settings of this run."""
        s = self.settings
        return {"params": self.params.name, "params_base": self.params.base,
                "excitation": self.motion.label, "excitation_meta": self.motion.meta,
                "model": MODEL, "controller": self.controller, "sensor_seed": self.seed,
                "sensors": "on" if self.params.sensors.enabled else "off",
                "imc_lambda_s": self.imc_design.lam,
                "settings": {"n_sub": s.n_sub, "locked_n_sub": s.locked_n_sub,
                             "jac_every": s.jac_every,
                             "log_every": s.log_every, "settle_s": s.settle_s,
                             "feedback_linearisation": s.feedback_linearisation},
                "package": f"activecab {__version__}"}


def simulate(params: ParameterSet, motion: LowerFrameMotion, controller: str = "active",
             seed: int = 0, settings: Settings | None = None,
             progress: Callable[[float, float], None] | None = None) -> tuple[TimeSeries, float]:
    """Run one controller on a motion; returns the time series and the wall time (s).

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
    controller : {"active", "passive", "locked"}
    seed : int
        Sensor-noise seed.
    settings : Settings, optional
    progress : callable, optional
        ``progress(t, t_end)``.
    """
    cascade = Cascade(params, motion, controller, seed, settings).run(progress=progress)
    return cascade.result(), cascade.wall_time_s


def run_with_controller(cascade: Cascade, controller: OuterController) -> TimeSeries:
    """Run a cascade with a caller's outer-loop controller at the outer rate.

    The controller sees the measurements of outer sample k and its forces act from sample
    k + 1 (one sample of computation delay, as on a real controller); the settling phase
    uses the built-in loops.

    Parameters
    ----------
    cascade : Cascade
        Freshly built, not yet run.
    controller : OuterController
    """
    cascade.run(until=-cascade.ts)  # settle with the built-in loops
    while not cascade.done:
        forces = controller.update(cascade.time, cascade.measurements())
        cascade.step(forces)
    return cascade.result()
