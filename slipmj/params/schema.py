"""What a parameter file may hold: for every key its unit, its allowed range and its shape.

The schema is the one place that says what is allowed; the loader checks every value against it
and the error messages quote it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

N_AXLES = 4
"""The rig has four axles (small discs), numbered 1..4 as in the paper."""


@dataclass(frozen=True)
class Check:
    """An allowed range of a float; ``text`` is what an error message says is allowed."""

    low: float
    high: float
    low_open: bool
    high_open: bool
    text: str

    def ok(self, x: float) -> bool:
        if not math.isfinite(x):
            return False
        lo = x > self.low if self.low_open else x >= self.low
        hi = x < self.high if self.high_open else x <= self.high
        return lo and hi


POSITIVE = Check(0.0, math.inf, True, True, "a finite number > 0")
NONNEGATIVE = Check(0.0, math.inf, False, True, "a finite number >= 0")
FRICTION = Check(0.0, 1.5, True, False, "a friction coefficient in (0, 1.5]")
POISSON = Check(0.0, 0.5, True, True, "a Poisson ratio in (0, 0.5)")
FINITE = Check(-math.inf, math.inf, True, True, "a finite number")
FRACTION = Check(0.0, 1.0, False, False, "a number in [0, 1]")

LINE_CONTACT_CREEP = ("elliptical-limit", "carter")
"""contact.line_contact_creep: the first is the default when the key is absent."""
SHAFT_TORSION = ("rigid", "elastic")
"""shaft.torsion: the large discs on one rigid body (the paper's), or on an elastic shaft."""
SCREW_MODES = ("force", "position")
"""screw.mode: constant preload force (the paper's), or the screw's travel set by the hand
wheel (the load follows the series stiffness chain)."""
RIGID = "rigid"
"""The word a coupling stiffness may be instead of a number: no coupling compliance."""


def within(low: float, high: float, why: str, *, low_open: bool = True) -> Check:
    """A physically meaningful range (low, high] with its reason, quoted by error messages."""
    bracket = "(" if low_open else "["
    return Check(low, high, low_open, False, f"a number in {bracket}{low:g}, {high:g}] ({why})")


# Physically meaningful ranges; each says why. A laboratory rig: sizes from 1 mm to 10 m.
LENGTH = within(1e-3, 10.0, "a laboratory rig's size: 1 mm to 10 m")
SMALL_LENGTH = within(1e-5, 1.0, "a screw or thread dimension: 10 um to 1 m")
DENSITY = within(500.0, 25e3, "solid engineering materials: wood 500 to osmium 22 600 kg/m^3")
MODULUS = within(1e8, 1.2e12, "solids: soft polymers 0.1 GPa to diamond 1 200 GPa")
STRENGTH = within(1e6, 1e10, "engineering materials: 1 MPa to 10 GPa")
GRAVITY = within(0.1, 30.0, "from a small moon to Jupiter's 24.8 m/s^2")
INERTIA = within(0.0, 1e4, "a laboratory rig's rotor: at most 10^4 kg m^2", low_open=False)
POS_INERTIA = within(0.0, 1e4, "a laboratory rig's rotor: at most 10^4 kg m^2")
WEIGHT = within(0.0, 1e6, "a laboratory rig's part: at most 100 t")
DAMPING = within(0.0, 1e4, "bearing damping: 0 (frictionless) to 10^4 N m s/rad", low_open=False)
LOAD = within(0.0, 1e6, "a contact load up to 1 MN (the rig itself allows 10 kN)")
CREEP_COEFFICIENT = within(
    1e2,
    1e9,
    "K = a b G C11: 10^9 N is ~25x a 10 mm steel contact's; beyond it the creep solve "
    "loses all precision",
)
POWER = within(0.0, 1e7, "a test-rig motor: at most 10 MW")
TORQUE = within(0.0, 1e5, "a test-rig motor: at most 100 kN m")
POLES = within(1.0, 64.0, "an induction motor's pole count: 2 to 64")
FREQUENCY = within(0.0, 1e3, "a supply frequency up to 1 kHz")
BREAKDOWN = within(
    1.0, 10.0, "an induction motor's breakdown/rated torque: 1 to 10", low_open=False
)
AZIMUTH = within(-360.0, 360.0, "an angle in degrees", low_open=False)


@dataclass(frozen=True)
class Field:
    """One key of a section: its unit (as written in the file), range and shape.

    ``length`` is None for a scalar, else the number of list elements required.
    ``required`` False means the key may be absent (the model then derives the value).
    """

    unit: str
    check: Check
    length: int | None = None
    required: bool = True
    integer: bool = False
    doc: str = ""
    choices: tuple[str, ...] | None = None
    """For a text-valued key: the allowed values (``check`` is then unused)."""
    words: tuple[str, ...] = ()
    """For a numeric key: words also allowed instead of a number (e.g. ``"rigid"``)."""


SECTIONS: dict[str, dict[str, Field]] = {
    "material": {
        "density": Field("kg/m^3", DENSITY, doc="steel density"),
        "young_modulus": Field("Pa", MODULUS, doc="Young's modulus E"),
        "poisson_ratio": Field("1", POISSON, doc="Poisson ratio nu"),
        "yield_strength": Field("Pa", STRENGTH, doc="yield strength of the shaft and screw steel"),
        "gravity": Field("m/s^2", GRAVITY, doc="standard gravity"),
    },
    "wheel": {
        "radius": Field("m", LENGTH, doc="small disc radius r (per axle override possible)"),
        "width": Field("m", LENGTH, doc="small disc width"),
        "bore": Field("m", LENGTH, doc="small disc bore = motor shaft diameter"),
        "rotor_inertia": Field("kg*m^2", INERTIA, doc="motor rotor polar inertia"),
        "crown_radius": Field(
            "m",
            within(1e-3, 1e4, "a crown radius from 1 mm to 10 km (nearly flat)"),
            required=False,
            doc="transverse crown radius; absent = flat disc",
        ),
        "inertia": Field(
            "kg*m^2",
            POS_INERTIA,
            required=False,
            doc="J_w override; absent = steel disc from dimensions + rotor_inertia",
        ),
    },
    "rail": {
        "radius": Field("m", LENGTH, doc="large disc radius R (per axle override possible)"),
        "width": Field("m", LENGTH, doc="large disc width"),
        "weight": Field("N", WEIGHT, doc="weight of one large disc"),
    },
    "shaft": {
        "diameter": Field("m", LENGTH, doc="shaft body diameter under the discs"),
        "length": Field("m", LENGTH, doc="shaft body length carrying the discs"),
        "weight": Field("N", WEIGHT, doc="total shaft weight"),
        "journal_diameter": Field("m", LENGTH, doc="journal diameter in the bearings"),
        "journal_length": Field("m", LENGTH, doc="length of each journal"),
        "damping": Field("N*m*s/rad", DAMPING, doc="bearing viscous damping c"),
        "disc_positions": Field(
            "m",
            within(0.0, 10.0, "on a shaft of at most 10 m", low_open=False),
            length=N_AXLES,
            doc="large-disc centres from the body's left end",
        ),
        "inertia": Field(
            "kg*m^2",
            POS_INERTIA,
            required=False,
            doc="J_eq override; absent = four discs and shaft from their weights",
        ),
        "torsion": Field(
            "-",
            FINITE,
            required=False,
            choices=SHAFT_TORSION,
            doc="the shaft between the large discs: rigid (one body) or elastic (G J / L)",
        ),
        "loss_factor": Field(
            "1",
            within(0.0, 0.5, "a metal's material loss factor: 0 to 0.5", low_open=False),
            required=False,
            doc="material loss factor eta of the elastic shaft",
        ),
    },
    "contact": {
        "friction": Field("1", FRICTION, doc="adhesion coefficient mu (per axle override)"),
        "normal_load": Field("N", LOAD, doc="normal load N per contact (per axle override)"),
        "reference_load": Field("N", LOAD, doc="N0 of eq 47"),
        "creep_coefficient": Field(
            "N",
            CREEP_COEFFICIENT,
            required=False,
            doc="K = a*b*G*C11 override; absent = Hertz contact + Kalker C11",
        ),
        "line_contact_creep": Field(
            "-",
            FINITE,
            required=False,
            choices=LINE_CONTACT_CREEP,
            doc="flat discs: K from Kalker's elliptical limit (paper eq 48) or Carter's 2-D theory",
        ),
    },
    "motor": {
        "rated_power": Field("W", POWER, doc="rated output power"),
        "rated_torque": Field("N*m", TORQUE, doc="rated output torque"),
        "poles": Field("1", POLES, integer=True, doc="number of poles"),
        "supply_frequency": Field("Hz", FREQUENCY, doc="rated supply frequency"),
        "breakdown_torque_ratio": Field("1", BREAKDOWN, doc="breakdown / rated torque"),
    },
    "power_screw": {
        "nominal_diameter": Field("m", LENGTH, doc="d of the Tr thread"),
        "minor_diameter": Field("m", LENGTH, doc="d3, core diameter"),
        "pitch_diameter": Field("m", LENGTH, doc="d2, flank diameter"),
        "pitch": Field("m", SMALL_LENGTH, doc="P, lead of a single-start thread"),
        "thread_depth": Field(
            "m", SMALL_LENGTH, doc="thread depth as the paper gives it (DIN 103 h3)"
        ),
        "root_flat": Field("m", SMALL_LENGTH, doc="width of the thread root"),
        "length": Field("m", LENGTH, doc="screw length L"),
        "nut_length": Field("m", LENGTH, doc="engaged nut length m"),
    },
    "coupling": {  # optional section (slipmj.drivetrain.coupling): absent = rigid coupling
        "stiffness": Field(
            "N*m/rad",
            POSITIVE,
            required=False,
            words=(RIGID,),
            doc='motor-to-disc coupling torsional stiffness, or "rigid"',
        ),
        "damping": Field(
            "N*m*s/rad", NONNEGATIVE, required=False, doc="motor-to-disc coupling damping"
        ),
        "relative_damping": Field(
            "1",
            within(0.0, 10.0, "an elastomer's relative damping psi: 0 to 10", low_open=False),
            required=False,
            doc="catalogue psi; gives the damping at the coupling mode when damping is absent",
        ),
    },
    "screw": {  # optional (slipmj.drivetrain.preload): absent = force-set preload (today)
        "mode": Field(
            "-",
            FINITE,
            required=False,
            choices=SCREW_MODES,
            doc="force (constant preload) or position (travel set; the load follows the chain)",
        ),
        "stiffness": Field(
            "N/m",
            POSITIVE,
            required=False,
            doc="screw, nut, carriage, frame series stiffness (position mode)",
        ),
    },
    "runout": {  # optional, superseded by axles.N.*_runout (read with a FutureWarning)
        "wheel": Field(
            "m", NONNEGATIVE, length=N_AXLES, required=False, doc="small-disc eccentricity"
        ),
        "wheel_phase": Field("deg", FINITE, length=N_AXLES, required=False, doc="its phase"),
        "rail": Field(
            "m", NONNEGATIVE, length=N_AXLES, required=False, doc="large-disc eccentricity"
        ),
        "rail_phase": Field("deg", FINITE, length=N_AXLES, required=False, doc="its phase"),
    },
    "bearing": {  # optional (slipmj.drivetrain.bearing): absent = the paper's viscous c only
        "lubricant_viscosity": Field(
            "m^2/s",
            POSITIVE,
            required=False,
            doc="present = Palmgren friction torque of the shaft bearings beside c",
        ),
    },
    "layout": {
        "wheel_azimuth": Field(
            "deg",
            AZIMUTH,
            length=N_AXLES,
            doc=(
                "where each small disc touches its large disc: the wheel centre lies along"
                " (cos a, 0, -sin a) from the shaft axis (world y); 0 = +x side, 180 = -x side"
            ),
        ),
    },
}

AXLE_KEYS: dict[str, tuple[str, str]] = {
    "wheel_radius": ("wheel", "radius"),
    "rail_radius": ("rail", "radius"),
    "friction": ("contact", "friction"),
    "normal_load": ("contact", "normal_load"),
}
"""Keys an ``[axles.N]`` table may override, and the common key each defaults to."""

AXLE_COMMON_OPTIONAL: dict[str, tuple[str, str]] = {
    "coupling_stiffness": ("coupling", "stiffness"),
    "coupling_damping": ("coupling", "damping"),
}
"""Per-axle overrides of optional common keys (absent common key: rigid / derived)."""

AXLE_ONLY: dict[str, Field] = {
    "wheel_runout": Field(
        "m",
        within(0.0, 1e-2, "an eccentricity up to 10 mm", low_open=False),
        doc="small-disc eccentricity e_w",
    ),
    "wheel_runout_phase": Field("deg", FINITE, doc="its phase at t = 0"),
    "rail_runout": Field(
        "m",
        within(0.0, 1e-2, "an eccentricity up to 10 mm", low_open=False),
        doc="large-disc eccentricity e_R",
    ),
    "rail_runout_phase": Field("deg", FINITE, doc="its phase at t = 0"),
}
"""Per-axle keys with no common value (0 when absent): the discs' runout."""

META_KEYS = {"name": str, "title": str, "version": int, "references": list}
