"""The compliant rig as a :class:`slipmj.plant.Plant`: motor rotors on torsional couplings.

Same step as :class:`slipmj.engine.plant.RigPlant` (read its docstring), with per axle a
rotor dof u (driven by the motor) joined to the small disc's dof omega by a coupling torque
S = k phi + c (u - omega), phi = theta_rotor - theta_disc. Per step:

* the spring term k phi is taken at the start of the step and the damper c at its end
  (semi-implicit, i.e. symplectic Euler for the spring: no numerical damping of the coupling
  mode, stable for w dt < 2; the damper implicit), and the coupling is eliminated per axle in
  closed form: S1 = sigma + kappa F1, so the disc sees an extra drive sigma / m_w and a
  reduced slip compliance h r (r - kappa) / m_w; the four contacts are then solved by the same
  Sherman-Morrison update as the rigid rig. A rigid axle (no stiffness) is the c -> infinity
  limit of the same formulas (u1 = omega1 exactly): a rigid-coupled compliant rig is the rigid
  rig to rounding (tests/test_compliance.py);
* the step-4 backward-Euler redo of the rigid rig, with the same eliminated coupling;
* motor 'induction' (slipmj.drivetrain.induction): the torque is a state, tau dT/dt =
  T_s(u) - T (explicit Euler, h << tau); the torque commands are then not used.

The law's slope enters the linearisation through the step map itself: :meth:`modes` takes
central differences of one step (slipmj.analysis.modes) about the current state.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace

import mujoco
import numpy as np

from slipmj.contact import SheLaw, contact_coefficients, resolve_creep_law
from slipmj.drivetrain import coupling_settings, induction_motor
from slipmj.drivetrain.bearing import shaft_friction
from slipmj.drivetrain.preload import approach_function, preload_settings
from slipmj.drivetrain.shaft import shaft_settings, shaft_torsion
from slipmj.engine.compliant_loop import run_steps
from slipmj.engine.compliant_shaft import run_steps_elastic
from slipmj.engine.compliant_state import CompliantState
from slipmj.engine.native_rig import compliant_kernel
from slipmj.engine.plant import CREEP_TOLERANCE
from slipmj.engine.redo import solve_contact
from slipmj.engine.structure import contact_jacobian, first_mujoco_warning, quiet_mujoco_log
from slipmj.engine.visual_side import VisualSide
from slipmj.errors import InputError, SimulationDiverged
from slipmj.mjcf.cache import cached_compliant_rig
from slipmj.mjcf.compliance import (
    CompliantRigModel,
    node_contact_jacobian,
    node_inertias,
    spin_inertias,
)
from slipmj.mjcf.inertia import RigInertias
from slipmj.mjcf.model import preload_equilibrium
from slipmj.motor import MOTOR_MODES, motor_envelope
from slipmj.params import N_AXLES, RigParameters
from slipmj.plant import Sampler

EXTRA_FIELDS = (("coupling_torque", 4),)
"""Snapshot fields after slipmj.plant.SNAPSHOT_FIELDS: coupling torque S [N m] on each disc."""


def needs_compliant_plant(params: RigParameters, motor: str) -> bool:
    """True where the run asks for what only the compliant rig models."""
    return (
        coupling_settings(params).compliant
        or motor == "induction"
        or preload_settings(params).active
        or shaft_friction(params) is not None
        or shaft_torsion(params) == "elastic"
    )


class CompliantRigPlant(CompliantState, VisualSide):
    """The rig with separate rotors and couplings; see the module docstring."""

    extra_fields = EXTRA_FIELDS

    def __init__(
        self,
        crig: CompliantRigModel,
        params: RigParameters,
        law: Callable,
        motor: str,
        *,
        tolerance: float = CREEP_TOLERANCE,
    ) -> None:
        self.crig = crig
        self.rig = rig = crig.rig
        self.params = params
        self.model = rig.model
        self.data = mujoco.MjData(self.model)
        self.law = law
        self.tolerance = float(tolerance)
        self.dt = h = float(self.model.opt.timestep)
        self.contacts = contact_coefficients(params)
        self.friction = [a.friction for a in params.axles]
        cs = coupling_settings(params)
        self.stiffness = [k for k in cs.stiffness]
        self.damping_c = list(cs.damping)
        self.induction = induction_motor(params) if motor == "induction" else None
        self.envelope = None if self.induction else motor_envelope(params, motor)
        d = mujoco.MjData(self.model)
        mujoco.mj_resetDataKeyframe(self.model, d, rig.home_key)
        mujoco.mj_forward(self.model, d)
        # the large discs: one rail dof (rigid shaft) or one node per disc (elastic shaft)
        self.elastic = bool(crig.rail_dofs)
        rail_dofs = list(crig.rail_dofs) if self.elastic else [rig.rail_dof] * N_AXLES
        self.rail_dof_axle = rail_dofs
        self.rail_qpos_axle = list(crig.rail_qpos) if self.elastic else [rig.rail_qpos] * N_AXLES
        jc = (
            node_contact_jacobian(crig, d) if self.elastic else contact_jacobian(self.model, d, rig)
        )
        self.r = [float(jc[i, rig.wheel_dofs[i]]) for i in range(N_AXLES)]
        self.big_r = [float(-jc[i, rail_dofs[i]]) for i in range(N_AXLES)]
        others = set(range(self.model.nv)) - {*rail_dofs, *rig.wheel_dofs}
        if np.abs(jc[:, sorted(others)]).max() > 1e-12:
            raise RuntimeError("slip Jacobian has terms beyond the wheel and rail dofs")
        self._j_rot, self._j_disc, j_rail = spin_inertias(crig)
        damp = self.model.dof_damping
        self.b_rot = [float(damp[j]) for j in crig.rotor_dofs]
        self.b_w = [float(damp[j]) for j in rig.wheel_dofs]
        self.b_rail = float(damp[rig.rail_dof])
        self.shaft = None
        if self.elastic:
            self._j_nodes = [float(x) for x in node_inertias(crig)]
            self.b_nodes = [float(damp[j]) for j in crig.rail_dofs]
            self.shaft = shaft_settings(params, self._j_nodes)
        self._j_rail = j_rail
        self._set_step(h)
        self.inertias = RigInertias(
            wheel=tuple(float(self._j_rot[i] + self._j_disc[i]) for i in range(N_AXLES)),
            rail=j_rail,
        )
        self._setup_preload()
        self.shaft_friction = shaft_friction(params)  # None: the paper's viscous c only
        self._ke = np.zeros(self.model.nv)
        self._cmd = [0.0] * N_AXLES
        self.command = (0.0,) * N_AXLES
        self._native = compliant_kernel(self)  # run_steps in C, or None (engine/native_rig.py)
        self.reset([0.0] * N_AXLES, 0.0)

    def _set_step(self, h: float) -> None:
        """The step's constants for a step ``h`` [s] (the model's own, or a finer one for
        :meth:`modes`): implicit damping in the effective inertias, the eliminated couplings."""
        self.dt = h
        self.model.opt.timestep = h
        j_rot, j_disc = self._j_rot, self._j_disc
        self.m_rot = [float(j_rot[i]) + h * self.b_rot[i] for i in range(N_AXLES)]
        self.m_w = [float(j_disc[i]) + h * self.b_w[i] for i in range(N_AXLES)]
        self.m_rail = self._j_rail + h * self.b_rail
        if self.elastic:
            self.m_nodes = [j + h * b for j, b in zip(self._j_nodes, self.b_nodes, strict=True)]
        # the eliminated coupling per axle, S1 = A phi + B (Delta + h (g_r - g_w)) + K F1,
        # and the disc's slip compliance h r (r - K) / m_w (module docstring)
        self.coef_a, self.coef_b, self.coef_k, self.coef_ae = [], [], [], []
        for i in range(N_AXLES):
            inv = 1.0 / self.m_rot[i] + 1.0 / self.m_w[i]
            k, c = self.stiffness[i], self.damping_c[i]
            if k is None:  # rigid: u1 = omega1 exactly
                a_, b_, k_ = 0.0, 1.0 / (h * inv), self.r[i] / (self.m_w[i] * inv)
            else:
                lam = 1.0 + h * c * inv
                a_, b_, k_ = k / lam, c / lam, h * c * self.r[i] / (self.m_w[i] * lam)
            self.coef_a.append(a_)
            self.coef_b.append(b_)
            self.coef_k.append(k_)
            self.coef_ae.append(h * self.r[i] * (self.r[i] - k_) / self.m_w[i])

    def _setup_preload(self) -> None:
        """Position-set screws and runout (slipmj.drivetrain.preload): a per-step hook."""
        self.preload = pre = preload_settings(self.params)
        self.pre_step = None
        if not pre.active:
            return
        m, rig = self.model, self.rig
        self._tendon_ids = [
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, f"contact_{i + 1}")
            for i in range(N_AXLES)
        ]
        self._rest = [float(m.tendon_range[t, 0]) for t in self._tendon_ids]
        self._home = [float(m.key_qpos[rig.home_key, a]) for a in rig.carriage_qpos]
        # the normal constraint's own static stiffness dN/dx (1 % more preload)
        moved = preload_equilibrium(replace(rig, preload=tuple(1.01 * x for x in rig.preload)))
        self.constraint_stiffness = [
            0.01 * rig.preload[i] / (moved[i] - self._home[i]) for i in range(N_AXLES)
        ]
        # position mode: the constraint's own compliance N/k_c swapped for Hertz's delta(N)
        # (slipmj.drivetrain.preload), relative to the preloaded home
        self._approach = None
        if pre.screw_stiffness is not None:
            self._approach = [approach_function(self.params, i) for i in range(N_AXLES)]
            self._approach0 = [
                self._approach[i](rig.preload[i]) - rig.preload[i] / self.constraint_stiffness[i]
                for i in range(N_AXLES)
            ]
        self.pre_step = self._pre_step

    def _pre_step(self) -> None:
        m, d, rig, pre = self.model, self.data, self.rig, self.preload
        q = d.qpos
        loads = d.sensordata
        for i in range(N_AXLES):
            u = pre.runout(i, float(q[rig.wheel_qpos[i]]), float(q[self.rail_qpos_axle[i]]))
            if self._approach is not None:  # the last step's load: explicit, gain < 1
                n = float(loads[rig.normal_force_adr[i]])
                shift = self._approach[i](n) - n / self.constraint_stiffness[i]
                u -= shift - self._approach0[i]
            m.tendon_range[self._tendon_ids[i], 0] = self._rest[i] + u
            if pre.screw_stiffness is not None:
                x = float(q[rig.carriage_qpos[i]])
                d.ctrl[rig.screw_ids[i]] = rig.preload[i] + pre.screw_stiffness * (
                    self._home[i] - x
                )

    # -- Plant protocol ------------------------------------------------------------------------
    def reset(self, omega_wheel: Sequence[float], omega_rail: float) -> None:
        m, d, rig = self.model, self.data, self.rig
        mujoco.mj_resetDataKeyframe(m, d, rig.home_key)
        for i in range(N_AXLES):
            d.qvel[rig.wheel_dofs[i]] = float(omega_wheel[i])
            d.qvel[self.crig.rotor_dofs[i]] = float(omega_wheel[i])
        for j in set(self.rail_dof_axle):
            d.qvel[j] = float(omega_rail)
        d.qfrc_applied[:] = 0.0
        mujoco.mj_forward(m, d)
        self.steps = 0
        self.iterations = 0
        self.time = 0.0
        self.motor_work = self.creep_dissipation = self.bearing_dissipation = 0.0
        self.coupling_dissipation = self.shaft_work = 0.0
        mot = self.induction
        self.motor_state = [mot.steady_torque(float(w)) if mot else 0.0 for w in omega_wheel]
        self.torque = list(self.motor_state)
        self.creep_force = [0.0] * N_AXLES
        self.coupling_torque = [0.0] * N_AXLES
        self._cache = None
        self._law_state = self._evaluate_now()

    def set_friction(self, axle: int, friction: float) -> None:
        self.friction[axle - 1] = float(friction)
        self._cache = None
        self._law_state = self._evaluate_now()

    def set_law(self, axle: int, law) -> None:
        """Axle's (1-based) creep law from now on (a condition event, issue 11): the plant's
        law becomes per axle (:func:`slipmj.contact.conditions.with_axle_law`)."""
        from slipmj.contact.conditions import with_axle_law

        self.law = with_axle_law(self.law, self.contacts, axle, law)
        self._cache = None
        self._law_state = self._evaluate_now()

    def measured_speeds(self):
        v = self.data.qvel
        return tuple(float(v[j]) for j in self.rig.wheel_dofs), float(v[self.rig.rail_dof])

    def normal_loads(self) -> tuple[float, ...]:
        s = self.data.sensordata
        return tuple(float(s[a]) for a in self.rig.normal_force_adr)

    def _evaluate_now(self):
        v = self.data.qvel
        loads = self.normal_loads()
        out = ([], [], [])
        for i in range(N_AXLES):
            big_v = self.big_r[i] * float(v[self.rail_dof_axle[i]])
            w = self.r[i] * float(v[self.rig.wheel_dofs[i]]) - big_v
            out[0].append(self.law(w, big_v, loads[i], self.friction[i], self.contacts[i])[0])
            out[1].append(w)
            out[2].append(big_v)
        return out

    # -- stepping --------------------------------------------------------------------------------
    def advance(
        self,
        torque: Sequence[float],
        n_steps: int,
        sampler: Sampler | None = None,
        sample_every: int = 1,
    ) -> None:
        """``n_steps`` steps of ``dt`` from the commands [N m] (unused by 'induction'), with
        the controller ``sampler`` called in the loop as RigPlant.advance does; the loop itself
        is slipmj.engine.compliant_loop.run_steps (the same in C, slipmj/csrc/compliant.c, the
        same doubles, where built; ``SLIPMJ_NATIVE=off`` keeps the Python one)."""
        self._cmd = [float(x) for x in torque]
        loop = run_steps_elastic if self.elastic else run_steps
        if self._native is not None:
            loop = self._native.run_steps
        loop(self, self._cmd, n_steps, sampler, sample_every)
        self._cmd = list(self.command)
        self.steps += n_steps
        self.time = self.steps * self.dt
        if n_steps > 0:  # any MuJoCo warning diverges the run, as in RigPlant (issue 9 item 2)
            if (warning := first_mujoco_warning(self.data)) is not None:
                self._diverged(warning)

    def _backward_euler(self, om, o5, ge, ae, g5, guess, loads):
        """The rigid rig's step-4 redo with the couplings eliminated (see RigPlant)."""
        h, law, n = self.dt, self.law, N_AXLES
        r, q, mr = self.r, self.big_r, self.m_rail
        tol = [1e-10 * self.friction[i] * loads[i] + 1e-12 for i in range(n)]
        f1 = list(guess)
        for _ in range(50):
            p5 = o5 + h * (g5 + sum(q[i] * f1[i] for i in range(n)) / mr)
            new = [
                solve_contact(
                    law,
                    self.friction[i],
                    self.contacts[i],
                    r[i] * (om[i] + h * ge[i]) - q[i] * p5,
                    ae[i],
                    q[i] * p5,
                    loads[i],
                    f1[i],
                    tol[i],
                )
                for i in range(n)
            ]
            change = max(abs(new[i] - f1[i]) - tol[i] for i in range(n))
            f1 = new
            if change <= 0.0:
                break
        p5 = o5 + h * (g5 + sum(q[i] * f1[i] for i in range(n)) / mr)
        # h (r - kappa) / m_w = ae / r: the disc's speed change per unit creep force
        pw_ = [om[i] + h * ge[i] - ae[i] * f1[i] / r[i] for i in range(n)]
        xs = [r[i] * pw_[i] - q[i] * p5 for i in range(n)]
        EH = [law(xs[i], q[i] * p5, loads[i], self.friction[i], self.contacts[i]) for i in range(n)]
        self.iterations += 1
        return f1, p5, pw_, xs, EH

    def _diverged(self, quantity: str = "wheel and rail speeds") -> None:
        w_list, o5 = self.measured_speeds()
        raise SimulationDiverged(
            self.time,
            self.steps,
            {"omega_wheel": [round(x, 6) for x in w_list], "omega_rail": o5},
            quantity=quantity,
        )


def make_compliant_plant(
    params: RigParameters,
    *,
    creep_law: Callable | str | None = None,
    dt: float = 1e-3,
    motor: str = "ideal",
    tolerance: float = CREEP_TOLERANCE,
) -> CompliantRigPlant:
    """The compliant rig of ``params`` as a Plant (arguments as make_rig_plant's)."""
    if motor not in MOTOR_MODES:
        raise InputError("--motor", "motor", motor, "one of " + ", ".join(MOTOR_MODES))
    if not (math.isfinite(dt) and 0.0 < dt <= 0.02):
        raise InputError("--dt", "dt", dt, "a step in (0, 0.02] s")
    law = SheLaw() if creep_law is None else resolve_creep_law(creep_law)
    quiet_mujoco_log()
    # compile_compliant_rig through the compiled-model cache (slipmj.mjcf.cache)
    crig = cached_compliant_rig(
        params,
        timestep=dt,
        motor_ctrllimited=(motor == "rated"),
        elastic_shaft=shaft_torsion(params) == "elastic",
    )
    return CompliantRigPlant(crig, params, law, motor, tolerance=tolerance)
