"""The ``activecab`` command line: parses, calls the package, prints, exits.

Each command lives in its own module of this package with a ``register(subparsers)``
function; :data:`COMMANDS` lists them in the order ``activecab --help`` shows. Input the
user can correct (:class:`~activecab.errors.InputError`) is printed as one line on stderr
with exit status 2; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from activecab import __version__
from activecab.errors import InputError

__all__ = ["main", "COMMANDS"]

COMMANDS = ("simulate", "params", "model", "hydraulics", "design", "valve_closed",
            "compare_models", "compare_controllers", "sizing", "sweep", "tune")


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # argparse's own errors: one line, status 2
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="activecab", description="Active hydraulic cabin suspension "
                     "for a forestry forwarder: models, controllers, simulation, sizing.")
    parser.add_argument("--version", action="version", version=f"activecab {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMANDS:
        importlib.import_module(f"activecab.cli.{name}").register(sub)
    return parser


def _named(err: InputError, args) -> str:
    """The refusal's line; a parameter field named without its file gets the file."""
    from activecab.params.schema import ParameterSet

    text = str(err).replace("\n", " ").replace("\r", " ")
    source = getattr(args, "params", None)
    head = err.where.split(".", 1)[0]
    if source and head in ParameterSet.model_fields and not err.where.startswith(source):
        text = f"{source}: {text}"
    return text


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except InputError as err:
        print(f"activecab: error: {_named(err, args)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("activecab: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader went away (e.g. `| head`): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
