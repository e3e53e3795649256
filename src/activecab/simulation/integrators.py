"""Fixed-step integrators for the compiled simulation loops.

:func:`rk4_frame_step` advances the nonlinear 3-DOF model of
:func:`activecab.mechanics.frame.frame_derivatives` by one classical Runge-Kutta step with
the cylinder forces held (zero-order hold of the controller) and the lower-frame
disturbance given at the start, middle and end of the step. It allocates nothing: the
caller passes a (5, 8) scratch array.
"""

from __future__ import annotations

from numba import njit

from activecab.mechanics.frame import frame_derivatives

__all__ = ["rk4_frame_step"]


@njit(cache=True)
def rk4_frame_step(x, F, w0, wm, w1, p, h, work, out):
    """One RK4 step of the frame model, written into ``out`` (may be ``x`` itself).

    Parameters
    ----------
    x : ndarray, shape (8,)
        State at t (:class:`activecab.mechanics.frame.State`).
    F : ndarray, shape (4,)
        Cylinder forces (N), held over the step.
    w0, wm, w1 : ndarray, shape (6,)
        Lower-frame disturbance at t, t + h/2 and t + h.
    p : ndarray
        Mechanical parameters (:func:`activecab.params.flat.mechanics_array`).
    h : float
        Step (s).
    work : ndarray, shape (5, 8)
        Scratch space.
    out : ndarray, shape (8,)
        Receives the state at t + h.
    """
    k1, k2, k3, k4, tmp = work[0], work[1], work[2], work[3], work[4]
    n = x.size
    frame_derivatives(x, F, w0, p, k1)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * h * k1[i]
    frame_derivatives(tmp, F, wm, p, k2)
    for i in range(n):
        tmp[i] = x[i] + 0.5 * h * k2[i]
    frame_derivatives(tmp, F, wm, p, k3)
    for i in range(n):
        tmp[i] = x[i] + h * k3[i]
    frame_derivatives(tmp, F, w1, p, k4)
    for i in range(n):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return out
