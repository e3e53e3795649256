"""Naming an outer-loop law: a registered name, ``module:Class``, a class or an object.

:func:`resolve_law` turns what a user wrote (``--law``, ``law =`` in a scenario, the
Python API's ``law=``) into the registered name of a compiled law, or into a Python
controller (the :class:`~activecab.control.interface.OuterController` protocol) and the
name it is reported by.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import sys
from pathlib import Path
from typing import Any

from activecab.errors import InputError
from activecab.params.schema import ParameterSet

__all__ = ["resolve_law", "is_python_law", "names_python_law"]


def law_names() -> tuple[str, ...]:
    """The registered laws' names."""
    from activecab.control.laws import law_names as names

    return names()


def names_python_law(law) -> bool:
    """Whether ``law`` names a Python controller to build: ``"module:Class"`` or a class.

    Parameters
    ----------
    law : str, class or object
    """
    return isinstance(law, type) or (isinstance(law, str) and ":" in law)


def is_python_law(obj) -> bool:
    """Whether ``obj`` is a Python controller (an object with ``update``)."""
    return not isinstance(obj, (str, type)) and callable(getattr(obj, "update", None))


def _instantiate(cls: type, params: ParameterSet, where: str):
    """``cls(params)`` when ``__init__`` takes one required argument, else ``cls()``."""
    try:
        sig = inspect.signature(cls)
    except (TypeError, ValueError):
        sig = None
    required = [] if sig is None else [
        p for p in sig.parameters.values()
        if p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    if len(required) > 1:
        raise InputError(where, cls.__name__, "a class whose __init__ takes no argument or "
                         "one (the parameter set)")
    obj = cls(params) if required else cls()
    if not is_python_law(obj):
        raise InputError(where, cls.__name__, "a class with a method update(t, measurements) "
                         "-> four forces (N)")
    return obj


def resolve_law(law: Any, params: ParameterSet | None = None,
                option: str = "law") -> tuple[str, object | None]:
    """The name of an outer-loop law and, for a Python law, the object to run.

    Parameters
    ----------
    law : str, class or object
        A registered name (:func:`law_names`), ``"module:Class"`` (an importable module,
        one in the current folder, or ``"file.py:Class"``), a class, or an object
        with ``update(t, measurements) -> forces`` (the
        :class:`~activecab.simulation.cascade.OuterController` protocol).
    params : ParameterSet, optional
        Passed to a class whose ``__init__`` takes one required argument.
    option : str
        How the user named the law (``--law`` on the command line), for the messages.

    Returns
    -------
    name : str
        The registered name, ``"module:Class"``, or the object's class as
        ``module.Class``.
    controller : object or None
        ``None`` for a registered (compiled) law, else the object with ``update``.

    Raises
    ------
    InputError
        An unknown name, a module or class that cannot be imported, a class without
        ``update``.
    """
    if params is None:
        from activecab.params import default

        params = default("cabin")
    if is_python_law(law):
        return f"{type(law).__module__}.{type(law).__qualname__}", law
    if isinstance(law, type):
        return f"{law.__module__}.{law.__qualname__}", _instantiate(law, params, option)
    if not isinstance(law, str):
        raise InputError(option, law, _law_allowed())
    if ":" in law:
        module, _, attr = law.rpartition(":")
        try:
            cls = getattr(_import_law_module(module), attr)
        except (ImportError, AttributeError, OSError) as err:
            raise InputError(option, law, f"module:Class of an importable module or a .py "
                             f"file ({err})") from None
        if not isinstance(cls, type):
            if is_python_law(cls):
                return law, cls
            raise InputError(option, law, "module:Class naming a class with update(t, "
                             "measurements)")
        return law, _instantiate(cls, params, option)
    names = law_names()
    if law not in names:
        raise InputError(option, law, _law_allowed(names))
    return law, None  # a registered law: run compiled through run_main_job(law=...)


def _import_law_module(module: str):
    """A module by dotted name (the current folder tried last) or a ``.py`` file."""
    if module.endswith(".py"):
        path = Path(module).resolve()
        spec = importlib.util.spec_from_file_location(path.stem, path)
        if spec is None or not path.is_file():
            raise ImportError(f"no file {module}")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as err:
        if err.name != module.partition(".")[0] or str(Path.cwd()) in sys.path:
            raise
        sys.path.append(str(Path.cwd()))  # as `python -m` would have it: modules beside you
        try:
            return importlib.import_module(module)
        finally:
            sys.path.remove(str(Path.cwd()))


def _law_allowed(names: tuple[str, ...] | None = None) -> str:
    names = names or law_names()
    return (f"one of {', '.join(names)}, 'module:Class', or an object with "
            "update(t, measurements) -> forces")
