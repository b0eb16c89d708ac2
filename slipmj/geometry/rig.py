"""What slipmj.geometry produces: the rig's meshes, bodies, placed parts and mass properties."""

from __future__ import annotations

from dataclasses import dataclass, field

from slipmj.geometry.mass import MassProperties
from slipmj.geometry.parts import BearingGeometry
from slipmj.lazy import lazy_module
from slipmj.params import RigParameters

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it

IDENTITY_QUAT = (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Part:
    """One placed mesh: geom ``name`` showing mesh ``mesh`` in body ``body`` at pos/quat.

    material: a key of constants.COLOURS; density [kg/m^3] for the mass properties, None for
    parts of static bodies and visual-only parts.
    """

    name: str
    mesh: str
    body: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    material: str
    density: float | None = None


@dataclass(frozen=True)
class BodyPose:
    """A body's frame relative to its parent: pos [m], quat (w, x, y, z)."""

    name: str
    parent: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]


@dataclass(frozen=True)
class AxleLayout:
    """Where axle i's parts are. index is 1-based; vectors in world coordinates [m]."""

    index: int
    wheel_radius: float
    rail_radius: float
    disc_y: float  # large-disc centre along y [m]
    normal: tuple[float, float, float]  # d_i: from the shaft axis towards the wheel centre
    tangent: tuple[float, float, float]  # t_i = y x d_i: the rail surface's motion direction
    wheel_centre: tuple[float, float, float]
    contact_point: tuple[float, float, float]  # on the large disc's rim
    frame: tuple[tuple[float, float, float], ...]  # carriage frame (rows of the matrix)
    motor_side: int  # +1: motor towards +y, -1: towards -y (world)
    local_motor_side: int  # the same along the carriage's local y


@dataclass(repr=False)
class RigGeometry:
    """Everything the MJCF builder needs: meshes, bodies, placed parts, mass properties."""

    params: RigParameters
    axis_height: float
    extension: float  # motor-shaft extension from the wheel mid-plane to the drive end [m]
    rotor_radius: float
    meshes: dict[str, trimesh.Trimesh] = field(default_factory=dict)
    bodies: dict[str, BodyPose] = field(default_factory=dict)
    parts: list[Part] = field(default_factory=list)
    axles: list[AxleLayout] = field(default_factory=list)
    mass: dict[str, MassProperties] = field(default_factory=dict)
    bearings: list[BearingGeometry] = field(default_factory=list)
    component_mass: dict[str, float] = field(default_factory=dict)
    """Masses [kg] of single parts for the checks against the paper's weights: 'rail_disc_i',
    'rail_shaft' (body and journals), 'wheel_disc_i', 'rotor', 'stator'."""

    def __repr__(self) -> str:
        return (
            f"RigGeometry({self.params.name!r}, {len(self.meshes)} meshes, "
            f"{len(self.parts)} parts, axis_height={self.axis_height:.4f})"
        )

    def add_mesh(self, name: str, mesh: trimesh.Trimesh) -> str:
        """Register ``mesh`` under ``name`` (once); it must be a closed, outward solid."""
        if name in self.meshes:
            raise ValueError(f"duplicate mesh {name}")
        if not mesh.is_watertight or mesh.volume <= 0.0:
            raise ValueError(f"mesh {name} is not a closed, outward-oriented solid")
        self.meshes[name] = mesh
        return name

    def add_part(
        self,
        name: str,
        mesh: str,
        body: str,
        pos=(0.0, 0.0, 0.0),
        quat=IDENTITY_QUAT,
        material: str = "steel",
        density: float | None = None,
    ) -> Part:
        """Place mesh ``mesh`` as geom ``name`` in ``body`` at pos [m] / quat (w, x, y, z)."""
        part = Part(name, mesh, body, tuple(pos), tuple(quat), material, density)  # type: ignore[arg-type]
        self.parts.append(part)
        return part

    def parts_of(self, body: str) -> list[Part]:
        return [p for p in self.parts if p.body == body]
