"""The rig's constant step structure, read from the compiled model once.

What :class:`slipmj.engine.plant.RigPlant` relies on (its module docstring): the slip-velocity
Jacobian Jc and the mass matrix M are constant for this model (fixed hinge axes, axisymmetric
spinning bodies with their COM on the axis, carriages sliding normal to the rim tangent), Jc
has terms on the wheel's and the large disc's spin dofs only and M~ = M + h B is diagonal on
the spinning dofs. :func:`spin_structure` reads them at the home keyframe and checks that
structure; tests/test_engine.py checks they do not change with the configuration.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from slipmj.mjcf.model import RigModel
from slipmj.mjcf.names import RAIL_BODY, wheel_body
from slipmj.params import N_AXLES


@dataclass(frozen=True)
class SpinStructure:
    """The constants of the step (h = the model's timestep [s])."""

    jc: np.ndarray
    """Slip-velocity Jacobian (4 x nv) [m]: :func:`contact_jacobian`."""
    mass_matrix: np.ndarray
    """M (nv x nv) at the home keyframe [kg m^2, kg]."""
    r: tuple[float, ...]
    """Jc's wheel terms r_i [m] (the small discs' radii)."""
    big_r: tuple[float, ...]
    """Minus Jc's rail terms R_i [m] (the large discs' radii)."""
    wheel_mass: tuple[float, ...]
    """M~ on the wheel dofs, J_w + h b_w [kg m^2]."""
    wheel_damping: tuple[float, ...]
    """Joint damping b_w of the wheel dofs [N m s/rad]."""
    rail_mass: float
    """M~ on the rail dof, J_eq + h b_rail [kg m^2]."""
    rail_damping: float
    """Joint damping of the rail dof [N m s/rad]."""


def spin_structure(m: mujoco.MjModel, rig: RigModel, h: float) -> SpinStructure:
    """Jc, M and their per-dof terms at the home keyframe, checked to have the structure the
    step assumes (module docstring); RuntimeError naming the contact or dof where not."""
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, rig.home_key)
    mujoco.mj_forward(m, d)
    jc = contact_jacobian(m, d, rig)
    mass_matrix = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, mass_matrix)
    nv = m.nv
    r, big_r = [], []
    for i in range(N_AXLES):
        row = jc[i]
        wd, rd = rig.wheel_dofs[i], rig.rail_dof
        others = [j for j in range(nv) if j not in (wd, rd)]
        scale = max(abs(row[wd]), abs(row[rd]))
        if max(abs(row[j]) for j in others) > 1e-12 * scale:
            raise RuntimeError(f"contact {i + 1}: slip Jacobian {row} has unexpected terms")
        r.append(float(row[wd]))
        big_r.append(float(-row[rd]))
    spin = [rig.rail_dof, *rig.wheel_dofs]
    for j in spin:
        off = [abs(mass_matrix[j, k]) for k in range(nv) if k != j]
        if max(off) > 1e-12 * mass_matrix[j, j]:
            raise RuntimeError(f"mass matrix row {j} couples a spinning dof to others")
    damping = m.dof_damping
    return SpinStructure(
        jc=jc,
        mass_matrix=mass_matrix,
        r=tuple(r),
        big_r=tuple(big_r),
        wheel_mass=tuple(float(mass_matrix[j, j] + h * damping[j]) for j in rig.wheel_dofs),
        wheel_damping=tuple(float(damping[j]) for j in rig.wheel_dofs),
        rail_mass=float(mass_matrix[rig.rail_dof, rig.rail_dof] + h * damping[rig.rail_dof]),
        rail_damping=float(damping[rig.rail_dof]),
    )


def step_constants(s: SpinStructure, rig: RigModel, h: float) -> tuple:
    """The constants :meth:`slipmj.engine.plant.RigPlant.advance` unpacks on every call, in
    its order: dof ids (4 wheels, rail), motor ids, normal-force sensor addresses, r_i, R_i,
    1/M~_i, b_i, (1/M~_rail, b_rail), h alpha_i = h r_i^2 / M~_i and h beta R_i = h R_i /
    M~_rail (A's two parts). The same expressions the step once evaluated per call."""
    r1, r2, r3, r4 = s.r
    q1, q2, q3, q4 = s.big_r
    i1, i2, i3, i4 = (1.0 / x for x in s.wheel_mass)
    ir = 1.0 / s.rail_mass
    return (
        (*rig.wheel_dofs, rig.rail_dof),
        rig.motor_ids,
        rig.normal_force_adr,
        s.r,
        s.big_r,
        (i1, i2, i3, i4),
        s.wheel_damping,
        (ir, s.rail_damping),
        (h * r1 * r1 * i1, h * r2 * r2 * i2, h * r3 * r3 * i3, h * r4 * r4 * i4),
        (h * q1 * ir, h * q2 * ir, h * q3 * ir, h * q4 * ir),
    )


def contact_jacobian(m: mujoco.MjModel, d: mujoco.MjData, rig: RigModel) -> np.ndarray:
    """Slip-velocity Jacobian (4 x nv): row i maps qvel to w_i = t_i . (v_wheel - v_rail) at
    the contact points (the wheel's rim point r_i from its centre towards the shaft, the large
    disc's rim point R_i from the axis), t_i the rim tangent. Needs positions computed."""
    out = np.zeros((N_AXLES, m.nv))
    jw, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    rail_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, RAIL_BODY)
    for ax in rig.geometry.axles:
        i = ax.index - 1
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, wheel_body(ax.index))
        centre = d.xpos[body]
        axis_pt = np.array([0.0, ax.disc_y, rig.geometry.axis_height])
        normal = np.asarray(ax.normal)
        p_wheel = centre - ax.wheel_radius * normal
        p_rail = axis_pt + ax.rail_radius * normal
        mujoco.mj_jac(m, d, jw, None, p_wheel, body)
        mujoco.mj_jac(m, d, jr, None, p_rail, rail_body)
        out[i] = np.asarray(ax.tangent) @ (jw - jr)
    return out


def quiet_mujoco_log() -> None:
    """MuJoCo's warnings are read from d.warning after each advance (a rise diverges the run):
    no MUJOCO_LOG.TXT in the user's folder, no console line."""
    log = mujoco.MjLogConfig.get()
    log.logto_file, log.logto_console = False, False
    log.set()


def first_mujoco_warning(data: mujoco.MjData) -> str | None:
    """The name of the first MuJoCo warning raised in ``data`` since its reset (bad
    qpos/qvel/qacc resets the state, a full contact or constraint buffer drops forces: the run
    is no longer the rig's), or None. Reads the counters as one array (``d.warning.number``,
    ~1 us; iterating ``d.warning``'s structs costs ~80 us)."""
    numbers = data.warning.number
    if not numbers.any():
        return None
    kind = next(k for k, count in enumerate(numbers.tolist()) if count > 0)
    return mujoco.mjtWarning(kind).name
