"""The classical fourth-order Runge-Kutta step: the one RK4 of the package.

For y' = f(t, y): k1 = f(t, y), k2 = f(t + h/2, y + h/2 k1), k3 = f(t + h/2, y + h/2 k2),
k4 = f(t + h, y + h k3), y(t + h) = y + h/6 (k1 + 2 k2 + 2 k3 + k4). The caller evaluates
f (it owns the model and its inputs); :func:`rk4_point` gives each stage's argument and
:func:`rk4_combine` the step. Nothing is allocated.
"""

from __future__ import annotations

from numba import njit

__all__ = ["rk4_point", "rk4_combine"]


@njit(cache=True)
def rk4_point(y, k, c, h, out):
    """A stage's argument, ``out`` = y + c h k (c = 1/2 for k2 and k3, 1 for k4).

    Parameters
    ----------
    y, k : ndarray, shape (n,)
        State at t and the previous stage.
    c : float
        Stage fraction of the step.
    h : float
        Step (s).
    out : ndarray, shape (n,)
        Receives the argument.
    """
    for i in range(y.size):
        out[i] = y[i] + c * h * k[i]


@njit(cache=True)
def rk4_combine(y, k1, k2, k3, k4, h, out):
    """The step, ``out`` = y + h/6 (k1 + 2 k2 + 2 k3 + k4) (``out`` may be ``y``).

    Parameters
    ----------
    y : ndarray, shape (n,)
        State at t.
    k1, k2, k3, k4 : ndarray, shape (n,)
        The four stages.
    h : float
        Step (s).
    out : ndarray, shape (n,)
        Receives the state at t + h.
    """
    for i in range(y.size):
        out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
