"""Options and output helpers shared by the commands."""

from __future__ import annotations

from activecab.jsontext import dumps, to_jsonable  # noqa: F401 (the commands' JSON)
from activecab.params import CONFIGURATIONS, ParameterSet, resolve


def add_params_options(parser, config: bool = True) -> None:
    """``--config`` and ``--params``, the parameter-set options every command takes."""
    if config:
        parser.add_argument("--config", choices=CONFIGURATIONS, default=None,
                            help="named default configuration (default: cabin, or the "
                                 "file's base)")
    parser.add_argument("--params", metavar="FILE", default=None,
                        help="TOML file overriding the defaults")


def params_from(args) -> ParameterSet:
    """The parameter set the options name."""
    return resolve(getattr(args, "config", None), args.params)
