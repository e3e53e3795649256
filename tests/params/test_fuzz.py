"""Property-based fuzzing (issue 16): any parameter value and any CSV content is either
refused cleanly (one InputError line) or accepted, and what is accepted runs without NaN."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.excitation.measured import load_csv
from activecab.excitation.signals import sine
from activecab.params import default, from_mapping
from activecab.params.schema import ParameterSet
from activecab.simulation.cascade import Settings, simulate
from activecab.studies.checks import check_params

BASE = default("cabin")
FLOAT_FIELDS = sorted(
    (section, key)
    for section in ParameterSet.model_fields if section not in ("name", "base")
    for key, field in type(getattr(BASE, section)).model_fields.items()
    if isinstance(getattr(getattr(BASE, section), key), float))

ANY_FLOAT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, -1e-300, 1e308, -1e308, 1e20, 1e-20, 5e-324]),
    st.floats(-1e6, 1e6))
ANY_VALUE = st.one_of(ANY_FLOAT, st.integers(-10**20, 10**20), st.booleans(),
                      st.text(max_size=8), st.lists(st.floats(), max_size=2),
                      st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))


def _one_line(err: InputError) -> None:
    msg = str(err)
    assert "\n" not in msg and msg.startswith("fuzz.toml: ") and len(msg) < 600


@settings(max_examples=150)
@given(field=st.sampled_from(FLOAT_FIELDS), value=ANY_VALUE)
def test_any_value_of_any_field_is_refused_cleanly_or_accepted(field, value):
    section, key = field
    try:
        params = from_mapping({section: {key: value}}, origin="fuzz.toml")
    except InputError as err:
        _one_line(err)
        return
    v = getattr(getattr(params, section), key)
    assert isinstance(v, float) and math.isfinite(v)


@settings(max_examples=15)
@given(fields=st.lists(st.sampled_from(FLOAT_FIELDS), min_size=1, max_size=3, unique=True),
       factor=st.floats(1e-4, 1e4))
def test_accepted_sets_pass_or_fail_every_check_as_input_errors(fields, factor):
    data: dict = {}
    for section, key in fields:
        data.setdefault(section, {})[key] = getattr(getattr(BASE, section), key) * factor
    try:
        params = from_mapping(data, origin="fuzz.toml")
        check_params(params, "fuzz.toml", controllers=("active",))
    except InputError as err:
        _one_line(err)


RUN_FIELDS = [("cabin", "mass"), ("cabin", "h_cab"), ("cabin", "I_xx"), ("frame", "mass"),
              ("hydraulics", "P_s"), ("hydraulics", "beta"), ("hydraulics", "C_L"),
              ("hydraulics", "viscous_friction"), ("control", "outer_bandwidth"),
              ("control", "pid_damping"), ("control", "heave_lp_hz"),
              ("bushings", "k_roll"), ("geometry", "stroke")]


@settings(max_examples=8)
@given(values=st.fixed_dictionaries({f: st.floats(0.6, 1.6) for f in RUN_FIELDS}))
def test_accepted_plausible_sets_run_without_nan(values):
    data: dict = {}
    for (section, key), factor in values.items():
        data.setdefault(section, {})[key] = getattr(getattr(BASE, section), key) * factor
    try:
        params = check_params(from_mapping(data, origin="fuzz.toml"), "fuzz.toml",
                              controllers=("active",))
    except InputError as err:
        _one_line(err)
        return
    ts = simulate(params, sine("roll", 0.02, 1.5, 1.0), "active",
                  settings=Settings(settle_s=0.2))[0]
    for name in ("z_e", "phi", "theta", "x_cyl"):
        assert np.all(np.isfinite(ts[name])), name


HEADER = "time_s,heave_acc_m_s2,roll_rate_rad_s,pitch_rate_rad_s"


def _good_lines(n=2500, fs=100.0):
    t = np.arange(n) / fs
    return [HEADER] + [f"{ti:.4f},{9.81 + 0.3 * math.sin(5 * ti):.5f},"
                       f"{0.01 * math.sin(2 * ti):.5f},{0.01 * math.cos(2 * ti):.5f}"
                       for ti in t]


GOOD = _good_lines()
CELL = st.one_of(st.text(max_size=12), st.sampled_from(["nan", "inf", "-inf", "", " ", "1e400",
                                                        "0x10", '"', "1,2", "\x00", "1e6"]),
                 st.floats().map(repr))


def _check_loaded(path):
    try:
        m = load_csv(path)
    except InputError as err:
        msg = str(err)
        assert "\n" not in msg and str(path) in msg
        return
    for a in (m.position, m.velocity, m.acceleration):
        assert np.all(np.isfinite(a))


@settings(max_examples=60)
@given(edits=st.lists(st.tuples(st.integers(0, len(GOOD) - 1), st.integers(0, 3), CELL),
                      min_size=1, max_size=4))
def test_edited_csv_is_refused_cleanly_or_loads_finite(tmp_path_factory, edits):
    lines = [ln.split(",") for ln in GOOD]
    for row, col, cell in edits:
        lines[row][col] = cell
    path = tmp_path_factory.mktemp("csv") / "m.csv"
    path.write_bytes("\n".join(",".join(r) for r in lines).encode("utf-8", "surrogatepass"))
    _check_loaded(path)


@settings(max_examples=60)
@given(data=st.one_of(st.binary(max_size=3000), st.text(max_size=3000).map(
    lambda s: s.encode("utf-8", "surrogatepass"))), keep=st.integers(0, len(GOOD)))
def test_arbitrary_csv_bytes_are_refused_cleanly_or_load_finite(tmp_path_factory, data,
                                                                keep):
    path = tmp_path_factory.mktemp("csv") / "m.csv"
    path.write_bytes("\n".join(GOOD[:keep]).encode() + data)
    _check_loaded(path)
