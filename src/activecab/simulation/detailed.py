"""The closed loop on the detailed multibody plant (MuJoCo, thesis 3.10.2 and chapter 6).

:class:`DetailedCascade` runs the same controllers (:func:`activecab.simulation.kernel.
controller_tick`: sensors, outer loops, allocation, modal force loops) and the same
hydraulics (:func:`activecab.hydraulics.single.chamber_rhs_flows`, exact spools) as
:class:`~activecab.simulation.cascade.Cascade`, but on the linkage of
:class:`~activecab.mechanics.multibody.model.DetailedModel` instead of the 3-DOF model:
rods with bushings, inclined cylinders, the x, y and yaw the 3-DOF model neglects. The
two are co-simulated: over each MuJoCo step (0.5 ms) the cylinder forces are held and
the chamber pressures advanced with the cylinder positions and rates at its start
(ROS2 on each cylinder's two pressures), which is stable and accurate for the oil
column's 30-250 Hz at that step. During the settling phase the lower frame moves
smoothly from rest to its first pose.

It runs in Python around compiled pieces, at a few simulated seconds per wall second
(MuJoCo steps at 0.5 ms): for comparisons, not for sweeps.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from activecab.excitation.motion import LowerFrameMotion
from activecab.hydraulics.cylinder import piston_force
from activecab.hydraulics.locked import valve_closed_force
from activecab.hydraulics.single import chamber_rhs_flows
from activecab.hydraulics.valve import valve_advance, valve_step_matrices
from activecab.mechanics.frame import Dist, State
from activecab.mechanics.passive import passive_forces
from activecab.params.flat import Cyl
from activecab.params.schema import ParameterSet
from activecab.simulation.cascade import Cascade, Settings
from activecab.simulation.kernel import Log, Work, controller_tick, lower_frame_at
from activecab.simulation.sensors import first_outer_sample
from activecab.simulation.plant import Mode, Plant

__all__ = ["DetailedCascade", "chambers_step", "MODEL_DETAILED"]

MODEL_DETAILED = ("MuJoCo multibody linkage (rods, bushings, inclined cylinders) on four "
                  "nonlinear cylinders with second-order valves, co-simulated at 0.5 ms")

_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


@njit(cache=True)
def chambers_step(p, x, xdot, work, u, vstep, dt, pc, ph, q_sup):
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
    work : ndarray
        The cascade's work array: the spools (``Work.SPOOL``) are advanced in place.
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
    g = _GAMMA * dt
    for i in range(4):
        xv0 = work[Work.SPOOL + 2 * i]
        xvd0 = work[Work.SPOOL + 2 * i + 1]
        xv1, xvd1 = valve_advance(xv0, xvd0, u[i], vstep, ph)
        pa, pb = p[2 * i], p[2 * i + 1]
        fa, fb, _, _, q_pa, q_pb = chamber_rhs_flows(x[i], xdot[i], pa, pb, xv0, pc, ph)
        q_sup[i] = q_pa + q_pb
        ea, eb = 1e-7 * max(abs(pa), 1e7), 1e-7 * max(abs(pb), 1e7)
        fa_a, fb_a, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa + ea, pb, xv0, pc, ph)
        fa_b, fb_b, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa, pb + eb, xv0, pc, ph)
        exv = 1e-9 + 1e-7 * abs(xv0)
        fa_x, fb_x, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa, pb, xv0 + exv, pc, ph)
        # W = I - g J, J the 2x2 Jacobian; time derivative df/dt = (df/dxv) xvd
        w11 = 1.0 - g * (fa_a - fa) / ea
        w12 = -g * (fa_b - fa) / eb
        w21 = -g * (fb_a - fb) / ea
        w22 = 1.0 - g * (fb_b - fb) / eb
        det = w11 * w22 - w12 * w21
        r1 = fa + g * (fa_x - fa) / exv * xvd0
        r2 = fb + g * (fb_x - fb) / exv * xvd0
        k1a = (w22 * r1 - w12 * r2) / det
        k1b = (w11 * r2 - w21 * r1) / det
        ga, gb, _, _, _, _ = chamber_rhs_flows(x[i], xdot[i], pa + dt * k1a, pb + dt * k1b,
                                               xv1, pc, ph)
        r1 = ga - 2.0 * k1a
        r2 = gb - 2.0 * k1b
        k2a = (w22 * r1 - w12 * r2) / det
        k2b = (w11 * r2 - w21 * r1) / det
        floor = pc[Cyl.P_FLOOR]
        p[2 * i] = max(pa + dt * (1.5 * k1a + 0.5 * k2a), floor)
        p[2 * i + 1] = max(pb + dt * (1.5 * k1b + 0.5 * k2b), floor)
        work[Work.SPOOL + 2 * i] = xv1
        work[Work.SPOOL + 2 * i + 1] = xvd1


def _smooth(tau: float) -> tuple[float, float, float]:
    """C2 ramp 0 -> 1 over tau in [0, 1]: value, and first and second derivatives."""
    tau = min(max(tau, 0.0), 1.0)
    return (tau**3 * (10 - 15 * tau + 6 * tau**2), 30 * tau**2 * (1 - tau) ** 2,
            60 * tau * (1 - tau) * (1 - 2 * tau))


class DetailedCascade(Cascade):
    """:class:`~activecab.simulation.cascade.Cascade` on the MuJoCo plant.

    Parameters
    ----------
    params : ParameterSet
    motion : LowerFrameMotion
    controller : {"active", "passive", "locked"}
    seed : int
        Sensor-noise seed.
    settings : Settings, optional
    mujoco_dt : float
        MuJoCo step (s); a divisor of the force-loop sample time.
    """

    def __init__(self, params: ParameterSet, motion: LowerFrameMotion,
                 controller: str = "active", seed: int = 0,
                 settings: Settings | None = None, mujoco_dt: float = 5e-4):
        super().__init__(params, motion, controller, seed, settings)
        from activecab.mechanics.multibody.model import DetailedModel, Numerics

        self.n_mj = int(round(self.ts / mujoco_dt))
        self.mujoco_dt = self.ts / self.n_mj
        self.model = DetailedModel(params, Numerics(timestep=self.mujoco_dt))
        self.pressures = self.arrays.y[Plant.CYL:].copy()
        self._vstep_mj = valve_step_matrices(self.arrays.ph, self.mujoco_dt)
        # settling: the simplified plant's lower frame (kernel.lower_frame_at) rests at
        # this pose until -settle_s / 2, then ramps into the first motion
        self._settle = max(self.settings.settle_s, 1e-9)
        self._w = np.empty(Dist.SIZE)
        lower_frame_at(-self._settle, self._settle, self.arrays.w, self.arrays.a, motion.dt,
                       self._w)
        self._rest = self._w[0::2].copy()

    def provenance(self) -> dict:
        """As :meth:`Cascade.provenance`, with the detailed plant named."""
        out = super().provenance()
        out["model"] = MODEL_DETAILED
        out["plant"] = "detailed"
        return out

    def _lower(self, t: float):
        m = self.motion
        if t <= 0.0:
            # settling: the MuJoCo linkage starts level at zero, so the lower frame first
            # moves smoothly to the simplified plant's resting pose, then follows its ramp
            # of the rates into the first motion (kernel.lower_frame_at), meeting it at
            # t = 0 without a velocity step
            half = 0.5 * self._settle
            if t <= -half:
                s, ds, dds = _smooth((t + self._settle) / half)
                r = self._rest
                return r * s, r * ds / half, r * dds / half**2, 0.0
            w = self._w
            a_l = lower_frame_at(t, self._settle, self.arrays.w, self.arrays.a, m.dt, w)
            return w[0::2].copy(), w[1::2].copy(), m.velocity[0] / half, float(a_l)
        i = min(int(t / m.dt), m.t.size - 2)
        f = t / m.dt - i
        lerp = lambda a: a[i] + f * (a[i + 1] - a[i])  # noqa: E731
        return lerp(m.position), lerp(m.velocity), lerp(m.acceleration), float(
            lerp(m.acceleration[:, 0]))

    def _advance(self, k_end: int) -> None:
        noise_o, noise_i = self._noise.block(self.k, k_end)
        tick0 = first_outer_sample(self.k, self.inner_per_outer)
        a, mdl, p = self.arrays, self.model, self.params
        mode = int(a.opt[0])
        mid = 0.5 * p.geometry.stroke
        g = p.environment.g
        truth_o, truth_i = np.empty(9), np.empty(8)
        scratch = np.zeros(48)
        F, q_sup, xs = np.zeros(4), np.zeros(4), np.zeros(4)
        u = a.work[Work.U:Work.U + 4]
        t0 = time.perf_counter()
        for k in range(self.k, k_end):
            t = (k - self.n_settle) * self.ts
            pos, vel, acc, a_l = self._lower(t)
            mdl.set_lower_frame(pos, vel, acc)
            x = mdl.read()
            z, zdot = mdl.strokes()
            if mode == Mode.ACTIVE:
                truth_o[:] = (x[State.R], x[State.P], x[State.PHI], x[State.THETA],
                              *(mid + z), a_l + g)
                truth_i[:] = self.pressures
                row_o = (noise_o[k // self.inner_per_outer - tick0]
                         if k % self.inner_per_outer == 0 else noise_i[k - self.k])
                controller_tick(k, truth_o, truth_i, a.opt, a.pm, a.pc, self.ts, a.ctl, a.cs,
                                a.imc, a.imc_s, a.bank_o, a.st_o, a.bank_i, a.st_i, row_o,
                                noise_i[k - self.k], self._alpha, a.f_ref_in, a.work, scratch)
            log_now = t >= -1e-12 and (k % self.settings.log_every) == 0
            for j in range(self.n_mj):
                if j > 0:
                    mdl.set_lower_frame(*self._lower(t + j * self.mujoco_dt)[:3])
                    z, zdot = mdl.strokes()
                xs[:] = mid + z
                if mode == Mode.ACTIVE:
                    for i in range(4):
                        F[i] = piston_force(self.pressures[2 * i], self.pressures[2 * i + 1],
                                            zdot[i], a.pc)
                    chambers_step(self.pressures, xs, zdot, a.work, u, self._vstep_mj,
                                  self.mujoco_dt, a.pc, a.ph, q_sup)
                elif mode == Mode.LOCKED:
                    for i in range(4):
                        F[i] = valve_closed_force(xs[i], zdot[i], mid, a.pb[8 + i],
                                                  a.pb[12 + i], a.pc)
                else:
                    passive_forces(z, zdot, a.pb[2], a.pb[3], a.pb[4:8], F)
                if j == 0 and log_now and self.n_log < self.log.shape[0]:
                    self._log_row(t, x, pos, vel, a_l, xs, F, q_sup)
                mdl.set_cylinder_forces(F)
                mdl.step(self.mujoco_dt)
        self.wall_time_s += time.perf_counter() - t0
        self.k = k_end
        if not np.all(np.isfinite(self.pressures)) or not np.all(np.isfinite(mdl.read())):
            raise FloatingPointError(f"the simulation diverged before t = {self.time:.3f} s")

    def _log_row(self, t, x, pos, vel, a_l, xs, F, q_sup) -> None:
        row = self.log[self.n_log]
        a = self.arrays
        row[Log.T] = t
        row[Log.FRAME:Log.FRAME + State.SIZE] = x
        row[Log.W:Log.W + 6] = (pos[0], vel[0], pos[1], vel[1], pos[2], vel[2])
        row[Log.A_L] = a_l
        row[Log.X:Log.X + 4] = xs
        row[Log.F:Log.F + 4] = F
        row[Log.F_REF:Log.F_REF + 4] = a.work[Work.F_REF:Work.F_REF + 4]
        row[Log.U:Log.U + 4] = a.work[Work.U:Work.U + 4]
        row[Log.PA:Log.PA + 4] = self.pressures[0::2]
        row[Log.PB:Log.PB + 4] = self.pressures[1::2]
        row[Log.Q_SUP:Log.Q_SUP + 4] = q_sup
        row[Log.Q_A:Log.Q_A + 4] = np.where(a.work[Work.SPOOL:Work.SPOOL + 8:2] >= 0,
                                            q_sup, -q_sup)
        self.n_log += 1

    def result(self):
        """As :meth:`Cascade.result`; the accelerations are differentiated from the rates."""
        L = self.log[:self.n_log]
        if self.n_log > 2:
            for i in (State.V_BZ, State.R, State.P, State.Z_E, State.PHI, State.THETA):
                L[:, Log.DFRAME + i] = np.gradient(L[:, Log.FRAME + i], L[:, Log.T])
        return super().result()
