"""The MuJoCo linkage as a plant (thesis 3.10.2 and chapter 6): rods with bushings,
inclined cylinders, the x, y and yaw the 3-DOF model neglects.

The same controllers (:func:`activecab.simulation.kernel.controller_tick`: sensors,
estimator, law, modal force loops) and the same hydraulics
(:func:`activecab.hydraulics.single.chamber_rhs_flows`, exact spools) as the 3-DOF plant
drive :class:`~activecab.mechanics.multibody.model.DetailedModel`. The two are
co-simulated: over each MuJoCo step (0.5 ms) the cylinder forces are held and the chamber
pressures advanced with the cylinder positions and rates at its start (ROS2 of
:mod:`activecab.numerics.ros2` on each cylinder's two pressures), which is stable and
accurate for the oil column's 30-250 Hz at that step. During the settling phase the lower
frame moves smoothly from rest to its first pose.

The lower frame is driven in all six axes (:meth:`DetailedModel.set_lower_frame`): the
heave, roll and pitch of the run's drive (the same as the 3-DOF plant's, read with
:func:`~activecab.excitation.motion.lower_frame_at`, its settling ramp and Hermite
interpolation) and, when the run takes them (``Settings.horizontal_base``, as the 3-DOF
plant does), the mount's longitudinal and lateral translation and yaw (the drive's
horizontal arrays, :func:`~activecab.excitation.motion.horizontal_at`, the same ramp and
interpolation; zero for a drive without them). So the rods carry the base's horizontal
accelerations to the upper frame and the cabin, whose inertial moments about the joints
the roll and pitch loops fight; the log's ``x_l_ddot``, ``y_l_ddot`` (which the seat
reads) are the accelerations the lower frame was driven with.

It runs in Python around compiled pieces, at a few simulated seconds per wall second: for
comparisons, not for sweeps.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from activecab.excitation.motion import horizontal_at, lower_frame_at
from activecab.hydraulics.cylinder import piston_force
from activecab.hydraulics.locked import valve_closed_force
from activecab.hydraulics.single import chamber_rhs_flows
from activecab.hydraulics.valve import valve_advance, valve_step_matrices
from activecab.mechanics.frame import Dist, State
from activecab.mechanics.passive import passive_forces
from activecab.numerics.ros2 import iteration_matrix, ros2_first, ros2_second
from activecab.params.flat import Cyl
from activecab.sensors.channels import Meas
from activecab.sensors.models import first_outer_sample
from activecab.simulation.kernel import Log, controller_tick
from activecab.simulation.plant import Mode, Plant

__all__ = ["DetailedPlant", "chambers_step", "MODEL_DETAILED"]

MODEL_DETAILED = ("MuJoCo multibody linkage (rods, bushings, inclined cylinders) on four "
                  "nonlinear cylinders with second-order valves, co-simulated at 0.5 ms")


@njit(cache=True)
def chambers_step(p, x, xdot, spool, u, vstep, dt, pc, ph, q_sup):
    """Advance the eight chamber pressures over ``dt`` with the cylinders' motion held.

    ROS2 per cylinder on (P_A, P_B) with its 2x2 finite-difference Jacobian and the
    time-derivative term of the moving spool; the spools move exactly
    (:func:`~activecab.hydraulics.valve.valve_advance`).

    Parameters
    ----------
    p : ndarray, shape (8,)
        P_A, P_B of the four cylinders (Pa), advanced in place.
    x, xdot : ndarray, shape (4,)
        Cylinder positions from fully retracted (m) and rates (m/s).
    spool : ndarray, shape (8,)
        Spool displacement and velocity of each valve, advanced in place.
    u : ndarray, shape (4,)
        Valve commands (V), held.
    vstep : ndarray, shape (6,)
        :func:`~activecab.hydraulics.valve.valve_step_matrices` for ``dt``.
    dt : float
        Step (s).
    pc, ph : ndarray
        Cylinder and valve parameters.
    q_sup : ndarray, shape (4,)
        Receives the supply flows at the start of the step (m^3/s).
    """
    jac = np.empty((2, 2))
    mat = np.empty((2, 2))
    piv = np.empty(2)
    f0 = np.empty(2)
    d = np.empty(2)
    k1 = np.empty(2)
    k2 = np.empty(2)
    yt = np.empty(2)
    f1 = np.empty(2)
    y = np.empty(2)
    floor = pc[Cyl.P_FLOOR]
    for i in range(4):
        xv0 = spool[2 * i]
        xvd0 = spool[2 * i + 1]
        xv1, xvd1 = valve_advance(xv0, xvd0, u[i], vstep, ph)
        pa, pb = p[2 * i], p[2 * i + 1]
        fa, fb, _, _, q_pa, q_pb = chamber_rhs_flows(x[i], xdot[i], pa, pb, xv0, pc, ph)
        q_sup[i] = q_pa + q_pb
        ea, eb = 1e-7 * max(abs(pa), 1e7), 1e-7 * max(abs(pb), 1e7)
        fa_a, fb_a, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa + ea, pb, xv0, pc, ph)
        fa_b, fb_b, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa, pb + eb, xv0, pc, ph)
        exv = 1e-9 + 1e-7 * abs(xv0)
        fa_x, fb_x, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa, pb, xv0 + exv, pc, ph)
        jac[0, 0], jac[0, 1] = (fa_a - fa) / ea, (fa_b - fa) / eb
        jac[1, 0], jac[1, 1] = (fb_a - fb) / ea, (fb_b - fb) / eb
        iteration_matrix(jac, dt, mat, piv, 2)
        f0[0], f0[1] = fa, fb
        # the time-derivative term gamma dt df/dt = gamma dt (df/dx_v) x_v'
        d[0] = (1.0 + 1.0 / math.sqrt(2.0)) * dt * (fa_x - fa) / exv * xvd0
        d[1] = (1.0 + 1.0 / math.sqrt(2.0)) * dt * (fb_x - fb) / exv * xvd0
        y[0], y[1] = pa, pb
        ros2_first(mat, piv, f0, d, dt, y, k1, yt, 2)
        f1[0], f1[1], _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], yt[0], yt[1], xv1, pc, ph)
        ros2_second(mat, piv, f1, k1, d, dt, y, k2, 2)
        p[2 * i] = max(y[0], floor)
        p[2 * i + 1] = max(y[1], floor)
        spool[2 * i] = xv1
        spool[2 * i + 1] = xvd1


_STILL = (np.zeros(3), np.zeros(3), np.zeros(3))


def _smooth(tau: float) -> tuple[float, float, float]:
    """C2 ramp 0 -> 1 over tau in [0, 1]: value, and first and second derivatives."""
    tau = min(max(tau, 0.0), 1.0)
    return (tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2,
            60 * tau * (1 - tau) * (1 - 2 * tau))


class DetailedPlant:
    """The MuJoCo linkage of a run (see :mod:`activecab.simulation.plants`).

    Parameters
    ----------
    run : Cascade
        The driver.
    mujoco_dt : float
        MuJoCo step (s); a divisor of the force-loop sample time.
    """

    name = "detailed"
    model = MODEL_DETAILED

    def __init__(self, run, mujoco_dt: float = 5e-4):
        from activecab.mechanics.multibody.model import DetailedModel, Numerics

        self.n_mj = int(round(run.ts / mujoco_dt))
        self.mujoco_dt = run.ts / self.n_mj
        self.mj = DetailedModel(run.params, Numerics(timestep=self.mujoco_dt))
        self.pressures = run.y0[Plant.CYL:].copy()
        self.spool = run.spool0.copy()
        self._vstep_mj = valve_step_matrices(run.plant_arrays.ph, self.mujoco_dt)
        # settling: the simplified plant's lower frame (lower_frame_at) rests at this pose
        # until -settle_s / 2, then ramps into the first motion
        self._settle = max(run.settings.settle_s, 1e-9)
        self._w = np.empty(Dist.SIZE)
        d = run.drive
        lower_frame_at(-self._settle, self._settle, d.w, d.a, d.dt, d.i0, self._w)
        self._rest = self._six(self._w[0:Dist.A_X:2], self._horizontal(run, -self._settle)[0])
        self._prev = None  # the frame's rates at the last sample, for the accelerometer

    @staticmethod
    def _six(heave_roll_pitch, horizontal) -> np.ndarray:
        """Six axes (x, y, z, roll, pitch, yaw: SIX_AXES) of the two three-axis parts."""
        (z, phi, theta), (x, y, psi) = heave_roll_pitch, horizontal
        return np.array([x, y, z, phi, theta, psi])

    def _horizontal(self, run, t: float):
        """The mount's horizontal motion at ``t`` (HORIZONTAL_AXES), zero unless the run
        takes it (``Settings.horizontal_base``: the run's window has none otherwise, as
        the 3-DOF plant's drive)."""
        m = run.window
        if not m.has_horizontal:
            return _STILL
        return horizontal_at(t, self._settle, m.horizontal_position, m.horizontal_velocity,
                             m.horizontal_acceleration, run.drive.dt, run.drive.i0)

    def _lower(self, run, t: float):
        """The lower frame's six-axis pose, rates and accelerations at ``t`` (SIX_AXES) and
        its heave acceleration (m/s^2) as the 3-DOF plant's drive gives it."""
        m = run.window  # the segment of the motion this call reaches (Cascade._window)
        d = run.drive
        if t <= 0.0:
            # settling: the MuJoCo linkage starts level at zero, so the lower frame first
            # moves smoothly to the simplified plant's resting pose, then follows its ramp
            # of the rates into the first motion (lower_frame_at, horizontal_at), meeting
            # it at t = 0 without a velocity step
            half = 0.5 * self._settle
            if t <= -half:
                s, ds, dds = _smooth((t + self._settle) / half)
                r = self._rest
                return r * s, r * ds / half, r * dds / half**2, 0.0
            w = self._w
            a_l = lower_frame_at(t, self._settle, d.w, d.a, d.dt, d.i0, w)
            hp, hv, ha = self._horizontal(run, t)
            return (self._six(w[0:Dist.A_X:2], hp), self._six(w[1:Dist.A_X:2], hv),
                    self._six(m.velocity[0] / half, ha), float(a_l))
        # heave, roll and pitch as the 3-DOF plant's drive (Hermite between samples),
        # their accelerations the samples' linearly interpolated, as lower_frame_at's heave
        w = self._w
        a_l = lower_frame_at(t, self._settle, d.w, d.a, d.dt, d.i0, w)
        i = min(int(t / d.dt), run.motion.n_samples - 2)
        f = t / d.dt - i
        i -= d.i0
        acc = m.acceleration[i] + f * (m.acceleration[i + 1] - m.acceleration[i])
        hp, hv, ha = self._horizontal(run, t)
        return (self._six(w[0:Dist.A_X:2], hp), self._six(w[1:Dist.A_X:2], hv), self._six(acc, ha),
                float(a_l))

    def _truth(self, run, x, z, a_l, truth) -> None:
        """True values of the measured channels (:data:`~activecab.sensors.channels.Meas`)."""
        g = run.params.environment.g
        mid = 0.5 * run.params.geometry.stroke
        truth[Meas.GYRO_R], truth[Meas.GYRO_P] = x[State.R], x[State.P]
        truth[Meas.INCL_PHI], truth[Meas.INCL_THETA] = x[State.PHI], x[State.THETA]
        truth[Meas.POS_1:Meas.POS_1 + 4] = mid + z
        truth[Meas.ACC_LOWER] = a_l + g
        # body heave acceleration by a backward difference of the logged rate (MuJoCo
        # gives positions and velocities at the step)
        vdot = 0.0 if self._prev is None else (x[State.V_BZ] - self._prev) / run.ts
        self._prev = x[State.V_BZ]
        truth[Meas.ACC_UPPER] = vdot + g * math.cos(x[State.PHI]) * math.cos(x[State.THETA])
        truth[Meas.P_A1:Meas.P_A1 + 8] = self.pressures

    def advance(self, run, k_end: int, sensing) -> int:
        """Step MuJoCo and the hydraulics from ``run.k`` to ``k_end``; returns the log rows.

        Parameters
        ----------
        run : Cascade
        k_end : int
        sensing : Sensing
            The driver's sensor banks with the segment's noise
            (:class:`~activecab.simulation.kernel.Sensing`).
        """
        k0 = run.k
        tick0 = first_outer_sample(k0, run.inner_per_outer)
        mdl, p, ctl = self.mj, run.params, run.ctl
        pa = run.plant_arrays
        mode = int(run.opt[0])
        mid = 0.5 * p.geometry.stroke
        F, q_sup, xs = np.zeros(4), np.zeros(4), np.zeros(4)
        n_log = run.n_log
        ipo = run.inner_per_outer
        for k in range(k0, k_end):
            t = (k - run.n_settle) * run.ts
            pos, vel, acc, a_l = self._lower(run, t)
            mdl.set_lower_frame(pos, vel, acc)
            x = mdl.read()
            z, zdot = mdl.strokes()
            if mode == Mode.ACTIVE:
                self._truth(run, x, z, a_l, ctl.truth)
                controller_tick(k, k // ipo - tick0 if k % ipo == 0 else 0, k - k0, run.opt,
                                run.ts, pa.pc, pa.pm, sensing, ctl, run.est_step,
                                run.law_step)
            log_now = t >= -1e-12 and (k % run.settings.log_every) == 0
            for j in range(self.n_mj):
                if j > 0:
                    mdl.set_lower_frame(*self._lower(run, t + j * self.mujoco_dt)[:3])
                    z, zdot = mdl.strokes()
                xs[:] = mid + z
                if mode == Mode.ACTIVE:
                    for i in range(4):
                        F[i] = piston_force(self.pressures[2 * i], self.pressures[2 * i + 1],
                                            zdot[i], pa.pc)
                    chambers_step(self.pressures, xs, zdot, self.spool, ctl.u, self._vstep_mj,
                                  self.mujoco_dt, pa.pc, pa.ph, q_sup)
                elif mode == Mode.LOCKED:
                    for i in range(4):
                        F[i] = valve_closed_force(xs[i], zdot[i], mid, pa.pb[8 + i],
                                                  pa.pb[12 + i], pa.pc)
                else:
                    passive_forces(z, zdot, pa.pb[2], pa.pb[3], pa.pb[4:8], F)
                if j == 0 and log_now and n_log < run.log.shape[0]:
                    self._log_row(run.log[n_log], run, t, x, pos, vel, acc, a_l, xs, F,
                                  q_sup)
                    n_log += 1
                mdl.set_cylinder_forces(F)
                mdl.step(self.mujoco_dt)
        return n_log

    def _log_row(self, row, run, t, x, pos, vel, acc, a_l, xs, F, q_sup) -> None:
        ctl = run.ctl
        row[Log.T] = t
        row[Log.FRAME:Log.FRAME + State.SIZE] = x
        row[Log.W:Log.W + Dist.A_X] = (pos[2], vel[2], pos[3], vel[3], pos[4], vel[4])
        row[Log.W + Dist.A_X], row[Log.W + Dist.A_Y] = acc[0], acc[1]  # x, y of SIX_AXES
        row[Log.A_L] = a_l
        row[Log.X:Log.X + 4] = xs
        row[Log.F:Log.F + 4] = F
        row[Log.F_REF:Log.F_REF + 4] = ctl.f_ref
        row[Log.U:Log.U + 4] = ctl.u
        row[Log.PA:Log.PA + 4] = self.pressures[0::2]
        row[Log.PB:Log.PB + 4] = self.pressures[1::2]
        row[Log.Q_SUP:Log.Q_SUP + 4] = q_sup
        row[Log.Q_A:Log.Q_A + 4] = np.where(self.spool[0::2] >= 0, q_sup, -q_sup)
        if row.size > Log.SIZE:
            row[Log.SIZE:] = ctl.est

    def finite(self) -> bool:
        """Whether the pressures and the linkage's state are finite."""
        return bool(np.all(np.isfinite(self.pressures))
                    and np.all(np.isfinite(self.mj.read())))

    def finish(self, log: np.ndarray) -> np.ndarray:
        """The accelerations differentiated from the logged rates (MuJoCo gives no rhs)."""
        if log.shape[0] > 2:
            for i in (State.V_BZ, State.R, State.P, State.Z_E, State.PHI, State.THETA):
                log[:, Log.DFRAME + i] = np.gradient(log[:, Log.FRAME + i], log[:, Log.T])
        return log
