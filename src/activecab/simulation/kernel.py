"""The compiled multi-rate loop of the cascade (thesis chapters 4-6).

One call of :func:`run_segment` advances the integrated plant
(:func:`~activecab.simulation.plant.plant_derivatives`) through a run of force-loop
samples:

- every ``inner_per_outer`` force-loop samples (50 Hz): the outer-loop sensors are read,
  roll and pitch are estimated, and the outer loops with the allocation
  (:func:`activecab.control.outer.controller_step`) set the four force references, held
  until the next outer sample (zero-order hold); or a caller's controller supplies them;
- every force-loop sample (500 Hz): the pressure sensors give the cylinder forces, and the
  modal force loops (:mod:`activecab.control.modal`: the IMC law of 5.6,
  :func:`activecab.control.force.imc_step`, per heave, roll and pitch pattern, a PI loop
  on the warp) the valve commands, held (and optionally delayed by ``delay`` samples,
  thesis 9.2 item 3);
- between samples the spools move exactly (:func:`activecab.hydraulics.valve.valve_advance`)
  and the rest of the plant is integrated with ``n_sub`` steps of the two-stage
  Rosenbrock method ROS2 (Verwer et al. 1999): L-stable, second order with any Jacobian,
  so the finite-difference Jacobian is refreshed only every ``jac_every`` force-loop
  samples; while a cylinder is within 10 mm of an end stop (or gets there within the
  sample), where the nearly empty chamber and the stop's contact stiffen the plant and
  switch it within a step, the sample takes :data:`STOP_REFINE` times finer steps, each
  with a fresh Jacobian. The oil columns and the pressure-flow feedback of
  nearly full or empty chambers make the plant stiff (eigenvalues to about 2.5e4 1/s),
  beyond an explicit method's reach at affordable steps. The plant depends on time
  through the lower frame's motion and the moving spools; ROS2 carries that as the
  term gamma h f_t, added to the first stage and taken off the second (the iteration
  matrix of the autonomised system). Without it, or with it in one stage only, the stiff
  pressure rows fall to first order and 2 ms steps miss the seat's a_w by up to 14-21 %
  (measured on the forest track); with it they are second order
  (``tests/simulation/test_cascade.py``).

All state lives in the arrays passed in, so segments chain exactly: the command line runs
a long simulation as a sequence of segments (showing progress), and the step-wise API
runs one outer sample at a time with a Python controller. Nothing is allocated in the
loop.
"""

from __future__ import annotations

import math
from enum import IntEnum

import numpy as np
from numba import njit

from activecab.control.force import imc_step
from activecab.control.outer import controller_step
from activecab.hydraulics.cylinder import working_volumes
from activecab.hydraulics.valve import valve_advance
from activecab.linalg import lu_factor, lu_solve
from activecab.mechanics.frame import (Dist, State, cylinder_displacements, cylinder_velocities,
                                       frame_derivatives)
from activecab.mechanics.kinematics import pose_from_strokes
from activecab.params.flat import Cyl, Mech
from activecab.simulation.plant import Aux, Plant, plant_derivatives
from activecab.simulation.sensors import first_outer_sample, sensors_measure

__all__ = ["Log", "Opt", "Work", "run_segment", "controller_tick", "lower_frame_at",
           "OUTER_CHANNELS", "INNER_CHANNELS", "STOP_REFINE"]

_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)
STOP_REFINE = 8  # ROS2 steps per regular step while a cylinder is at (or reaching) a stop
_N = int(Plant.SIZE)
_NW = int(Dist.SIZE)
_NS = int(State.SIZE)
_NAUX = int(Aux.SIZE)
_MODES = np.array([[1.0, 1.0, 1.0, 1.0], [-1.0, 1.0, -1.0, 1.0],
                   [1.0, 1.0, -1.0, -1.0], [1.0, -1.0, -1.0, 1.0]])  # control.modal.MODES


class Log(IntEnum):
    """Columns of the log, one row every ``log_every`` force-loop samples."""

    T = 0            # time (s)
    FRAME = 1        # the eight frame states (mechanics.frame.State)
    DFRAME = 9       # their time derivatives (accelerations in V_BZ, R, P)
    W = 17           # lower-frame disturbance (mechanics.frame.Dist)
    A_L = 23         # lower-frame heave acceleration (m/s^2)
    X = 24           # four cylinder positions from fully retracted (m)
    F = 28           # four cylinder forces on the frame (N)
    F_REF = 32       # four force references (N)
    U = 36           # four valve commands as applied (V)
    PA = 40          # four piston-side pressures (Pa)
    PB = 44          # four rod-side pressures (Pa)
    Q_A = 48         # four flows into A (m^3/s, + extending)
    Q_SUP = 52       # four supply flows P->A + P->B (m^3/s)
    SIZE = 56


class Opt(IntEnum):
    """Integer options of :func:`run_segment`."""

    MODE = 0              # plant mode (simulation.plant.Mode)
    INNER_PER_OUTER = 1   # force-loop samples per outer sample
    N_SUB = 2             # ROS2 steps per force-loop sample
    JAC_EVERY = 3         # force-loop samples between Jacobian refreshes
    DELAY = 4             # force-loop samples of computation delay
    LOG_EVERY = 5         # force-loop samples between log rows
    BUILTIN_OUTER = 6     # 1: the built-in outer loops; 0: references from f_ref_in
    SENSORS = 7           # 1: sensor models; 0: true values
    SIZE = 8


class Work(IntEnum):
    """Layout of the float work array carried between segments."""

    U = 0                 # 4 commands held
    F_REF = 4             # 4 references held
    PHI_HAT = 8           # roll and pitch estimates
    THETA_HAT = 9
    UBUF = 10             # delay ring buffer, 4 x 11
    MEAS = 54             # the last outer-loop measurements (OUTER_CHANNELS)
    XMEAS = 63            # the state estimate built from them (mechanics.frame.State)
    WARP_I = 71           # integral of the warp force error (N s)
    KP_W = 72             # warp loop gains (V/N, V/(N s)), set by the caller
    KI_W = 73
    SPOOL = 74            # spool displacement and velocity of the four valves, 2 each
    MAT_H = 82            # the step the iteration matrix was factored for (s)
    SIZE = 83


OUTER_CHANNELS = 9   # gyro r, p; inclinometer phi, theta; four positions; accelerometer
INNER_CHANNELS = 8   # pressures P_A, P_B of the four cylinders


@njit(cache=True)
def lower_frame_at(t, t_settle, w_grid, a_grid, dt_w, w):
    """Lower-frame disturbance at time ``t`` into ``w``; returns its heave acceleration.

    From t = 0 on, the motion's samples, linearly interpolated. While the suspension
    settles (t < 0) the lower frame rests until -t_settle / 2, then its heave, roll and
    pitch rates ramp linearly from zero to the motion's first rates, arriving at its first
    pose at t = 0: a run starts without a velocity step (which would strike the cabin
    with an impulse no terrain makes).

    Parameters
    ----------
    t : float
        Time (s).
    t_settle : float
        Length of the settling phase before t = 0 (s).
    w_grid : ndarray, shape (M, 6)
        Disturbance (:class:`~activecab.mechanics.frame.Dist`) every ``dt_w`` from t = 0.
    a_grid : ndarray, shape (M,)
        Heave acceleration on the same grid (m/s^2).
    dt_w : float
        Sample time of the grid (s).
    w : ndarray, shape (6,)
        Receives the disturbance.
    """
    n = w_grid.shape[0]
    if t <= 0.0:
        ramp = 0.5 * t_settle
        s = 1.0 if ramp <= 0.0 else max(0.0, 1.0 + t / ramp)  # 0 until -ramp, 1 at t = 0
        for j in range(0, Dist.SIZE, 2):  # (position, rate) pairs
            v0 = w_grid[0, j + 1]
            w[j] = w_grid[0, j] - 0.5 * v0 * ramp * (1.0 - s * s)
            w[j + 1] = v0 * s
        return w_grid[0, Dist.Z_L_DOT] / ramp if ramp > 0.0 and s > 0.0 else 0.0
    s = t / dt_w
    i = int(s)
    if i >= n - 1:
        for j in range(Dist.SIZE):
            w[j] = w_grid[n - 1, j]
        return a_grid[n - 1]
    f = s - i
    for j in range(Dist.SIZE):
        w[j] = w_grid[i, j] + f * (w_grid[i + 1, j] - w_grid[i, j])
    return a_grid[i] + f * (a_grid[i + 1] - a_grid[i])


@njit(cache=True)
def _jacobian(y, xv, w, mode, pm, pc, ph, pb, f0, forces, yt, ft, aux, fw, df, jac, wt, jw):
    """Finite-difference Jacobian of the plant at ``y`` (``f0``, ``forces`` evaluated there).

    The frame columns take one evaluation each. The pressure columns are grouped: a
    cylinder's pressure rates depend on its own pressures only, so all four P_A (then all
    four P_B) are perturbed at once; the frame rows of those columns follow from the
    force each pressure makes (dF/dP_A = A_A, dF/dP_B = -A_B) through the frame's
    response to the cylinder forces. Ten plant evaluations instead of sixteen; six more
    give ``jw``, the derivative with respect to the disturbance (16, 6), for the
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


_SCRATCH = 48


@njit(cache=True)
def _outer_tick(truth_o, opt, pm, pc, ts_outer, ctl, cs, bank_o, st_o, noise_o, incl_alpha,
                f_ref_in, work, scratch):
    """The outer sample of :func:`controller_tick`: measure, estimate, set the references."""
    meas_o = scratch[0:9]
    x_meas = scratch[9:17]
    zm = scratch[17:21]
    f_out = scratch[21:25]
    zero_w = scratch[37:43]
    mid = 0.5 * pc[Cyl.STROKE]
    if opt[Opt.SENSORS] == 1:
        sensors_measure(bank_o, truth_o, st_o, noise_o, meas_o)
        work[Work.PHI_HAT] = (incl_alpha * (work[Work.PHI_HAT] + meas_o[0] * ts_outer)
                              + (1.0 - incl_alpha) * meas_o[2])
        work[Work.THETA_HAT] = (incl_alpha * (work[Work.THETA_HAT] + meas_o[1] * ts_outer)
                                + (1.0 - incl_alpha) * meas_o[3])
    else:
        for i in range(OUTER_CHANNELS):
            meas_o[i] = truth_o[i]
        work[Work.PHI_HAT] = meas_o[2]
        work[Work.THETA_HAT] = meas_o[3]
    for i in range(4):
        zm[i] = meas_o[4 + i] - mid
    z_d, phi_d, theta_d = pose_from_strokes(zm, pm[Mech.X1:Mech.X1 + 4],
                                            pm[Mech.Y1:Mech.Y1 + 4])
    for i in range(_NS):
        x_meas[i] = 0.0
    x_meas[State.Z_E] = z_d
    x_meas[State.PHI] = work[Work.PHI_HAT]
    x_meas[State.THETA] = work[Work.THETA_HAT]
    x_meas[State.R] = meas_o[0]
    x_meas[State.P] = meas_o[1]
    x_meas[State.PHI_D] = phi_d
    x_meas[State.THETA_D] = theta_d
    for i in range(OUTER_CHANNELS):
        work[Work.MEAS + i] = meas_o[i]
    for i in range(_NS):
        work[Work.XMEAS + i] = x_meas[i]
    if opt[Opt.BUILTIN_OUTER] == 1:
        for i in range(_NW):
            zero_w[i] = 0.0
        controller_step(ctl, cs, x_meas, zero_w, meas_o[8] - pm[Mech.G], zm, pm, f_out)
        for i in range(4):
            work[Work.F_REF + i] = f_out[i]
    else:
        for i in range(4):
            work[Work.F_REF + i] = f_ref_in[i]


@njit(cache=True)
def controller_tick(k, truth_o, truth_i, opt, pm, pc, ts_inner, ctl, cs, imc, imc_s, bank_o,
                    st_o, bank_i, st_i, noise_o, noise_i, incl_alpha, f_ref_in, work,
                    scratch):
    """The controllers at force-loop sample ``k``: the new valve commands in ``work``.

    Every ``INNER_PER_OUTER`` samples the outer-loop sensors are read, roll and pitch
    estimated (complementary filter of gyro and inclinometer), and the outer loops with the
    allocation (or the caller's references ``f_ref_in``) set the force references; every
    sample the pressure sensors give the forces and the modal force loops
    (:mod:`activecab.control.modal`) the commands, through the delay buffer. Any plant
    can call it: the compiled loop here and the multibody loop of
    :mod:`activecab.simulation.detailed`.

    Parameters
    ----------
    k : int
        Force-loop sample.
    truth_o : ndarray, shape (9,)
        True values of the outer channels: body rates r, p (rad/s), angles phi, theta
        (rad), four cylinder positions (m), the lower frame's vertical specific force
        (m/s^2).
    truth_i : ndarray, shape (8,)
        True chamber pressures P_A, P_B of the four cylinders (Pa).
    opt : ndarray of int64
        Options (:class:`Opt`).
    pm, pc : ndarray
        Mechanical and cylinder parameters.
    ts_inner : float
        Force-loop sample time (s).
    ctl, cs : ndarray
        Outer-loop coefficients and state.
    imc, imc_s : ndarray
        Modal IMC designs and states.
    bank_o, st_o, bank_i, st_i : ndarray
        Sensor banks and their filter states.
    noise_o, noise_i : ndarray, shape (9,) and (8,)
        Standard-normal draws for the outer bank (used at outer samples) and the pressure
        bank at this sample (:class:`~activecab.simulation.sensors.SensorNoise`).
    incl_alpha : float
        Complementary-filter weight of the integrated gyro.
    f_ref_in : ndarray, shape (4,)
        References of a caller's controller.
    work : ndarray
        Work array (:class:`Work`); receives the commands in ``Work.U``.
    scratch : ndarray, shape (48,)
        Scratch space.
    """
    ipo = opt[Opt.INNER_PER_OUTER]
    delay = opt[Opt.DELAY]
    if k % ipo == 0:
        _outer_tick(truth_o, opt, pm, pc, ts_inner * ipo, ctl, cs, bank_o, st_o, noise_o,
                    incl_alpha, f_ref_in, work, scratch)
    # every sample: the pressures, the modal force loops. Scratch entries by index, not
    # through slices: in this loop a slice's reference count costs more than its use.
    meas_i = scratch[25:33]
    if opt[Opt.SENSORS] == 1:
        sensors_measure(bank_i, truth_i, st_i, noise_i, meas_i)
    else:
        for i in range(INNER_CHANNELS):
            meas_i[i] = truth_i[i]
    f_out, cmd = 21, 33  # scratch offsets of the four measured forces and commands
    for i in range(4):
        scratch[f_out + i] = meas_i[2 * i] * pc[Cyl.A_A] - meas_i[2 * i + 1] * pc[Cyl.A_B]
        scratch[cmd + i] = 0.0
    # modal force control (control.modal): per mode j the error and force along the
    # pattern MODES[j]; IMC for heave, roll, pitch; PI for the warp
    for j in range(4):
        e_j = 0.0
        y_j = 0.0
        for i in range(4):
            e_j += _MODES[j, i] * (work[Work.F_REF + i] - scratch[f_out + i])
            y_j += _MODES[j, i] * scratch[f_out + i]
        e_j *= 0.25
        y_j *= 0.25
        if j < 3:
            u_j = imc_step(imc[j], imc_s[j], y_j + e_j, y_j)
        else:
            work[Work.WARP_I] += e_j * ts_inner
            u_j = work[Work.KP_W] * e_j + work[Work.KI_W] * work[Work.WARP_I]
        for i in range(4):
            scratch[cmd + i] += _MODES[j, i] * u_j
    u_max = imc[0, 3]  # Imc.U_MAX
    slot = k % (delay + 1)
    for i in range(4):
        work[Work.UBUF + 4 * slot + i] = min(max(scratch[cmd + i], -u_max), u_max)
    read = (k - delay) % (delay + 1)
    for i in range(4):
        work[Work.U + i] = work[Work.UBUF + 4 * read + i]


@njit(cache=True)
def run_segment(k0, k1, t0, y, opt, pm, pc, ph, pb, vstep, vstep_fine, w_grid, a_grid, dt_w,
                ts_inner, ctl, cs, imc, imc_s, bank_o, st_o, bank_i, st_i, noise_o, noise_i,
                incl_alpha, f_ref_in, work, mat, piv, jw, log, n_log):
    """Advance the cascade over force-loop samples ``k0 <= k < k1``; returns rows logged.

    Parameters
    ----------
    k0, k1 : int
        Force-loop sample range; sample k is at time ``t0 + k ts_inner``.
    t0 : float
        Time of sample 0 (s): minus the settling phase, during which the lower frame rests,
        then ramps into its first motion (:func:`lower_frame_at`).
    y : ndarray, shape (16,)
        Plant state (:class:`~activecab.simulation.plant.Plant`), advanced in place.
    opt : ndarray of int64
        Options (:class:`Opt`).
    pm, pc, ph, pb : ndarray
        Mechanical, cylinder, valve and baseline parameters (see
        :func:`~activecab.simulation.plant.plant_derivatives`).
    vstep, vstep_fine : ndarray, shape (6,)
        Exact spool step over one ROS2 step, and over one of the finer steps taken while a
        cylinder is at or reaching an end stop (:data:`STOP_REFINE` per regular step)
        (:func:`activecab.hydraulics.valve.valve_step_matrices`).
    w_grid : ndarray, shape (M, 6)
        Lower-frame disturbance sampled every ``dt_w`` from t = 0.
    a_grid : ndarray, shape (M,)
        Lower-frame heave acceleration (m/s^2) on the same grid.
    dt_w : float
        Sample time of the disturbance (s).
    ts_inner : float
        Force-loop sample time (s).
    ctl, cs : ndarray
        Outer-loop coefficients and state (:mod:`activecab.control.outer`).
    imc : ndarray, shape (3, L)
        Packed IMC designs of the heave, roll and pitch modes
        (:func:`activecab.control.modal.modal_designs`).
    imc_s : ndarray, shape (3, n)
        Their states.
    bank_o, st_o : ndarray
        Outer-loop sensor bank (:data:`OUTER_CHANNELS` channels) and filter states.
    bank_i, st_i : ndarray
        Pressure sensor bank (:data:`INNER_CHANNELS` channels) and filter states.
    noise_o, noise_i : ndarray
        The segment's sensor noise (:meth:`~activecab.simulation.sensors.SensorNoise.block`):
        one row per outer sample, one per force-loop sample.
    incl_alpha : float
        Weight of the integrated gyro in the complementary roll/pitch estimate
        (tau / (tau + T_s)).
    f_ref_in : ndarray, shape (4,)
        Force references from a caller's controller (used when ``BUILTIN_OUTER`` is 0).
    work : ndarray
        Held commands, references, estimates and the delay buffer (:class:`Work`).
    mat, piv : ndarray
        Iteration matrix (16, 16) and pivots, kept between refreshes.
    jw : ndarray, shape (16, 6)
        Derivative of the plant with respect to the disturbance, refreshed with the
        Jacobian.
    log : ndarray, shape (R, Log.SIZE)
        Receives the log rows, from row ``n_log`` on.
    n_log : int
        Rows already in ``log``.
    """
    mode = opt[Opt.MODE]
    n_sub = opt[Opt.N_SUB]
    jac_every = opt[Opt.JAC_EVERY]
    log_every = opt[Opt.LOG_EVERY]
    mid = 0.5 * pc[Cyl.STROKE]
    ipo = opt[Opt.INNER_PER_OUTER]
    tick0 = first_outer_sample(k0, ipo)  # the row of noise_o[0]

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
    truth_o = np.empty(OUTER_CHANNELS)
    truth_i = np.empty(INNER_CHANNELS)
    scratch = np.zeros(_SCRATCH)
    u = work[Work.U:Work.U + 4]
    f_ref = work[Work.F_REF:Work.F_REF + 4]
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
        a_l = lower_frame_at(t, -t0, w_grid, a_grid, dt_w, w)
        frame = y[:State.SIZE]
        cylinder_displacements(frame, w, pm, z)
        if mode == 0:
            truth_o[0] = frame[State.R]
            truth_o[1] = frame[State.P]
            truth_o[2] = frame[State.PHI]
            truth_o[3] = frame[State.THETA]
            for i in range(4):
                truth_o[4 + i] = mid + z[i]
            truth_o[8] = a_l + pm[Mech.G]
            for i in range(INNER_CHANNELS):
                truth_i[i] = y[Plant.CYL + i]
            # the outer bank's row exists (and is read) at outer samples only
            row_o = noise_o[k // ipo - tick0] if k % ipo == 0 else noise_i[k - k0]
            controller_tick(k, truth_o, truth_i, opt, pm, pc, ts_inner, ctl, cs, imc, imc_s,
                            bank_o, st_o, bank_i, st_i, row_o, noise_i[k - k0], incl_alpha,
                            f_ref_in, work, scratch)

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
        vst = vstep_fine if near_stop else vstep
        for j in range(n_loc):
            tj = t + j * h_loc  # w holds the disturbance at tj: the sample's, then w1's
            for i in range(4):
                xv0[i] = work[Work.SPOOL + 2 * i]
                xv1[i], xvd1[i] = valve_advance(xv0[i], work[Work.SPOOL + 2 * i + 1], u[i],
                                                vst, ph)
            lower_frame_at(tj + h_loc, -t0, w_grid, a_grid, dt_w, w1)
            plant_derivatives(y, xv0, w, mode, pm, pc, ph, pb, f0, aux)
            if j == 0 and logging and n_log < log.shape[0]:
                row = log[n_log]
                row[Log.T] = t
                for i in range(State.SIZE):
                    row[Log.FRAME + i] = y[i]
                    row[Log.DFRAME + i] = f0[i]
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
                n_log += 1
            if (j == 0 and (k % jac_every) == 0) or near_stop or work[Work.MAT_H] != h_loc:
                for i in range(4):
                    forces4[i] = aux[Aux.FORCE, i]
                _jacobian(y, xv0, w, mode, pm, pc, ph, pb, f0, forces4, yt, ft, aux_log, fw4,
                          df8, jac, wt, jw)
                g = _GAMMA * h_loc
                work[Work.MAT_H] = h_loc
                for r in range(_N):
                    for c in range(_N):
                        mat[r, c] = -g * jac[r, c]
                    mat[r, r] += 1.0
                lu_factor(mat, piv, _N)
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
            for i in range(_N):
                k1v[i] = f0[i] + tdr[i]
            lu_solve(mat, piv, k1v, _N)
            for i in range(_N):
                yt[i] = y[i] + h_loc * k1v[i]
            plant_derivatives(yt, xv1, w1, mode, pm, pc, ph, pb, f1, aux_log)
            for i in range(_N):
                k2v[i] = f1[i] - 2.0 * k1v[i] - tdr[i]
            lu_solve(mat, piv, k2v, _N)
            for i in range(_N):
                y[i] += h_loc * (1.5 * k1v[i] + 0.5 * k2v[i])
            _project(y, pc)
            for i in range(4):
                work[Work.SPOOL + 2 * i] = xv1[i]
                work[Work.SPOOL + 2 * i + 1] = xvd1[i]
            for i in range(_NW):
                w[i] = w1[i]
    return n_log
