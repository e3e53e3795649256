"""The one exception type for input a user can correct.

Anything raised as :class:`InputError` is the user's to fix (a parameter file, a CSV, a
command-line value); the command line prints its message as one line and exits with
status 2. Every other exception is a bug and keeps its traceback.
"""

from __future__ import annotations

__all__ = ["InputError"]


class InputError(ValueError):
    """Invalid user input: names the field or file, the value, and what is allowed.

    Parameters
    ----------
    where : str
        The file and/or dotted field name, e.g. ``"my.toml: cabin.mass"``.
    value : object
        The offending value (shown with ``repr``); ``None`` to omit it.
    allowed : str
        What would have been accepted, e.g. ``"a number > 0 (kg)"``.
    """

    def __init__(self, where: str, value: object, allowed: str):
        self.where = where
        self.value = value
        self.allowed = allowed
        shown = "" if value is None else f" = {value!r}"
        super().__init__(f"{where}{shown}: {allowed}")
