"""The compliant rig's MuJoCo model: each motor rotor its own body on its own hinge.

Built on :func:`slipmj.mjcf.spec.rig_spec` (the rigid rig's spec, unchanged): per axle
the rotor's mesh and mass properties move from body ``wheel_i`` to a new body ``rotor_i``, a
sibling of the wheel in carriage i with the same frame and a hinge ``rotor_i_spin`` about the
same axis, and the motor actuator drives that hinge. The coupling between rotor and disc is
not a MuJoCo element: the compliant plant (slipmj.engine.compliant) applies its torque inside
its own linearly-implicit solve, so the mass matrix stays diagonal on the spinning dofs.

With ``elastic_shaft`` the large discs 2-4 leave body ``rail_shaft`` for bodies
``rail_node_i`` (siblings, same frame, hinge ``rail_node_i_spin`` about the shaft axis), each
with its disc's mesh, collision cylinder and marker; every node (``rail_shaft`` is node 1)
gets its disc's mass properties plus a quarter of the rest (shaft body, bearing rings: the
discs sit at (2k-1)L/8, so each carries a quarter of the body's length). The bearings' c is
split between nodes 1 and 4 (the journals). The shaft's torsion springs, like the couplings,
are applied by the plant (implicitly: MuJoCo's joint stiffness is explicit in every
integrator, tests/test_compliance_shaft.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from slipmj.geometry import rig_geometry
from slipmj.geometry.mass import MassProperties, axisymmetric, combine, mass_of
from slipmj.geometry.shaft import SPIN_AXIS_INDEX
from slipmj.mjcf import names as nm
from slipmj.mjcf.model import RigModel, _ids, physics_spec, preload_equilibrium
from slipmj.mjcf.spec import _set_inertial, rig_spec
from slipmj.params import N_AXLES, RigParameters

ROTOR_MESH = nm.MOTOR_ROTOR_MESH


def rotor_body(i: int) -> str:
    return f"rotor_{i}"


def rotor_joint(i: int) -> str:
    return f"rotor_{i}_spin"


@dataclass(frozen=True)
class CompliantRigModel:
    """The compiled compliant rig: the rigid rig's ids (``rig``; its motor_ids drive the
    rotors) and the rotors' dof and qpos addresses."""

    rig: RigModel
    rotor_dofs: tuple[int, ...]
    rotor_qpos: tuple[int, ...]
    rail_dofs: tuple[int, ...] = ()
    """The large discs' dofs, node 1..4 (elastic shaft); () when the shaft is one body."""
    rail_qpos: tuple[int, ...] = ()


def rail_node_body(i: int) -> str:
    return nm.RAIL_BODY if i == 1 else f"rail_node_{i}"


def rail_node_joint(i: int) -> str:
    return nm.RAIL_JOINT if i == 1 else f"rail_node_{i}_spin"


_GEOM_ATTRS = ("type", "size", "pos", "quat", "meshname", "material", "group", "rgba",
               "contype", "conaffinity", "condim", "mass")  # fmt: skip


def _move_geom(spec: mujoco.MjSpec, name: str, body: mujoco.MjsBody) -> None:
    """Re-create geom ``name`` (same attributes and default class) on ``body``."""
    geom = spec.geom(name)
    kept = {a: getattr(geom, a) for a in _GEOM_ATTRS}
    default = geom.classname
    spec.delete(geom)
    new = body.add_geom(default, name=name)
    for a, v in kept.items():
        setattr(new, a, v)


def _split_rail(spec: mujoco.MjSpec, geo, params: RigParameters) -> None:
    """Large discs 2-4 onto their own hinges (module docstring)."""
    rail = spec.body(nm.RAIL_BODY)
    parts = geo.parts_of(nm.RAIL_BODY)
    rho = params.material.density
    mass = {p.name: mass_of(geo.meshes[p.mesh], p.density or rho, p.pos, p.quat) for p in parts}
    discs = {i: nm.rail_disc_part(i) for i in range(1, N_AXLES + 1)}
    rest = combine([mp for n, mp in mass.items() if n not in discs.values()])
    quarter = MassProperties(
        rest.mass / 4.0, rest.com, tuple(tuple(x / 4.0 for x in r) for r in rest.inertia)
    )
    joint = spec.joint(nm.RAIL_JOINT)
    c = np.asarray(joint.damping, dtype=float).copy()
    joint.damping = 0.5 * c
    for i in range(1, N_AXLES + 1):
        node_mp = axisymmetric(combine([mass[discs[i]], quarter]), SPIN_AXIS_INDEX)
        if i == 1:
            _set_inertial(rail, node_mp)
            continue
        body = rail.parent.add_body(
            name=rail_node_body(i), pos=list(rail.pos), quat=list(rail.quat)
        )
        _set_inertial(body, node_mp)
        body.add_joint(
            name=rail_node_joint(i),
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(joint.axis),
            damping=0.5 * c if i == N_AXLES else 0.0 * c,
        )
        for g in (discs[i], nm.rail_collision_geom(i), nm.rail_marker_geom(i)):
            _move_geom(spec, g, body)
        spec.add_exclude(bodyname1=nm.wheel_body(i), bodyname2=rail_node_body(i))


def _split_rotor(geo, params: RigParameters, i: int) -> tuple:
    """(disc side, rotor) mass properties of wheel i's body, rotor scaled as the rigid rig's."""
    parts = geo.parts_of(nm.wheel_body(i))
    rho = params.material.density
    disc = [
        mass_of(geo.meshes[p.mesh], p.density, p.pos, p.quat) for p in parts if p.mesh != ROTOR_MESH
    ]
    (rp,) = [p for p in parts if p.mesh == ROTOR_MESH]
    rotor = mass_of(geo.meshes[rp.mesh], rp.density or rho, rp.pos, rp.quat)
    scale = params.wheel.rotor_inertia / rotor.moment_about((0.0, 1.0, 0.0))
    rotor = MassProperties(
        rotor.mass, rotor.com, tuple(tuple(float(x) * scale for x in r) for r in rotor.inertia)
    )
    return (
        axisymmetric(combine(disc), SPIN_AXIS_INDEX),
        axisymmetric(rotor, SPIN_AXIS_INDEX),
        rp,
    )


def compile_compliant_rig(
    params: RigParameters,
    *,
    timestep: float = 1e-3,
    motor_ctrllimited: bool = True,
    elastic_shaft: bool = False,
) -> CompliantRigModel:
    """Compile the compliant rig (physics-only model for stepping, as the rigid engine does;
    ``rig.full_model()`` has the meshes) with ``home`` at the preloaded equilibrium."""
    geo = rig_geometry(params)
    spec = rig_spec(params, geo, timestep=timestep, motor_ctrllimited=motor_ctrllimited)
    for i in range(1, N_AXLES + 1):
        wheel = spec.body(nm.wheel_body(i))
        disc_mp, rotor_mp, part = _split_rotor(geo, params, i)
        _set_inertial(wheel, disc_mp)
        geom = spec.geom(part.name)
        mesh, pos, quat, material = geom.meshname, list(geom.pos), list(geom.quat), geom.material
        group, rgba, default = geom.group, list(geom.rgba), geom.classname  # an MjsDefault
        spec.delete(geom)
        joint = spec.joint(nm.wheel_joint(i))
        rotor = wheel.parent.add_body(
            name=rotor_body(i), pos=list(wheel.pos), quat=list(wheel.quat)
        )
        _set_inertial(rotor, rotor_mp)
        rotor.add_joint(
            name=rotor_joint(i),
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(joint.axis),
            damping=joint.damping,
            armature=joint.armature,
        )
        rotor.add_geom(
            default,
            name=part.name,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=mesh,
            pos=pos,
            quat=quat,
            material=material,
            group=group,
            rgba=rgba,
        )
        spec.actuator(nm.motor_actuator(i)).target = rotor_joint(i)
    n_rail = 1
    if elastic_shaft:
        _split_rail(spec, geo, params)
        n_rail = N_AXLES
    spec.key(nm.HOME_KEY).qpos = [0.0] * (n_rail + 3 * N_AXLES)
    model = physics_spec(spec).compile()
    rig = _ids(model, spec, geo, params, True)
    xs = preload_equilibrium(rig)
    qpos = [0.0] * model.nq
    for k, adr in enumerate(rig.carriage_qpos):
        model.key_qpos[rig.home_key, adr] = xs[k]
        qpos[adr] = xs[k]
    spec.key(nm.HOME_KEY).qpos = qpos

    def jid(name: str) -> int:
        return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    rotors = [jid(rotor_joint(i)) for i in range(1, N_AXLES + 1)]
    nodes = [jid(rail_node_joint(i)) for i in range(1, N_AXLES + 1)] if elastic_shaft else []
    return CompliantRigModel(
        rig=rig,
        rotor_dofs=tuple(int(model.jnt_dofadr[j]) for j in rotors),
        rotor_qpos=tuple(int(model.jnt_qposadr[j]) for j in rotors),
        rail_dofs=tuple(int(model.jnt_dofadr[j]) for j in nodes),
        rail_qpos=tuple(int(model.jnt_qposadr[j]) for j in nodes),
    )


def node_contact_jacobian(m: CompliantRigModel, d: mujoco.MjData) -> np.ndarray:
    """The slip Jacobian (4 x nv) of slipmj.engine.structure.contact_jacobian with each
    contact's rail rim point on its own large disc's body (elastic shaft)."""
    model, rig = m.rig.model, m.rig
    out = np.zeros((N_AXLES, model.nv))
    jw, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    for ax in rig.geometry.axles:
        i = ax.index
        wheel = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, nm.wheel_body(i))
        node = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, rail_node_body(i))
        normal = np.asarray(ax.normal)
        axis_pt = np.array([0.0, ax.disc_y, rig.geometry.axis_height])
        mujoco.mj_jac(model, d, jw, None, d.xpos[wheel] - ax.wheel_radius * normal, wheel)
        mujoco.mj_jac(model, d, jr, None, axis_pt + ax.rail_radius * normal, node)
        out[i - 1] = np.asarray(ax.tangent) @ (jw - jr)
    return out


def spin_inertias(m: CompliantRigModel) -> tuple[np.ndarray, np.ndarray, float]:
    """(rotor J (4), disc-side J (4), rail J_eq) [kg m^2] from the compiled mass matrix
    (elastic shaft: J_eq is the four nodes' sum; :func:`node_inertias` gives each)."""
    model = m.rig.model
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, full)
    rot = np.array([full[j, j] for j in m.rotor_dofs])
    disc = np.array([full[j, j] for j in m.rig.wheel_dofs])
    rails = m.rail_dofs or (m.rig.rail_dof,)
    return rot, disc, float(sum(full[j, j] for j in rails))


def node_inertias(m: CompliantRigModel) -> np.ndarray:
    """Each large-disc node's polar inertia [kg m^2] (elastic shaft), node 1..4."""
    model = m.rig.model
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, d, full)
    return np.array([full[j, j] for j in m.rail_dofs])
