"""The time-varying discrete Kalman filter of heave, roll and pitch (thesis 7.1, 9.2 item 1).

The design model, inputs and measurements of the steady-state filter
(:mod:`activecab.control.estimators.kalman`), with the gain from the Riccati recursion at
every outer sample instead of its fixed point:

    P- = A P A^T + G Q G^T,   S = C P- C^T + R,   K = P- C^T S^-1,
    x = x- + K (y - C x-),    P = (I - K C) P- (I - K C)^T + K R K^T   (Joseph form)

from P_0 = ``KalmanTuning``-independent ``P0_SCALE`` times the steady-state a-priori
covariance (an uncertain start), so that the gain is large while the estimate settles
and converges to the steady-state one (tested). The covariance P carries what the filter
believes of its own error: the estimate's uncertainty at each sample, the basis of a
filter whose noise model changes (sensor faults, a changed Q) that the steady-state gain
cannot follow. The 6 x 6 innovation covariance is solved by a Cholesky factorisation in
place; no array is allocated per sample.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from activecab.control.estimators import kalman as K
from activecab.control.interface import ESTIMATOR_STEP, Estimator
from activecab.numerics.layout import layout
from activecab.params.schema import ParameterSet

__all__ = ["ESTIMATOR", "Coef", "St", "P0_SCALE", "build", "reset", "step", "riccati_step"]

NX, NU, NY = K.NX, K.NU, K.NY
#: the start covariance over the steady-state one
P0_SCALE = 100.0

# the steady-state filter's layouts first (its helpers read them), then the recursion's
Coef = layout("Coef", K.COEF_FIELDS + [("GQG", NX * NX), ("R", NY * NY), ("P0", NX * NX)],
              "Coefficients of the time-varying Kalman estimator (matrices row-major).")
St = layout("St", K.ST_FIELDS + [("P", NX * NX), ("PM", NX * NX), ("S", NY * NY),
                                 ("PCT", NX * NY), ("KG", NX * NY), ("IKC", NX * NX),
                                 ("W", NX * NX)],
            "State of the time-varying Kalman estimator: the steady-state one's, the "
            "covariance P, and work arrays.")


def build(params: ParameterSet, options, tuning: K.KalmanTuning | None = None
          ) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (the design model, G Q G^T, R, P_0) and a zero state.

    Parameters
    ----------
    params : ParameterSet
    options : Settings
        Not read.
    tuning : KalmanTuning, optional
    """
    tuning = K.KalmanTuning() if tuning is None else tuning
    d = K.design(params, tuning)
    c0, _ = K.build(params, options, tuning)
    c = np.zeros(Coef.SIZE)
    c[:c0.size] = c0
    c[Coef.GQG:Coef.GQG + NX * NX] = (d.G @ d.Q @ d.G.T).ravel()
    c[Coef.R:Coef.R + NY * NY] = d.R.ravel()
    c[Coef.P0:Coef.P0 + NX * NX] = (P0_SCALE * d.P).ravel()
    return c, np.zeros(St.SIZE)


@njit(cache=True)
def riccati_step(c, s):
    """One step of the recursion: the gain K (into ``St.KG``) and the new P.

    Parameters
    ----------
    c : ndarray
        Coefficients (:data:`Coef`).
    s : ndarray
        State (:data:`St`): ``P`` is the last a-posteriori covariance, updated.
    """
    a0, c0 = Coef.A, Coef.C
    P, PM, S = s[St.P:St.P + NX * NX], s[St.PM:St.PM + NX * NX], s[St.S:St.S + NY * NY]
    PCT, KG = s[St.PCT:St.PCT + NX * NY], s[St.KG:St.KG + NX * NY]
    IKC, W = s[St.IKC:St.IKC + NX * NX], s[St.W:St.W + NX * NX]
    # W = A P, PM = W A^T + G Q G^T
    for i in range(NX):
        for j in range(NX):
            acc = 0.0
            for k in range(NX):
                acc += c[a0 + i * NX + k] * P[k * NX + j]
            W[i * NX + j] = acc
    for i in range(NX):
        for j in range(NX):
            acc = c[Coef.GQG + i * NX + j]
            for k in range(NX):
                acc += W[i * NX + k] * c[a0 + j * NX + k]
            PM[i * NX + j] = acc
    # PCT = PM C^T (NX x NY), S = C PCT + R
    for i in range(NX):
        for m in range(NY):
            acc = 0.0
            for k in range(NX):
                acc += PM[i * NX + k] * c[c0 + m * NX + k]
            PCT[i * NY + m] = acc
    for m in range(NY):
        for n in range(NY):
            acc = c[Coef.R + m * NY + n]
            for k in range(NX):
                acc += c[c0 + m * NX + k] * PCT[k * NY + n]
            S[m * NY + n] = acc
    # Cholesky S = L L^T in place (lower triangle)
    for j in range(NY):
        d = S[j * NY + j]
        for k in range(j):
            d -= S[j * NY + k] * S[j * NY + k]
        d = np.sqrt(d)
        S[j * NY + j] = d
        for i in range(j + 1, NY):
            acc = S[i * NY + j]
            for k in range(j):
                acc -= S[i * NY + k] * S[j * NY + k]
            S[i * NY + j] = acc / d
    # K^T = S^-1 PCT^T: solve L L^T K^T = PCT^T, column by column of K^T (row i of K)
    for i in range(NX):
        for m in range(NY):       # forward: L z = b
            acc = PCT[i * NY + m]
            for k in range(m):
                acc -= S[m * NY + k] * KG[i * NY + k]
            KG[i * NY + m] = acc / S[m * NY + m]
        for m in range(NY - 1, -1, -1):   # backward: L^T k = z
            acc = KG[i * NY + m]
            for k in range(m + 1, NY):
                acc -= S[k * NY + m] * KG[i * NY + k]
            KG[i * NY + m] = acc / S[m * NY + m]
    # Joseph form: P = (I - K C) PM (I - K C)^T + K R K^T
    for i in range(NX):
        for j in range(NX):
            acc = 1.0 if i == j else 0.0
            for m in range(NY):
                acc -= KG[i * NY + m] * c[c0 + m * NX + j]
            IKC[i * NX + j] = acc
    for i in range(NX):
        for j in range(NX):
            acc = 0.0
            for k in range(NX):
                acc += IKC[i * NX + k] * PM[k * NX + j]
            W[i * NX + j] = acc
    for i in range(NX):
        for j in range(NX):
            acc = 0.0
            for k in range(NX):
                acc += W[i * NX + k] * IKC[j * NX + k]
            for m in range(NY):
                for n in range(NY):
                    acc += KG[i * NY + m] * c[Coef.R + m * NY + n] * KG[j * NY + n]
            P[i * NX + j] = acc


@njit(cache=True)
def reset(c, s, meas, pm, est):
    """Settle the estimate on ``meas`` (as the steady-state filter) and start P at P_0.

    Parameters
    ----------
    c, s : ndarray
        Coefficients and state (reset in place).
    meas : ndarray
        Measurement vector.
    pm : ndarray
        Mechanical parameters.
    est : ndarray
        Receives the estimate.
    """
    K.reset(c, s, meas, pm, est)
    for i in range(NX * NX):
        s[St.P + i] = c[Coef.P0 + i]


@njit(ESTIMATOR_STEP, cache=True)
def step(c, s, meas, pm, est):
    """One outer sample: the Riccati step's gain, then predict and correct.

    Parameters
    ----------
    c, s : ndarray
        Coefficients and state.
    meas : ndarray
        Measurement vector (:data:`~activecab.sensors.channels.Meas`).
    pm : ndarray
        Mechanical parameters.
    est : ndarray
        Receives the estimate (:data:`~activecab.control.estimate.Est`).
    """
    riccati_step(c, s)
    # the steady-state filter's step with this sample's gain in the coefficients' slot
    for i in range(NX * NY):
        c[Coef.K + i] = s[St.KG + i]
    K.step(c, s, meas, pm, est)


ESTIMATOR = Estimator(
    name="kalman_tv",
    description="time-varying discrete Kalman filter (the Riccati recursion at every "
                "sample, Joseph form) on the steady-state filter's design model (7.1, "
                "9.2 item 1)",
    build=build, reset=reset, step=step)
