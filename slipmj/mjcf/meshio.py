"""Mesh files: Wavefront OBJ text with fixed number formats (byte-for-byte reproducible)."""

from __future__ import annotations

import numpy as np

from slipmj.geometry.primitives import VERTEX_DECIMALS
from slipmj.lazy import lazy_module

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it


def obj_text(mesh: trimesh.Trimesh) -> str:
    """OBJ text of ``mesh``: ``v x y z`` lines with 6 decimals [m], then 1-based ``f a b c``.

    Built with one %-format per block (the same C formatter as ``f"{x:.6f}"``, so the same
    text, ~5x faster than a format call per number: part of a cold start-up, issue 14)."""
    v = np.asarray(mesh.vertices, dtype=np.float64) + 0.0
    f = np.asarray(mesh.faces, dtype=np.int64) + 1
    x = f"%.{VERTEX_DECIMALS}f"
    vertex_lines = (f"v {x} {x} {x}\n" * len(v)) % tuple(v.ravel().tolist())
    face_lines = ("f %d %d %d\n" * len(f)) % tuple(f.ravel().tolist())
    return "# slipmj mesh; units: m\n" + vertex_lines + face_lines


def obj_bytes(mesh: trimesh.Trimesh) -> bytes:
    """:func:`obj_text` as UTF-8 bytes."""
    return obj_text(mesh).replace("-0.000000", "0.000000").encode("utf-8")
