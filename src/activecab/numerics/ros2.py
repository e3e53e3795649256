"""The two-stage Rosenbrock method ROS2 (Verwer, Spee, Blom & Hundsdorfer, SIAM J. Sci.
Comput. 20, 1999): the one ROS2 of the package.

For y' = f(t, y) with W = I - gamma h J (J any approximation of df/dy, gamma =
1 + 1/sqrt(2)) and the time-derivative term d = gamma h f_t (zero for an autonomous
system),

    W k1 = f(t, y) + d,
    W k2 = f(t + h, y + h k1) - 2 k1 - d,
    y(t + h) = y + h (3 k1 + k2) / 2.

L-stable and second order with *any* J, so a Jacobian can be kept over many steps. A
step is :func:`iteration_matrix` (when J or h changes: it inverts W, once), :func:`ros2_first`
(gives the second stage's argument), the caller's evaluation of f there, then
:func:`ros2_second`; each stage's solve is then the product with W^-1 (on the cascade's
16 states 0.10 instead of 0.31 us per solve; W is refreshed every 50 steps, and every step
near the end stops, where the inversion's 1.8 us replace the factorisation's 1.2 us). The caller owns the right-hand side, the Jacobian and every
scratch array: nothing is allocated. The two stages are inlined into their callers (a call would count the
references of its eight arrays, which costs the compiled loop about a tenth of its speed).
"""

from __future__ import annotations

import math

from numba import njit

from activecab.numerics.linalg import invert, matvec

__all__ = ["GAMMA", "iteration_matrix", "ros2_first", "ros2_second"]

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


@njit(cache=True)
def iteration_matrix(jac, h, mat, piv, n):
    """W^-1 for W = I - gamma h J, into ``mat`` (``piv`` is scratch).

    Parameters
    ----------
    jac : ndarray, shape (n, n)
        The Jacobian (any approximation).
    h : float
        Step (s).
    mat : ndarray, shape (n, n)
        Receives W^-1.
    piv : ndarray, shape (n,)
        Scratch (the pivots of the inversion).
    n : int
        Size.
    """
    g = GAMMA * h
    for r in range(n):
        for c in range(n):
            mat[r, c] = -g * jac[r, c]
        mat[r, r] += 1.0
    invert(mat, piv, n)


@njit(cache=True, inline="always")
def ros2_first(mat, piv, f0, d, h, y, k1, yt, n):
    """First stage: ``k1`` = W^-1 (f0 + d), and ``yt`` = y + h k1.

    Parameters
    ----------
    mat, piv : ndarray
        W^-1 from :func:`iteration_matrix`, and its scratch (unused here).
    f0 : ndarray, shape (n,)
        f(t, y).
    d : ndarray, shape (n,)
        The time-derivative term gamma h f_t (zeros for an autonomous system).
    h : float
        Step (s).
    y : ndarray, shape (n,)
        State at t.
    k1, yt : ndarray, shape (n,)
        Receive the first stage and the second stage's argument.
    n : int
        Size.
    """
    for i in range(n):
        yt[i] = f0[i] + d[i]
    matvec(mat, yt, k1, n)
    for i in range(n):
        yt[i] = y[i] + h * k1[i]


@njit(cache=True, inline="always")
def ros2_second(mat, piv, f1, k1, d, h, y, k2, n):
    """Second stage from f1 = f(t + h, yt); advances ``y`` to t + h in place.

    Parameters
    ----------
    mat, piv : ndarray
        W^-1 as in :func:`ros2_first`.
    f1 : ndarray, shape (n,)
        f at the second stage's argument; overwritten (scratch).
    k1 : ndarray, shape (n,)
        The first stage.
    d : ndarray, shape (n,)
        The time-derivative term of :func:`ros2_first`.
    h : float
        Step (s).
    y : ndarray, shape (n,)
        State, advanced in place.
    k2 : ndarray, shape (n,)
        Receives the second stage.
    n : int
        Size.
    """
    for i in range(n):
        f1[i] = f1[i] - 2.0 * k1[i] - d[i]
    matvec(mat, f1, k2, n)
    for i in range(n):
        y[i] += h * (1.5 * k1[i] + 0.5 * k2[i])
