"""The linkage geometry, its exact kinematics and the bushing distribution."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from activecab.errors import InputError
from activecab.mechanics.multibody.compare import neglected_motions
from activecab.mechanics.multibody.linkage import (_rod_residual, bushing_rates,
                                                   cylinder_inclinations, euler_zyx,
                                                   linkage_geometry, rotation_zyx,
                                                   solve_pose)
from activecab.params import default, from_mapping


@pytest.fixture(scope="module")
def frame():
    return default("frame")


def test_geometry_matches_eqs_3_1_to_3_4_lengths(frame):
    link = linkage_geometry(frame)
    assert np.allclose(link.rod_length, [0.670, 0.670, 1.137])
    assert np.allclose(np.linalg.norm(link.rod_upper - link.rod_lower, axis=1),
                       link.rod_length)
    # cylinders perpendicular to the lower frame at mid-stroke (3.1, item 2)
    assert np.allclose(cylinder_inclinations(link, 0.0, 0.0, 0.0), 0.0)


@given(st.floats(-1.0, 1.0), st.floats(-0.5, 0.5), st.floats(-math.pi, math.pi))
def test_euler_round_trip(phi, theta, psi):
    assert np.allclose(euler_zyx(rotation_zyx(phi, theta, psi)), (phi, theta, psi))


@given(st.floats(-0.1, 0.1), st.floats(-0.2, 0.2), st.floats(-0.1, 0.1))
def test_solve_pose_keeps_every_rod_length(z, phi, theta):
    link = linkage_geometry(default("frame"))
    x, y, psi = solve_pose(link, z, phi, theta)
    assert np.abs(_rod_residual((x, y, psi), link, z, phi, theta)).max() < 1e-10


def test_pure_roll_lateral_shift_closed_form(frame):
    """Centred lateral rods in the joint plane: a roll phi about O moves the rod's upper
    end to (y_u cos phi, y_u sin phi); the rod length then fixes the lateral shift
    y = y_u + l - y_u cos phi - sqrt(l^2 - y_u^2 sin^2 phi), and yaw stays zero."""
    g = frame.geometry
    phi = g.max_roll
    x, y, psi = solve_pose(linkage_geometry(frame), 0.0, phi, 0.0)
    yu, ll = g.lateral_rod_y_upper, g.short_rod_length
    expected = yu + ll - yu * math.cos(phi) - math.sqrt(ll**2 - (yu * math.sin(phi))**2)
    assert y == pytest.approx(expected, abs=1e-10)
    assert abs(psi) < 1e-12


def test_neglected_motions_within_the_thesis_bounds(frame):
    """Eqs. 3.1-3.2 take the rods to swing by the full frame angle; rods that fit inside
    the frame swing less, so the displacements stay below 6.23 mm and 14.64 mm."""
    n = neglected_motions(frame, n_grid=5)
    assert 0 < n.max_longitudinal_mm < n.thesis_formulas["X_max_mm (3.1)"]
    assert 0 < n.max_lateral_mm < n.thesis_formulas["Y_max_mm (3.2)"]
    # 3.3-3.4 as printed need two different cylinder lengths (0.236 m and 0.257 m)
    f = n.thesis_formulas
    assert f["L_cylinder_implied_by_3.3_m"] == pytest.approx(0.2358, abs=5e-4)
    assert f["L_cylinder_implied_by_3.4_m"] == pytest.approx(0.2570, abs=5e-4)
    # all rods lie on one side, so the frame shifts left at either roll limit: at
    # -12 deg the right cylinders are short (0.15 m) and their joints' inward travel
    # adds to the shift; that is the largest inclination, twice the 2.555 deg of 3.3
    neg = max(n.at_roll_limit["negative"]["cylinder_inclination_deg"])
    pos = max(n.at_roll_limit["positive"]["cylinder_inclination_deg"])
    assert n.max_cylinder_inclination_deg == pytest.approx(neg, rel=1e-9)
    assert neg > 2 * f["roll_cyl_max_deg (3.3)"] > pos
    assert n.at_roll_limit["negative"]["y_mm"] == pytest.approx(
        n.at_roll_limit["positive"]["y_mm"])


def test_bushing_rates_reproduce_lumped_rates(frame):
    b = bushing_rates(frame)
    assert b.stiffness[1, 1] == pytest.approx(frame.bushings.k_roll)
    assert b.stiffness[2, 2] == pytest.approx(frame.bushings.k_pitch)
    assert b.damping[1, 1] == pytest.approx(frame.bushings.d_roll)
    assert b.damping[2, 2] == pytest.approx(frame.bushings.d_pitch)
    # centred rods: no heave-roll-pitch coupling, a heave rate the 3-DOF model lacks
    off = b.stiffness - np.diag(np.diag(b.stiffness))
    assert np.abs(off).max() < 1e-9 * b.stiffness.max()
    assert b.stiffness[0, 0] > 0


def test_unreachable_rates_are_refused():
    # lateral rods far out at the frame ends: their swing alone exceeds k_pitch
    p = from_mapping({"base": "frame", "geometry": {"lateral_rod_x_front": -0.9,
                                                    "lateral_rod_x_rear": 0.9}})
    with pytest.raises(InputError, match="k_roll"):
        bushing_rates(p)
