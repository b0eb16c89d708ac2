"""Mass properties of placed meshes: one part, a sum of parts, snapping onto a spin axis."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slipmj.geometry.primitives import frame_matrix, matrix_from_quat, transformed
from slipmj.lazy import lazy_module

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it


def as_tuple(v) -> tuple[float, ...]:
    """Plain floats (and -0.0 made 0.0), for frozen dataclasses and reproducible files."""
    return tuple(float(x) + 0.0 for x in v)


@dataclass(frozen=True)
class MassProperties:
    """Mass [kg], centre of mass (3) [m] and inertia (3x3) [kg m^2] about it, in a body frame."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]

    def moment_about(self, axis) -> float:
        """Moment of inertia [kg m^2] about the line through the COM along unit ``axis``."""
        a = np.asarray(axis, dtype=float)
        return float(a @ np.asarray(self.inertia) @ a)

    def scaled_inertia(self, factor: float) -> MassProperties:
        """The same mass and COM with the inertia tensor times ``factor``."""
        rows = tuple(as_tuple(np.asarray(r) * factor) for r in self.inertia)
        return MassProperties(self.mass, self.com, rows)  # type: ignore[arg-type]


def mass_of(mesh: trimesh.Trimesh, density: float, pos, quat) -> MassProperties:
    """Mass properties of ``mesh`` of ``density`` [kg/m^3] placed at pos [m] / quat (w, x, y,
    z) in a body (trimesh's volume integrals of the closed mesh)."""
    placed = transformed(mesh, frame_matrix(matrix_from_quat(quat), pos))
    mp = placed.mass_properties
    inertia = np.asarray(mp.inertia) * (density / mp.density)
    return MassProperties(
        float(density * mp.volume),
        as_tuple(mp.center_mass),  # type: ignore[arg-type]
        tuple(as_tuple(r) for r in inertia),  # type: ignore[arg-type]
    )


def combine(items: list[MassProperties]) -> MassProperties:
    """Sum of mass properties in one frame (parallel-axis theorem)."""
    m = float(sum(i.mass for i in items))
    c = sum(i.mass * np.asarray(i.com) for i in items) / m
    inertia = np.zeros((3, 3))
    for i in items:
        dv = np.asarray(i.com) - c
        inertia += np.asarray(i.inertia) + i.mass * (dv @ dv * np.eye(3) - np.outer(dv, dv))
    return MassProperties(m, as_tuple(c), tuple(as_tuple(r) for r in inertia))  # type: ignore[arg-type]


def axisymmetric(mp: MassProperties, axis_index: int, tol: float = 2e-6) -> MassProperties:
    """Snap a body that turns about a principal axis through its origin onto that axis.

    The parts are round about the axis, so the COM lies on it and the products of inertia
    with it vanish; the meshes' 1 um vertex rounding leaves ~1e-9 of both. Values past
    ``tol`` [m] (COM) or ``tol`` relative (products) mean a real asymmetry and raise.
    """
    com = list(mp.com)
    inertia = np.array(mp.inertia)
    scale = float(np.trace(inertia))
    for k in range(3):
        if k == axis_index:
            continue
        if abs(com[k]) > tol:
            raise ValueError(f"centre of mass {mp.com} is off the spin axis")
        com[k] = 0.0
        if abs(inertia[k, axis_index]) > tol * scale:
            raise ValueError(f"inertia {mp.inertia} has products with the spin axis")
        inertia[k, axis_index] = inertia[axis_index, k] = 0.0
    return MassProperties(float(mp.mass), as_tuple(com), tuple(as_tuple(r) for r in inertia))  # type: ignore[arg-type]
