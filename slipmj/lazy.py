"""Deferred imports for heavy libraries a run may not need (start-up time, issue 14).

``trimesh = lazy_module("trimesh")`` at the top of a module binds a module object whose code
runs on the first attribute access (``importlib.util.LazyLoader``, the standard library's
recipe). A run that loads its compiled model from the cache (slipmj.mjcf.cache) never touches
trimesh, so it never pays its ~1 s import (trimesh pulls in scipy.spatial, networkx, PIL).
"""

from __future__ import annotations

import importlib.util
import sys
from types import ModuleType


def lazy_module(name: str) -> ModuleType:
    """``name`` as a module that is executed on first use (the loaded module if it already is);
    ImportError naming it if it is not installed."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.find_spec(name)
    if spec is None or spec.loader is None:
        raise ImportError(f"slipmj needs the package {name!r}: not installed")
    loader = importlib.util.LazyLoader(spec.loader)
    spec.loader = loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    loader.exec_module(module)
    return module
