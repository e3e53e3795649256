"""TOML overrides, provenance, round trips, and every refused input."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.params import default, describe, dumps_toml, from_mapping, load, provenance, resolve


def write(tmp_path, text, name="p.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_override_one_value_keeps_the_rest(tmp_path):
    path = write(tmp_path, "[cabin]\nmass = 1900.0\n")
    p = load(path)
    assert p.cabin.mass == 1900.0
    assert p.geometry == default("cabin").geometry
    assert p.name == "p" and p.base == "cabin"
    assert provenance(p) == {"cabin.mass": str(path)}
    row = next(r for r in describe(p) if r.key == "cabin.mass")
    assert row.tag == "user" and row.source == str(path)


def test_integer_is_accepted_for_a_float(tmp_path):
    assert load(write(tmp_path, "[frame]\nmass = 300\n")).frame.mass == 300.0


def test_frame_base_and_mounting_a_cabin(tmp_path):
    assert load(write(tmp_path, 'base = "frame"\n')).cabin is None
    p = load(write(tmp_path, 'base = "frame"\n[cabin]\nmass = 1000.0\n'))
    assert p.cabin.mass == 1000.0 and p.cabin.h_cab == 0.5


def test_resolve_config_and_file_must_agree(tmp_path):
    path = write(tmp_path, 'base = "frame"\n')
    assert resolve("frame", str(path)).base == "frame"
    with pytest.raises(InputError, match="must match --config cabin"):
        resolve("cabin", str(path))
    assert resolve("frame", str(write(tmp_path, "", "empty.toml"))).base == "frame"


@pytest.mark.parametrize("config", ["frame", "cabin"])
def test_toml_round_trip_of_the_defaults(tmp_path, config):
    p = default(config)
    q = load(write(tmp_path, dumps_toml(p)))
    assert q.model_dump() == p.model_dump()


@given(mass=st.floats(10.0, 5000.0), h=st.floats(0.0, 2.0), ps=st.floats(130e5, 400e5),
       lw1=st.floats(0.1, 1.0), ll2=st.floats(0.2, 2.0))
def test_toml_round_trip_of_random_sets(mass, h, ps, lw1, ll2):
    p = from_mapping({"cabin": {"mass": mass, "h_cab": h}, "hydraulics": {"P_s": ps},
                      "geometry": {"l_w1": lw1, "l_l2": ll2}})
    import tomllib
    q = from_mapping(tomllib.loads(dumps_toml(p)))
    assert q.model_dump() == p.model_dump()


REFUSED = [
    ("[cabin]\nmass = -3.0\n", "cabin.mass", "> 0"),
    ("[frame]\nI_xx = -1.0\n", "frame.I_xx", "> 0"),
    ("[cabin]\nI_yy = 0.0\n", "cabin.I_yy", "> 0"),
    ("[geometry]\nstroke = 0.0\n", "geometry.stroke", "> 0"),
    ("[hydraulics]\nP_s = 0.5e5\n", "hydraulics.P_s", "tank pressure"),
    ("[geometry]\nl_w1 = 0.0\nl_w2 = 0.0\n", "geometry.l_w1 + geometry.l_w2", "singular"),
    ("[geometry]\nl_l1 = 0.0\nl_l2 = 0.0\n", "geometry.l_l1 + geometry.l_l2", "singular"),
    ("[geometry]\nl_w1 = -0.1\n", "geometry.l_w1", ">= 0"),
    ("[cabin]\nmasss = 3.0\n", "cabin.masss", "unknown key"),
    ("[wheels]\nn = 8\n", "wheels", "unknown key"),
    ("cabin = 3\n", "cabin", "must be a table"),
    ('[cabin]\nmass = "heavy"\n', "cabin.mass", "a finite number (kg)"),
    ("[cabin]\nmass = true\n", "cabin.mass", "a finite number"),
    ("[cabin]\nmass = nan\n", "cabin.mass", "a finite number"),
    ("[cabin]\nmass = inf\n", "cabin.mass", "a finite number"),
    ("[control]\nimc_order = 2.5\n", "control.imc_order", "a whole number"),
    ("[control]\ninner_ts = 0.05\n", "control.inner_ts", "faster"),
    ("[hydraulics]\nA_B = 0.002\n", "hydraulics.A_B", "smaller than the piston area"),
    ("[frame]\nI_xy = 100.0\n", "frame.I_xy", "positive definite"),
    ("[hydraulics]\np_min_work = 300e5\n", "hydraulics.p_min_work", "between"),
    ('base = "truck"\n', "base", "one of frame, cabin"),
    ("x = = 3\n", "p.toml", "not valid TOML"),
]


@pytest.mark.parametrize("text,key,allowed", REFUSED)
def test_refused_with_one_line_naming_key_value_and_allowed(tmp_path, text, key, allowed):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(path))
    assert key in msg and allowed in msg


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        load(tmp_path / "nope.toml")


def test_error_shows_the_value(tmp_path):
    with pytest.raises(InputError, match=r"cabin.mass = -3.0: a number > 0 \(kg\)"):
        load(write(tmp_path, "[cabin]\nmass = -3.0\n"))
    assert math.isfinite(default().mass)
