"""The optional C kernels (slipmj/csrc/, built by setup.py as ``_slipmj_<name>``).

A kernel replaces a plant's per-step float arithmetic, never a seam: the creep law, the
controller and the motor envelope stay Python callables that the kernel calls. Each kernel
gives the same doubles as the Python loop it replaces (same operations in the same order,
compiled without fused multiply-add or reassociation); tests/test_native*.py check that bit
for bit. ``SLIPMJ_NATIVE=off`` in the environment makes every plant take its Python loop (for
those tests and for A/B benchmarks); a kernel that was not built (no C compiler at install)
does the same, silently but visibly in :func:`status`.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

__all__ = ["enabled", "kernel", "status"]

_loaded: dict[str, ModuleType | None] = {}

KERNELS = ("probe", "rig", "compliant", "ref", "refbatch", "rigbatch")
"""The kernels slipmj knows (slipmj/csrc/<name>.c); :func:`status` reports each."""


def enabled() -> bool:
    """False when ``SLIPMJ_NATIVE`` is ``off`` / ``0`` / ``no`` (read at each call)."""
    return os.environ.get("SLIPMJ_NATIVE", "").strip().lower() not in ("off", "0", "no", "false")


def kernel(name: str) -> ModuleType | None:
    """The built kernel module ``_slipmj_<name>``, or None (not built, or disabled)."""
    if not enabled():
        return None
    if name not in _loaded:
        try:
            _loaded[name] = importlib.import_module(f"_slipmj_{name}")
        except ImportError:
            _loaded[name] = None
    return _loaded[name]


def status() -> dict[str, str]:
    """Each known kernel's state: 'built' (with its file), 'not built', or 'disabled'."""
    names = KERNELS
    if not enabled():
        return dict.fromkeys(names, "disabled (SLIPMJ_NATIVE=off)")
    out = {}
    for n in names:
        mod = kernel(n)
        out[n] = f"built ({mod.__file__})" if mod is not None else "not built"
    return out
