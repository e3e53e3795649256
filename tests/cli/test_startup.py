"""Building the parser is cheap: ``--help`` and argparse's refusals load nothing heavy."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"
HEAVY = ("matplotlib", "control", "numba", "scipy.signal", "mujoco", "dask", "optuna",
         "pydantic", "numpy")

_PROBE = """
import contextlib, io, json, sys
from activecab.cli import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        main(sys.argv[1:])
    except SystemExit:
        pass
print(json.dumps(sorted(sys.modules)))
"""


def _modules(*argv: str) -> set[str]:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    proc = subprocess.run([sys.executable, "-c", _PROBE, *argv], capture_output=True,
                          text=True, env=env, check=True)
    return set(json.loads(proc.stdout.splitlines()[-1]))


@pytest.mark.parametrize("argv", [["--help"], ["simulate", "--help"], ["sweep", "--help"],
                                  ["simulate", "--duration", "x"],
                                  ["simulate", "--hardware", "nope"]])
def test_the_parser_imports_nothing_heavy(argv):
    loaded = _modules(*argv)
    heavy = sorted(m for m in loaded for h in HEAVY if m == h or m.startswith(h + "."))
    assert not heavy, heavy
    assert "activecab.cli.simulate" in loaded  # the parser was built


def test_the_choices_named_before_import_are_those_of_their_modules():
    from activecab import names
    from activecab.excitation.motion import AXES
    from activecab.mechanics.linear import AXES as LINEAR_AXES
    from activecab.params import CONFIGURATIONS
    from activecab.simulation.cascade import CONTROLLERS
    from activecab.simulation.scenario import SCENARIOS

    assert names.SCENARIO_NAMES == tuple(SCENARIOS)
    assert names.CONFIGURATIONS == CONFIGURATIONS
    assert names.HARDWARE == CONTROLLERS
    assert names.AXES == AXES == LINEAR_AXES
