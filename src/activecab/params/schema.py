"""Validated parameter models: the one source of truth for every parameter.

Each field carries its default (the thesis value of ``shared/PARAMETERS.md``), its unit, its
tag (``given`` printed in the thesis, ``derived`` computed from printed values, ``estimate``
not in the thesis) and its source, next to the constraint that makes it physical. Values are
SI (angles in rad, pressures in Pa, flows in m^3/s).

Coordinates (thesis 3.2, read consistently): origin O at the upper frame's centre of gravity
in the plane of the cylinder joints, x backward (opposite to the driving direction), y to the
machine's *right*, z up. Positive roll lifts the right side (cylinders 2 and 4), positive
pitch lifts the front (cylinders 1 and 2). Cylinders: 1 front-left, 2 front-right, 3
rear-left, 4 rear-right.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, model_validator

__all__ = [
    "Geometry",
    "UpperFrame",
    "Cabin",
    "Bushings",
    "Hydraulics",
    "Control",
    "Environment",
    "ParameterSet",
    "Tag",
]

Tag = Literal["given", "derived", "estimate"]


def quantity(default: Any, unit: str, tag: Tag, source: str, **constraints: Any) -> Any:
    """A parameter field: default value, unit, tag and source, and its constraints."""
    return Field(default, json_schema_extra={"unit": unit, "tag": tag, "source": source},
                 **constraints)


class _Section(BaseModel):
    # strict: a string or a boolean is never silently taken for a number
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True,
                              validate_default=True, allow_inf_nan=False)


class Geometry(_Section):
    """Suspension geometry (thesis 1.4, 3.1, 3.4)."""

    stroke: float = quantity(0.200, "m", "given", "1.4.1, 1.4.2: 200 mm, usable +/-100 mm "
                             "about mid-stroke", gt=0)
    l_w1: float = quantity(0.481, "m", "estimate", "half of l_width = 0.2 m / sin 12 deg "
                           "(derived); CG to the left joints (3.18)", ge=0)
    l_w2: float = quantity(0.481, "m", "estimate", "half of l_width; CG to the right joints "
                           "(3.18)", ge=0)
    l_l1: float = quantity(0.957, "m", "estimate", "half of l_length = 0.2 m / sin 6 deg "
                           "(derived); CG to the front joints (3.18)", ge=0)
    l_l2: float = quantity(0.957, "m", "estimate", "half of l_length; CG to the rear joints "
                           "(3.18)", ge=0)
    long_rod_length: float = quantity(1.137, "m", "derived", "eq. 3.1: 6.2286 mm / "
                                      "(1 - cos 6 deg)", gt=0)
    short_rod_length: float = quantity(0.670, "m", "derived", "eq. 3.2: 14.6411 mm / "
                                       "(1 - cos 12 deg)", gt=0)
    cylinder_length: float = quantity(0.25, "m", "derived", "eqs. 3.3-3.4: l_width/L = 4.08, "
                                      "l_length/L = 7.45 give 0.24-0.26 m", gt=0)
    max_roll: float = quantity(math.radians(12.0), "rad", "given", "3.1: +/-12 deg between "
                               "the frames", gt=0, lt=math.pi / 2)
    max_pitch: float = quantity(math.radians(6.0), "rad", "given", "3.1: +/-6 deg between "
                                "the frames", gt=0, lt=math.pi / 2)
    # ---- the linkage of the detailed multibody model (1.4.1, 3.1, 3.10.2; CAD lost) ----
    # Rod ends lie in the plane rod_z above the joint plane at mid-stroke, rods horizontal
    # there; each rod's upper-frame bushing is given, its lower-frame bushing lies one rod
    # length away along +y (lateral rods) or +x (longitudinal rod).
    lateral_rod_x_front: float = quantity(-0.4, "m", "estimate", "x of the front lateral "
                                          "rod (1.4.1: two lateral rods; CAD lost); near "
                                          "the centre so that pitch, which swings these "
                                          "rods, leaves room for k_pitch of 3.26 (beyond "
                                          "+/-0.55 m their bushings alone exceed it)")
    lateral_rod_x_rear: float = quantity(0.4, "m", "estimate", "x of the rear lateral rod")
    lateral_rod_y_upper: float = quantity(-0.335, "m", "estimate", "y of the lateral rods' "
                                          "upper-frame bushings: -short_rod_length / 2, "
                                          "the rods centred on O, which leaves the lumped "
                                          "bushing stiffness free of heave-roll coupling, "
                                          "as the diagonal k_1, k_2 of 3.20-3.21 assume")
    long_rod_x_upper: float = quantity(-0.5685, "m", "estimate", "x of the longitudinal "
                                       "rod's upper-frame bushing: -long_rod_length / 2, "
                                       "centred on O (no heave-pitch coupling)")
    long_rod_y: float = quantity(0.0, "m", "estimate", "y of the longitudinal rod: centre "
                                 "line")
    rod_z: float = quantity(0.0, "m", "estimate", "height of the rod axes above the joint "
                            "plane at mid-stroke: 0 puts the roll and pitch centres at O, "
                            "as the 3-DOF model and the second-order displacements of "
                            "eqs. 3.1-3.2 assume")
    rod_outer_radius: float = quantity(0.030, "m", "estimate", "steel tube 60 mm", gt=0)
    rod_wall: float = quantity(0.005, "m", "estimate", "steel tube wall 5 mm", gt=0)
    steel_density: float = quantity(7850.0, "kg/m^3", "given", "3.10.2: 7.85 g/cm^3", gt=0)

    @property
    def l_width(self) -> float:
        """Distance between the left and right cylinder joints (m)."""
        return self.l_w1 + self.l_w2

    @property
    def l_length(self) -> float:
        """Distance between the front and rear cylinder joints (m)."""
        return self.l_l1 + self.l_l2

    def joints(self) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame x and y of the four upper cylinder joints, cylinders 1-4.

        x is backward and y to the right, so the front joints have x = -l_l1 and the
        left joints y = -l_w1.
        """
        x = np.array([-self.l_l1, -self.l_l1, self.l_l2, self.l_l2])
        y = np.array([-self.l_w1, self.l_w2, -self.l_w1, self.l_w2])
        return x, y


class UpperFrame(_Section):
    """The upper frame without the cabin (thesis 3.6, 4.2)."""

    mass: float = quantity(250.0, "kg", "estimate", "steel frame of the derived size", gt=0)
    I_xx: float = quantity(1.0 / 0.03782, "kg m^2", "derived", "1 / I_2 with I_2 = 0.03782 "
                           "1/(kg m^2) of eq. 4.14", gt=0)
    I_yy: float = quantity(90.0, "kg m^2", "estimate", "frame of the derived length", gt=0)
    I_xy: float = quantity(0.0, "kg m^2", "given", "3.8: I_1, I_4 small, slightly coupled")
    I_zz: float = quantity(1.0 / 0.03782 + 90.0, "kg m^2", "estimate", "yaw, for the "
                           "multibody model: perpendicular-axis theorem of a flat frame, "
                           "I_xx + I_yy", gt=0)


class Cabin(_Section):
    """The operator cabin mounted on the upper frame (thesis 3.9, 8.3)."""

    mass: float = quantity(1750.0, "kg", "derived", "8.3: 2000 kg suspended with the cabin, "
                           "less the frame's 250 kg (estimate)", gt=0)
    h_cab: float = quantity(0.5, "m", "given", "3.9: CG about half a metre above the "
                            "cylinder joints", ge=0)
    I_xx: float = quantity(760.0, "kg m^2", "estimate", "about its own CG: box 1.4 m wide, "
                           "1.8 m tall, 1750 kg", gt=0)
    I_yy: float = quantity(850.0, "kg m^2", "estimate", "about its own CG: box 1.6 m long, "
                           "1.8 m tall, 1750 kg", gt=0)
    I_zz: float = quantity(660.0, "kg m^2", "estimate", "yaw about its own CG, for the "
                           "multibody model: box 1.4 m x 1.6 m, 1750 kg", gt=0)
    coeff_rod: float = quantity(0.0, "N m", "estimate", "eqs. 3.33-3.36: 'could be estimated "
                                "by experiments'")
    seat_x: float = quantity(0.0, "m", "estimate", "seat reference point, x from O "
                             "(backward)")
    seat_y: float = quantity(0.3, "m", "estimate", "seat reference point 0.3 m off the "
                             "centre line (right)")
    seat_z: float = quantity(0.9, "m", "estimate", "seat reference point 0.9 m above the "
                             "joint plane")


class Bushings(_Section):
    """The six rubber bushings, lumped (thesis 3.6, eqs. 3.20-3.28)."""

    k_roll: float = quantity(687.55, "N m/rad", "given", "eq. 3.25: K_conical / 2, "
                             "K_conical = 24 N m/deg (3.24)", ge=0)
    k_pitch: float = quantity(1375.1, "N m/rad", "given", "eq. 3.26: K_conical", ge=0)
    d_roll: float = quantity(28.65, "N m s/rad", "given", "eq. 3.28: D_conical / 2, "
                             "D_conical = 1 N m s/deg (3.27)", ge=0)
    d_pitch: float = quantity(57.3, "N m s/rad", "derived", "D_conical, by analogy with "
                              "k_pitch = K_conical", ge=0)


class Hydraulics(_Section):
    """Cylinders, valves and supply (thesis chapters 5 and 8)."""

    A_A: float = quantity(0.0013, "m^2", "given", "5.3.1: piston area", gt=0)
    A_B: float = quantity(7.6576e-4, "m^2", "given", "5.3.1: annulus area", gt=0)
    beta: float = quantity(1.0e9, "Pa", "given", "5.3.3: VG32 mineral oil", gt=0)
    R_va: float = quantity(6.9488e-5, "m^2/(s sqrt(Pa))", "given", "5.3.4: flow coefficient, "
                           "spool displacement in m", gt=0)
    R_vb: float = quantity(6.9488e-5, "m^2/(s sqrt(Pa))", "given", "5.3.4: same geometry "
                           "as port A (sigma = 1)", gt=0)
    valve_freq_hz: float = quantity(70.0, "Hz", "given", "5.2.2: omega_v = 70 Hz", gt=0)
    valve_zeta: float = quantity(1.0, "1", "given", "5.2.2: no resonance peak", gt=0)
    valve_tau: float = quantity(1.0 / (2 * math.pi * 70.0), "s", "derived",
                                "first-order valve 1/(2 pi 70 Hz); 5.2.2 prints 0.00318 s "
                                "= 1/(2 pi 50 Hz), inconsistent with 70 Hz", gt=0)
    K_v: float = quantity(8.3333e-4, "m/V", "given", "5.2.2: x_vmax / U_max", gt=0)
    U_max: float = quantity(10.0, "V", "estimate", "gives x_vmax = 8.33 mm and 151 l/min at "
                            "190 bar drop, matching 5.5.3's 150 l/min", gt=0)
    dead_length_A: float = quantity(0.001, "m", "given", "5.3.2: piston side", ge=0)
    dead_length_B: float = quantity(0.005, "m", "given", "5.3.2: rod side", ge=0)
    P_s: float = quantity(240.0e5, "Pa", "given", "8.3: maximum system pressure, constant-"
                          "pressure supply", gt=0)
    P_t: float = quantity(1.0e5, "Pa", "estimate", "tank", gt=0)
    p_min_work: float = quantity(130.0e5, "Pa", "given", "8.3: minimum working pressure",
                                 gt=0)
    C_L: float = quantity(2.5e-12, "m^3/(s Pa)", "estimate", "laminar cross-port leakage, "
                          "about 1 l/min at 70 bar; 5.2 names C_L, prints no value", ge=0)
    rho: float = quantity(870.0, "kg/m^3", "estimate", "VG32 mineral oil", gt=0)
    p_transition: float = quantity(2.0e5, "Pa", "estimate", "laminar-turbulent transition "
                                   "of the regularised orifice law", gt=0)
    p_floor: float = quantity(1.0e4, "Pa", "estimate", "absolute pressure floor near "
                              "cavitation", gt=0)
    viscous_friction: float = quantity(2000.0, "N s/m", "estimate", "piston and rod seals; "
                                       "5.2 assumption 6 neglects friction (set 0)", ge=0)
    real_valve_x_max: float = quantity(0.020, "m", "given", "5.5.1: maximum opening", gt=0)
    real_valve_area_max: float = quantity(3.14e-4, "m^2", "given", "5.5.1: maximum area",
                                          gt=0)
    real_valve_dp_rated: float = quantity(35.0e5, "Pa", "given", "5.5.1: rated drop per "
                                          "landing", gt=0)
    pump_flow_min: float = quantity(220.0 / 60000.0, "m^3/s", "given", "8.3: 220 l/min",
                                    gt=0)
    pump_flow_max: float = quantity(280.0 / 60000.0, "m^3/s", "given", "8.3: 280 l/min",
                                    gt=0)

    @property
    def alpha(self) -> float:
        """Area ratio A_B / A_A (eq. 5.11)."""
        return self.A_B / self.A_A

    @property
    def x_v_max(self) -> float:
        """Maximum spool displacement K_v U_max (m)."""
        return self.K_v * self.U_max


class Control(_Section):
    """The cascade's rates and design targets (thesis chapters 4, 5, 9)."""

    outer_ts: float = quantity(0.02, "s", "given", "4.2.2: backward-Euler discretisation",
                               gt=0)
    outer_bandwidth: float = quantity(15.0, "rad/s", "given", "4.2.2", gt=0)
    outer_overshoot_max: float = quantity(0.05, "1", "given", "4.2.2: step overshoot < 5 %",
                                          ge=0)
    inner_ts: float = quantity(0.002, "s", "given", "9.2 item 3: 500 Hz", gt=0)
    inner_bandwidth_hz: float = quantity(15.0, "Hz", "given", "4.2.2, 5.6", gt=0)
    imc_order: int = quantity(3, "1", "given", "5.6: IMC filter order", ge=1, le=6)
    imc_lambda: float = quantity(0.012, "s", "given", "5.6: printed IMC time constant", gt=0)


class Environment(_Section):
    """Physical constants."""

    g: float = quantity(9.81, "m/s^2", "given", "standard gravity", ge=0)


class ParameterSet(BaseModel):
    """A complete, validated parameter set.

    ``base`` names the default configuration the set started from: ``"frame"`` (the upper
    frame without the cabin, ``cabin`` is ``None``) or ``"cabin"`` (with the cabin), as the
    thesis studies both. Build one with :func:`activecab.params.default` or
    :func:`activecab.params.load`.
    """

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)

    name: str = "cabin"
    base: Literal["frame", "cabin"] = "cabin"
    geometry: Geometry = Geometry()
    frame: UpperFrame = UpperFrame()
    cabin: Cabin | None = Cabin()
    bushings: Bushings = Bushings()
    hydraulics: Hydraulics = Hydraulics()
    control: Control = Control()
    environment: Environment = Environment()
    # dotted key -> file, for every value a user file overrode (see params.provenance)
    _overrides: dict[str, str] = PrivateAttr(default_factory=dict)

    # ---- derived quantities of the suspended body (upper frame plus cabin) ---------------
    @property
    def mass(self) -> float:
        """Suspended mass m: frame plus cabin (kg)."""
        return self.frame.mass + (self.cabin.mass if self.cabin else 0.0)

    @property
    def static_moment(self) -> float:
        """Static moment m_cab h_cab of the cabin about the joint plane (kg m).

        The composite centre of gravity lies ``static_moment / mass`` above O; gravity's
        tipping stiffness about O is ``g * static_moment`` (eqs. 3.35-3.36).
        """
        return self.cabin.mass * self.cabin.h_cab if self.cabin else 0.0

    @property
    def inertia(self) -> np.ndarray:
        """2x2 roll-pitch inertia about O of the suspended body (kg m^2), M_B of eq. 3.16.

        The cabin's inertia about its own CG is moved to O by the parallel-axis theorem.
        """
        f = self.frame
        ixx, iyy, ixy = f.I_xx, f.I_yy, f.I_xy
        if self.cabin:
            c = self.cabin
            ixx += c.I_xx + c.mass * c.h_cab**2
            iyy += c.I_yy + c.mass * c.h_cab**2
        return np.array([[ixx, ixy], [ixy, iyy]])

    @model_validator(mode="after")
    def _physical(self) -> ParameterSet:
        from activecab.errors import InputError

        h = self.hydraulics
        if h.P_s <= h.P_t:
            raise InputError("hydraulics.P_s", h.P_s, f"supply pressure must exceed the "
                             f"tank pressure hydraulics.P_t = {h.P_t:g} Pa")
        if not h.P_t < h.p_min_work <= h.P_s:
            raise InputError("hydraulics.p_min_work", h.p_min_work, "must lie between "
                             f"P_t = {h.P_t:g} Pa and P_s = {h.P_s:g} Pa")
        if h.A_B >= h.A_A:
            raise InputError("hydraulics.A_B", h.A_B, "the annulus area must be smaller "
                             f"than the piston area hydraulics.A_A = {h.A_A:g} m^2")
        if h.pump_flow_max < h.pump_flow_min:
            raise InputError("hydraulics.pump_flow_max", h.pump_flow_max, "must be >= "
                             f"hydraulics.pump_flow_min = {h.pump_flow_min:g} m^3/s")
        if self.control.inner_ts >= self.control.outer_ts:
            raise InputError("control.inner_ts", self.control.inner_ts, "the force loop "
                             f"must sample faster than control.outer_ts = "
                             f"{self.control.outer_ts:g} s")
        g = self.geometry
        x, y = g.joints()
        a_eq = np.vstack([np.ones(4), y, -x])
        if np.linalg.cond(a_eq) > 1e8:
            key, value = (("geometry.l_w1 + geometry.l_w2", g.l_width)
                          if g.l_width < 1e-6 * max(g.l_length, 1.0) else
                          ("geometry.l_l1 + geometry.l_l2", g.l_length))
            raise InputError(key, value, "must be > 0 m: the joints must span a width "
                             "and a length, else A_eq (eq. 4.3) is singular")
        if g.rod_wall >= g.rod_outer_radius:
            raise InputError("geometry.rod_wall", g.rod_wall, "the rod tube's wall must be "
                             f"thinner than geometry.rod_outer_radius = "
                             f"{g.rod_outer_radius:g} m")
        f = self.frame
        if f.I_xx * f.I_yy <= f.I_xy**2:
            raise InputError("frame.I_xy", f.I_xy, "the inertia matrix must be positive "
                             "definite: I_xy^2 < I_xx I_yy")
        return self
