"""Frozen dataclasses of a loaded parameter set. SI units throughout.

Field names follow the TOML keys; each section's docstring says where the values come from.
The provenance of every value (unit and source, as written in the file, or the formula of a
derived value) is in :attr:`RigParameters.provenance`, keyed by dotted name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Provenance:
    """Unit and source of one value: the paper's table/equation, or 'inferred: how'."""

    unit: str
    source: str


@dataclass(frozen=True)
class Material:
    """Steel of discs, shaft and screw."""

    density: float  # [kg/m^3]
    young_modulus: float  # [Pa]
    poisson_ratio: float  # [1]
    yield_strength: float  # [Pa]
    gravity: float  # [m/s^2]

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))


@dataclass(frozen=True)
class Wheel:
    """Small disc ('wheel') common values; radius may be overridden per axle."""

    radius: float  # [m]
    width: float  # [m]
    bore: float  # [m]
    rotor_inertia: float  # [kg m^2]
    crown_radius: float | None  # [m]; None = flat disc (line contact)
    inertia: float | None  # [kg m^2] J_w override, None = derived


@dataclass(frozen=True)
class Rail:
    """Large disc ('rail') common values; radius may be overridden per axle."""

    radius: float  # [m]
    width: float  # [m]
    weight: float  # [N]


@dataclass(frozen=True)
class Shaft:
    """The shaft carrying the four large discs, and its bearings' damping."""

    diameter: float  # [m]
    length: float  # [m]
    weight: float  # [N]
    journal_diameter: float  # [m]
    journal_length: float  # [m]
    damping: float  # [N m s/rad]
    disc_positions: tuple[float, ...]  # [m] from the body's left end
    inertia: float | None  # [kg m^2] J_eq override, None = derived
    torsion: str | None = None  # 'rigid' (None: absent) or 'elastic'
    loss_factor: float | None = None  # [1] material loss factor of the elastic shaft


@dataclass(frozen=True)
class Contact:
    """Common contact values; friction and normal load may be overridden per axle."""

    friction: float  # [1]
    normal_load: float  # [N]
    reference_load: float  # [N]
    creep_coefficient: float | None  # [N]; None = Hertz + Kalker
    line_contact_creep: str = "elliptical-limit"  # flat discs: 'elliptical-limit' or 'carter'


@dataclass(frozen=True)
class Motor:
    """Induction motor of each small disc (Table 1)."""

    rated_power: float  # [W]
    rated_torque: float  # [N m]
    poles: int  # [1]
    supply_frequency: float  # [Hz]
    breakdown_torque_ratio: float  # [1]

    @property
    def synchronous_speed(self) -> float:
        """Synchronous speed 2*pi*f / (poles/2) [rad/s]."""
        return 2.0 * math.pi * self.supply_frequency / (self.poles / 2.0)

    @property
    def base_speed(self) -> float:
        """Speed at which rated torque gives rated power, P/T [rad/s]."""
        return self.rated_power / self.rated_torque


@dataclass(frozen=True)
class PowerScrew:
    """Trapezoidal power screw (DIN 103) pressing each small disc onto its large disc."""

    nominal_diameter: float  # [m]
    minor_diameter: float  # [m]
    pitch_diameter: float  # [m]
    pitch: float  # [m]
    thread_depth: float  # [m]
    root_flat: float  # [m]
    length: float  # [m]
    nut_length: float  # [m]


@dataclass(frozen=True)
class Layout:
    """Placement of the small discs around the large ones."""

    wheel_azimuth: tuple[float, ...]  # [rad] (file holds degrees)


@dataclass(frozen=True)
class Axle:
    """One axle's resolved values: the common ones with its ``[axles.N]`` overrides applied."""

    index: int  # 1-based
    wheel_radius: float  # [m] r_i
    rail_radius: float  # [m] R_i
    friction: float  # [1] mu_i
    normal_load: float  # [N] N_i
    wheel_inertia: float  # [kg m^2] J_w_i (disc + rotor)
    shaft_position: float  # [m] large-disc centre along the shaft body
    wheel_azimuth: float  # [rad]
    coupling_stiffness: float | None = None  # [N m/rad]; None = rigid coupling
    coupling_damping: float | None = None  # [N m s/rad]; None = from psi, or 0
    wheel_runout: float = 0.0  # [m] small-disc eccentricity
    wheel_runout_phase: float = 0.0  # [rad] (file holds degrees)
    rail_runout: float = 0.0  # [m] large-disc eccentricity
    rail_runout_phase: float = 0.0  # [rad] (file holds degrees)


@dataclass(frozen=True)
class RigParameters:
    """A whole parameter set: the single source of truth for geometry, models and checks."""

    name: str
    title: str
    version: int
    references: tuple[str, ...]
    source_file: Path | None
    material: Material
    wheel: Wheel
    rail: Rail
    shaft: Shaft
    contact: Contact
    motor: Motor
    power_screw: PowerScrew
    layout: Layout
    axles: tuple[Axle, ...]
    rail_inertia: float  # [kg m^2] J_eq (4 large discs + shaft)
    provenance: dict[str, Provenance] = field(compare=False, repr=False)
    raw: dict = field(compare=False, repr=False)
    """The validated file content (with overrides applied): what inputs.toml records."""

    @property
    def mass_rail_disc(self) -> float:
        """Mass of one large disc from its stated weight [kg]."""
        return self.rail.weight / self.material.gravity

    @property
    def mass_shaft(self) -> float:
        """Mass of the shaft from its stated weight [kg]."""
        return self.shaft.weight / self.material.gravity
