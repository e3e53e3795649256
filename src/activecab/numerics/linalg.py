"""Small dense linear algebra for compiled kernels: in place, allocation-free.

LU factorisation with partial pivoting and the matching solve, and the inverse by
Gauss-Jordan elimination with partial pivoting, in place: the iteration matrices of the
Rosenbrock integrators (:mod:`activecab.numerics.ros2`) are inverted once per refresh, so
that each of their many solves is a matrix-vector product (:func:`matvec`).
"""

from __future__ import annotations

from numba import njit

__all__ = ["lu_factor", "lu_solve", "invert", "matvec"]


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


@njit(cache=True, inline="always")
def _pivot(w, piv, i, n):
    """Partial pivoting at column i: the row r >= i of the largest |w[r, i]| is swapped
    into row i, and r recorded in ``piv[i]``."""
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
        _pivot(w, piv, i, n)
        for r in range(i + 1, n):
            w[r, i] /= w[i, i]
            for j in range(i + 1, n):
                w[r, j] -= w[r, i] * w[i, j]


@njit(cache=True)
def invert(w, piv, n):
    """Invert ``w`` in place: Gauss-Jordan elimination with partial (row) pivoting.

    Column k is eliminated from every other row after the largest |w[r, k]|, r >= k, is
    swapped into row k; the row swaps, recorded in ``piv``, are undone at the end as the
    same swaps of the columns, in reverse order (Press et al., Numerical Recipes, 2.1).
    About n^3 multiply-adds, three times a factorisation's (1.8 against 1.2 us at n = 16);
    a solve with the inverse (:func:`matvec`, n^2 on contiguous rows) then costs a third
    of :func:`lu_solve` (0.10 against 0.31 us).

    Parameters
    ----------
    w : ndarray, shape (n, n)
        Overwritten with its inverse.
    piv : ndarray, shape (n,)
        Receives the row pivots (scratch).
    n : int
        Order.
    """
    for k in range(n):
        _pivot(w, piv, k, n)
        inv = 1.0 / w[k, k]
        w[k, k] = 1.0
        for j in range(n):
            w[k, j] *= inv
        for r in range(n):
            if r != k:
                f = w[r, k]
                if f != 0.0:
                    w[r, k] = 0.0
                    for j in range(n):
                        w[r, j] -= f * w[k, j]
    for k in range(n - 1, -1, -1):
        p = int(piv[k])
        if p != k:
            for r in range(n):
                t = w[r, k]
                w[r, k] = w[r, p]
                w[r, p] = t


@njit(cache=True, inline="always")
def matvec(a, x, out, n):
    """``out = a @ x`` for an (n, n) ``a``, without allocating (``out`` is not ``x``).

    Parameters
    ----------
    a : ndarray, shape (n, n)
    x : ndarray, shape (n,)
    out : ndarray, shape (n,)
        Receives the product.
    n : int
        Order.
    """
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += a[i, j] * x[j]
        out[i] = s
