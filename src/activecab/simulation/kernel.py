"""The compiled multi-rate loop: it integrates the 3-DOF plant and schedules the samples.

One call of :func:`run_segment` advances the integrated plant
(:func:`~activecab.simulation.plant.plant_derivatives`) through a run of force-loop
samples. It knows no control law: at each sample it hands the plant's true values to
:func:`controller_tick`, which runs the blocks of the cascade behind their interfaces:

- every ``inner_per_outer`` force-loop samples (50 Hz): the outer sensor banks are read
  (:mod:`activecab.sensors`), the estimator (:mod:`activecab.control.estimators`) updates
  the state estimate and the law (:mod:`activecab.control.laws`) sets the four force
  references, held until the next outer sample (zero-order hold); or a caller's Python
  controller supplies them (``Opt.OVERRIDE``): from the next outer sample on (1), or
  within the sample (2: the kernel returns after the estimator with ``Opt.PENDING`` set,
  the caller writes the forces and calls again from the same sample); the stroke guard
  (:mod:`activecab.control.stroke_guard`) adds its centring forces to either;
- every force-loop sample (500 Hz): the pressure sensors give the cylinder forces and the
  modal force loops (:func:`activecab.control.modal.force_loop_step`) the valve
  commands, held (and delayed by ``delay`` samples, thesis 9.2 item 3).

The law and the estimator are passed as compiled functions of fixed signature
(:data:`~activecab.control.interface.LAW_STEP`,
:data:`~activecab.control.interface.ESTIMATOR_STEP`; numba's first-class function type),
so the kernel is compiled once, whatever the law.

Between samples the spools move exactly (:func:`activecab.hydraulics.valve.valve_advance`)
and the rest of the plant is integrated with ``n_sub`` steps of ROS2
(:mod:`activecab.numerics.ros2`): L-stable, second order with any Jacobian, so the
finite-difference Jacobian is refreshed only every ``jac_every`` force-loop samples;
while a cylinder is within 10 mm of an end stop (or gets there within the sample), where
the nearly empty chamber and the stop's contact stiffen the plant and switch it within a
step, the sample takes :data:`STOP_REFINE` times finer steps, each with a fresh Jacobian.
The oil columns and the pressure-flow feedback of nearly full or empty chambers make the
plant stiff (eigenvalues to about 2.5e4 1/s). The plant depends on time through the lower
frame's motion and the moving spools; ROS2 carries that as the term gamma h f_t, added to
the first stage and taken off the second. Without it, or with it in one stage only, the
stiff pressure rows fall to first order and 2 ms steps miss the seat's a_w by up to
14-21 % (measured on the forest track); with it they are second order
(``tests/simulation/test_cascade.py``).

The arguments come in a few named records (:class:`PlantArrays`, :class:`Drive`,
:class:`Sensing`, :class:`ControlArrays`, :class:`Integration`) whose array sizes follow
from the layouts of the plant, the sensors, the estimate and the law. All state lives in
them, so segments chain exactly: the command line runs a long simulation as a sequence of
segments (showing progress), and the step-wise API one outer sample at a time. The drive
of a call is the segment of the lower frame's motion it reaches (:class:`Drive`), so an
8-hour drive is never held whole. Nothing is allocated in the loop but the segment's few
scratch vectors.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np
from numba import njit, types

from activecab.control.estimate import Est
from activecab.control.interface import ARRAY, ESTIMATOR_STEP, LAW_STEP
from activecab.control.force import Imc
from activecab.control.modal import force_loop_step
from activecab.control.stroke_guard import guard_forces
from activecab.control.volume_schedule import schedule_step
from activecab.excitation.motion import lower_frame_at
from activecab.hydraulics.cylinder import working_volumes
from activecab.hydraulics.valve import valve_advance
from activecab.mechanics.frame import (Dist, State, cylinder_displacements, cylinder_velocities,
                                       frame_derivatives)
from activecab.numerics.layout import layout
from activecab.numerics.ros2 import GAMMA as _GAMMA
from activecab.numerics.ros2 import iteration_matrix, ros2_first, ros2_second
from activecab.params.flat import Cyl
from activecab.sensors.channels import bank_channels
from activecab.sensors.models import first_outer_sample, sensors_measure_at
from activecab.simulation.plant import Aux, Plant, plant_derivatives, truth_3dof

__all__ = ["Log", "Opt", "PlantArrays", "Drive", "Sensing", "ControlArrays", "Integration",
           "run_segment", "controller_tick", "STOP_REFINE"]

STOP_REFINE = 8  # ROS2 steps per regular step while a cylinder is at (or reaching) a stop
_N = int(Plant.SIZE)
_NW = int(Dist.SIZE)
_NS = int(State.SIZE)
_NAUX = int(Aux.SIZE)
_O0, _NO = bank_channels("outer")
_I0, _NI = bank_channels("pressure")
_U0, _NU = bank_channels("upper")

Log = layout("Log", [("T", 1), ("FRAME", _NS), ("DFRAME", _NS), ("W", _NW), ("A_L", 1),
                     ("X", 4), ("F", 4), ("F_REF", 4), ("U", 4), ("PA", 4), ("PB", 4),
                     ("Q_A", 4), ("Q_SUP", 4)],
             "Columns of the log, one row every ``log_every`` force-loop samples: time (s), "
             "the frame's states and their derivatives (the trajectory's: central over the "
             "ROS2 steps either side, see run_segment), the lower frame's disturbance and "
             "heave acceleration, per cylinder position, force, reference, command, "
             "pressures, flow into A and supply flow. A log with more columns than SIZE "
             "holds the state estimate (:data:`~activecab.control.estimate.Est`) after them.")


class Opt(IntEnum):
    """Integer options of :func:`run_segment`."""

    MODE = 0              # plant mode (simulation.plant.Mode)
    INNER_PER_OUTER = 1   # force-loop samples per outer sample
    N_SUB = 2             # ROS2 steps per force-loop sample
    JAC_EVERY = 3         # force-loop samples between Jacobian refreshes
    DELAY = 4             # force-loop samples of computation delay
    LOG_EVERY = 5         # force-loop samples between log rows
    OVERRIDE = 6          # 1: the references of ControlArrays.f_override, not the law's;
                          # 2: the same, given within the sample (pause after the estimator)
    PENDING = 7           # set by the kernel when it paused at an outer sample (OVERRIDE 2)
    SIZE = 8


class PlantArrays(NamedTuple):
    """The 3-DOF plant's parameters (:func:`~activecab.simulation.plant.plant_derivatives`)."""

    pm: np.ndarray          # mechanical (params.flat.Mech)
    pc: np.ndarray          # cylinder (params.flat.Cyl)
    ph: np.ndarray          # valve (params.flat.Hyd)
    pb: np.ndarray          # baseline and end stops
    vstep: np.ndarray       # exact spool step over one ROS2 step (valve_step_matrices)
    vstep_fine: np.ndarray  # and over one of the finer steps at an end stop


class Drive(NamedTuple):
    """The segment of the lower frame's motion a call is driven by (:func:`lower_frame_at`)."""

    w: np.ndarray           # (M, 8) disturbance (mechanics.frame.Dist) at t = (i0 + i) dt
    a: np.ndarray           # (M,) heave acceleration (m/s^2) on the same grid
    dt: float               # its sample time (s)
    t_settle: float         # settling before t = 0 (s)
    i0: int                 # the motion's sample at the first row


class Sensing(NamedTuple):
    """The three sensor banks (:data:`~activecab.sensors.channels.BANKS`) and a segment's noise."""

    bank_o: np.ndarray      # (9, 5) outer bank (sensors.models.channel_bank)
    st_o: np.ndarray        # its filter states
    bank_i: np.ndarray      # (8, 5) pressure bank
    st_i: np.ndarray
    bank_u: np.ndarray      # (1, 5) upper frame's accelerometer
    st_u: np.ndarray
    noise_o: np.ndarray     # one row per outer sample of the segment
    noise_i: np.ndarray     # one row per force-loop sample
    noise_u: np.ndarray     # one row per outer sample


class ControlArrays(NamedTuple):
    """Measurements, estimate, the law's and the force loops' arrays, held outputs."""

    truth: np.ndarray       # (Meas.SIZE,) the plant's true values of every channel
    meas: np.ndarray        # (Meas.SIZE,) the latest measurements
    est: np.ndarray         # (Est.SIZE,) the state estimate
    est_coef: np.ndarray    # the estimator's coefficients and state
    est_state: np.ndarray
    law_coef: np.ndarray    # the law's coefficients and state
    law_state: np.ndarray
    imc: np.ndarray         # (3, L) modal IMC designs (control.modal)
    imc_s: np.ndarray       # (3, n) their states
    warp: np.ndarray        # (3,) warp loop (control.modal.Warp)
    f_ref: np.ndarray       # (4,) force references held (N)
    f_override: np.ndarray  # (4,) a Python controller's references (N)
    u: np.ndarray           # (4,) valve commands held (V)
    ubuf: np.ndarray        # (delay + 1, 4) the commands' delay ring
    f_meas: np.ndarray      # (4,) scratch: measured forces (N)
    cmd: np.ndarray         # (4,) scratch: commands before the delay (V)
    guard: np.ndarray       # the stroke guard (control.stroke_guard.Guard)
    sched: np.ndarray       # the force loops' volume schedule (control.volume_schedule)


class Integration(NamedTuple):
    """The plant's state and what ROS2 keeps between steps."""

    y: np.ndarray           # (16,) plant state (simulation.plant.Plant)
    spool: np.ndarray       # (8,) spool displacement and velocity of the four valves
    mat: np.ndarray         # (16, 16) factored iteration matrix
    piv: np.ndarray         # (16,) its pivots
    jw: np.ndarray          # (16, 8) derivative of the plant with respect to the disturbance
    mat_h: np.ndarray       # (1,) the step the iteration matrix was factored for (s)
    slope: np.ndarray       # (State.SIZE + 1,) the frame's mean rates over the last ROS2
                            # step, (y(t) - y(t - h)) / h, then that step h (0: none yet):
                            # the backward half of the logged rates (run_segment)


_A2 = types.float64[:, ::1]
_I1 = types.int64[::1]
_F = types.float64
_PLANT_T = types.NamedUniTuple(ARRAY, 6, PlantArrays)  # homogeneous: numba types it so
_DRIVE_T = types.NamedTuple([_A2, ARRAY, _F, _F, types.int64], Drive)
_SENSING_T = types.NamedTuple([_A2, ARRAY, _A2, ARRAY, _A2, ARRAY, _A2, _A2, _A2], Sensing)
_CONTROL_T = types.NamedTuple([ARRAY] * 7 + [_A2, _A2] + [ARRAY] * 4 + [_A2] + [ARRAY] * 4,
                              ControlArrays)
_INTEG_T = types.NamedTuple([ARRAY, ARRAY, _A2, ARRAY, _A2, ARRAY, ARRAY], Integration)
_LAW_T = types.FunctionType(LAW_STEP)
_EST_T = types.FunctionType(ESTIMATOR_STEP)


@njit(inline="always")
def _tick(k, row_o, row_i, opt, ts_inner, pc, pm, sensing, ctl, est_step, law_step):
    # the body of controller_tick, inlined into run_segment: a call would count the
    # references of the records' 25 arrays at every force-loop sample (~0.4 us)
    # returns True when it paused at an outer sample for a Python controller (OVERRIDE 2):
    # the sensors and the estimator have run, the caller gives the forces and calls again
    ipo = opt[Opt.INNER_PER_OUTER]
    delay = opt[Opt.DELAY]
    truth, meas = ctl.truth, ctl.meas
    if opt[Opt.OVERRIDE] == 2 and opt[Opt.PENDING] == 1 and k % ipo == 0:
        # resumed: this sample's readings and estimate are those of the pause
        for i in range(4):
            ctl.f_ref[i] = ctl.f_override[i]
        guard_forces(ctl.guard, ctl.est, ctl.f_ref)
        opt[Opt.PENDING] = 0
    else:
        sensors_measure_at(sensing.bank_i, truth, sensing.st_i, sensing.noise_i[row_i], meas,
                           _I0)
        if k % ipo == 0:
            sensors_measure_at(sensing.bank_o, truth, sensing.st_o, sensing.noise_o[row_o],
                               meas, _O0)
            sensors_measure_at(sensing.bank_u, truth, sensing.st_u, sensing.noise_u[row_o],
                               meas, _U0)
            est_step(ctl.est_coef, ctl.est_state, meas, pm, ctl.est)
            if opt[Opt.OVERRIDE] == 2:
                opt[Opt.PENDING] = 1
                return True
            if opt[Opt.OVERRIDE] == 1:
                for i in range(4):
                    ctl.f_ref[i] = ctl.f_override[i]
            else:
                law_step(ctl.law_coef, ctl.law_state, meas, ctl.est, pm, ctl.f_ref)
            guard_forces(ctl.guard, ctl.est, ctl.f_ref)
    f_meas = ctl.f_meas
    for i in range(4):
        f_meas[i] = meas[_I0 + 2 * i] * pc[Cyl.A_A] - meas[_I0 + 2 * i + 1] * pc[Cyl.A_B]
    force_loop_step(ctl.imc, ctl.imc_s, ctl.warp, ts_inner, ctl.f_ref, f_meas, ctl.cmd)
    schedule_step(ctl.sched, ctl.est, ctl.imc[0, Imc.U_Q], ctl.imc[0, Imc.U_MAX], ctl.cmd)
    slot = k % (delay + 1)
    for i in range(4):
        ctl.ubuf[slot, i] = ctl.cmd[i]
    read = (k - delay) % (delay + 1)
    for i in range(4):
        ctl.u[i] = ctl.ubuf[read, i]
    return False


@njit(types.void(types.int64, types.int64, types.int64, _I1, _F, ARRAY, ARRAY, _SENSING_T,
                 _CONTROL_T, _EST_T, _LAW_T), cache=True)
def controller_tick(k, row_o, row_i, opt, ts_inner, pc, pm, sensing, ctl, est_step, law_step):
    """The controllers at force-loop sample ``k``: new valve commands in ``ctl.u``.

    The pressure bank is read at every sample; at every ``INNER_PER_OUTER``-th sample
    the outer banks too, then the estimator and the law (or the override) run. Then the
    modal force loops and the delay ring. Any plant calls it: the compiled loop here and
    the multibody loop of :mod:`activecab.simulation.plants.detailed`.

    Parameters
    ----------
    k : int
        Force-loop sample (counted from the start of settling).
    row_o, row_i : int
        This sample's rows of the segment's outer (and upper) and inner noise (the outer
        row is read at outer samples only).
    opt : ndarray of int64
        Options (:class:`Opt`).
    ts_inner : float
        Force-loop sample time (s).
    pc, pm : ndarray
        Cylinder and mechanical parameters.
    sensing : Sensing
        Banks, filter states and the segment's noise.
    ctl : ControlArrays
        ``truth`` holds the plant's true values now.
    est_step, law_step : function
        The estimator's and the law's compiled ``step``.
    """
    _tick(k, row_o, row_i, opt, ts_inner, pc, pm, sensing, ctl, est_step, law_step)


@njit(cache=True)
def _jacobian(y, xv, w, mode, pm, pc, ph, pb, f0, forces, yt, ft, aux, fw, df, jac, wt, jw):
    """Finite-difference Jacobian of the plant at ``y`` (``f0``, ``forces`` evaluated there).

    The frame columns take one evaluation each. The pressure columns are grouped: a
    cylinder's pressure rates depend on its own pressures only, so all four P_A (then all
    four P_B) are perturbed at once; the frame rows of those columns follow from the
    force each pressure makes (dF/dP_A = A_A, dF/dP_B = -A_B) through the frame's
    response to the cylinder forces. Ten plant evaluations instead of sixteen; eight more
    give ``jw``, the derivative with respect to the disturbance (16, 8), for the
    time-derivative term of the Rosenbrock steps.
    """
    for j in range(_NW):
        for i in range(_NW):
            wt[i] = w[i]
        eps = 1e-7 * max(abs(w[j]), 1e-2)
        wt[j] += eps
        plant_derivatives(y, xv, wt, mode, pm, pc, ph, pb, ft, aux)
        for i in range(_N):
            jw[i, j] = (ft[i] - f0[i]) / eps
    for j in range(_N):
        for i in range(_N):
            jac[i, j] = 0.0
    for j in range(State.SIZE):
        eps = 1e-7 * max(abs(y[j]), 1e-2)
        for i in range(_N):
            yt[i] = y[i]
        yt[j] += eps
        plant_derivatives(yt, xv, w, mode, pm, pc, ph, pb, ft, aux)
        for i in range(_N):
            jac[i, j] = (ft[i] - f0[i]) / eps
    if mode != 0:
        return  # locked and passive: the pressures are not states of the motion
    # the frame's response to each cylinder force
    for c in range(4):
        for i in range(4):
            fw[i] = forces[i]
        d_f = 1e-6 * max(abs(forces[c]), 1e3)
        fw[c] += d_f
        frame_derivatives(y[:_NS], fw, w, pm, df)
        for r in range(_NS):
            jac[r, Plant.CYL + 2 * c] = (df[r] - f0[r]) / d_f * pc[Cyl.A_A]
            jac[r, Plant.CYL + 2 * c + 1] = -(df[r] - f0[r]) / d_f * pc[Cyl.A_B]
    for side in range(2):
        for i in range(_N):
            yt[i] = y[i]
        for c in range(4):
            o = Plant.CYL + 2 * c + side
            yt[o] += 1e-7 * max(abs(y[o]), 1e7)
        plant_derivatives(yt, xv, w, mode, pm, pc, ph, pb, ft, aux)
        for c in range(4):
            o = Plant.CYL + 2 * c
            col = o + side
            eps = yt[col] - y[col]
            jac[o, col] = (ft[o] - f0[o]) / eps
            jac[o + 1, col] = (ft[o + 1] - f0[o + 1]) / eps


@njit(cache=True)
def _project(y, pc):
    floor = pc[Cyl.P_FLOOR]
    for i in range(Plant.CYL, _N):
        y[i] = max(y[i], floor)




@njit(cache=True)
def _project(y, pc):
    floor = pc[Cyl.P_FLOOR]
    for i in range(Plant.CYL, _N):
        y[i] = max(y[i], floor)


@njit(types.int64(types.int64, types.int64, _F, _F, _I1, _PLANT_T, _DRIVE_T, _SENSING_T,
                  _CONTROL_T, _INTEG_T, _A2, types.int64, _EST_T, _LAW_T), cache=True)
def run_segment(k0, k1, t0, ts_inner, opt, plant, drive, sensing, ctl, integ, log, n_log,
                est_step, law_step):
    """Advance the cascade over force-loop samples ``k0 <= k < k1``; returns rows logged.

    Parameters
    ----------
    k0, k1 : int
        Force-loop sample range; sample k is at time ``t0 + k ts_inner``.
    t0 : float
        Time of sample 0 (s): minus the settling phase, during which the lower frame rests,
        then ramps into its first motion (:func:`lower_frame_at`).
    ts_inner : float
        Force-loop sample time (s).
    opt : ndarray of int64
        Options (:class:`Opt`).
    plant : PlantArrays
    drive : Drive
        The segment of the motion samples ``k0 .. k1`` reach (and the first sample while
        settling).
    sensing : Sensing
        Its noise holds the segment's draws
        (:meth:`~activecab.sensors.models.SensorNoise.block`).
    ctl : ControlArrays
    integ : Integration
        The plant's state, advanced in place, and the integrator's memory.
    log : ndarray, shape (R, Log.SIZE) or (R, Log.SIZE + Est.SIZE)
        Receives the log rows, from row ``n_log`` on (with the estimate when wider). The
        frame's rates in a row (``Log.DFRAME``) are the trajectory's own at the row's
        time t: the derivative of the parabola through the states at t - h0, t, t + h1
        of the ROS2 steps either side, (h0 s1 + h1 s0) / (h0 + h1) with s0, s1 the mean
        rates over the two steps; second order in the steps, so the seat's comfort is
        that of the logged motion. Not f(t, y(t)): the stiff oil columns make the
        plant's acceleration their deflection times omega^2, and ROS2's O(h^2) error of
        that small deflection (about 1.45 (omega h)^2 relative, omega the 32 Hz heave
        mode of the locked cabin) put f(t, y) 0.36 % below the trajectory's acceleration
        at 0.25 ms steps, at every drive frequency. (A row without a step before it, a
        run without settling, keeps f(t, y).)
    n_log : int
        Rows already in ``log``.
    est_step, law_step : function
        The estimator's and the law's compiled ``step``.
    """
    mode = opt[Opt.MODE]
    n_sub = opt[Opt.N_SUB]
    jac_every = opt[Opt.JAC_EVERY]
    log_every = opt[Opt.LOG_EVERY]
    ipo = opt[Opt.INNER_PER_OUTER]
    pm, pc, ph, pb = plant.pm, plant.pc, plant.ph, plant.pb
    y, spool, mat, piv, jw = integ.y, integ.spool, integ.mat, integ.piv, integ.jw
    w_grid, a_grid, dt_w, t_settle, i_w = drive.w, drive.a, drive.dt, drive.t_settle, drive.i0
    mid = 0.5 * pc[Cyl.STROKE]
    tick0 = first_outer_sample(k0, ipo)  # the row of noise_o[0]
    log_est = log.shape[1] >= Log.SIZE + Est.SIZE

    w = np.empty(_NW)
    w1 = np.empty(_NW)
    f0 = np.empty(_N)
    f1 = np.empty(_N)
    k1v = np.empty(_N)
    k2v = np.empty(_N)
    yt = np.empty(_N)
    ft = np.empty(_N)
    jac = np.empty((_N, _N))
    aux = np.empty((_NAUX, 4))
    aux_log = np.empty((_NAUX, 4))
    z = np.empty(4)
    zd4 = np.empty(4)
    u = ctl.u
    f_ref = ctl.f_ref
    xv0 = np.empty(4)
    xv1 = np.empty(4)
    xvd1 = np.empty(4)
    forces4 = np.empty(4)
    fw4 = np.empty(4)
    df8 = np.empty(_NS)
    tdr = np.empty(_N)
    wt = np.empty(_NW)

    for k in range(k0, k1):
        t = t0 + k * ts_inner
        a_l = lower_frame_at(t, t_settle, w_grid, a_grid, dt_w, i_w, w)
        frame = y[:State.SIZE]
        cylinder_displacements(frame, w, pm, z)
        # the plant's rates at the sample: the upper frame's accelerometer reads them, and
        # they are the first stage's (the spools have not moved yet)
        for i in range(4):
            xv0[i] = spool[2 * i]
        plant_derivatives(y, xv0, w, mode, pm, pc, ph, pb, f0, aux)
        if mode == 0:
            if k % ipo == 0:  # the outer banks read every channel
                truth_3dof(y, z, a_l, f0[State.V_BZ], pc, pm, ctl.truth)
            else:  # the pressure bank alone
                for i in range(8):
                    ctl.truth[_I0 + i] = y[Plant.CYL + i]
            if _tick(k, k // ipo - tick0 if k % ipo == 0 else 0, k - k0, opt, ts_inner, pc,
                     pm, sensing, ctl, est_step, law_step):
                break  # paused before sample k's force loop: the caller resumes at k

        logging = t >= -1e-12 and (k % log_every) == 0
        # within 10 mm of an end stop, or reaching that within this sample, the nearly
        # empty chamber and the stop's contact make the plant far stiffer, and switch it
        # within a step: finer steps, each with a fresh Jacobian (a stale one would meet
        # the stop's stiffness explicitly)
        cylinder_velocities(frame, w, pm, zd4)
        near_stop = False
        for i in range(4):
            if abs(z[i]) + abs(zd4[i]) * ts_inner > mid - 0.01:
                near_stop = True
        # (at 2 ms steps throughout, violent impacts at 2 m/s on the forest track went
        # numerically through the stops)
        n_loc = n_sub * STOP_REFINE if near_stop else n_sub
        h_loc = ts_inner / n_loc
        vst = plant.vstep_fine if near_stop else plant.vstep
        row_i = -1  # the log row of this sample, its rates still to be set
        for j in range(n_loc):
            tj = t + j * h_loc  # w holds the disturbance at tj: the sample's, then w1's
            for i in range(4):
                xv0[i] = spool[2 * i]
                xv1[i], xvd1[i] = valve_advance(xv0[i], spool[2 * i + 1], u[i], vst, ph)
            lower_frame_at(tj + h_loc, t_settle, w_grid, a_grid, dt_w, i_w, w1)
            if j > 0:
                plant_derivatives(y, xv0, w, mode, pm, pc, ph, pb, f0, aux)
            if j == 0 and logging and n_log < log.shape[0]:
                row_i = n_log
                row = log[n_log]
                row[Log.T] = t
                for i in range(State.SIZE):
                    row[Log.FRAME + i] = y[i]
                    row[Log.DFRAME + i] = f0[i]  # replaced by the trajectory's after the step
                for i in range(Dist.SIZE):
                    row[Log.W + i] = w[i]
                row[Log.A_L] = a_l if t > 0.0 else 0.0
                for i in range(4):
                    o = Plant.CYL + 2 * i
                    row[Log.X + i] = aux[Aux.X, i]
                    row[Log.F + i] = aux[Aux.FORCE, i]
                    row[Log.F_REF + i] = f_ref[i]
                    row[Log.U + i] = u[i]
                    row[Log.PA + i] = y[o]
                    row[Log.PB + i] = y[o + 1]
                    row[Log.Q_A + i] = aux[Aux.Q_A, i]
                    row[Log.Q_SUP + i] = aux[Aux.Q_PA, i] + aux[Aux.Q_PB, i]
                if log_est:
                    for i in range(Est.SIZE):
                        row[Log.SIZE + i] = ctl.est[i]
                n_log += 1
            if (j == 0 and (k % jac_every) == 0) or near_stop or integ.mat_h[0] != h_loc:
                for i in range(4):
                    forces4[i] = aux[Aux.FORCE, i]
                _jacobian(y, xv0, w, mode, pm, pc, ph, pb, f0, forces4, yt, ft, aux_log, fw4,
                          df8, jac, wt, jw)
                integ.mat_h[0] = h_loc
                iteration_matrix(jac, h_loc, mat, piv, _N)
            # ROS2's time-derivative term gamma h f_t: the plant depends on time through
            # the lower frame's motion w(t) and the moving spools x_v(t). Added to the
            # first stage and taken off the second (the autonomised system's iteration
            # matrix); without it the stiff pressure rows are only first-order accurate.
            # The rates are those over the step, (w(t + h) - w(t)) / h and likewise x_v.
            for i in range(_N):
                acc = 0.0
                for c in range(_NW):
                    acc += jw[i, c] * (w1[c] - w[c])
                tdr[i] = _GAMMA * acc
            if mode == 0:
                # the port flows are linear in x_v on either side of zero, so
                # d P_A' / d x_v = beta / V_A q_a / x_v (and likewise for B)
                for i in range(4):
                    o = Plant.CYL + 2 * i
                    if abs(xv0[i]) > 1e-12:
                        v_a, v_b = working_volumes(aux[Aux.X, i], pc)
                        rate = _GAMMA * (xv1[i] - xv0[i]) / xv0[i] * pc[Cyl.BETA]
                        tdr[o] += rate * aux[Aux.Q_A, i] / v_a
                        tdr[o + 1] += rate * aux[Aux.Q_B, i] / v_b
            ros2_first(mat, piv, f0, tdr, h_loc, y, k1v, yt, _N)
            plant_derivatives(yt, xv1, w1, mode, pm, pc, ph, pb, f1, aux_log)
            ros2_second(mat, piv, f1, k1v, tdr, h_loc, y, k2v, _N)
            _project(y, pc)
            # the logged rates of the frame are the trajectory's own: the derivative at t of
            # the parabola through the states of the steps either side of it (second order
            # in the steps, exact for a quadratic), not f(t, y(t)) (see ``log`` above)
            h_prev = integ.slope[_NS]
            if row_i >= 0 and h_prev > 0.0:
                row = log[row_i]
                for i in range(_NS):
                    s_next = 1.5 * k1v[i] + 0.5 * k2v[i]  # (y(t + h) - y(t)) / h
                    row[Log.DFRAME + i] = ((h_prev * s_next + h_loc * integ.slope[i])
                                           / (h_prev + h_loc))
            row_i = -1
            for i in range(_NS):
                integ.slope[i] = 1.5 * k1v[i] + 0.5 * k2v[i]
            integ.slope[_NS] = h_loc
            for i in range(4):
                spool[2 * i] = xv1[i]
                spool[2 * i + 1] = xvd1[i]
            for i in range(_NW):
                w[i] = w1[i]
    return n_log
