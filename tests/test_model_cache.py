"""The user cache (slipmj.diskcache, slipmj.mjcf.cache): a hit gives the same model as a fresh
compile, a changed input is a miss, a corrupt or stale entry is rebuilt, the folder follows
the environment. The independent reference everywhere is a fresh ``compile_rig`` or an
uncached computation; equality is exact (the cache stores bytes, never approximations)."""

import json
import zipfile

import mujoco
import numpy as np
import pytest

from slipmj.contact import SheLaw, slip_targets
from slipmj.diskcache import CACHE_ENV, cache_dir
from slipmj.engine import make_rig_plant
from slipmj.mjcf import cache as mc
from slipmj.mjcf.cache import CachedLayout, cached_rig, entry_path, model_key
from slipmj.mjcf.model import compile_rig
from slipmj.params import load_parameter_set


@pytest.fixture(scope="module")
def fresh(params):
    """The independent reference: the rig compiled afresh (no cache)."""
    return compile_rig(params, physics_only=True)


@pytest.fixture(scope="module")
def stored(params, tmp_path_factory):
    """One entry of ``params`` built by cached_rig (a miss), copied into each test's folder."""
    d = tmp_path_factory.mktemp("stored")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(CACHE_ENV, str(d))
        built = cached_rig(params)
    assert not isinstance(built.geometry, CachedLayout)  # a miss builds
    return entry_path(_key(params), d)


@pytest.fixture
def folder(tmp_path, monkeypatch, stored):
    d = tmp_path / "cache"
    d.mkdir()
    (d / stored.name).write_bytes(stored.read_bytes())
    monkeypatch.setenv(CACHE_ENV, str(d))
    return d


def _trajectory(model: mujoco.MjModel, n: int = 300) -> np.ndarray:
    """qpos, qvel and sensors after n steps from the home keyframe with torques and speeds."""
    d = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, d, 0)
    d.qvel[:] = np.linspace(-5.0, 40.0, model.nv)
    for k in range(n):
        d.ctrl[:4] = 3.0 + 0.01 * k
        d.qfrc_applied[:] = np.sin(0.1 * k)
        mujoco.mj_step(model, d)
    return np.concatenate([d.qpos, d.qvel, d.sensordata])


def _key(params) -> str:
    return model_key(params, timestep=1e-3, motor_ctrllimited=True)


def test_miss_then_hit_gives_the_compiled_models(folder, params, fresh):
    assert entry_path(_key(params), folder).is_file()  # written by the miss (fixture)
    loaded = cached_rig(params)  # hit: read back
    assert isinstance(loaded.geometry, CachedLayout) and loaded.spec is None
    # the same ids and home keyframe, and the same steps bit for bit
    for name in ("rail_dof", "wheel_dofs", "carriage_qpos", "normal_force_adr", "motor_ids"):
        assert getattr(loaded, name) == getattr(fresh, name)
    assert np.array_equal(loaded.model.key_qpos, fresh.model.key_qpos)
    assert np.array_equal(_trajectory(loaded.model), _trajectory(fresh.model))
    # what the engine reads of the geometry is the geometry's, exactly
    for a, b in zip(loaded.geometry.axles, fresh.geometry.axles, strict=True):
        assert (a.wheel_radius, a.rail_radius, a.disc_y) == (
            b.wheel_radius,
            b.rail_radius,
            b.disc_y,
        )
        assert a.normal == tuple(b.normal) and a.tangent == tuple(b.tangent)
    assert loaded.geometry.axis_height == fresh.geometry.axis_height
    # the recording's full model: meshes and dynamics as compiled
    full, ref = loaded.full_model(), fresh.full_model()
    assert (full.ngeom, full.nmesh) == (ref.ngeom, ref.nmesh)
    assert np.array_equal(full.mesh_vert, ref.mesh_vert)
    assert np.array_equal(_trajectory(full), _trajectory(ref))


def test_plant_from_the_cache_runs_as_a_fresh_one(folder, params, monkeypatch):
    cached_rig(params, motor_ctrllimited=False)  # fill the cache (ideal motors: no ctrl limit)
    hit = make_rig_plant(params)
    assert isinstance(hit.rig.geometry, CachedLayout)
    monkeypatch.setenv(CACHE_ENV, "off")
    fresh = make_rig_plant(params)
    assert not isinstance(fresh.rig.geometry, CachedLayout)
    for pl in (hit, fresh):
        pl.reset([15.0, 15.2, 14.9, 15.1], 3.0)
        pl.advance([4.0, 8.0, 2.0, 6.0], 500)
    assert hit.snapshot() == fresh.snapshot()
    assert (hit.motor_work, hit.creep_dissipation) == (fresh.motor_work, fresh.creep_dissipation)


def test_a_changed_parameter_or_generator_is_a_different_entry(folder, params, monkeypatch):
    wider = load_parameter_set("molatefi2020", {"wheel.radius": 0.065})
    assert _key(wider) != _key(params)
    rig = cached_rig(wider)  # a miss: built from the new value, not the old entry
    assert not isinstance(rig.geometry, CachedLayout)
    assert rig.geometry.axles[0].wheel_radius == pytest.approx(0.065)
    assert len(list(folder.glob("rig-*.zip"))) == 2
    # the compile options and the generating code are in the key too
    assert model_key(params, timestep=5e-4, motor_ctrllimited=True) != _key(params)
    assert model_key(params, timestep=1e-3, motor_ctrllimited=False) != _key(params)
    before = _key(params)
    monkeypatch.setattr(mc, "source_digest", lambda patterns: "an edited generator module")
    assert _key(params) != before


@pytest.mark.parametrize("damage", ["truncate", "garbage", "flip_model_byte", "other_key"])
# other_key: an entry whose meta names another key (a stale or misplaced file)
def test_a_corrupt_or_stale_entry_is_rebuilt(folder, params, fresh, damage):
    path = entry_path(_key(params), folder)
    data = path.read_bytes()
    if damage == "truncate":
        path.write_bytes(data[: len(data) // 3])
    elif damage == "garbage":
        path.write_bytes(b"not a zip at all" * 100)
    elif damage == "flip_model_byte":  # a valid zip whose physics.mjb differs from its hash
        with zipfile.ZipFile(path) as z:
            members = {n: z.read(n) for n in z.namelist()}
        phys = bytearray(members["physics.mjb"])
        phys[len(phys) // 2] ^= 0xFF
        members["physics.mjb"] = bytes(phys)
        with zipfile.ZipFile(path, "w") as z:
            for n, b in members.items():
                z.writestr(n, b)
    else:  # another parameter set's entry under this name: its meta key does not match
        other = load_parameter_set("molatefi2020", {"wheel.radius": 0.065})
        with zipfile.ZipFile(path) as z:
            members = {n: z.read(n) for n in z.namelist()}
        meta = json.loads(members["meta.json"])
        meta["key"] = _key(other)
        members["meta.json"] = json.dumps(meta).encode()
        with zipfile.ZipFile(path, "w") as z:
            for n, b in members.items():
                z.writestr(n, b)
    rig = cached_rig(params)
    assert not isinstance(rig.geometry, CachedLayout)  # rebuilt, not trusted
    again = cached_rig(params)  # and rewritten: the next run hits
    assert isinstance(again.geometry, CachedLayout)
    assert np.array_equal(_trajectory(again.model, 100), _trajectory(fresh.model, 100))


def test_the_folder_follows_the_environment(tmp_path, monkeypatch, params):
    # SLIPMJ_CACHE_DIR, else XDG_CACHE_HOME/slipmj, else ~/.cache/slipmj; "off": none
    monkeypatch.delenv(CACHE_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "slipmj"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_dir() == tmp_path / "home" / ".cache" / "slipmj"
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "mine"))
    slip_targets(params, SheLaw(), 0.9, 50.0)
    assert len(list((tmp_path / "mine").glob("peaks-*.json"))) == 1
    monkeypatch.setenv(CACHE_ENV, "off")
    assert cache_dir() is None
    rig = cached_rig(params)  # no cache: compiled every time, nothing written
    assert not isinstance(rig.geometry, CachedLayout)
    assert len(list((tmp_path / "mine").glob("*"))) == 1


def test_a_read_only_folder_leaves_the_run_uncached(tmp_path, monkeypatch, params):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the folder should be")
    monkeypatch.setenv(CACHE_ENV, str(blocker / "cache"))
    rig = cached_rig(params)
    assert not isinstance(rig.geometry, CachedLayout) and rig.model.nv > 0


def test_peak_queries_cached_equal_computed(folder, params, monkeypatch):
    law = SheLaw()
    first = slip_targets(params, law, 0.9, 50.0)  # computed and stored
    assert len(list(folder.glob("peaks-targets-*.json"))) == 1
    hit = slip_targets(params, law, 0.9, 50.0)
    monkeypatch.setenv(CACHE_ENV, "off")
    computed = slip_targets(params, law, 0.9, 50.0)
    assert first == hit == computed  # exact: floats round-trip through JSON by repr
    # another fraction is another entry; a user's law (not a slipmj dataclass) never cached
    monkeypatch.setenv(CACHE_ENV, str(folder))
    slip_targets(params, law, 0.8, 50.0)
    assert len(list(folder.glob("peaks-targets-*.json"))) == 2

    def user_law(w, v, n, mu, c):
        return law(w, v, n, mu, c)

    assert slip_targets(params, user_law, 0.9, 50.0) == computed
    assert len(list(folder.glob("peaks-targets-*.json"))) == 2


@pytest.mark.parametrize("damage", ["garbage", "edited_value"])
def test_a_corrupt_peak_entry_is_recomputed(folder, params, monkeypatch, damage):
    law = SheLaw()
    monkeypatch.setenv(CACHE_ENV, "off")
    computed = slip_targets(params, law, 0.9, 50.0)
    monkeypatch.setenv(CACHE_ENV, str(folder))
    slip_targets(params, law, 0.9, 50.0)
    (path,) = folder.glob("peaks-targets-*.json")
    if damage == "garbage":
        path.write_text("{not json")
    else:  # valid JSON, right key, a number changed: the value's hash no longer matches
        entry = json.loads(path.read_text())
        entry["value"][0] *= 2.0
        path.write_text(json.dumps(entry))
    assert slip_targets(params, law, 0.9, 50.0) == computed
    assert json.loads(path.read_text())["value"] == computed  # rewritten


def test_mesh_normals_cached_equal_trimesh(folder, params):
    from slipmj.viz.rig3d import mesh_normals, vertex_normals

    full = compile_rig(params).model
    meshes = []
    for i in range(3):
        v0, nv = full.mesh_vertadr[i], full.mesh_vertnum[i]
        f0, nf = full.mesh_faceadr[i], full.mesh_facenum[i]
        meshes.append(
            (full.mesh_vert[v0 : v0 + nv].astype(np.float32), full.mesh_face[f0 : f0 + nf])
        )
    first = mesh_normals(meshes)  # computed by trimesh, stored
    (path,) = folder.glob("normals-*.npz")
    again = mesh_normals(meshes)  # read back
    for (v, f), a, b in zip(meshes, first, again, strict=True):
        ref = vertex_normals(v, f)
        assert a.dtype == b.dtype == ref.dtype and np.array_equal(a, ref) and np.array_equal(b, ref)
    path.write_bytes(path.read_bytes()[:100])  # truncated: recomputed
    assert all(np.array_equal(a, b) for a, b in zip(mesh_normals(meshes), first, strict=True))


@pytest.mark.parametrize("elastic", [False, True])
def test_compliant_rig_from_the_cache_is_the_compiled_one(tmp_path, monkeypatch, params, elastic):
    from slipmj.mjcf.cache import cached_compliant_rig
    from slipmj.mjcf.compliance import compile_compliant_rig

    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    built = cached_compliant_rig(params, elastic_shaft=elastic)  # miss: compiled, stored
    loaded = cached_compliant_rig(params, elastic_shaft=elastic)  # hit
    assert isinstance(loaded.rig.geometry, CachedLayout)
    assert not isinstance(built.rig.geometry, CachedLayout)
    fresh = compile_compliant_rig(params, elastic_shaft=elastic)
    for name in ("rotor_dofs", "rotor_qpos", "rail_dofs", "rail_qpos"):
        assert getattr(loaded, name) == getattr(fresh, name)
    assert bool(loaded.rail_dofs) == elastic
    assert loaded.rig.wheel_dofs == fresh.rig.wheel_dofs
    assert np.array_equal(_trajectory(loaded.rig.model, 200), _trajectory(fresh.rig.model, 200))
    assert loaded.rig.full_model().nmesh == fresh.rig.full_model().nmesh
    # the rigid rig of the same set is another entry
    assert len(list(tmp_path.glob("rig-*.zip"))) == 1
    cached_rig(params)
    assert len(list(tmp_path.glob("rig-*.zip"))) == 2


def test_runs_that_differ_only_in_friction_share_one_entry(folder, params, monkeypatch):
    """No friction acts in the MuJoCo model (creep is computed outside it), so a μ sweep
    compiles and stores the rig once; a plant on the shared entry with another μ runs as a
    freshly compiled one (the same snapshot to the last bit)."""
    cached_rig(params, motor_ctrllimited=False)
    entries = sorted(folder.glob("rig-*.zip"))
    low = load_parameter_set("molatefi2020", {"contact.friction": 0.1})
    assert _key(low) == _key(params)
    assert isinstance(cached_rig(low, motor_ctrllimited=False).geometry, CachedLayout)  # a hit
    assert sorted(folder.glob("rig-*.zip")) == entries  # nothing new stored
    hit = make_rig_plant(low)
    assert isinstance(hit.rig.geometry, CachedLayout)
    monkeypatch.setenv(CACHE_ENV, "off")
    fresh = make_rig_plant(low)
    for pl in (hit, fresh):
        pl.reset([15.0, 15.2, 14.9, 15.1], 3.0)
        pl.advance([4.0, 8.0, 2.0, 6.0], 500)
    assert hit.snapshot() == fresh.snapshot()
    assert hit.creep_dissipation == fresh.creep_dissipation
