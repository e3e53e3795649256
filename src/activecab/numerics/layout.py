"""Array layouts computed from their fields, never numbered by hand.

A compiled kernel indexes a flat array with :class:`enum.IntEnum` members (numba folds
them to integer constants). :func:`layout` makes such an enum from the fields and their
sizes: each member is the offset of its field, ``SIZE`` the total.
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["layout"]


def layout(name: str, fields, doc: str = "") -> type[IntEnum]:
    """An :class:`~enum.IntEnum` of the offsets of ``fields`` in a flat array.

    Parameters
    ----------
    name : str
        Name of the enum.
    fields : sequence of (str, int)
        Field names and sizes, in order.
    doc : str
        Docstring of the enum.

    Returns
    -------
    type
        The enum; its member ``SIZE`` is the sum of the sizes.

    Examples
    --------
    >>> L = layout("L", [("T", 1), ("X", 4), ("F", 4)])
    >>> int(L.X), int(L.F), int(L.SIZE)
    (1, 5, 9)
    """
    members, offset = {}, 0
    for field, size in fields:
        if field in members or field == "SIZE":
            raise ValueError(f"layout {name}: field {field!r} twice or reserved")
        if int(size) < 1:
            raise ValueError(f"layout {name}: field {field!r} of size {size}")
        members[field] = offset
        offset += int(size)
    members["SIZE"] = offset
    enum = IntEnum(name, members)
    enum.__doc__ = doc or f"Offsets of the fields of {name}."
    return enum
