"""Mesh primitives: solids of revolution, boxes, spheres, a helical thread; rounding; mass.

Every generator returns a closed, outward-oriented triangle mesh as a :class:`trimesh.Trimesh`
whose vertices are rounded to :data:`VERTEX_DECIMALS` decimals of a metre, so that the files
written from it (and the mass properties computed from it) are the same on every machine.

Round parts are regular polygons of ``sections`` sides whose radii are scaled by
:func:`area_factor` so that each polygon has the area of its circle: a revolved part then has
the volume (mass) of the true solid of revolution, and its polar inertia too, to a few 1e-6
(the residual is the rounding of the vertices to 1 um; see tests/test_geometry.py).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from slipmj.lazy import lazy_module

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it

VERTEX_DECIMALS = 6
"""Vertices are rounded to 1e-6 m (1 um): far below any visible or mass-relevant size."""


def area_factor(sections: int) -> float:
    """Radius scale making a regular ``sections``-gon's area equal to its circle's [1].

    A regular n-gon of circumradius a has area (n/2) a^2 sin(2 pi/n); setting it to pi r^2
    gives a = r sqrt(2 pi / (n sin(2 pi / n))).
    """
    n = int(sections)
    return math.sqrt(2.0 * math.pi / (n * math.sin(2.0 * math.pi / n)))


def finish(vertices: np.ndarray, faces: np.ndarray) -> trimesh.Trimesh:
    """Round the vertices, build the mesh, orient it outward (positive volume)."""
    v = np.round(np.asarray(vertices, dtype=np.float64), VERTEX_DECIMALS) + 0.0  # no -0.0
    f = np.asarray(faces, dtype=np.int64)
    mesh = trimesh.Trimesh(vertices=v, faces=f, process=False, validate=False)
    if mesh.volume < 0.0:
        mesh = trimesh.Trimesh(vertices=v, faces=f[:, ::-1].copy(), process=False, validate=False)
    return mesh


def revolve(profile: Sequence[tuple[float, float]], sections: int) -> trimesh.Trimesh:
    """Solid of revolution about the local z axis.

    profile: a closed, simple polygon of (r, z) points [m] (r >= 0, no repeated last point);
    points with r = 0 lie on the axis and become single vertices. sections: polygon sides.
    """
    k = area_factor(sections)
    n = int(sections)
    ang = 2.0 * math.pi * np.arange(n) / n
    cos, sin = np.cos(ang), np.sin(ang)
    verts: list[np.ndarray] = []
    rings: list[list[int]] = []
    count = 0
    for r, z in profile:
        if r < 0.0:
            raise ValueError(f"profile radius must be >= 0, got {r}")
        if r == 0.0:
            verts.append(np.array([[0.0, 0.0, z]]))
            rings.append([count] * n)
            count += 1
        else:
            rr = k * r
            verts.append(np.column_stack([rr * cos, rr * sin, np.full(n, z)]))
            rings.append(list(range(count, count + n)))
            count += n
    faces: list[tuple[int, int, int]] = []
    m = len(profile)
    for a in range(m):
        b = (a + 1) % m
        ra, rb = rings[a], rings[b]
        on_a, on_b = profile[a][0] == 0.0, profile[b][0] == 0.0
        if on_a and on_b:
            continue
        for j in range(n):
            jn = (j + 1) % n
            if on_a:
                faces.append((ra[0], rb[j], rb[jn]))
            elif on_b:
                faces.append((ra[j], rb[0], ra[jn]))
            else:
                faces.append((ra[j], rb[j], rb[jn]))
                faces.append((ra[j], rb[jn], ra[jn]))
    return finish(np.vstack(verts), np.array(faces))


def tube(r_in: float, r_out: float, z0: float, z1: float, sections: int) -> trimesh.Trimesh:
    """Annular cylinder (r_in = 0: solid) from z0 to z1 about the local z axis [m]."""
    if r_in > 0.0:
        return revolve([(r_in, z0), (r_out, z0), (r_out, z1), (r_in, z1)], sections)
    return revolve([(0.0, z0), (r_out, z0), (r_out, z1), (0.0, z1)], sections)


def box(size: Sequence[float], centre: Sequence[float] = (0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    """Axis-aligned box of full size (x, y, z) [m] centred at ``centre`` [m]."""
    b = trimesh.creation.box(extents=[float(s) for s in size])
    return finish(b.vertices + np.asarray(centre, dtype=np.float64), b.faces)


def sphere(radius: float, centre: Sequence[float], subdivisions: int = 1) -> trimesh.Trimesh:
    """Icosphere of ``radius`` [m] at ``centre`` [m] (its volume is a little under the ball's)."""
    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=float(radius))
    return finish(s.vertices + np.asarray(centre, dtype=np.float64), s.faces)


def concatenate(meshes: Sequence[trimesh.Trimesh]) -> trimesh.Trimesh:
    """Several closed shells as one mesh (not a boolean union: overlaps count twice)."""
    verts, faces, offset = [], [], 0
    for m in meshes:
        verts.append(np.asarray(m.vertices))
        faces.append(np.asarray(m.faces) + offset)
        offset += len(m.vertices)
    return finish(np.vstack(verts), np.vstack(faces))


def transformed(mesh: trimesh.Trimesh, matrix: np.ndarray) -> trimesh.Trimesh:
    """A copy of ``mesh`` moved by the 4x4 homogeneous ``matrix`` (rounded again)."""
    v = np.asarray(mesh.vertices) @ matrix[:3, :3].T + matrix[:3, 3]
    f = np.asarray(mesh.faces)
    if np.linalg.det(matrix[:3, :3]) < 0.0:
        f = f[:, ::-1]
    return finish(v, f)


def helical_ridge(
    profile: Sequence[tuple[float, float]],
    pitch: float,
    z_start: float,
    turns: float,
    sections_per_turn: int,
) -> trimesh.Trimesh:
    """A closed polygonal cross-section swept along a helix about the local z axis.

    profile: the section in the axial half-plane as (u, rho) points [m] (u axial offset,
    rho radius), a simple polygon; pitch [m] advance per turn; z_start [m] where u = 0 starts;
    turns: number of turns (the ridge ends flat at both ends); sections_per_turn: steps.
    Right-handed: z grows with the angle.
    """
    n_steps = max(2, int(round(turns * sections_per_turn)))
    theta = 2.0 * math.pi * turns * np.arange(n_steps + 1) / n_steps
    p = len(profile)
    verts = np.zeros((n_steps + 1, p, 3))
    for k, (u, rho) in enumerate(profile):
        verts[:, k, 0] = rho * np.cos(theta)
        verts[:, k, 1] = rho * np.sin(theta)
        verts[:, k, 2] = z_start + pitch * theta / (2.0 * math.pi) + u
    flat = verts.reshape(-1, 3)
    faces = []
    for s in range(n_steps):
        for k in range(p):
            kn = (k + 1) % p
            a, b = s * p + k, s * p + kn
            c, d = (s + 1) * p + kn, (s + 1) * p + k
            faces.append((a, b, c))
            faces.append((a, c, d))
    last = n_steps * p
    for k in range(1, p - 1):  # end caps: fans of the (convex) section
        faces.append((0, k + 1, k))
        faces.append((last, last + k, last + k + 1))
    return finish(flat, np.array(faces))


def quat_from_matrix(rot: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z), w >= 0, of a 3x3 rotation matrix (mujoco.mju_mat2Quat)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rot, dtype=np.float64).ravel())
    if q[0] < 0.0:
        q = -q
    return tuple(float(x) + 0.0 for x in q)  # type: ignore[return-value]


def matrix_from_quat(quat: Sequence[float]) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (w, x, y, z) (mujoco.mju_quat2Mat)."""
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(quat, dtype=np.float64))
    return m.reshape(3, 3)


def frame_matrix(
    rot: np.ndarray | None = None, pos: Sequence[float] = (0.0, 0.0, 0.0)
) -> np.ndarray:
    """4x4 homogeneous transform from a 3x3 rotation (default identity) and a position."""
    t = np.eye(4)
    if rot is not None:
        t[:3, :3] = rot
    t[:3, 3] = pos
    return t


def rot_y(angle: float) -> np.ndarray:
    """Rotation about y by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> np.ndarray:
    """Rotation about z by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# Columns are the images of the local x, y, z axes.
Z_TO_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
"""Rotation taking a part's local z axis to +y (its local y to -z): about x by -90 deg."""
Z_TO_X = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
"""Rotation taking a part's local z axis to +x (about y by +90 deg)."""
