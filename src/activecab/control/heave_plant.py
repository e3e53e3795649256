"""The heave plant the outer loop acts on in the integrated cascade (ch. 4-6), as
python-control objects: the cylinder in relative coordinates with the valve
(:func:`heave_plant`), sampled with its force loop and sensors (:func:`inner_loop`),
and lifted to the outer sample time (:func:`lifted_plant`); see
:mod:`activecab.control.heave_loop` for the equations and the closed loops built on
them. The heave design on the cascade (:func:`activecab.control.design.
robust_pole_radius`) designs on :func:`lifted_plant`.
"""

from __future__ import annotations

import math

import control
import numpy as np
from scipy.linalg import expm

from activecab.control.modal import modal_designs
from activecab.hydraulics.linear import linearize, operating_point
from activecab.params.schema import ParameterSet

__all__ = ["heave_plant", "inner_loop", "force_loop_blocks", "upsample", "phase_average_hold", "ss_response",
           "lifted_plant", "mode_mount"]


def mode_mount(params: ParameterSet, mode: str) -> tuple[float, float, float]:
    """Mass, stiffness and damping one cylinder carries in a mode's pattern (kg, N/m, N s/m).

    Heave: a quarter of the suspended mass, no stiffness (the rods leave heave free).
    Roll (pitch): the corner mass I / (4 l^2) of :func:`activecab.control.modal.
    modal_masses` and the bushings' torsional k and d as the same per cylinder, k / (4
    l^2), l half the joints' track (wheelbase): a torque T moves the pattern's four forces
    T / (4 l), a relative angle q the strokes l q. The tipping stiffness is left out (the
    outer loop's feedback linearisation cancels it).

    Parameters
    ----------
    params : ParameterSet
    mode : {"heave", "roll", "pitch"}
    """
    from activecab.control.modal import modal_masses

    mass = modal_masses(params)[mode]
    if mode == "heave":
        return mass, 0.0, 0.0
    geo = params.geometry
    half = 0.5 * (geo.l_width if mode == "roll" else geo.l_length)
    k, d = params.bushings.of_axis(mode)
    return mass, k / (4.0 * half**2), d / (4.0 * half**2)


def heave_plant(params: ParameterSet, friction: bool = True,
                mode: str = "heave", x: float | None = None) -> control.StateSpace:
    """The continuous heave pattern of one cylinder (module docstring): (U, a_l) -> (F, z_r, a_u).

    States (z_r, v_r, P_L, u_v, u_v'), deviations from rest; U and u_v in V, F in N. With
    ``mode`` roll or pitch, the same cylinder in that pattern: its corner mass and the
    bushings' share (:func:`mode_mount`), m v_r' = A_A P_L - (d + d_b) v_r - k_b z_r -
    m a_l, a_l the lower frame's acceleration along the cylinder.

    Parameters
    ----------
    params : ParameterSet
        Hydraulics (5.37-5.38 at the quarter load, mid-stroke) and valve (5.6).
    friction : bool
        Keep the seals' viscous friction ``hydraulics.viscous_friction`` (eq. 5.5).
    mode : {"heave", "roll", "pitch"}
    x : float, optional
        Piston position of the linearisation (m from retracted); default mid-stroke.
    """
    import dataclasses

    m_q, k_b, d_b = mode_mount(params, mode)
    point = operating_point(params, mass=params.mass / 4.0, x=x)
    lin = linearize(params, dataclasses.replace(point, mass=m_q))
    hy = params.hydraulics
    d = (hy.viscous_friction if friction else 0.0) + d_b
    a_aa = hy.A_A
    a21, a22 = lin.A[1, 0], lin.A[1, 1]
    b2 = lin.B[1, 0]
    w = 2.0 * math.pi * hy.valve_freq_hz
    z = hy.valve_zeta
    A = np.array([[0.0, 1.0, 0.0, 0.0, 0.0],
                  [-k_b / m_q, -d / m_q, a_aa / m_q, 0.0, 0.0],
                  [0.0, a21, a22, b2, 0.0],
                  [0.0, 0.0, 0.0, 0.0, 1.0],
                  [0.0, 0.0, 0.0, -w * w, -2.0 * z * w]])
    B = np.array([[0.0, 0.0], [0.0, -1.0], [0.0, 0.0], [0.0, 0.0], [w * w, 0.0]])
    C = np.array([[0.0, 0.0, a_aa, 0.0, 0.0],
                  [1.0, 0.0, 0.0, 0.0, 0.0],
                  [-k_b / m_q, -d / m_q, a_aa / m_q, 0.0, 0.0]])
    D = np.zeros((3, 2))
    return control.ss(A, B, C, D, inputs=["U", "a_l"], outputs=["F", "z_r", "a_u"],
                      states=["z_r", "v_r", "P_L", "u_v", "u_v_dot"], name="heave_plant")

def _sample(sys: control.StateSpace, ts: float) -> control.StateSpace:
    """Sample ``sys`` at ``ts``: zero-order hold on input 0 (the held command), first-order
    (triangle) hold on input 1 (a_l, continuous), as ``scipy.signal.cont2discrete``'s
    ``foh``, so the disturbance is not delayed by half a sample.
    """
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    # zero-order hold for U
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n] = A * ts, B[:, 0] * ts
    E = expm(M)
    Ad, bu = E[:n, :n], E[:n, n]
    # first-order hold for a_l: x+ = Ad x + G0 w_k + G1 (w_{k+1} - w_k)
    M2 = np.zeros((n + 2, n + 2))
    M2[:n, :n], M2[:n, n] = A * ts, B[:, 1] * ts
    M2[n, n + 1] = 1.0
    E2 = expm(M2)
    g0, g1 = E2[:n, n], E2[:n, n + 1]
    # in the state xi = x - g1 w: xi+ = Ad xi + (g0 - g1 + Ad g1) w, y = C xi + (D + C g1) w
    bw = g0 + Ad @ g1 - g1
    Cd = C
    Dd = np.column_stack([D[:, 0], D[:, 1] + C @ g1])
    Bd = np.column_stack([bu, bw])
    return control.ss(Ad, Bd, Cd, Dd, ts, inputs=sys.input_labels,
                      outputs=sys.output_labels, name=f"{sys.name}_d")

def _sensor(pole_hz: float, ts: float, name: str) -> control.TransferFunction:
    """The discrete first-order sensor low-pass of :mod:`activecab.sensors.models`."""
    a = math.exp(-2.0 * math.pi * pole_hz * ts)
    return control.tf([1.0 - a, 0.0], [1.0, -a], ts, inputs="u", outputs="y", name=name)

def inner_loop(params: ParameterSet, force_loop: str = "imc",
               friction: bool = True, mode: str = "heave") -> control.StateSpace:
    """The 500 Hz force loop of the heave pattern, closed: (F_ref, a_l) -> (F, z_r, a_u).

    Parameters
    ----------
    params : ParameterSet
        Plant, sensors (``sensors.pressure_bandwidth_hz``) and the heave IMC design
        (:func:`activecab.control.force.default_lambda`).
    force_loop : {"imc", "ideal"}
        ``"imc"``: the sampled plant under the heave IMC of 5.6; ``"ideal"``: the design
        assumption F = F_ref on the mass alone (no friction, no oil column).
    friction : bool
        Keep the seals' viscous friction (eq. 5.5).
    mode : {"heave", "roll", "pitch"}
        The pattern (:func:`heave_plant`), under that mode's IMC
        (:func:`activecab.control.modal.modal_designs`); ``"ideal"`` is heave's only.
    """
    ts = params.control.inner_ts
    if force_loop == "ideal":
        m_q = params.mass / 4.0
        # z_r'' = F / m_q - a_l; a_u = F / m_q
        sysc = control.ss([[0.0, 1.0], [0.0, 0.0]], [[0.0, 0.0], [1.0 / m_q, -1.0]],
                          [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]],
                          [[1.0, 0.0], [0.0, 0.0], [1.0 / m_q, 0.0]],
                          inputs=["F_ref", "a_l"], outputs=["F", "z_r", "a_u"],
                          name="ideal_actuator")
        return _sample(sysc, ts)
    if force_loop != "imc":
        raise ValueError(f"force_loop must be 'imc' or 'ideal', not {force_loop!r}")
    plant, c_eq, p_sensor = force_loop_blocks(params, mode, friction)
    c_eq = control.ss(c_eq.A, c_eq.B, c_eq.C, c_eq.D, ts, inputs="e", outputs="U",
                      name="imc")
    p_sensor = control.tf(p_sensor.num, p_sensor.den, ts, inputs="F", outputs="F_m",
                          name="pressure_sensor")
    err = control.summing_junction(inputs=["F_ref", "-F_m"], output="e", dt=ts,
                                   name="error")
    return control.interconnect([plant, c_eq, p_sensor, err], inplist=["F_ref", "a_l"],
                                outlist=["F", "z_r", "a_u"], dt=ts, name="inner_loop")

def force_loop_blocks(params: ParameterSet, mode: str = "heave", friction: bool = True,
                      x: float | None = None):
    """The 500 Hz force loop's three blocks: sampled cylinder, IMC, pressure sensor.

    The cylinder of :func:`heave_plant` (``mode``, ``friction``, linearised at ``x``)
    sampled at ``control.inner_ts`` (:func:`_sample`); the IMC of that mode
    (:func:`activecab.control.modal.modal_designs`) as one controller, U = Gc / (1 - Gc
    Gp) e; the pressure sensors' discrete low-pass. :func:`inner_loop` closes them,
    :func:`activecab.control.heave_loop.force_loop_gain` breaks them at the valve.

    Parameters
    ----------
    params : ParameterSet
    mode : {"heave", "roll", "pitch"}
    friction : bool
    x : float, optional
        Piston position of the linearisation (m from retracted); default mid-stroke.

    Returns
    -------
    plant : control.StateSpace
        (U, a_l) -> (F, z_r, a_u).
    imc : control.StateSpace
        e -> U.
    sensor : control.TransferFunction
        F -> F_m.
    """
    ts = params.control.inner_ts
    plant = _sample(heave_plant(params, friction, mode, x), ts)
    imc = modal_designs(params)[("heave", "roll", "pitch").index(mode)]
    c_eq = control.ss(control.feedback(imc.gc_d, imc.gp_d, sign=+1))
    sens = params.sensors
    sensor = _sensor(sens.pressure_bandwidth_hz if sens.enabled else math.inf, ts,
                     "pressure_sensor")
    return plant, c_eq, sensor


def upsample(sys: control.TransferFunction, n: int) -> control.TransferFunction:
    """G(z) at ``dt`` as G(z^n) at ``dt / n``: a block run at the slow rate, seen by the
    fundamental of a signal at the fast rate.

    Parameters
    ----------
    sys : control.TransferFunction
        Discrete SISO system.
    n : int
        Rate ratio.
    """
    def spread(p):
        p = np.atleast_1d(np.asarray(p, float))
        out = np.zeros((p.size - 1) * n + 1)
        out[::n] = p
        return out
    num = np.asarray(sys.num[0][0], float)
    den = np.asarray(sys.den[0][0], float)
    # equal lengths so that the relative degree (delay) is kept
    k = max(num.size, den.size)
    num = np.concatenate([np.zeros(k - num.size), num])
    den = np.concatenate([np.zeros(k - den.size), den])
    num, den = spread(num), spread(den)
    while den[0] == 0.0:
        if num[0] != 0.0:
            raise ValueError("improper system")
        num, den = num[1:], den[1:]
    return control.tf(num, den, sys.dt / n)

def phase_average_hold(n: int, dt: float) -> control.TransferFunction:
    """Sampling every ``n`` samples then holding, averaged over the n phases (dt = fast rate).

    (1 + z^-1 + ... + z^-(n-1)) / n: the fundamental's response of a sampler and
    zero-order hold at n dt (aliases left out).

    Parameters
    ----------
    n : int
        Rate ratio.
    dt : float
        The fast sample time (s).
    """
    return control.tf(np.ones(n) / n, np.concatenate([[1.0], np.zeros(n - 1)]), dt)

def _lift(inner: control.StateSpace, n: int) -> control.StateSpace:
    """The inner loop's input 0 held for n samples, outputs read every n: (A^n, sum A^j B)."""
    A, B, C, D = (np.asarray(m, float) for m in (inner.A, inner.B, inner.C, inner.D))
    An = np.linalg.matrix_power(A, n)
    Bn = sum(np.linalg.matrix_power(A, j) for j in range(n)) @ B[:, :1]
    return control.ss(An, Bn, C, D[:, :1], inner.dt * n)

def ss_response(sys: control.StateSpace, z) -> np.ndarray:
    """Frequency response C (z I - A)^-1 B + D of a SISO state-space model at the points z.

    The same values as ``sys(z)``, by one batched solve instead of python-control's
    point-by-point evaluation (which dominates the cascade design's cost otherwise).

    Parameters
    ----------
    sys : control.StateSpace
        A single-input, single-output model.
    z : array_like of complex
        Evaluation points (z = exp(j w T_s) for a discrete model, s = j w for a continuous
        one).
    """
    z = np.atleast_1d(np.asarray(z, complex))
    A, B, C, D = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    n = A.shape[0]
    rhs = np.broadcast_to(B.astype(complex), (z.size, n, 1))
    x = np.linalg.solve(z[:, None, None] * np.eye(n) - A, rhs)
    return (C @ x)[:, 0, 0] + D[0, 0]

def lifted_plant(params: ParameterSet) -> control.StateSpace:
    """The exact 50 Hz plant of the heave sPID: U_z (N, held) -> z_r (m) at the outer samples.

    The 500 Hz closed force loop of :func:`inner_loop` (IMC, cylinder, valve, friction),
    its reference U_z / 4 per cylinder held for ``outer_ts``, read every ``outer_ts``.

    Parameters
    ----------
    params : ParameterSet
    """
    ctl = params.control
    n = int(round(ctl.outer_ts / ctl.inner_ts))
    lifted = _lift(inner_loop(params), n)
    return control.ss(lifted.A, lifted.B / 4.0, lifted.C[1:2], lifted.D[1:2] / 4.0,
                      lifted.dt)
