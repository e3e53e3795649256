"""Control allocation of the over-actuated suspension (thesis 4.1, eqs. 4.1-4.11).

Four cylinder forces F = [F_1, F_2, F_3, F_4] (1 FL, 2 FR, 3 RL, 4 RR, N, positive pushing
the frames apart) realise the virtual input v = [U_z, U_phi, U_theta] the outer loops ask
for through A_eq F = v (4.1), A_eq of eq. 4.3 (:func:`a_eq`):

    row 1: 1, 1, 1, 1
    row 2: -l_w1 c, l_w2 c, -l_w1 c, l_w2 c              (a21 = a23, a22 = a24)
    row 3:  l_l1 c, l_l1 c, -l_l2 c, -l_l2 c             (a31 = a32, a33 = a34)

with c = cos(phi_delta) cos(theta_delta). Among the solutions the allocation picks the one
of least sum F_i^2 (4.2). Methods (:func:`allocate`):

``"closed_form"``
    the thesis' simplified algorithm (4.6-4.11) with the coefficients c1-c7 derived
    again (see :func:`closed_form_coefficients` for the slips of the print). Compiled:
    :func:`closed_form_kernel` is the allocation-free numba kernel of the simulation loop.
``"pinv"``
    the weighted pseudo-inverse of eq. 4.5: F = W^-1 A^T (A W^-1 A^T)^-1 v minimises
    F^T W F (W = I gives 4.2).
``"qp"``
    a general QP solver (qpsolvers, quadprog) on min F^T W F s.t. A_eq F = v: the reference.
``"constrained"``
    beyond the thesis: per-cylinder force bounds (:func:`force_bounds`, from the supply and
    tank pressures and the areas) and force-rate bounds; when v cannot be met, the closest
    achievable v in a configurable priority order (:func:`allocate_constrained`).

The direction of the null space of A_eq is D = (1, -1, -1, 1) for every geometry (the
columns of A_eq pair up: 1 with 3 in row 2, 1 with 2 in row 3), so the least-norm force is
the one orthogonal to D: this is the first row of A_1 in 4.9, and it holds for
l_w1 != l_w2 and l_l1 != l_l2 too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

from activecab.errors import InputError
from activecab.mechanics.frame import input_matrix
from activecab.params.flat import Mech
from activecab.params.schema import ParameterSet

__all__ = [
    "METHODS",
    "AXES",
    "a_eq",
    "force_bounds",
    "closed_form_coefficients",
    "closed_form",
    "closed_form_kernel",
    "pinv",
    "qp",
    "AllocationResult",
    "allocate_constrained",
    "allocate",
]

METHODS = ("closed_form", "pinv", "qp", "constrained")
AXES = ("heave", "roll", "pitch")
NULL_DIRECTION = np.array([1.0, -1.0, -1.0, 1.0])


def _params(params: ParameterSet | None) -> ParameterSet:
    if params is None:
        from activecab.params import default

        return default("cabin")
    return params


def a_eq(params: ParameterSet | None = None, phi_delta: float = 0.0,
         theta_delta: float = 0.0) -> np.ndarray:
    """The 3x4 input matrix A_eq of eq. 4.3 at the current angle differences.

    Reuses :func:`activecab.mechanics.frame.input_matrix` (the heave row of ones, as the
    thesis allocates axial forces; the outer loop divides U_z by c, see
    :mod:`activecab.control.outer`).

    Parameters
    ----------
    params : ParameterSet, optional
        Geometry (the joint coordinates give the lever arms); default ``default("cabin")``.
    phi_delta, theta_delta : float
        Angle differences between the upper and the lower frame (rad); the torque rows
        carry c = cos(phi_delta) cos(theta_delta).
    """
    return input_matrix(_params(params), phi_delta, theta_delta, project_heave=False)


def force_bounds(params: ParameterSet | None = None,
                 margin: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Per-cylinder force bounds (N) from the supply and tank pressures and the areas.

    F_max = P_s A_A - P_t A_B (piston side at supply, rod side at tank) and
    F_min = P_t A_A - P_s A_B, tightened symmetrically by ``margin`` (a fraction of the
    range F_max - F_min; default ``params.control.alloc_force_margin``).

    Returns
    -------
    f_min, f_max : ndarray, shape (4,)
    """
    params = _params(params)
    h = params.hydraulics
    f_max = h.P_s * h.A_A - h.P_t * h.A_B
    f_min = h.P_t * h.A_A - h.P_s * h.A_B
    m = params.control.alloc_force_margin if margin is None else float(margin)
    if not 0.0 <= m < 0.5:
        raise InputError("margin", margin, "a fraction in [0, 0.5)")
    span = f_max - f_min
    return np.full(4, f_min + m * span), np.full(4, f_max - m * span)


# ---------------------------------------------------------------------------------------
# closed form (4.6-4.11)
# ---------------------------------------------------------------------------------------
@njit(cache=True)
def _coefficients(a21, a22, a31, a33, out):
    """c1..c7 (out[0..6]) of the derived closed form; see closed_form_coefficients."""
    c1 = -a21 * a33 + a22 * a33 - a31 * a22 + a31 * a21
    out[0] = c1
    out[1] = a21 * a33 - 3.0 * a22 * a33 + a31 * a22 + a31 * a21
    out[2] = -3.0 * a21 * a33 + a22 * a33 + a31 * a22 + a31 * a21
    out[3] = a22 * a33 - 3.0 * a31 * a22 + a21 * a33 + a31 * a21
    out[4] = -a22 * a33 + 3.0 * a31 * a21 - a21 * a33 - a31 * a22
    out[5] = 1.0 / (2.0 * (a21 - a22))
    out[6] = 1.0 / (2.0 * (a31 - a33))
    return out


def closed_form_coefficients(params: ParameterSet | None = None, phi_delta: float = 0.0,
                             theta_delta: float = 0.0) -> np.ndarray:
    """The coefficients c1..c7 of eqs. 4.10-4.11, derived again.

    With a = a21 (= a23), b = a22 (= a24), e = a31 (= a32), f = a33 (= a34) of 4.3, the
    equations A_1 F = [0, U_z, U_phi, U_theta] of 4.9 give F_1 + F_3 = (b U_z - U_phi) /
    (b - a), F_1 + F_2 = (U_theta - f U_z) / (e - f) and F_1 + F_4 = F_2 + F_3 = U_z / 2,
    hence

        F_1 = -c2/(4 c1) U_z + c6 U_phi + c7 U_theta
        F_2 =  c3/(4 c1) U_z - c6 U_phi + c7 U_theta
        F_3 =  c4/(4 c1) U_z + c6 U_phi - c7 U_theta
        F_4 =  c5/(4 c1) U_z - c6 U_phi - c7 U_theta

    with c1..c5 as printed *once every a32 is read as a33*, c6 = 1 / (2 (a21 - a22)) as
    printed and c7 = 1 / (2 (a31 - a33)). Slips of the print:

    - c1, c2, c3, c4, c5 and c7 write a32 where a33 (the rear lever arm) belongs: as printed
      c1 = (a32 - a31)(a22 - a21) and the denominator of c7 vanish because a31 = a32
      (4.3), so A_1^-1 would not exist.
    - 4.11 gives F_1 the term -c6 U_phi and F_2, F_4 the term +c6 U_phi, contradicting the
      matrix 4.10 (columns c6, -c6, c6, -c6); 4.10 is right (the left cylinders 1, 3 take
      c6 U_phi < 0 for a positive roll torque, which lifts the right side).

    Checked against the pseudo-inverse in ``tests/control/test_allocation.py``.

    Parameters
    ----------
    params : ParameterSet, optional
        Geometry (the lever arms of A_eq); default ``default("cabin")``.
    phi_delta, theta_delta : float
        Angle differences between the frames (rad), as for :func:`a_eq`.

    Returns
    -------
    ndarray, shape (7,)
        c1..c7.
    """
    a = a_eq(params, phi_delta, theta_delta)
    return _coefficients(a[1, 0], a[1, 1], a[2, 0], a[2, 2], np.empty(7))


@njit(cache=True)
def closed_form_kernel(u_z, u_phi, u_theta, phi_delta, theta_delta, p, out):
    """Least-norm cylinder forces, the closed form of 4.10-4.11 (compiled, no allocation).

    Parameters
    ----------
    u_z, u_phi, u_theta : float
        Virtual input (N, N m, N m).
    phi_delta, theta_delta : float
        Angle differences between the frames (rad).
    p : ndarray
        Mechanical parameters (:func:`activecab.params.flat.mechanics_array`); the joint
        coordinates X1.., Y1.. give the lever arms.
    out : ndarray, shape (4,)
        Receives F_1..F_4 (N).
    """
    c = math.cos(phi_delta) * math.cos(theta_delta)
    a21 = p[Mech.Y1] * c          # -l_w1 c
    a22 = p[Mech.Y1 + 1] * c      # l_w2 c
    a31 = -p[Mech.X1] * c         # l_l1 c
    a33 = -p[Mech.X1 + 2] * c     # -l_l2 c
    c1 = -a21 * a33 + a22 * a33 - a31 * a22 + a31 * a21
    c2 = a21 * a33 - 3.0 * a22 * a33 + a31 * a22 + a31 * a21
    c3 = -3.0 * a21 * a33 + a22 * a33 + a31 * a22 + a31 * a21
    c4 = a22 * a33 - 3.0 * a31 * a22 + a21 * a33 + a31 * a21
    c5 = -a22 * a33 + 3.0 * a31 * a21 - a21 * a33 - a31 * a22
    c6 = 1.0 / (2.0 * (a21 - a22))
    c7 = 1.0 / (2.0 * (a31 - a33))
    k = 1.0 / (4.0 * c1)
    out[0] = -c2 * k * u_z + c6 * u_phi + c7 * u_theta
    out[1] = c3 * k * u_z - c6 * u_phi + c7 * u_theta
    out[2] = c4 * k * u_z + c6 * u_phi - c7 * u_theta
    out[3] = c5 * k * u_z - c6 * u_phi - c7 * u_theta
    return out


def closed_form(v, phi_delta: float = 0.0, theta_delta: float = 0.0,
                params: ParameterSet | None = None) -> np.ndarray:
    """The closed form 4.10-4.11 in plain Python (numpy), for reading and benchmarking.

    Same arithmetic as :func:`closed_form_kernel`.

    Parameters
    ----------
    v : array_like, shape (3,)
        Virtual input [U_z (N), U_phi (N m), U_theta (N m)].
    phi_delta, theta_delta : float
        Angle differences between the frames (rad).
    params : ParameterSet, optional
        Geometry (the lever arms of A_eq); default ``default("cabin")``.
    """
    c1, c2, c3, c4, c5, c6, c7 = closed_form_coefficients(params, phi_delta, theta_delta)
    u_z, u_phi, u_theta = (float(x) for x in v)
    k = 1.0 / (4.0 * c1)
    return np.array([-c2 * k * u_z + c6 * u_phi + c7 * u_theta,
                     c3 * k * u_z - c6 * u_phi + c7 * u_theta,
                     c4 * k * u_z + c6 * u_phi - c7 * u_theta,
                     c5 * k * u_z - c6 * u_phi - c7 * u_theta])


# ---------------------------------------------------------------------------------------
# weighted pseudo-inverse (4.5) and the QP reference
# ---------------------------------------------------------------------------------------
def _weights(W) -> np.ndarray:
    if W is None:
        return np.eye(4)
    W = np.asarray(W, float)
    if W.shape == (4,):
        W = np.diag(W)
    if W.shape != (4, 4) or not np.allclose(W, W.T):
        raise InputError("W", W.shape, "a symmetric 4x4 matrix or 4 positive weights")
    if np.linalg.eigvalsh(W).min() <= 0:
        raise InputError("W", None, "the weighting matrix must be positive definite")
    return W


def pinv(v, phi_delta: float = 0.0, theta_delta: float = 0.0,
         params: ParameterSet | None = None, W=None) -> np.ndarray:
    """Weighted pseudo-inverse allocation (eq. 4.5), minimising F^T W F.

    F = W^-1 A^T (A W^-1 A^T)^-1 v. The thesis prints u = W B^T (B W B^T)^-1 v, which is
    the minimiser of u^T W^-1 u: with the objective of 4.4, W enters inverted (the same for
    W = I, the case of 4.2).

    Parameters
    ----------
    v : array_like, shape (3,)
        Virtual input [U_z (N), U_phi (N m), U_theta (N m)].
    phi_delta, theta_delta : float
        Angle differences between the frames (rad).
    params : ParameterSet, optional
        Geometry (the lever arms of A_eq); default ``default("cabin")``.
    W : array_like (4,) or (4, 4), optional
        Symmetric positive definite weighting of the force norm, or its diagonal; default
        the identity (eq. 4.2).
    """
    A = a_eq(params, phi_delta, theta_delta)
    Winv = np.linalg.inv(_weights(W))
    AW = A @ Winv
    return AW.T @ np.linalg.solve(AW @ A.T, np.asarray(v, float))


def _solve_qp(P, q, A=None, b=None, lb=None, ub=None, G=None, h=None,
              solver: str = "quadprog", fallback=None) -> np.ndarray:
    """qpsolvers' solve_qp; ``fallback`` (a feasible point) if the solver gives up."""
    from qpsolvers import solve_qp

    try:
        x = solve_qp(P, q, G=G, h=h, A=A, b=b, lb=lb, ub=ub, solver=solver)
    except ValueError:  # quadprog: "constraints are inconsistent" at round-off level
        x = None
    if x is None and fallback is not None:
        return np.asarray(fallback, float)
    if x is None:
        raise RuntimeError(f"QP solver {solver!r} found no solution")
    return np.asarray(x, float)


def qp(v, phi_delta: float = 0.0, theta_delta: float = 0.0,
       params: ParameterSet | None = None, W=None, f_min=None, f_max=None,
       solver: str = "quadprog") -> np.ndarray:
    """Reference: min F^T W F s.t. A_eq F = v (and bounds, if given) by a QP solver.

    Parameters
    ----------
    v : array_like, shape (3,)
        Virtual input [U_z (N), U_phi (N m), U_theta (N m)].
    phi_delta, theta_delta : float
        Angle differences between the frames (rad).
    params : ParameterSet, optional
        Geometry (the lever arms of A_eq); default ``default("cabin")``.
    W : array_like (4,) or (4, 4), optional
        Weighting of the force norm (default identity, eq. 4.2).
    f_min, f_max : float or array_like (4,), optional
        Lower and upper force bounds (N), a scalar applying to all four cylinders; no bound
        if omitted.
    solver : str
        qpsolvers back end (``"quadprog"``, ``"clarabel"``, ...).
    """
    A = a_eq(params, phi_delta, theta_delta)
    P = 2.0 * _weights(W)
    lb = None if f_min is None else np.broadcast_to(np.asarray(f_min, float), (4,)).copy()
    ub = None if f_max is None else np.broadcast_to(np.asarray(f_max, float), (4,)).copy()
    return _solve_qp(P, np.zeros(4), A=A, b=np.asarray(v, float), lb=lb, ub=ub,
                     solver=solver)


# ---------------------------------------------------------------------------------------
# constrained allocation with priorities
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class AllocationResult:
    """Result of :func:`allocate_constrained`.

    Attributes
    ----------
    forces : ndarray, shape (4,)
        Cylinder forces F_1..F_4 (N).
    demand, achieved : ndarray, shape (3,)
        Asked and realised virtual input [U_z (N), U_phi (N m), U_theta (N m)].
    lower, upper : ndarray, shape (4,)
        Effective per-cylinder bounds (N): force bounds intersected with the rate bounds.
    active_lower, active_upper : ndarray of bool, shape (4,)
        Which cylinders sit on their lower / upper effective bound.
    rate_limited : ndarray of bool, shape (4,)
        Which of the active bounds come from the force rate rather than the force range.
    feasible : bool
        True when the demand is met within tolerance (the unconstrained optimum, if it
        fits the bounds).
    priority : tuple of str
        The order in which the axes were served.
    mode : str
        ``"lexicographic"`` or ``"weighted"``.
    """

    forces: np.ndarray
    demand: np.ndarray
    achieved: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    active_lower: np.ndarray
    active_upper: np.ndarray
    rate_limited: np.ndarray
    feasible: bool
    priority: tuple[str, ...]
    mode: str
    notes: dict = field(default_factory=dict)

    @property
    def error(self) -> np.ndarray:
        """Demand minus achieved virtual input."""
        return self.demand - self.achieved


def _check_priority(priority) -> tuple[str, ...]:
    pr = tuple(priority)
    if sorted(pr) != sorted(AXES):
        raise InputError("priority", priority, f"a permutation of {', '.join(AXES)}")
    return pr


def allocate_constrained(v, phi_delta: float = 0.0, theta_delta: float = 0.0,
                         params: ParameterSet | None = None, f_min=None, f_max=None,
                         f_prev=None, dt: float | None = None, rate_max=None,
                         priority=("roll", "pitch", "heave"), mode: str = "lexicographic",
                         priority_weights=(1e6, 1e3, 1.0), W=None,
                         solver: str = "quadprog", tol: float = 1e-6) -> AllocationResult:
    """Least-norm allocation within force and force-rate bounds, with priorities.

    Bounds: ``f_min <= F <= f_max`` (default :func:`force_bounds`) and, when ``f_prev`` is
    given, ``|F - f_prev| <= rate_max dt`` (defaults ``params.control.alloc_force_rate_max``
    and ``params.control.outer_ts``). If the unconstrained least-norm forces (4.5) fit, they
    are returned unchanged. Otherwise:

    ``mode="lexicographic"`` (sequential QP)
        for each axis in ``priority`` in turn, minimise (a_k F - v_k)^2 within the bounds
        while keeping what the axes before it achieved (to 1e-9 of the force scale, so
        round-off cannot make the stage infeasible); then, with all three achieved
        values kept, minimise F^T W F. A lower-priority axis never costs a higher one
        anything.
    ``mode="weighted"`` (Härkegård's wls_alloc formulation, solved by a QP)
        minimise sum_k w_k (a_k F - v_k)^2 + eps F^T W F within the bounds, the weights
        ``priority_weights`` taken in the order of ``priority``; eps is 1e-9 of the
        smallest weight.

    The axes are compared in their own units (N, N m); the lever arms are of order 1 m.

    Parameters
    ----------
    v : array_like, shape (3,)
        Demand [U_z (N), U_phi (N m), U_theta (N m)].
    phi_delta, theta_delta : float
        Angle differences between the frames (rad).
    params : ParameterSet, optional
        Geometry and hydraulics; default ``default("cabin")``.
    f_min, f_max : float or array_like (4,), optional
        Force bounds (N); default :func:`force_bounds`.
    f_prev : array_like (4,), optional
        Forces of the previous sample (N); enables the rate bounds.
    dt : float, optional
        Sample time of the rate bound (s).
    rate_max : float, optional
        Force-rate bound (N/s).
    priority : sequence of str
        A permutation of ``("heave", "roll", "pitch")``, most important first.
    mode : {"lexicographic", "weighted"}
    priority_weights : sequence of 3 floats
        Weights of ``mode="weighted"``, in the order of ``priority``.
    W : array_like (4,) or (4, 4), optional
        Weighting of the force norm (default identity, eq. 4.2).
    solver : str
        qpsolvers back end (``"quadprog"``, ``"clarabel"``, ...).
    tol : float
        Relative tolerance of the feasibility and active-bound tests.

    Returns
    -------
    AllocationResult
    """
    params = _params(params)
    pr = _check_priority(priority)
    if mode not in ("lexicographic", "weighted"):
        raise InputError("mode", mode, "'lexicographic' or 'weighted'")
    v = np.asarray(v, float).reshape(3)
    A = a_eq(params, phi_delta, theta_delta)
    Wm = _weights(W)
    d_lo, d_hi = force_bounds(params)
    lo = d_lo if f_min is None else np.broadcast_to(np.asarray(f_min, float), (4,)).copy()
    hi = d_hi if f_max is None else np.broadcast_to(np.asarray(f_max, float), (4,)).copy()
    if np.any(lo > hi):
        raise InputError("f_min", lo.tolist(), f"must not exceed f_max = {hi.tolist()}")
    rate_lo = np.full(4, -np.inf)
    rate_hi = np.full(4, np.inf)
    if f_prev is not None:
        step = (params.control.alloc_force_rate_max if rate_max is None else rate_max) * (
            params.control.outer_ts if dt is None else dt)
        f_prev = np.asarray(f_prev, float).reshape(4)
        rate_lo, rate_hi = f_prev - step, f_prev + step
    lower = np.maximum(lo, rate_lo)
    upper = np.minimum(hi, rate_hi)
    if np.any(lower > upper):  # the rate cannot bring F back into range this step:
        lower = np.minimum(lower, upper)   # the force range wins over the rate bound
        upper = np.maximum(lower, upper)
    scale = max(1.0, float(np.abs(v).max()), float(np.abs(upper).max()))

    F = pinv(v, phi_delta, theta_delta, params, Wm)
    notes: dict = {}
    if np.all(F >= lower - tol * scale) and np.all(F <= upper + tol * scale):
        F = np.clip(F, lower, upper)
        notes["stages"] = 0
    elif mode == "lexicographic":
        idx = [AXES.index(a) for a in pr]
        kept: list[int] = []
        kept_vals: list[float] = []
        reg = 1e-12 * np.eye(4)
        band = 1e-9 * scale  # the achieved values are kept to within this (round-off)

        def keep_rows():
            if not kept:
                return None, None
            rows = np.array([A[j] for j in kept])
            vals = np.array(kept_vals)
            return np.vstack([rows, -rows]), np.concatenate([vals + band, -(vals - band)])

        F = np.clip(F, lower, upper)
        for k in idx:
            a = A[k]
            P = 2.0 * (np.outer(a, a) + reg * float(a @ a))
            G, h = keep_rows()
            F = _solve_qp(P, -2.0 * v[k] * a, G=G, h=h, lb=lower, ub=upper, solver=solver,
                          fallback=F)
            kept.append(k)
            kept_vals.append(float(A[k] @ F))
        G, h = keep_rows()
        F = _solve_qp(2.0 * Wm, np.zeros(4), G=G, h=h, lb=lower, ub=upper, solver=solver,
                      fallback=F)
        notes["stages"] = len(idx) + 1
    else:
        w = np.zeros(3)
        for a_name, wk in zip(pr, priority_weights):
            w[AXES.index(a_name)] = float(wk)
        if np.any(w <= 0):
            raise InputError("priority_weights", priority_weights, "three positive weights")
        eps = 1e-9 * w.min()
        Qv = A.T @ np.diag(w) @ A
        P = 2.0 * (Qv + eps * Wm)
        q = -2.0 * A.T @ (w * v)
        F = _solve_qp(P, q, lb=lower, ub=upper, solver=solver)
        notes["stages"] = 1
    achieved = A @ F
    atol = tol * scale
    act_lo = F <= lower + atol
    act_hi = F >= upper - atol
    rate_limited = (act_lo & (rate_lo >= lo)) | (act_hi & (rate_hi <= hi))
    feasible = bool(np.all(np.abs(achieved - v) <= 1e-6 * max(1.0, float(np.abs(v).max()))))
    return AllocationResult(forces=F, demand=v, achieved=achieved, lower=lower, upper=upper,
                            active_lower=act_lo, active_upper=act_hi,
                            rate_limited=rate_limited, feasible=feasible, priority=pr,
                            mode=mode, notes=notes)


# ---------------------------------------------------------------------------------------
# the public face
# ---------------------------------------------------------------------------------------
def allocate(v, phi_delta=0.0, theta_delta=0.0, params=None, method="closed_form",
             f_min=None, f_max=None):
    """Cylinder forces F_1..F_4 (N) that realise the virtual input ``v``.

    Parameters
    ----------
    v : array_like, shape (3,)
        [U_z (N), U_phi (N m), U_theta (N m)] of eq. 4.1 (body frame).
    phi_delta, theta_delta : float
        Angle differences between the upper and the lower frame (rad), eq. 4.3.
    params : ParameterSet, optional
        Geometry (and, for ``"constrained"``, hydraulics); default ``default("cabin")``.
    method : {"closed_form", "pinv", "qp", "constrained"}
        See the module docstring. All four return the least-norm solution of 4.2 when no
        bound is active.
    f_min, f_max : float or array_like (4,), optional
        Force bounds (N). ``"constrained"`` defaults them to :func:`force_bounds`;
        ``"qp"`` adds them to the QP when given (no priorities); the other methods take
        none.

    Returns
    -------
    ndarray, shape (4,)
        Cylinder forces, cylinders 1 FL, 2 FR, 3 RL, 4 RR. For the active bounds and the
        achieved input use :func:`allocate_constrained`.

    Examples
    --------
    >>> F = allocate([4000.0, 100.0, -50.0])
    >>> round(float(F.sum()), 6)
    4000.0
    """
    if method not in METHODS:
        raise InputError("method", method, f"one of {', '.join(METHODS)}")
    v = np.asarray(v, float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError("v", v.tolist() if v.ndim else float(v),
                         "three finite numbers [U_z, U_phi, U_theta]")
    if (f_min is not None or f_max is not None) and method in ("closed_form", "pinv"):
        raise InputError("method", method, "force bounds need method 'constrained' or 'qp'")
    if method == "closed_form":
        return closed_form(v, phi_delta, theta_delta, params)
    if method == "pinv":
        return pinv(v, phi_delta, theta_delta, params)
    if method == "qp":
        return qp(v, phi_delta, theta_delta, params, f_min=f_min, f_max=f_max)
    return allocate_constrained(v, phi_delta, theta_delta, params, f_min=f_min,
                                f_max=f_max).forces
