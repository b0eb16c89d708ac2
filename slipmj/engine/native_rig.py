"""The rigs' C step loops (slipmj/csrc/rig.c, ``_slipmj_rig``): what a kernel needs from MuJoCo.

A kernel calls ``mj_step1`` / ``mj_step2`` through function pointers of the libmujoco that the
mujoco package has loaded (no MuJoCo headers or linking at build time) and reads and writes
the MjData arrays through their buffers' addresses, given once per plant. Anything missing
(a kernel not built, ``SLIPMJ_NATIVE=off``, no library file found) gives None: the plant
then runs its Python loop, the same numbers (tests/test_native_rig.py), slower.
"""

from __future__ import annotations

import ctypes
import functools
import glob
import os

import mujoco
import numpy as np

from slipmj import native
from slipmj.motor import MotorEnvelope
from slipmj.plant import SampleState

__all__ = ["compliant_kernel", "mujoco_step_functions", "rig_kernel"]


@functools.cache
def mujoco_step_functions() -> tuple[int, int] | None:
    """Addresses of ``mj_step1`` and ``mj_step2`` in the loaded libmujoco, or None."""
    folder = os.path.dirname(mujoco.__file__)
    names = ("libmujoco.so*", "libmujoco*.dylib", "mujoco*.dll")
    found = sorted(p for pattern in names for p in glob.glob(os.path.join(folder, pattern)))
    for path in found:
        try:
            lib = ctypes.CDLL(path)  # the file the package loaded: dlopen returns its handle
            step1, step2 = (ctypes.cast(lib[f], ctypes.c_void_p).value for f in STEP_FUNCTIONS)
        except (OSError, AttributeError):
            continue
        if step1 and step2:
            return step1, step2
    return None


STEP_FUNCTIONS = ("mj_step1", "mj_step2")


def rig_kernel(plant):
    """The C step loop for ``plant`` (a :class:`slipmj.engine.plant.RigPlant`), or None."""
    mod = native.kernel("rig")
    steps = mujoco_step_functions() if mod is not None else None
    m, d = plant.model, plant.data
    warn = d.warning.number  # a view of MjData's warning[i].number (int)
    arrays = (d.qvel, d.qfrc_applied, d.ctrl, d.sensordata)
    if steps is None or not _plain(arrays) or warn.dtype != np.int32 or not _addressed(m, d):
        return None
    return mod.Rig(
        *steps,
        m._address,
        d._address,
        *(a.ctypes.data for a in arrays),
        warn.ctypes.data,
        warn.strides[0],
        warn.shape[0],
        plant._step_constants,
        (m.nv, m.nu, m.nsensordata),
        SampleState,
        (m, d, *arrays, warn),  # kept alive with the kernel
    )


def compliant_kernel(plant):
    """The C step loop (run_steps) for ``plant`` (a CompliantRigPlant with the rigid large
    shaft; the elastic shaft's loop has none), or None."""
    mod = native.kernel("compliant")
    steps = mujoco_step_functions() if mod is not None else None
    d = plant.data
    arrays = (d.qpos, d.qvel, d.qfrc_applied, d.ctrl, d.sensordata)
    m, rig, crig = plant.model, plant.rig, plant.crig
    if steps is None or plant.elastic or not _plain(arrays) or not _addressed(m, d):
        return None
    layout = (
        rig.wheel_dofs,
        crig.rotor_dofs,
        rig.wheel_qpos,
        crig.rotor_qpos,
        rig.motor_ids,
        rig.normal_force_adr,
        rig.rail_dof,
    )
    return mod.Compliant(
        *steps,
        m._address,
        d._address,
        *(a.ctypes.data for a in arrays),
        layout,
        (m.nq, m.nv, m.nu, m.nsensordata),
        SampleState,
        MotorEnvelope,  # a disabled one's limit() returns the command: not called
        (m, d, *arrays),  # kept alive with the kernel
    )


def _plain(arrays) -> bool:
    """MjData arrays as the kernels index them: contiguous float64."""
    return all(a.dtype == np.float64 and a.flags.c_contiguous for a in arrays)


def _addressed(*objs) -> bool:
    """The mujoco bindings give the raw mjModel / mjData addresses (``_address``)."""
    return all(isinstance(getattr(o, "_address", None), int) for o in objs)
