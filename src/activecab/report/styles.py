"""How each series of the report's figures is drawn: colour, line style and marker.

Every series has its own colour *and* its own line style, so that two curves that
coincide (the locked cabin on the lower frame, roll on pitch) stay both visible, and a
print in grey still tells them apart. The colours are Okabe and Ito's (2008) colour-blind
safe set; reference lines (limits, the supply and tank pressures, the action and limit
values) are neutral greys and black, never a series' colour.
"""

from __future__ import annotations

__all__ = ["series_style", "cylinder_style", "REFERENCE", "LIMIT", "LOW_COHERENCE"]

_PALETTE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442")
_DASHES = ("-", "--", "-.", (0, (1, 1)), (0, (5, 1, 1, 1, 1, 1)), (0, (8, 2)),
           (0, (3, 1, 3, 1, 1, 1)))

_NAMED = {
    "lower frame": dict(color="black", ls=(0, (1, 1.5)), lw=1.5),
    "active": dict(color=_PALETTE[0], ls="-", lw=1.1),
    "locked": dict(color=_PALETTE[1], ls="--", lw=1.1),
    "passive": dict(color=_PALETTE[2], ls="-.", lw=1.1),
    "active (MuJoCo)": dict(color=_PALETTE[3], ls=_DASHES[4], lw=1.1),
}

#: a reference line (a limit, the supply or tank pressure, an action value)
REFERENCE = dict(color="0.35", ls=(0, (6, 3)), lw=1.0)
#: the harder of two reference lines (a limit value, an end stop)
LIMIT = dict(color="black", ls=(0, (2, 2)), lw=1.2)
#: where an estimate is unreliable (low coherence)
LOW_COHERENCE = dict(color="0.75", ls="-", lw=0.7)


def series_style(name: str, index: int = 0) -> dict:
    """Matplotlib keywords (``color``, ``ls``, ``lw``) for the series ``name``.

    The lower frame and the variants (``locked``, ``passive``, ``active``) have fixed
    styles; ``"<variant> (...)"`` and ``"active:<law>"`` take their variant's colour with
    a line style of their own; any other name the ``index``-th of the cycle.

    Parameters
    ----------
    name : str
        The series' label.
    index : int
        Its place among the figure's series (for names without a style of their own).

    Returns
    -------
    dict
    """
    if name in _NAMED:
        return dict(_NAMED[name])
    base, _, detail = name.partition(" (")
    law = name.partition(":")[2]
    if base in _NAMED and detail.startswith("3-DOF"):
        return dict(_NAMED[base])
    if base in _NAMED and detail:
        return dict(_NAMED[base], ls=_DASHES[(index + 3) % len(_DASHES)])
    if law:
        return dict(color=_PALETTE[(index + 2) % len(_PALETTE)],
                    ls=_DASHES[index % len(_DASHES)], lw=1.1)
    return dict(color=_PALETTE[index % len(_PALETTE)], ls=_DASHES[index % len(_DASHES)],
                lw=1.1)


def cylinder_style(i: int) -> dict:
    """Matplotlib keywords for cylinder ``i`` (0-3: front-left, front-right, rear-left,
    rear-right): a colour and a line style each.

    Parameters
    ----------
    i : int
    """
    return dict(color=_PALETTE[i % len(_PALETTE)], ls=_DASHES[i % len(_DASHES)], lw=0.8)
