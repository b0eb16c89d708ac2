"""The welded base frame under everything: square tubes on levelling pads."""

from __future__ import annotations

import numpy as np

from slipmj.geometry import constants as C
from slipmj.geometry.primitives import box, concatenate, frame_matrix, transformed, tube
from slipmj.geometry.rig import IDENTITY_QUAT, BodyPose, RigGeometry
from slipmj.lazy import lazy_module
from slipmj.mjcf import names as nm

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it


def add_base_frame(geo: RigGeometry, table_corners: list[np.ndarray]) -> None:
    """Body base_frame spanning the motor tables' corners [m] (world) and the housings' feet,
    with constants.FRAME_MARGIN all round."""
    sh = geo.params.shaft
    half_l = sh.length / 2.0
    pts = np.array(table_corners)
    x_half = max(float(np.max(np.abs(pts[:, 0]))), C.HOUSING_BASE_WIDTH / 2.0) + C.FRAME_MARGIN
    y_half = max(float(np.max(np.abs(pts[:, 1]))), half_l + sh.journal_length) + C.FRAME_MARGIN
    geo.bodies[nm.BASE_BODY] = BodyPose(nm.BASE_BODY, "world", (0.0, 0.0, 0.0), IDENTITY_QUAT)
    y_pedestal = half_l + sh.journal_length / 2.0
    geo.add_mesh(nm.BASE_BODY, base_frame(x_half, y_half, y_pedestal))
    geo.add_part(nm.BASE_BODY, nm.BASE_BODY, nm.BASE_BODY, material="frame_paint")


def base_frame(x_half: float, y_half: float, y_pedestal: float) -> trimesh.Trimesh:
    """Welded frame of square tubes on levelling pads, in world coordinates (floor z = 0):
    outer size 2 x_half by 2 y_half [m], cross tubes under the pedestals at +-y_pedestal."""
    t = C.FRAME_TUBE
    zc = C.FOOT_HEIGHT + t / 2.0
    beams = [
        box((2 * x_half, t, t), (0.0, -y_half + t / 2.0, zc)),
        box((2 * x_half, t, t), (0.0, y_half - t / 2.0, zc)),
        box((t, 2 * y_half - 2 * t, t), (-x_half + t / 2.0, 0.0, zc)),
        box((t, 2 * y_half - 2 * t, t), (x_half - t / 2.0, 0.0, zc)),
    ]
    for s in (-1.0, 1.0):
        beams.append(box((2 * x_half - 2 * t, t, t), (0.0, s * y_pedestal, zc)))
    pads = []
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            pad = tube(0.0, C.FOOT_PAD_DIAMETER / 2.0, 0.0, C.FOOT_HEIGHT, C.FOOT_PAD_SECTIONS)
            corner = (sx * (x_half - t / 2.0), sy * (y_half - t / 2.0), 0.0)
            pads.append(transformed(pad, frame_matrix(pos=corner)))
    return concatenate(beams + pads)
