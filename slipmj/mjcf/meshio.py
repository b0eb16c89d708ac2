"""Mesh files: Wavefront OBJ text with fixed number formats (byte-for-byte reproducible)."""

from __future__ import annotations

import numpy as np

from slipmj.geometry.primitives import VERTEX_DECIMALS
from slipmj.lazy import lazy_module

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it


def obj_text(mesh: trimesh.Trimesh) -> str:
    """OBJ text of ``mesh``: ``v x y z`` lines with 6 decimals [m], then 1-based ``f a b c``."""
    v = np.asarray(mesh.vertices, dtype=np.float64) + 0.0
    fmt = f"{{:.{VERTEX_DECIMALS}f}}"
    lines = ["# slipmj mesh; units: m"]
    lines += ["v " + " ".join(fmt.format(x) for x in row) for row in v.tolist()]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in np.asarray(mesh.faces).tolist()]
    return "\n".join(lines) + "\n"


def obj_bytes(mesh: trimesh.Trimesh) -> bytes:
    """:func:`obj_text` as UTF-8 bytes."""
    return obj_text(mesh).replace("-0.000000", "0.000000").encode("utf-8")
