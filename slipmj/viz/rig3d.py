"""The 3D part of a recording: the rig's meshes and poses, contact-force arrows, spin markers.

Entities (times on ``sim_time``)::

    rig                                static view coordinates (MuJoCo: right-handed, z up)
    rig/<body>                         Transform3D over time (static bodies: once)
    rig/<body>/<mesh>                  static Mesh3D + its pose in the body frame
    rig/<wheel body>/spin_marker       a spoke on the disc's face, turning with the disc;
                                       its label states the true speed and the pose rate
    rig/contacts/creep_force           Arrows3D, 4 per frame, along the contact tangent
    rig/contacts/normal_load           Arrows3D, 4 per frame, along the contact normal

Poses are sampled at the run's visual rate (25 frames/s): a disc turning more than half a
turn per frame (above pi x 25 = 78.5 rad/s) cannot be shown truly by poses at that rate (it
appears slower or backwards), so each wheel carries a spoke at its true angle and a label
with its true speed, saying when the picture aliases.

The arrows start at the contact points moved along the shaft axis to the discs' face on the
camera's side (between the discs they would be hidden), so the default camera sees them.
"""

from __future__ import annotations

import hashlib
import math

import mujoco
import numpy as np

from slipmj.diskcache import memo_arrays
from slipmj.lazy import lazy_module
from slipmj.mjcf import names
from slipmj.plant import VisualBody, VisualRecord
from slipmj.viz.plots import friction_series, lighter
from slipmj.viz.rrutil import part, time_column
from slipmj.viz.style import AXLE_RGBA

trimesh = lazy_module("trimesh")  # ~1 s to import: only for normals not in the user cache

ARROW_FRACTION = 0.5
"""The longest arrow is this fraction of the largest rail disc radius (0.15 m on the paper's
rig: well out of the 60 mm wheels): the normal-load arrows are scaled so that the set's
largest N is that long, the creep-force arrows so that the largest mu N of the run's friction
timeline is (a creep arrow at full length = the adhesion limit). Scales come from the
parameter set and the scenario, so they are known before the run (the live stream)."""
ARROW_RADIUS = 0.008  # [m]
FACE_CLEARANCE = 0.006
"""[m] How far in front of a disc's face the arrows and spin markers sit (not inside it)."""


def arrow_length(config) -> float:
    """[m] Length of the longest arrow (see :data:`ARROW_FRACTION`)."""
    return ARROW_FRACTION * max(a.rail_radius for a in config.params.axles)


def arrow_scales(config) -> tuple[float, float]:
    """(normal, creep) arrow scales [m/N] from the parameter set and scenario."""
    axles = config.params.axles
    n_max = max(abs(a.normal_load) for a in axles)
    t_events = np.asarray([0.0] + [e.t for e in config.scenario.events])
    mu = friction_series(config, t_events)
    f_max = float(np.max(np.abs(mu * np.asarray([a.normal_load for a in axles]))))
    length = arrow_length(config)
    return (length / n_max if n_max > 0 else 0.0, length / f_max if f_max > 0 else 0.0)


def face_offset(config) -> float:
    """[m] From a contact's mid-plane to just in front of the wider disc's face."""
    p = config.params
    return 0.5 * max(p.wheel.width, p.rail.width) + FACE_CLEARANCE


def shaft_axis(tangent: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Unit shaft axis (3,) from one contact's tangent and normal (tangent = axis x out,
    normal = -out, so axis = tangent x normal), made to point towards the camera (-y first,
    see :data:`CAMERA_DIRECTION`)."""
    axis = np.cross(tangent, normal)
    axis /= max(float(np.linalg.norm(axis)), 1e-12)
    return axis if float(np.dot(axis, CAMERA_DIRECTION)) >= 0 else -axis


CAMERA_DIRECTION = np.array([0.35, -0.55, 0.76])
"""From the rig's centre towards the default camera (above, in front): it looks down into
the gaps between the discs, where the arrows sit, past the motors (outside, lower)."""


def camera(visual: VisualRecord) -> tuple[np.ndarray, np.ndarray]:
    """(eye position, look target) [m] of the default 3D view, from the contact points."""
    target = np.asarray(visual.contact_pos[0], dtype=float).mean(axis=0)
    spread = float(np.ptp(np.asarray(visual.contact_pos[0], dtype=float), axis=0).max())
    distance = 2.6 * max(spread, 0.2)
    d = CAMERA_DIRECTION / np.linalg.norm(CAMERA_DIRECTION)
    return target + distance * d, target


# -- static: meshes and markers ------------------------------------------------------------


def log_rig_static(rec, config, visual: VisualRecord) -> None:
    """View coordinates, every mesh in its body, the spin markers, the arrows' look."""
    import rerun as rr

    rec.log("rig", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    meshes = [
        (body, mesh, np.asarray(mesh.vertices, dtype=np.float32), np.asarray(mesh.faces, np.uint32))
        for body in visual.bodies
        for mesh in body.meshes
    ]
    normals = mesh_normals([(v, f) for _b, _m, v, f in meshes])
    for (body, mesh, vertices, faces), vertex_normal in zip(meshes, normals, strict=True):
        rec.log(
            f"rig/{part(body.name)}/{part(mesh.name)}",
            rr.Transform3D(translation=mesh.pos, quaternion=xyzw(mesh.quat)),
            rr.Mesh3D(
                vertex_positions=vertices,
                triangle_indices=faces,
                vertex_normals=vertex_normal,
                albedo_factor=_rgba8(mesh.rgba),
            ),
            static=True,
        )
    for i, (body, strip) in spin_markers(config, visual).items():
        rec.log(
            f"rig/{part(body.name)}/spin_marker",
            rr.LineStrips3D([strip], colors=[AXLE_RGBA[i]], radii=0.004),
            static=True,
        )
    rec.log(
        "rig/contacts/creep_force",
        rr.Arrows3D.from_fields(colors=AXLE_RGBA, radii=ARROW_RADIUS),
        static=True,
    )
    rec.log(
        "rig/contacts/normal_load",
        rr.Arrows3D.from_fields(colors=[lighter(c) for c in AXLE_RGBA], radii=ARROW_RADIUS),
        static=True,
    )


def spin_markers(config, visual: VisualRecord) -> dict[int, tuple[VisualBody, np.ndarray]]:
    """Per axle (0-based) with a wheel body: (body, (2, 3) spoke in the body frame) from the
    wheel's centre to its rim at the first frame's contact, in front of the disc's face."""
    out = {}
    index = {b.name: j for j, b in enumerate(visual.bodies)}
    for i, axle in enumerate(config.params.axles):
        j = index.get(names.wheel_body(i + 1))
        if j is None:
            continue
        pos, quat = visual.poses[0, j, :3], visual.poses[0, j, 3:]
        rim = np.asarray(visual.contact_pos[0, i], dtype=float)
        normal = np.asarray(visual.contact_normal[0, i], dtype=float)
        axis = shaft_axis(np.asarray(visual.contact_tangent[0, i], dtype=float), normal)
        shift = face_offset(config) * axis
        centre = rim - axle.wheel_radius * normal  # normal points from the wheel to the rail
        world = np.stack([centre + shift, rim + shift])
        out[i] = (visual.bodies[j], np.stack([to_body_frame(p, pos, quat) for p in world]))
    return out


def to_body_frame(point, body_pos, body_quat) -> np.ndarray:
    """A world point [m] in the frame of a body at ``body_pos`` with (w, x, y, z) quat."""
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, np.asarray(body_quat, dtype=np.float64))
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, np.asarray(point, np.float64) - body_pos, inverse)
    return out


# -- over time: poses, spin labels, arrows ----------------------------------------------------


def log_rig_frames(rec, config, visual: VisualRecord, series) -> None:
    """Body poses, spin labels and force arrows at ``visual.t`` (a run or a chunk of one);
    ``series`` must cover those times (forces are interpolated to them)."""
    log_poses(rec, visual)
    log_spin_labels(rec, config, visual, series)
    log_contact_forces(rec, config, visual, series)


def log_poses(rec, visual: VisualRecord, *, static: bool = False) -> None:
    """Each moving body's world pose over time, or (``static``) the static bodies' once."""
    import rerun as rr

    times = [time_column(visual.t)]
    for j, body in enumerate(visual.bodies):
        if body.moving == static:
            continue
        path = f"rig/{part(body.name)}"
        pos = np.asarray(visual.poses[:, j, :3], dtype=np.float64)
        quat = np.asarray(visual.poses[:, j, [4, 5, 6, 3]], dtype=np.float64)  # wxyz -> xyzw
        if static:
            rec.log(path, rr.Transform3D(translation=pos[0], quaternion=quat[0]), static=True)
        else:
            rec.send_columns(
                path,
                indexes=times,
                columns=rr.Transform3D.columns(translation=pos, quaternion=quat),
            )


def pose_interval(visual: VisualRecord) -> float | None:
    """[s] The time between poses (None with fewer than two)."""
    t = np.asarray(visual.t, dtype=float)
    return float(np.median(np.diff(t))) if t.size > 1 else None


def spin_label(axle: int, omega: float, dt: float | None) -> str:
    """'ω1 = 119.7 rad/s' and, when poses dt apart cannot show it, that it aliases."""
    text = f"ω{axle} {omega:.0f} rad/s"
    if dt and abs(omega) * dt > math.pi:
        text += f" (aliased at {1 / dt:.0f} Hz)"
    return text


def log_spin_labels(rec, config, visual: VisualRecord, series) -> None:
    import rerun as rr

    dt = pose_interval(visual)
    tv = np.asarray(visual.t, dtype=float)
    for i, (body, _strip) in spin_markers(config, visual).items():
        omega = np.interp(tv, series["t"], series["omega_wheel"][:, i])
        rec.send_columns(
            f"rig/{part(body.name)}/spin_marker",
            indexes=[time_column(tv)],
            columns=rr.LineStrips3D.columns(labels=[spin_label(i + 1, w, dt) for w in omega]),
        )


def log_contact_forces(rec, config, visual: VisualRecord, series) -> None:
    """Creep force (along the tangent) and normal load (along the normal) on the rail disc,
    at the four contacts moved to the discs' face (see the module docstring)."""
    import rerun as rr

    tv = np.asarray(visual.t, dtype=float)
    m = tv.shape[0]
    t = series["t"]
    force = _interp_columns(tv, t, series["creep_force"])
    load = _interp_columns(tv, t, series["normal_load"])
    n_scale, f_scale = arrow_scales(config)
    tangent = np.asarray(visual.contact_tangent, dtype=np.float64)
    normal = np.asarray(visual.contact_normal, dtype=np.float64)
    axes = np.stack(
        [shaft_axis(tangent[0, i], normal[0, i]) for i in range(4)]
    )  # the shaft does not tilt: one axis per contact
    origins = np.asarray(visual.contact_pos, np.float64) + face_offset(config) * axes[None]
    for name, value, direction, scale in (
        ("creep_force", force, tangent, f_scale),
        ("normal_load", load, normal, n_scale),
    ):
        vectors = direction * (value * scale)[:, :, None]
        rec.send_columns(
            f"rig/contacts/{name}",
            indexes=[time_column(tv)],
            columns=rr.Arrows3D.columns(
                origins=origins.reshape(m * 4, 3),
                vectors=np.nan_to_num(vectors.reshape(m * 4, 3)),
            ).partition([4] * m),
        )


# -- helpers -------------------------------------------------------------------------------


def mesh_normals(meshes: list[tuple[np.ndarray, np.ndarray]]) -> list[np.ndarray]:
    """:func:`vertex_normals` of each (vertices, faces), through the user cache
    (slipmj.diskcache, keyed by the meshes' bytes): trimesh's import is ~1 s of a recording's
    start-up."""
    h = hashlib.sha256()
    for v, f in meshes:
        h.update(f"{v.shape}{v.dtype}{f.shape}{f.dtype}".encode())
        h.update(np.ascontiguousarray(v).tobytes())
        h.update(np.ascontiguousarray(f).tobytes())
    key = h.hexdigest()
    return memo_arrays("normals", key, lambda: [vertex_normals(v, f) for v, f in meshes])


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Vertex normals (V, 3) of a triangle mesh, as trimesh computes them (float32)."""
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    return np.asarray(mesh.vertex_normals, dtype=np.float32)


def xyzw(wxyz) -> list[float]:
    """MuJoCo's (w, x, y, z) quaternion in Rerun's (x, y, z, w) order."""
    w, x, y, z = (float(q) for q in wxyz)
    return [x, y, z, w]


def _interp_columns(tv: np.ndarray, t: np.ndarray, values: np.ndarray) -> np.ndarray:
    return np.stack([np.interp(tv, t, values[:, i]) for i in range(values.shape[1])], axis=1)


def _rgba8(rgba) -> list[int]:
    return [int(round(255 * min(max(float(c), 0.0), 1.0))) for c in rgba]
