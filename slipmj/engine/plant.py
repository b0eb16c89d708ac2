"""The MuJoCo rig as a :class:`slipmj.plant.Plant`: creep forces integrated linearly-implicitly.

Each physics step (``dt``, Euler integrator) does

1. ``mj_step1`` (positions, velocities, the normal constraints' Jacobians);
2. per contact i, from the model's state: slip velocity w_i = Jc_i . qvel (the wheel's
   contact-point velocity minus the large disc's, along the rim's tangent: r_i omega_i -
   R_i omega_5), rolling speed V_i = R_i omega_5 (the large disc's contact-point speed) and
   the normal load N_i (the force of the normal constraint ``contact_i`` from the previous
   step's solve); the creep law gives F_i and dF_i/dw;
3. the linearly-implicit creep force (engine-notes.md, option 1): with A = Jc M~^-1 Jc^T and
   the slip acceleration c the other forces would give (M~ = M + h B, the mass matrix as
   MuJoCo's Euler step uses it, B the joint damping), solve
   (I + h D A) F1 = F + h D c, D = diag(dF/dw), i.e. F1 = F(w + h (c - A F1)) to first order;
4. the predicted end-of-step slips are fed to the law again; if a contact's force there is
   more than ``tolerance`` mu N from F1 -- the step crossed the adhesion peak, where the
   tangent says nothing (it is 0 past the peak) -- the step is redone as a backward-Euler
   step, F1 = F(w1(F1)) solved to 1e-10 mu N (:func:`slipmj.engine.redo.backward_euler`), so a wheel
   neither overshoots into the opposite saturation nor gets the wrong impulse;
5. qfrc_applied = -Jc^T F1 (the wheel gets -F r, the large disc +F R), ``mj_step2``.

The law's value at the predicted end-of-step state is the next step's F and D, so the law is
called four times per step (more only in the steps step 4 redoes: a handful per
adhesion/sliding transition).

What is constant: Jc and M for this model (fixed hinge axes, axisymmetric spinning bodies
with their COM on the axis, carriages sliding normal to the rim tangent). They are read from
the compiled model once and checked to have that structure (slipmj.engine.structure);
tests/test_engine.py checks they do not change with the configuration. M~ is diagonal on the
spinning dofs, so A is diag(r^2/J_w) + R R^T / J_eq and the 4x4 solve is a Sherman-Morrison
update in plain floats.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from slipmj.contact import SheLaw, contact_coefficients, creepage, resolve_creep_law
from slipmj.engine.native_rig import rig_kernel
from slipmj.engine.redo import backward_euler, diverged, law_state
from slipmj.engine.structure import (
    contact_jacobian,
    first_mujoco_warning,
    quiet_mujoco_log,
    spin_structure,
    step_constants,
)
from slipmj.engine.visual_side import VisualSide
from slipmj.errors import InputError
from slipmj.mjcf.cache import cached_rig
from slipmj.mjcf.inertia import RigInertias, rig_inertias
from slipmj.mjcf.model import RigModel
from slipmj.motor import MOTOR_MODES, MotorEnvelope, motor_envelope
from slipmj.params import N_AXLES, RigParameters
from slipmj.plant import Sampler, SampleState

__all__ = [
    "CREEP_TOLERANCE",
    "MOTOR_MODES",
    "RigPlant",
    "contact_jacobian",
    "make_rig_plant",
    "quiet_mujoco_log",
]

CREEP_TOLERANCE = 1e-3
"""Step-4 acceptance: |F(w_pred) - F1| <= CREEP_TOLERANCE * mu N [1]."""


class RigPlant(VisualSide):
    """The 3D rig stepped by MuJoCo with creep forces at the four disc contacts.

    Implements :class:`slipmj.plant.Plant`. Built by :func:`make_rig_plant`; ``model`` and
    ``data`` are the MuJoCo objects stepped (the physics-only model); the recording's meshes
    come from ``rig.full_model()`` (same body ids).
    """

    def __init__(
        self,
        rig: RigModel,
        params: RigParameters,
        law: Callable,
        envelope: MotorEnvelope,
        *,
        tolerance: float = CREEP_TOLERANCE,
    ) -> None:
        self.rig = rig
        self.params = params
        self.model = rig.model
        self.data = mujoco.MjData(self.model)
        self.law = law
        self.envelope = envelope
        self.tolerance = float(tolerance)
        self.dt = float(self.model.opt.timestep)
        self.contacts = contact_coefficients(params)
        self.friction = [a.friction for a in params.axles]
        self.inertias: RigInertias = rig_inertias(self.model)
        self._precompute()
        self.reset([0.0] * N_AXLES, 0.0)

    # -- constant structure --------------------------------------------------------------------
    def _precompute(self) -> None:
        s = spin_structure(self.model, self.rig, self.dt)
        self.jc, self.mass_matrix = s.jc, s.mass_matrix
        self.r, self.big_r = s.r, s.big_r
        self.wheel_mass, self.wheel_damping = s.wheel_mass, s.wheel_damping
        self.rail_mass, self.rail_damping = s.rail_mass, s.rail_damping
        self._ke = np.zeros(self.model.nv)
        # what advance() unpacks on every call, computed once (the same expressions)
        self._step_constants = step_constants(s, self.rig, self.dt)
        self._native = rig_kernel(self)  # the C step loop, or None (slipmj.engine.native_rig)
        # MuJoCo's arrays as memoryviews (the same doubles, half the cost of numpy's scalar
        # indexing); MjData's buffers live as long as the data
        d = self.data
        self._views = tuple(memoryview(a) for a in (d.qvel, d.qfrc_applied, d.ctrl, d.sensordata))

    # -- Plant protocol ------------------------------------------------------------------------
    def reset(self, omega_wheel: Sequence[float], omega_rail: float) -> None:
        m, d, rig = self.model, self.data, self.rig
        mujoco.mj_resetDataKeyframe(m, d, rig.home_key)
        for i, dof in enumerate(rig.wheel_dofs):
            d.qvel[dof] = float(omega_wheel[i])
        d.qvel[rig.rail_dof] = float(omega_rail)
        d.qfrc_applied[:] = 0.0
        mujoco.mj_forward(m, d)
        self.steps = 0
        self.iterations = 0  # steps redone by step 4 since the reset (diagnostic)
        self.time = 0.0
        self.motor_work = 0.0
        self.creep_dissipation = 0.0
        self.bearing_dissipation = 0.0
        self.torque = [0.0] * N_AXLES
        self.command = (0.0,) * N_AXLES
        self.creep_force = [0.0] * N_AXLES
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

    def measured_speeds(self) -> tuple[tuple[float, float, float, float], float]:
        v = self.data.qvel
        rig = self.rig
        return tuple(float(v[j]) for j in rig.wheel_dofs), float(v[rig.rail_dof])  # type: ignore[return-value]

    def normal_loads(self) -> tuple[float, ...]:
        """Force of each normal constraint ``contact_i`` [N] (sensor contact_i_normal_force)."""
        s = self.data.sensordata
        return tuple(float(s[a]) for a in self.rig.normal_force_adr)

    def snapshot(self) -> tuple[float, ...]:
        v, _, _, s = self._views
        k1, k2, k3, k4, kr = self._step_constants[0]
        n1, n2, n3, n4 = self._step_constants[2]
        forces, (w1, w2, w3, w4), (V1, V2, V3, V4) = self._law_state
        return (
            self.time,
            v[k1],
            v[k2],
            v[k3],
            v[k4],
            v[kr],
            creepage(w1, V1),
            creepage(w2, V2),
            creepage(w3, V3),
            creepage(w4, V4),
            *forces,
            s[n1],
            s[n2],
            s[n3],
            s[n4],
            *self.torque,
        )

    def kinetic_energy(self) -> float:
        """1/2 qvel^T M qvel over every dof (discs, rotors, carriages) [J]."""
        mujoco.mj_mulM(self.model, self.data, self._ke, self.data.qvel)
        return 0.5 * float(self.data.qvel @ self._ke)

    # -- stepping --------------------------------------------------------------------------------
    _evaluate_now = law_state  # the law at the current state (slipmj.engine.redo)

    def advance(
        self,
        torque: Sequence[float],
        n_steps: int,
        sampler: Sampler | None = None,
        sample_every: int = 1,
    ) -> None:
        """Take ``n_steps`` steps of ``dt`` from the four torque commands [N m].

        With a ``sampler`` (see :class:`slipmj.plant.Sampler`) the commands are replaced by
        ``sampler(t, state)`` at the start of every step whose index (since the reset) is a
        multiple of ``sample_every`` -- except the call's first step, which uses ``torque``
        (the caller sampled there) -- and held in between (zero-order hold). The last
        commands are left in :attr:`command`.

        The loop is written out for the four contacts in plain floats (no numpy per step):
        it is where the run's time goes. MuJoCo's arrays are read and written through
        memoryviews, the constants come from one tuple made once, and the previous step's
        end-of-step law values stay in locals. The same loop in C (slipmj/csrc/rig.c, the same
        doubles) runs instead where built; ``SLIPMJ_NATIVE=off`` keeps this one.
        """
        if self._native is not None:
            if self._native.advance(self, torque, n_steps, sampler, sample_every):
                self._diverged(n_steps, first_mujoco_warning(self.data))  # as below
            return
        m, d = self.model, self.data
        law, env = self.law, self.envelope
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        qvel, qfrc, ctrl, sens = self._views
        new_state = tuple.__new__  # SampleState(...) without its Python-level __new__
        h = self.dt
        mu1, mu2, mu3, mu4 = self.friction
        tol = self.tolerance
        e1, e2, e3, e4 = tol * mu1, tol * mu2, tol * mu3, tol * mu4
        c1, c2, c3, c4 = self.contacts
        (
            (k1, k2, k3, k4, kr),
            (a1, a2, a3, a4),
            (s1, s2, s3, s4),
            (r1, r2, r3, r4),
            (q1, q2, q3, q4),
            (i1, i2, i3, i4),
            (b1, b2, b3, b4),
            (ir, br),
            (ha1, ha2, ha3, ha4),
            (hb1, hb2, hb3, hb4),
        ) = self._step_constants
        u1, u2, u3, u4 = (float(x) for x in torque)
        limited = env.enabled
        t1, t2, t3, t4 = u1, u2, u3, u4
        if not limited:
            ctrl[a1], ctrl[a2], ctrl[a3], ctrl[a4] = t1, t2, t3, t4
        # offset (in this call) of the next step that samples the controller
        every = max(1, int(sample_every))
        next_sample = n_steps if sampler is None else every - self.steps % every
        k0 = self.steps
        # the previous step's predicted end state and the law there (x, p5; E, H)
        cached = self._cache is not None
        if cached:
            x1, x2, x3, x4, p5, (E1, H1, E2, H2, E3, H3, E4, H4) = self._cache
        else:
            x1 = x2 = x3 = x4 = p5 = E1 = H1 = E2 = H2 = E3 = H3 = E4 = H4 = 0.0
        e_motor = e_creep = e_bear = 0.0
        G1 = G2 = G3 = G4 = P1 = P2 = P3 = P4 = 0.0
        for n in range(n_steps):
            step1(m, d)
            o1, o2, o3, o4, o5 = qvel[k1], qvel[k2], qvel[k3], qvel[k4], qvel[kr]
            if n == next_sample:  # a controller sample: true speeds, last delivered torques
                next_sample += every
                u1, u2, u3, u4 = sampler(  # type: ignore[misc]
                    (k0 + n) * h, new_state(SampleState, ((o1, o2, o3, o4), o5, (t1, t2, t3, t4)))
                )
                if not limited:
                    t1, t2, t3, t4 = u1, u2, u3, u4
                    ctrl[a1], ctrl[a2], ctrl[a3], ctrl[a4] = t1, t2, t3, t4
            n1, n2, n3, n4 = sens[s1], sens[s2], sens[s3], sens[s4]
            V1, V2, V3, V4 = q1 * o5, q2 * o5, q3 * o5, q4 * o5
            w1, w2, w3, w4 = r1 * o1 - V1, r2 * o2 - V2, r3 * o3 - V3, r4 * o4 - V4
            if cached and (
                abs(w1 - x1) + abs(w2 - x2) + abs(w3 - x3) + abs(w4 - x4) <= 4e-12
                and abs(o5 - p5) <= 1e-12 * (1.0 + abs(o5))
            ):
                F1, D1, F2, D2, F3, D3, F4, D4 = E1, H1, E2, H2, E3, H3, E4, H4
            else:
                F1, D1 = law(w1, V1, n1, mu1, c1)
                F2, D2 = law(w2, V2, n2, mu2, c2)
                F3, D3 = law(w3, V3, n3, mu3, c3)
                F4, D4 = law(w4, V4, n4, mu4, c4)
            if limited:
                t1 = env.limit(u1, o1)
                t2 = env.limit(u2, o2)
                t3 = env.limit(u3, o3)
                t4 = env.limit(u4, o4)
                ctrl[a1], ctrl[a2], ctrl[a3], ctrl[a4] = t1, t2, t3, t4
            # accelerations without creep (motor, damping), and the free slip accelerations
            g1, g2 = (t1 - b1 * o1) * i1, (t2 - b2 * o2) * i2
            g3, g4 = (t3 - b3 * o3) * i3, (t4 - b4 * o4) * i4
            g5 = -br * o5 * ir
            # (I + h D A) F1 = F + h D c with A = diag(alpha) + beta R R^T: Sherman-Morrison
            d1, d2, d3, d4 = D1, D2, D3, D4
            if d1 < 0.0 or d2 < 0.0 or d3 < 0.0 or d4 < 0.0:  # falling branch: stay posed
                d1, d2 = max(d1, -0.5 / ha1), max(d2, -0.5 / ha2)
                d3, d4 = max(d3, -0.5 / ha3), max(d4, -0.5 / ha4)
            l1, l2, l3, l4 = 1.0 + d1 * ha1, 1.0 + d2 * ha2, 1.0 + d3 * ha3, 1.0 + d4 * ha4
            y1 = (F1 + h * d1 * (r1 * g1 - q1 * g5)) / l1
            y2 = (F2 + h * d2 * (r2 * g2 - q2 * g5)) / l2
            y3 = (F3 + h * d3 * (r3 * g3 - q3 * g5)) / l3
            y4 = (F4 + h * d4 * (r4 * g4 - q4 * g5)) / l4
            z1, z2, z3, z4 = d1 * hb1 / l1, d2 * hb2 / l2, d3 * hb3 / l3, d4 * hb4 / l4
            f = (q1 * y1 + q2 * y2 + q3 * y3 + q4 * y4) / (
                1.0 + q1 * z1 + q2 * z2 + q3 * z3 + q4 * z4
            )
            G1, G2, G3, G4 = y1 - z1 * f, y2 - z2 * f, y3 - z3 * f, y4 - z4 * f
            # the predicted end-of-step state, and the law there (the next step's F, D)
            p5 = o5 + h * g5 + (q1 * G1 + q2 * G2 + q3 * G3 + q4 * G4) * h * ir
            p1, p2 = o1 + h * (g1 - r1 * G1 * i1), o2 + h * (g2 - r2 * G2 * i2)
            p3, p4 = o3 + h * (g3 - r3 * G3 * i3), o4 + h * (g4 - r4 * G4 * i4)
            P1, P2, P3, P4 = q1 * p5, q2 * p5, q3 * p5, q4 * p5
            x1, x2, x3, x4 = r1 * p1 - P1, r2 * p2 - P2, r3 * p3 - P3, r4 * p4 - P4
            E1, H1 = law(x1, P1, n1, mu1, c1)
            E2, H2 = law(x2, P2, n2, mu2, c2)
            E3, H3 = law(x3, P3, n3, mu3, c3)
            E4, H4 = law(x4, P4, n4, mu4, c4)
            if (
                abs(E1 - G1) > e1 * n1
                or abs(E2 - G2) > e2 * n2
                or abs(E3 - G3) > e3 * n3
                or abs(E4 - G4) > e4 * n4
            ):
                G, p, x, E, H = self._backward_euler(
                    (o1, o2, o3, o4, o5),
                    (G1, G2, G3, G4),
                    (t1, t2, t3, t4),
                    (n1, n2, n3, n4),
                )
                G1, G2, G3, G4 = G
                p1, p2, p3, p4, p5 = p
                x1, x2, x3, x4 = x
                E1, E2, E3, E4 = E
                H1, H2, H3, H4 = H
                P1, P2, P3, P4 = q1 * p5, q2 * p5, q3 * p5, q4 * p5
            qfrc[k1] = -r1 * G1
            qfrc[k2] = -r2 * G2
            qfrc[k3] = -r3 * G3
            qfrc[k4] = -r4 * G4
            qfrc[kr] = q1 * G1 + q2 * G2 + q3 * G3 + q4 * G4
            step2(m, d)
            # energy over the step, trapezoidal in the velocities (exact for this update)
            e_motor += t1 * (o1 + p1) + t2 * (o2 + p2) + t3 * (o3 + p3) + t4 * (o4 + p4)
            e_creep += G1 * (w1 + x1) + G2 * (w2 + x2) + G3 * (w3 + x3) + G4 * (w4 + x4)
            e_bear += (
                br * p5 * (o5 + p5)
                + b1 * p1 * (o1 + p1)
                + b2 * p2 * (o2 + p2)
                + b3 * p3 * (o3 + p3)
                + b4 * p4 * (o4 + p4)
            )
            cached = True
            if not -1e9 < p1 + p2 + p3 + p4 + p5 < 1e9:
                self._diverged(n_steps)
        self.motor_work += 0.5 * h * e_motor
        self.creep_dissipation += 0.5 * h * e_creep
        self.bearing_dissipation += 0.5 * h * e_bear
        self.steps += n_steps
        self.time = self.steps * h
        self.command = (u1, u2, u3, u4)
        if n_steps > 0:
            self._cache = (x1, x2, x3, x4, p5, (E1, H1, E2, H2, E3, H3, E4, H4))
            self.torque = [t1, t2, t3, t4]
            self.creep_force = [G1, G2, G3, G4]
            self._law_state = ([E1, E2, E3, E4], [x1, x2, x3, x4], [P1, P2, P3, P4])
            if (warning := first_mujoco_warning(d)) is not None:  # not the rig's run now
                self._diverged(n_steps, warning)

    _backward_euler = backward_euler  # step 4's redo, the rare path (slipmj.engine.redo)
    _diverged = diverged  # raises SimulationDiverged (slipmj.engine.redo)


def make_rig_plant(
    params: RigParameters,
    *,
    creep_law: Callable | str | None = None,
    dt: float = 1e-3,
    motor: str = "ideal",
    tolerance: float = CREEP_TOLERANCE,
) -> RigPlant:
    """The MuJoCo rig of ``params`` as a Plant.

    creep_law: a callable (see slipmj.contact), a shipped law's name, or None (SheLaw);
    dt: physics step [s]; motor: 'ideal' (torque source, the paper's scenarios) or 'rated'
    (the 0.75 kW motor's torque-speed envelope, slipmj.motor); tolerance: see
    :data:`CREEP_TOLERANCE`.
    """
    if motor not in MOTOR_MODES:
        raise InputError("--motor", "motor", motor, "one of " + ", ".join(MOTOR_MODES))
    if not (math.isfinite(dt) and 0.0 < dt <= 0.02):
        raise InputError("--dt", "dt", dt, "a step in (0, 0.02] s")
    law = SheLaw() if creep_law is None else resolve_creep_law(creep_law)
    quiet_mujoco_log()
    # the physics-only model, from the compiled-model cache (slipmj.mjcf.cache) when it holds it
    rig = cached_rig(params, timestep=dt, motor_ctrllimited=(motor == "rated"))
    return RigPlant(rig, params, law, motor_envelope(params, motor), tolerance=tolerance)
