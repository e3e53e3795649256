"""Small dense linear algebra for compiled kernels: in place, allocation-free.

LU factorisation with partial pivoting and the matching solve, for the iteration matrices
of the Rosenbrock integrators (:mod:`activecab.hydraulics.single`,
:mod:`activecab.simulation.kernel`).
"""

from __future__ import annotations

from numba import njit

__all__ = ["lu_factor", "lu_solve"]


@njit(cache=True)
def lu_solve(w, piv, b, n):
    """Solve w z = b in place (b <- z) with a factorisation from :func:`lu_factor`.

    Parameters
    ----------
    w : ndarray, shape (n, n)
        The factors from :func:`lu_factor`.
    piv : ndarray, shape (n,)
        The pivots from :func:`lu_factor`.
    b : ndarray, shape (n,)
        Right-hand side, overwritten with the solution.
    n : int
        Order.
    """
    for i in range(n):
        k = int(piv[i])
        t = b[i]
        b[i] = b[k]
        b[k] = t
    for i in range(1, n):  # forward substitution, row by row (contiguous rows)
        s = b[i]
        for j in range(i):
            s -= w[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= w[i, j] * b[j]
        b[i] = s / w[i, i]


@njit(cache=True)
def lu_factor(w, piv, n):
    """LU factorisation of ``w`` with partial pivoting, in place.

    Parameters
    ----------
    w : ndarray, shape (n, n)
        Overwritten with the unit-lower and upper factors.
    piv : ndarray, shape (n,)
        Receives the row pivots.
    n : int
        Order.
    """
    for i in range(n):
        k = i
        big = abs(w[i, i])
        for r in range(i + 1, n):
            if abs(w[r, i]) > big:
                big = abs(w[r, i])
                k = r
        piv[i] = k
        if k != i:
            for j in range(n):
                t = w[i, j]
                w[i, j] = w[k, j]
                w[k, j] = t
        for r in range(i + 1, n):
            w[r, i] /= w[i, i]
            for j in range(i + 1, n):
                w[r, j] -= w[r, i] * w[i, j]
