"""A new compiled law is one module plus one registry line, and runs in the compiled loop.

The law below is written to a module of its own outside the package (in ``tmp_path``),
imported and registered: no file of the package is touched. It is a virtual spring and
damper on each cylinder's stroke around the static load, read from the state estimate;
its state counts its calls, so the test can see the kernel called it at every outer
sample.
"""

from __future__ import annotations

import importlib
import sys
import textwrap

import numpy as np
import pytest

from activecab import excitation
from activecab.control.laws import LAWS, get_law, register_law
from activecab.params import default
from activecab.simulation.cascade import Cascade, Settings

LAW_MODULE = '''
import numpy as np
from numba import njit

from activecab.control.estimate import Est
from activecab.control.interface import LAW_STEP, BuiltLaw, Law
from activecab.mechanics.frame import static_forces


def build(params, options):
    coef = np.zeros(6)
    coef[0], coef[1] = 3.0e4, 3.0e3          # N/m, N s/m per cylinder
    coef[2:6] = static_forces(params)
    return BuiltLaw(coef, np.zeros(1))


@njit(cache=False)
def reset(coef, state, meas, est, pm):
    state[0] = 0.0


@njit(LAW_STEP, cache=False)
def step(coef, state, meas, est, pm, forces):
    state[0] += 1.0
    for i in range(4):
        forces[i] = coef[2 + i] - coef[0] * est[Est.S1 + i] - coef[1] * est[Est.SD1 + i]


LAW = Law(name="test_spring_damper", description="virtual spring-damper (test)",
          build=build, reset=reset, step=step)
'''


@pytest.fixture()
def plugin_law(tmp_path, monkeypatch):
    (tmp_path / "my_spring_law.py").write_text(textwrap.dedent(LAW_MODULE))
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("my_spring_law")
    law = register_law(module.LAW)
    yield law
    LAWS.remove(law.name)
    sys.modules.pop("my_spring_law", None)


def test_a_law_from_its_own_module_runs_compiled(plugin_law):
    params = default("cabin")
    motion = excitation.build(params, duration=3.0, speed=0.5, seed=2)
    settings = Settings(settle_s=1.0)
    run = Cascade(params, motion, "active", settings=settings, law="test_spring_damper")
    assert get_law("test_spring_damper") is plugin_law
    ts = run.run().result()
    outer_samples = -(-run.samples // run.inner_per_outer)
    assert run.ctl.law_state[0] == outer_samples  # called by the kernel at every outer sample
    assert ts.attrs["law"] == "test_spring_damper"
    strokes = ts["x_cyl"] - 0.5 * params.geometry.stroke
    assert np.all(np.isfinite(strokes)) and np.max(np.abs(strokes)) < 0.08
    # the references are the law's: static load minus spring and damper
    assert np.allclose(ts["force_ref"].mean(axis=0), run.law.build(params, settings).coef[2:],
                       rtol=0.05)


def test_unknown_law_is_refused_naming_the_option():
    from activecab.errors import InputError
    with pytest.raises(InputError, match="--law = 'nope': a law: one of thesis"):
        get_law("nope")
