"""A compiled-model cache: a run loads its rig instead of building meshes (issue 14, start-up).

Building the rig (trimesh meshes, their mass properties, the MjSpec, two compiles and the
preload equilibrium) takes ~0.7 s plus ~1 s of trimesh/scipy imports, on every run. The result
depends only on the parameter set's values, the compile options and the code that generates
it, so :func:`cached_rig` keeps it on disk:

* **key**: sha256 of the parameter set's values (every compared field of
  :class:`~slipmj.params.RigParameters`, recursively, floats by ``repr``: exact), the compile
  options (timestep, motor_ctrllimited), the versions of mujoco, numpy and trimesh, and the
  source of every module the model is generated from (:data:`GENERATOR_MODULES`). Any change
  to one of them is a different entry; nothing is ever updated in place.
* **entry**: one zip file ``rig-<key>.zip`` in :func:`cache_dir`: ``physics.mjb`` (the
  physics-only model, home keyframe at the preloaded equilibrium, as ``compile_rig`` leaves
  it), ``full.mjb`` (the model with the visual meshes, for recordings and the viewer) and
  ``meta.json`` (the key, the sha256 of both models, and the few geometry numbers the engine
  reads: the shaft axis height and each axle's radii, disc position and contact frame).
* **written atomically** (a temporary file in the same folder, then ``os.replace``); two runs
  racing write the same bytes.
* **never trusted blindly**: an entry whose zip, meta, key or model hashes do not check out is
  rebuilt and rewritten (MuJoCo is never handed unchecked bytes). A folder that cannot be
  written leaves the run uncached, not failed.

The cache folder is :func:`slipmj.diskcache.cache_dir`: ``$SLIPMJ_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/slipmj``, else ``~/.cache/slipmj``; ``SLIPMJ_CACHE_DIR=off`` disables the
cache (every run builds).
Entries are ~7 MB; deleting the folder is always safe.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import sys
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from slipmj.diskcache import cache_dir, canonical, digest, source_digest, write_atomic
from slipmj.mjcf.model import RigModel, _ids, compile_rig
from slipmj.params import RigParameters

FORMAT_VERSION = 1
"""Bumped when the entry's layout changes."""

GENERATOR_MODULES = (
    "slipmj/geometry/*.py",
    "slipmj/params/*.py",
    "slipmj/mjcf/spec.py",
    "slipmj/mjcf/model.py",
    "slipmj/mjcf/names.py",
    "slipmj/mjcf/meshio.py",
    "slipmj/mjcf/cache.py",
)
"""The sources (globs relative to the repository root) the compiled model comes from."""


@dataclass(frozen=True)
class AxleFrame:
    """What the engine reads of an axle's layout (slipmj.geometry.AxleLayout's fields of the
    same names): index (1-based), wheel_radius, rail_radius [m], disc_y [m], normal and
    tangent (unit vectors, world)."""

    index: int
    wheel_radius: float
    rail_radius: float
    disc_y: float
    normal: tuple[float, float, float]
    tangent: tuple[float, float, float]


@dataclass(frozen=True)
class CachedLayout:
    """``RigModel.geometry`` of a rig loaded from the cache: the numbers of the
    :class:`~slipmj.geometry.RigGeometry` the engine uses (slipmj.engine.structure), no
    meshes. axis_height [m]."""

    axis_height: float
    axles: tuple[AxleFrame, ...]


def _trimesh_version() -> str:
    """trimesh's version from its dist-info folder name (importing trimesh costs ~1 s, and
    importlib.metadata ~50 ms)."""
    from importlib.machinery import PathFinder

    spec = PathFinder.find_spec("trimesh")  # not sys.modules': that is the lazy module
    if spec is None or spec.origin is None:
        return "absent"
    site = Path(spec.origin).parent.parent
    found = sorted(p.name for p in site.glob("trimesh-*.dist-info"))
    return found[-1] if found else "unknown"


COMPLIANT_MODULES = ("slipmj/mjcf/compliance.py",)
"""What the compliant rig's model comes from beyond :data:`GENERATOR_MODULES`."""


def model_params(params: RigParameters) -> RigParameters:
    """The part of ``params`` a compiled rig depends on: friction set to 0 on every axle and
    in the contact, since no friction acts in the MuJoCo model (creep is computed outside
    it, slipmj.mjcf.spec): runs that differ only in μ share one model and one cache entry."""
    return replace(
        params,
        axles=tuple(replace(a, friction=0.0) for a in params.axles),
        contact=replace(params.contact, friction=0.0),
    )


def model_key(
    params: RigParameters,
    *,
    timestep: float,
    motor_ctrllimited: bool,
    variant: str = "rigid",
) -> str:
    """The cache key of a rig (module docstring): 64 hex digits. ``variant``: 'rigid'
    (compile_rig), 'compliant' or 'compliant-elastic-shaft' (compile_compliant_rig)."""
    code = GENERATOR_MODULES + (COMPLIANT_MODULES if variant != "rigid" else ())
    return digest(
        {
            "format": FORMAT_VERSION,
            "variant": variant,
            "params": canonical(model_params(params)),
            "timestep": repr(float(timestep)),
            "motor_ctrllimited": bool(motor_ctrllimited),
            "mujoco": mujoco.__version__,
            "numpy": np.__version__,
            "trimesh": _trimesh_version(),
            "python": f"{sys.version_info[0]}.{sys.version_info[1]}",
            "code": source_digest(code),
        }
    )


def entry_path(key: str, folder: Path) -> Path:
    """Where the entry of ``key`` lives in ``folder``."""
    return folder / f"rig-{key[:32]}.zip"


def cached_rig(
    params: RigParameters, *, timestep: float = 1e-3, motor_ctrllimited: bool = True
) -> RigModel:
    """The physics-only rig of :func:`slipmj.mjcf.model.compile_rig` (``physics_only=True``)
    from the cache, built and stored on a miss (module docstring). Its ``full_model()`` is
    the cached full model; ``spec`` is None and ``geometry`` a :class:`CachedLayout` for a
    loaded rig (a freshly built one has both, as compile_rig gives them)."""

    def build() -> RigModel:
        return compile_rig(
            params, timestep=timestep, motor_ctrllimited=motor_ctrllimited, physics_only=True
        )

    options = {"timestep": timestep, "motor_ctrllimited": motor_ctrllimited, "variant": "rigid"}
    return _through_cache(params, options, build, lambda rig: rig, lambda _rig: {}, lambda r, _e: r)


def cached_compliant_rig(
    params: RigParameters,
    *,
    timestep: float = 1e-3,
    motor_ctrllimited: bool = True,
    elastic_shaft: bool = False,
):
    """:func:`slipmj.mjcf.compliance.compile_compliant_rig` through the cache (as
    :func:`cached_rig`; the rotor and shaft-node addresses are kept in the entry's meta)."""
    from slipmj.mjcf.compliance import CompliantRigModel, compile_compliant_rig

    def build():
        return compile_compliant_rig(
            params,
            timestep=timestep,
            motor_ctrllimited=motor_ctrllimited,
            elastic_shaft=elastic_shaft,
        )

    def extra_of(crig) -> dict:
        return {name: list(getattr(crig, name)) for name in _COMPLIANT_IDS}

    def restore(rig: RigModel, extra: dict):
        ids = {name: tuple(int(x) for x in extra[name]) for name in _COMPLIANT_IDS}
        return CompliantRigModel(rig=rig, **ids)

    variant = "compliant-elastic-shaft" if elastic_shaft else "compliant"
    options = {"timestep": timestep, "motor_ctrllimited": motor_ctrllimited, "variant": variant}
    return _through_cache(params, options, build, lambda c: c.rig, extra_of, restore)


_COMPLIANT_IDS = ("rotor_dofs", "rotor_qpos", "rail_dofs", "rail_qpos")


def _through_cache(params, options: dict, build, rig_of, extra_of, restore):
    """``build()`` (a compiled rig, or something holding one: ``rig_of``) from the cache:
    a hit is ``restore(loaded RigModel, extra)``, a miss builds and stores the rig's models
    and ``extra_of(built)`` (JSON-able ids)."""
    folder = cache_dir()
    if folder is None:
        return build()
    key = model_key(params, **options)
    path = entry_path(key, folder)
    loaded = _load(path, key, params, lambda: rig_of(build()))
    if loaded is not None:
        try:
            return restore(*loaded)
        except (KeyError, TypeError, ValueError):
            pass  # an entry without the ids this kind needs: rebuilt
    built = build()
    _store(path, key, rig_of(built), extra_of(built))
    return built


# -- reading and writing entries ----------------------------------------------------------------
def _model_bytes(model: mujoco.MjModel) -> bytes:
    buf = np.zeros(mujoco.mj_sizeModel(model), dtype=np.uint8)
    mujoco.mj_saveModel(model, None, buf)
    return buf.tobytes()


def _layout(rig: RigModel) -> dict:
    geo = rig.geometry
    return {
        "axis_height": geo.axis_height,
        "axles": [
            {
                "index": a.index,
                "wheel_radius": a.wheel_radius,
                "rail_radius": a.rail_radius,
                "disc_y": a.disc_y,
                "normal": list(a.normal),
                "tangent": list(a.tangent),
            }
            for a in geo.axles
        ],
    }


def _store(path: Path, key: str, rig: RigModel, extra: dict) -> None:
    """Write the entry of ``rig`` atomically; a folder that cannot be written is skipped."""
    physics = _model_bytes(rig.model)
    full = _model_bytes(rig.full_model())
    meta = {
        "format": FORMAT_VERSION,
        "key": key,
        "sha256": {
            "physics.mjb": hashlib.sha256(physics).hexdigest(),
            "full.mjb": hashlib.sha256(full).hexdigest(),
        },
        "layout": _layout(rig),
        "extra": extra,
    }
    blob = io.BytesIO()
    with zipfile.ZipFile(blob, "w", zipfile.ZIP_STORED) as z:
        z.writestr("meta.json", json.dumps(meta, indent=1))
        z.writestr("physics.mjb", physics)
        z.writestr("full.mjb", full)
    write_atomic(path, blob.getvalue())  # a read-only or full folder: this run stays uncached


def _checked(z: zipfile.ZipFile, meta: dict, name: str) -> bytes | None:
    data = z.read(name)
    return data if hashlib.sha256(data).hexdigest() == meta["sha256"][name] else None


def _load(path: Path, key: str, params: RigParameters, rebuild) -> tuple[RigModel, dict] | None:
    """(The rig stored at ``path``, its meta's extra ids), or None if it is absent or does
    not check out; ``rebuild()`` compiles the rig afresh (the full model's fallback)."""
    try:
        with zipfile.ZipFile(path) as z:
            meta = json.loads(z.read("meta.json"))
            if meta.get("format") != FORMAT_VERSION or meta.get("key") != key:
                return None
            physics = _checked(z, meta, "physics.mjb")
            if physics is None:
                return None
            model = mujoco.MjModel.from_binary_path("physics.mjb", {"physics.mjb": physics})
            lay = meta["layout"]
            layout = CachedLayout(
                axis_height=float(lay["axis_height"]),
                axles=tuple(
                    AxleFrame(
                        index=int(a["index"]),
                        wheel_radius=float(a["wheel_radius"]),
                        rail_radius=float(a["rail_radius"]),
                        disc_y=float(a["disc_y"]),
                        normal=tuple(float(x) for x in a["normal"]),  # type: ignore[arg-type]
                        tangent=tuple(float(x) for x in a["tangent"]),  # type: ignore[arg-type]
                    )
                    for a in lay["axles"]
                ),
            )
    except (OSError, KeyError, TypeError, ValueError, zipfile.BadZipFile):
        return None  # absent, truncated, not a zip, bad json or fields, MuJoCo refused it
    rig = _ids(model, None, layout, params, True)  # type: ignore[arg-type]
    rig = dataclasses.replace(rig, full_loader=lambda: _load_full(path, meta, rebuild))
    return rig, meta.get("extra", {})


def _load_full(path: Path, meta: dict, rebuild) -> mujoco.MjModel:
    """The entry's full model (recordings); rebuilt by ``rebuild()`` (a fresh compile_rig)
    if the entry no longer checks out."""
    try:
        with zipfile.ZipFile(path) as z:
            full = _checked(z, meta, "full.mjb")
        if full is not None:
            return mujoco.MjModel.from_binary_path("full.mjb", {"full.mjb": full})
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        pass
    return rebuild().full_model()
