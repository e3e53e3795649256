"""The one validation of a parameter set: every check any command runs on it.

:func:`check_params` is what ``activecab params check FILE`` runs and what ``simulate``,
``tune`` and the other commands run before they compute or write anything: the schema's
per-field, cross-field and plausibility checks (:mod:`activecab.params.schema`, already
run by loading), the sample-time multiple of the cascade, and the designs the simulation
builds (the outer-loop designs of :func:`activecab.control.design.design_all`, the force
loops of :func:`activecab.control.modal.modal_designs`, and the construction of each
controller's cascade on a short still excitation). Every refusal is one
:class:`~activecab.errors.InputError` naming the file and the field.
"""

from __future__ import annotations

import numpy as np

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["check_params", "named"]


def named(err: InputError, origin: str | None) -> InputError:
    """``err`` with ``origin`` (a file) in front of its field, unless it names it.

    Parameters
    ----------
    err : InputError
    origin : str or None
    """
    if not origin or err.where.startswith(str(origin)):
        return err
    return InputError(f"{origin}: {err.where}", err.value, err.allowed)


def check_params(params: ParameterSet, origin: str | None = None,
                 controllers=("locked", "passive", "active")) -> ParameterSet:
    """Run every check a command would run on ``params``; returns ``params``.

    Parameters
    ----------
    params : ParameterSet
    origin : str, optional
        The file the set came from, named in the refusal.
    controllers : sequence of str
        The controllers whose cascades are built.

    Raises
    ------
    InputError
        Naming ``origin`` and the field: an outer sample time that is no whole multiple of
        the inner one, a design target no design reaches, ...
    """
    try:
        _check(params.model_dump_json(), params, tuple(controllers))
    except InputError as err:
        raise named(err, origin) from None
    return params


_PASSED: set = set()  # the sets (as JSON) that passed, so a process checks each once


def _check(key: str, params: ParameterSet, controllers: tuple) -> None:
    if (key, controllers) in _PASSED:
        return
    ctl = params.control
    ratio = ctl.outer_ts / ctl.inner_ts
    if abs(ratio - round(ratio)) > 1e-9:
        raise InputError("control.outer_ts", ctl.outer_ts, "a whole multiple of "
                         f"control.inner_ts = {ctl.inner_ts:g} s")
    from activecab.control.design import design_all
    from activecab.control.modal import modal_designs
    from activecab.excitation.motion import LowerFrameMotion
    from activecab.simulation.cascade import Cascade, Settings

    design_all(params)
    modal_designs(params)
    n = 100
    t = np.arange(n) * 0.001
    zero = np.zeros((n, 3))
    still = LowerFrameMotion(t, zero, zero.copy(), zero.copy(), label="still (check)")
    for ctrl in controllers:
        Cascade(params, still, ctrl, 0, Settings(settle_s=0.0))
    if len(_PASSED) < 1000:
        _PASSED.add((key, controllers))
