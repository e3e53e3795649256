"""The small interfaces of the cascade's blocks: estimators and outer-loop laws.

Both are compiled functions of flat arrays with fixed signatures (:data:`LAW_STEP`,
:data:`ESTIMATOR_STEP`), so the simulation kernel is compiled once and calls any of
them through a function pointer (numba's first-class function type); a new law or
estimator is a module defining one :class:`Law` or :class:`Estimator` plus one line in
its registry (:mod:`activecab.control.laws`, :mod:`activecab.control.estimators`). The
calls happen at the outer rate (50 Hz): the pointer costs about 10 ns a call.

A law's ``step`` maps the measurement vector (:data:`activecab.sensors.channels.Meas`)
and the state estimate (:data:`activecab.control.estimate.Est`) to the four cylinder force
references (N), which the force loops then track; laws that compute a net force and two
torques use the shared allocation (:func:`activecab.control.allocation.closed_form_kernel`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np
from numba import types
from numba.core.types.function_type import WrapperAddressProtocol

__all__ = ["ARRAY", "LAW_STEP", "ESTIMATOR_STEP", "Law", "Estimator", "BuiltLaw",
           "OuterController", "FunctionPointer"]

ARRAY = types.float64[::1]
#: ``step(coef, state, meas, est, pm, forces)``: the law's coefficients and state, the
#: measurement vector, the estimate, the mechanical parameters
#: (:func:`activecab.params.flat.mechanics_array`) and the four force references it writes.
LAW_STEP = types.void(ARRAY, ARRAY, ARRAY, ARRAY, ARRAY, ARRAY)
#: ``step(coef, state, meas, pm, est)``: the estimator's coefficients and state, the
#: measurement vector, the mechanical parameters and the estimate it writes.
ESTIMATOR_STEP = types.void(ARRAY, ARRAY, ARRAY, ARRAY, ARRAY)


class FunctionPointer(WrapperAddressProtocol):
    """A compiled function passed to the kernel by its address, looked up once.

    numba unboxes a dispatcher passed as a first-class function by looking its compiled
    wrapper up at every call (about 0.1 ms); a Python controller advances the kernel at
    every outer sample, so the run would spend more in the lookups than in the loop.
    This object does the lookup, and builds its numba type, once (numba's wrapper
    address protocol).

    Parameters
    ----------
    func : numba dispatcher
        Compiled with ``signature``.
    signature : numba signature
        :data:`LAW_STEP` or :data:`ESTIMATOR_STEP`.
    """

    def __init__(self, func, signature):
        from numba.experimental.function_type import _get_wrapper_address

        self.func = func
        self._sig = signature
        self._addr = _get_wrapper_address(func, signature)
        # numba's typeof reads this before anything else: the type is built once too
        self._numba_type_ = types.FunctionType(signature)

    def __wrapper_address__(self) -> int:
        return self._addr

    def signature(self):
        return self._sig

    def __call__(self, *args):
        return self.func(*args)


@dataclass(frozen=True)
class BuiltLaw:
    """A law's arrays for one run: coefficients (its design) and its state.

    Attributes
    ----------
    coef : ndarray
    state : ndarray
    info : dict
        What the design found (gains, margins), for the provenance.
    """

    coef: np.ndarray
    state: np.ndarray
    info: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Law:
    """An outer-loop control law of the registry.

    Attributes
    ----------
    name : str
        Registry name (command line, scenario and sweep files, reports).
    description : str
        One line: what it is, with its source.
    build : callable
        ``build(params, options) -> BuiltLaw``: the design from a parameter set;
        ``options`` is the run's :class:`~activecab.simulation.cascade.Settings`.
    reset : callable
        Compiled ``reset(coef, state, meas, est, pm)``: the law at rest on the first
        measurement and estimate.
    step : callable
        Compiled with the signature :data:`LAW_STEP`.
    design_keys : tuple of str
        Parameter keys (``section.key``) its design reads: what ``activecab tune``
        searches.
    transmissibility : callable, optional
        ``transmissibility(params, axis, f_hz) -> complex ndarray``: the law's linear
        prediction of upper over lower frame motion (heave, roll or pitch), which the
        controller comparison shows beside the simulated one.
    design_space : dict
        ``control`` key (without the section) -> (low, high, log scale): the ranges
        ``activecab tune --law`` searches, within ``design_keys``.
    """

    name: str
    description: str
    build: Callable
    reset: Callable
    step: Callable
    design_keys: tuple[str, ...] = ()
    transmissibility: Callable | None = None
    design_space: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Estimator:
    """A state estimator of the registry.

    Attributes
    ----------
    name : str
    description : str
    build : callable
        ``build(params, options) -> (coef, state)``.
    reset : callable
        Compiled ``reset(coef, state, meas, pm, est)``: settled on the first measurement.
    step : callable
        Compiled with the signature :data:`ESTIMATOR_STEP`.
    """

    name: str
    description: str
    build: Callable
    reset: Callable
    step: Callable


class OuterController(Protocol):
    """A Python outer-loop law for :func:`activecab.simulation.cascade.run_with_controller` (do-mpc's ``make_step``).

    Called at every outer sample (50 Hz) from t = 0 on; the settling before is run by the
    compiled default law. Its forces act from the outer sample ``t`` on; by default the
    measurements it gets are those of the sample before (one outer sample of computation
    delay). A controller with the attribute ``delay_samples = 0`` gets those of the
    sample ``t`` itself (it computes within the sample, as the compiled laws do; the
    simplified plant only).
    """

    def update(self, t: float, measurements: dict) -> np.ndarray:
        """Return the four cylinder force references (N) for the next outer sample.

        Parameters
        ----------
        t : float
            Time of the outer sample (s).
        measurements : dict
            The measurement vector by channel name (lower case, e.g. ``gyro_r``,
            ``pos_1``, ``acc_upper``, ``p_a1``; :data:`activecab.sensors.channels.CHANNELS`
            gives units and sensors), grouped too: ``gyro`` (r, p in rad/s),
            ``inclinometer`` (phi, theta in rad), ``positions`` (four, m from fully
            retracted), ``accelerometer`` (the lower frame's vertical specific force,
            m/s^2), ``accelerometer_upper`` (the upper frame's, along its body z),
            ``pressures`` (P_A, P_B of each cylinder, Pa), and ``estimate``: the state
            estimate by name (:mod:`activecab.control.estimate`, lower case: ``z_abs``,
            ``v_abs`` (the upper frame's absolute heave velocity, m/s), ``phi``, ``theta``,
            ``r``, ``p``, ``z_rel``, ``phi_d``, ``theta_d``, ``a_lower``, and the four
            ``strokes``, ``stroke_rates`` and ``forces``), and ``estimate_vector``, the
            same as one array in the order of :data:`activecab.control.estimate.Est`.
        """
        ...
