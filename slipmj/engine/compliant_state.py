"""The compliant rig's state beyond the rigid rig's: twists, spring energy, the reduced state
the modes are taken on (a mixin of :class:`slipmj.engine.compliant.CompliantRigPlant`)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from slipmj.analysis.modes import Mode
from slipmj.analysis.rig_modes import plant_modes
from slipmj.contact import creepage
from slipmj.drivetrain.shaft import chain_frequencies
from slipmj.params import N_AXLES


class CompliantState:
    """Needs the plant's data, crig, rig, stiffness, shaft, elastic, induction, motor_state."""

    def twists(self) -> list[float]:
        """phi_i = theta_rotor - theta_disc [rad]."""
        q = self.data.qpos
        return [
            float(q[self.crig.rotor_qpos[i]] - q[self.rig.wheel_qpos[i]]) for i in range(N_AXLES)
        ]

    def snapshot(self) -> tuple[float, ...]:
        w_list, o5 = self.measured_speeds()
        forces, slips, speeds = self._law_state
        return (
            self.time,
            *w_list,
            o5,
            *(creepage(slips[i], speeds[i]) for i in range(N_AXLES)),
            *forces,
            *self.normal_loads(),
            *self.torque,
            *self.coupling_torque,
        )

    def kinetic_energy(self) -> float:
        """1/2 qvel^T M qvel over every dof (rotors included) [J]."""
        mujoco.mj_mulM(self.model, self.data, self._ke, self.data.qvel)
        return 0.5 * float(self.data.qvel @ self._ke)

    def shaft_twists(self) -> list[float]:
        """psi_j = theta_{j+1} - theta_j of the elastic shaft's segments [rad] ([] if rigid)."""
        q, adr = self.data.qpos, self.crig.rail_qpos
        return [float(q[adr[j + 1]] - q[adr[j]]) for j in range(len(adr) - 1)]

    def spring_energy(self) -> float:
        """1/2 sum k phi^2 of the compliant couplings and the elastic shaft [J]."""
        e = sum(
            0.5 * k * p * p
            for k, p in zip(self.stiffness, self.twists(), strict=True)
            if k is not None
        )
        if self.shaft is not None:
            e += sum(
                0.5 * k * p * p
                for k, p in zip(self.shaft.stiffness, self.shaft_twists(), strict=True)
            )
        return e

    def state_names(self) -> list[str]:
        names = [f"twist_{i + 1}" for i in range(N_AXLES)]
        if self.elastic:
            names += [f"shaft_twist_{j + 1}" for j in range(N_AXLES - 1)]
        if self.induction is not None:
            names += [f"motor_torque_{i + 1}" for i in range(N_AXLES)]
        names += [f"rotor_{i + 1}" for i in range(N_AXLES)]
        names += [f"wheel_{i + 1}" for i in range(N_AXLES)]
        if self.elastic:
            return [*names, *(f"rail_{j + 1}" for j in range(N_AXLES))]
        return [*names, "rail"]

    @property
    def n_velocities(self) -> int:
        """The reduced state's last entries: rotor, disc and rail (node) speeds [rad/s]."""
        return 2 * N_AXLES + (N_AXLES if self.elastic else 1)

    def _speed_dofs(self) -> list[int]:
        rails = list(self.crig.rail_dofs) if self.elastic else [self.rig.rail_dof]
        return [*self.crig.rotor_dofs, *self.rig.wheel_dofs, *rails]

    def reduced_state(self) -> np.ndarray:
        """(twists [rad], shaft twists [rad] if elastic, motor torques [N m] if dynamic,
        rotor, disc, rail speeds [rad/s])."""
        v = self.data.qvel
        x = list(self.twists())
        if self.elastic:
            x += self.shaft_twists()
        if self.induction is not None:
            x += list(self.motor_state)
        x += [float(v[j]) for j in self._speed_dofs()]
        return np.array(x)

    def set_reduced_state(self, x: np.ndarray) -> None:
        d, n = self.data, N_AXLES
        k = 0
        for i in range(n):
            d.qpos[self.crig.rotor_qpos[i]] = d.qpos[self.rig.wheel_qpos[i]] + x[k]
            k += 1
        if self.elastic:
            adr = self.crig.rail_qpos
            for j in range(n - 1):
                d.qpos[adr[j + 1]] = d.qpos[adr[j]] + x[k]
                k += 1
        if self.induction is not None:
            self.motor_state = [float(x[k + i]) for i in range(n)]
            k += n
        for j in self._speed_dofs():
            d.qvel[j] = x[k]
            k += 1
        self._cache = None

    def modes(self) -> list[Mode]:
        """Oscillatory modes about the current state (commands held), least damped first
        (:func:`slipmj.analysis.rig_modes.plant_modes`). With the elastic shaft the step map
        is taken at h = min(dt, 0.1 / w_max) (w_max the shaft chain's highest mode): a coarser
        step's implicit springs would report their numerical damping, not the shaft's."""
        if self.shaft is None:
            return plant_modes(self)
        k, j = self.shaft.stiffness, self._j_nodes
        w_max = 2.0 * math.pi * float(chain_frequencies(j, k)[-1])
        h_run = self.dt
        h = min(h_run, 0.1 / w_max)
        if h == h_run:
            return plant_modes(self)
        self._set_step(h)
        try:
            return plant_modes(self)
        finally:
            self._set_step(h_run)
