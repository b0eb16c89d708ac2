"""The plant seam: what the run loop needs from a simulator (3D rig or reference model).

Both :class:`slipmj.reference.ReferencePlant` and the MuJoCo rig implement :class:`Plant`, so
a controller and a scenario run unchanged on either.

Per physics step a plant applies the held motor torque commands through the motor envelope,
evaluates the creep law at the four contacts and advances by ``dt``. It accumulates the energy
audit (motor work, creep dissipation, bearing dissipation) as it goes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Protocol

SNAPSHOT_FIELDS = (
    ("t", 1),
    ("omega_wheel", 4),
    ("omega_rail", 1),
    ("creepage", 4),
    ("creep_force", 4),
    ("normal_load", 4),
    ("torque", 4),
)
"""Names and widths of the flat tuple :meth:`Plant.snapshot` returns, in order (25 floats):
t [s], omega_wheel [rad/s], omega_rail [rad/s], creepage [1], creep_force [N] (on the rail, >0
when the wheel drives), normal_load [N], torque [N m] (delivered by the motor, after the
envelope)."""

SNAPSHOT_WIDTH = sum(w for _, w in SNAPSHOT_FIELDS)


class SampleState(NamedTuple):
    """What a controller sample is given: the TRUE state (a sensor model, if any, lives in the
    sampler): wheel speeds [rad/s] (4), rail speed [rad/s], torques the motors delivered in
    the last step [N m] (4, after the motor envelope)."""

    omega_wheel: tuple[float, float, float, float]
    omega_rail: float
    torque: tuple[float, float, float, float]


class Sampler(Protocol):
    """The controller seam as the plant's step loop calls it, once per sample period:
    ``sampler(t, state) -> four torque commands [N m]``, held until the next sample."""

    def __call__(self, t: float, state: SampleState) -> Sequence[float]: ...


class Plant(Protocol):
    """A simulator of the four-disc rig, stepped at a fixed ``dt``."""

    dt: float  # [s]
    time: float  # [s]
    motor_work: float  # [J] integral of sum T_i omega_i
    creep_dissipation: float  # [J] integral of sum F_i w_i (w slip velocity)
    bearing_dissipation: float  # [J] integral of c omega_rail^2 (+ any other damping)
    command: tuple[float, ...]  # [N m] the last torque commands (a sampler's, or as given)

    def reset(self, omega_wheel: Sequence[float], omega_rail: float) -> None:
        """Set speeds [rad/s], time 0, zero the energy accumulators."""

    def advance(
        self,
        torque: Sequence[float],
        n_steps: int,
        sampler: Sampler | None = None,
        sample_every: int = 1,
    ) -> None:
        """Take ``n_steps`` steps of ``dt`` from the four motor torque commands [N m]; with a
        ``sampler``, the commands become ``sampler(t, state)`` at every step whose index since
        the reset is a multiple of ``sample_every`` (except the call's first) and are held in
        between; the last commands are left in ``command``."""

    def measured_speeds(self) -> tuple[tuple[float, float, float, float], float]:
        """(omega_wheel, omega_rail) [rad/s] as a controller's encoders read them."""

    def snapshot(self) -> tuple[float, ...]:
        """The current state as a flat tuple laid out as :data:`SNAPSHOT_FIELDS`."""

    def kinetic_energy(self) -> float:
        """Kinetic energy of all moving parts [J]."""

    def set_friction(self, axle: int, friction: float) -> None:
        """Change mu of one axle (1-based) from now on (a scenario event)."""

    def set_law(self, axle: int, law) -> None:
        """Change the creep law of one axle (1-based) from now on (a condition event)."""


# -- optional: what a plant with 3D geometry offers for recordings -------------------------

from dataclasses import dataclass, field  # noqa: E402

import numpy as np  # noqa: E402


@dataclass(frozen=True)
class VisualMesh:
    """One triangle mesh fixed to a body: vertices [m] (V, 3) in the mesh frame, faces (F, 3),
    rgba (4,) in [0, 1], and the mesh frame's pose in the body frame: pos [m] (3,),
    quat (4,) as (w, x, y, z) (MuJoCo's order)."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    rgba: tuple[float, float, float, float]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class VisualBody:
    """A rigid body of the rig with its meshes (``moving`` False for the static frame)."""

    name: str
    meshes: tuple[VisualMesh, ...]
    moving: bool = True


@dataclass
class VisualRecord:
    """Poses over time for a 3D view, sampled at the run's visual rate.

    t [s] (m,); poses (m, n_bodies, 7): world position [m] then quaternion (w, x, y, z) per
    body, in the order of ``bodies``; contact_pos [m] (m, 4, 3) world contact points;
    contact_tangent and contact_normal (m, 4, 3): unit vectors, the direction in which a
    positive creep force acts on the rail disc and the direction of the normal load on it.
    """

    bodies: tuple[VisualBody, ...]
    t: np.ndarray
    poses: np.ndarray
    contact_pos: np.ndarray
    contact_tangent: np.ndarray
    contact_normal: np.ndarray
    extra: dict = field(default_factory=dict)


class VisualPlant(Protocol):
    """A plant that can show itself: implemented by the 3D rig, not the reference model."""

    def visual_bodies(self) -> tuple[VisualBody, ...]:
        """The bodies and their meshes (called once)."""

    def visual_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Current (poses (n_bodies, 7), contact_pos (4, 3), contact_tangent (4, 3),
        contact_normal (4, 3)) as in :class:`VisualRecord`."""
