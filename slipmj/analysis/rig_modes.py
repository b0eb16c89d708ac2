"""Modes of the compliant rig about its current state, and the ``slipmj modes`` report.

The step map is one call of the plant's own ``advance`` (so the creep law's slope, its
linearly-implicit solve, the couplings and the motor lag are all in it), about a saved MuJoCo
state: x = (twists, motor torques when dynamic, rotor, disc and rail speeds). Central
differences (slipmj.analysis.modes.jacobian_fd); s = ln(lambda) / dt.
"""

from __future__ import annotations

import mujoco
import numpy as np

from slipmj.analysis.modes import Mode, jacobian_fd, modes_of_step_map

_KEPT = (
    "steps", "time", "motor_work", "creep_dissipation", "bearing_dissipation",
    "coupling_dissipation", "shaft_work", "motor_state", "torque", "creep_force", "coupling_torque",
    "_cache", "_law_state", "iterations",
)  # fmt: skip
"""Plant attributes one step changes: restored after the differences."""


def plant_modes(plant) -> list[Mode]:
    """Oscillatory modes of ``plant`` (a CompliantRigPlant) about its state, commands held,
    least damped first; the plant is left exactly as it was."""
    m, d = plant.model, plant.data
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.empty(mujoco.mj_stateSize(m, kind))
    mujoco.mj_getState(m, d, saved, kind)
    keep = {k: getattr(plant, k) for k in _KEPT}
    sens = d.sensordata.copy()
    cmd = list(plant._cmd)
    x0 = plant.reduced_state()

    def step(x: np.ndarray) -> np.ndarray:
        mujoco.mj_setState(m, d, saved, kind)
        d.sensordata[:] = sens
        plant.set_reduced_state(x)
        plant.advance(cmd, 1)
        return plant.reduced_state()

    try:
        a = jacobian_fd(step, x0, np.maximum(np.abs(x0), 1e-3))
    finally:
        mujoco.mj_setState(m, d, saved, kind)
        d.sensordata[:] = sens
        for k, val in keep.items():
            setattr(plant, k, val)
    names = plant.state_names()
    n_vel = plant.n_velocities
    vel = slice(len(names) - n_vel, len(names))
    return modes_of_step_map(a, plant.dt, names[vel], shape_slice=vel)


def format_modes(modes: list[dict], header: str) -> str:
    """The table ``slipmj modes`` prints: one line per mode, least damped first."""
    lines = [header, f"{'f [Hz]':>10} {'zeta':>10} {'growth [1/s]':>13}  moving"]
    for md in modes:
        lines.append(
            f"{md['frequency_hz']:10.3f} {md['damping_ratio']:10.5f} "
            f"{md['growth_rate']:13.4f}  {', '.join(md['shape'])}"
        )
    if not modes:
        lines.append("  (no oscillatory mode)")
    return "\n".join(lines)
