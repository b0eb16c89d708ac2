"""The compiled rig: :func:`compile_rig` and :class:`RigModel` (where things are in it).

Two compiled models come from the one spec of :func:`slipmj.mjcf.spec.rig_spec`:

* the **full** model, with the visual meshes, for recordings and viewers;
* the **physics-only** model (``compile_rig(..., physics_only=True)``) for stepping: the same
  spec less the geoms that never collide (MjSpec.discard_visual: the 84 mesh and marker
  geoms, materials, meshes) and with contact disabled (mjDSBL_CONTACT): the rig has no
  contacts, its normal constraints are limited tendons. Its trajectories are those of the
  full model bit for bit (tests/test_mjcf.py), at a lower cost per mj_step.

Both have the same bodies, joints, sites, tendons, actuators, sensors and keyframe, in the
same order, so every id and address of those (qpos, dof, xpos / xquat rows, site_xpos,
sensordata, ctrl) means the same in both: a recorder may read poses from the physics data
and draw them with the full model's meshes. Only geom, mesh and material ids differ: map
geoms by name (slipmj.mjcf.names).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco

from slipmj.geometry import RigGeometry, rig_geometry
from slipmj.mjcf import names as nm
from slipmj.mjcf.spec import rig_spec
from slipmj.params import N_AXLES, RigParameters


@dataclass(frozen=True)
class RigModel:
    """A compiled rig and where things are in it.

    model: the MjModel (physics-only if ``physics_only``); spec: the full rig's MjSpec (home
    keyframe at the preloaded equilibrium) it was compiled from; geometry: what that was built
    from; qpos/dof addresses and ids (0-based) of the rail hinge, the four wheel hinges and the
    four carriage slides; sensor addresses of the four normal forces; actuator ids of motors
    and screws; preload [N] per carriage; id of keyframe ``home``.
    """

    model: mujoco.MjModel
    spec: mujoco.MjSpec | None
    geometry: RigGeometry
    physics_only: bool
    rail_dof: int
    wheel_dofs: tuple[int, ...]
    carriage_dofs: tuple[int, ...]
    rail_qpos: int
    wheel_qpos: tuple[int, ...]
    carriage_qpos: tuple[int, ...]
    normal_force_adr: tuple[int, ...]
    motor_ids: tuple[int, ...]
    screw_ids: tuple[int, ...]
    preload: tuple[float, ...]
    home_key: int
    _full: list = field(default_factory=list, repr=False, compare=False)
    full_loader: Callable[[], mujoco.MjModel] | None = field(
        default=None, repr=False, compare=False
    )
    """Where ``full_model()`` gets the full model when there is no ``spec`` (a rig loaded
    from slipmj.mjcf.cache: spec None, geometry a CachedLayout)."""

    def full_model(self) -> mujoco.MjModel:
        """The rig with its visual meshes (for recordings and viewers): ``model`` itself unless
        it is physics-only, else compiled from ``spec`` on the first call (then kept). Its
        body, joint, site, sensor and actuator ids are ``model``'s."""
        if not self.physics_only:
            return self.model
        if not self._full:
            if self.spec is None:
                if self.full_loader is None:
                    raise RuntimeError("a physics-only RigModel without a spec or full_loader")
                self._full.append(self.full_loader())
            else:
                self._full.append(self.spec.compile())
        return self._full[0]


def physics_spec(spec: mujoco.MjSpec) -> mujoco.MjSpec:
    """A copy of the rig's ``spec`` for stepping: no visual geoms, no materials or meshes,
    contact disabled. Bodies, joints, sites, tendons, actuators, sensors and keys are kept in
    their order, so their ids are the full model's."""
    phys = spec.copy()
    phys.discard_visual()
    phys.option.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    return phys


def compile_rig(
    params: RigParameters,
    *,
    timestep: float = 1e-3,
    motor_ctrllimited: bool = True,
    geometry: RigGeometry | None = None,
    physics_only: bool = False,
) -> RigModel:
    """Compile the rig in memory and set its ``home`` keyframe to the preloaded equilibrium.

    timestep [s]; motor_ctrllimited: see :func:`slipmj.mjcf.spec.rig_spec`; physics_only: the
    returned ``model`` is the physics-only model (the engine steps it; ``full_model()`` gives
    the full one for drawing). The equilibrium is found on the model compiled, and written
    (unrounded) into both the model and the spec, so the full model's ``home`` is the same.
    """
    geometry = geometry if geometry is not None else rig_geometry(params)
    spec = rig_spec(params, geometry, timestep=timestep, motor_ctrllimited=motor_ctrllimited)
    model = (physics_spec(spec) if physics_only else spec).compile()
    rig = _ids(model, spec, geometry, params, physics_only)
    xs = preload_equilibrium(rig)
    qpos = [0.0] * model.nq
    for k, adr in enumerate(rig.carriage_qpos):
        model.key_qpos[rig.home_key, adr] = xs[k]
        qpos[adr] = xs[k]
    spec.key(nm.HOME_KEY).qpos = qpos
    return rig


def _ids(
    model: mujoco.MjModel,
    spec: mujoco.MjSpec,
    geo: RigGeometry,
    params: RigParameters,
    physics_only: bool,
) -> RigModel:
    def jid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    def aid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)

    def sadr(name: str) -> int:
        return int(model.sensor_adr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)])

    axles = range(1, N_AXLES + 1)
    rail = jid(nm.RAIL_JOINT)
    wheels = [jid(nm.wheel_joint(i)) for i in axles]
    carts = [jid(nm.carriage_joint(i)) for i in axles]
    return RigModel(
        model=model,
        spec=spec,
        geometry=geo,
        physics_only=physics_only,
        rail_dof=int(model.jnt_dofadr[rail]),
        wheel_dofs=tuple(int(model.jnt_dofadr[j]) for j in wheels),
        carriage_dofs=tuple(int(model.jnt_dofadr[j]) for j in carts),
        rail_qpos=int(model.jnt_qposadr[rail]),
        wheel_qpos=tuple(int(model.jnt_qposadr[j]) for j in wheels),
        carriage_qpos=tuple(int(model.jnt_qposadr[j]) for j in carts),
        normal_force_adr=tuple(sadr(nm.normal_force_sensor(i)) for i in axles),
        motor_ids=tuple(aid(nm.motor_actuator(i)) for i in axles),
        screw_ids=tuple(aid(nm.screw_actuator(i)) for i in axles),
        preload=tuple(a.normal_load for a in params.axles),
        home_key=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, nm.HOME_KEY),
    )


def preload_equilibrium(rig: RigModel, *, tol: float = 1e-10, max_iter: int = 60) -> list[float]:
    """Carriage positions [m] at which each preload is balanced by its normal constraint.

    With all speeds zero and the screws at their preload, find per carriage the slide
    position where its acceleration vanishes (secant iterations on mj_forward; the four
    carriages are independent). ``tol`` is on the acceleration relative to preload / mass.
    """
    m = rig.model
    d = mujoco.MjData(m)
    for k, sid in enumerate(rig.screw_ids):
        d.ctrl[sid] = rig.preload[k]

    def accel(xs):
        d.qpos[:] = 0.0
        d.qvel[:] = 0.0
        for k, adr in enumerate(rig.carriage_qpos):
            d.qpos[adr] = xs[k]
        mujoco.mj_forward(m, d)
        return [float(d.qacc[dof]) for dof in rig.carriage_dofs]

    x0 = [0.0] * N_AXLES
    a0 = accel(x0)
    x1 = [1e-5] * N_AXLES
    a1 = accel(x1)
    scale = max(abs(a) for a in a0)
    for _ in range(max_iter):
        if max(abs(a) for a in a1) <= tol * scale:
            return x1
        x2 = []
        for k in range(N_AXLES):
            if a1[k] == a0[k]:
                x2.append(x1[k])
            else:
                x2.append(x1[k] - a1[k] * (x1[k] - x0[k]) / (a1[k] - a0[k]))
        x0, a0 = x1, a1
        x1, a1 = x2, accel(x2)
    raise RuntimeError(f"carriage preload equilibrium not found: residual accelerations {a1}")
