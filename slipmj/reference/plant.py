"""The reference model as a fixed-step :class:`slipmj.plant.Plant` for closed-loop runs.

Each step of ``dt`` is one step of the two-stage Rosenbrock method ROS2 (Verwer, Spee, Blom &
Hundsdorfer, SIAM J. Sci. Comput. 20 (1999) 1456-1480; gamma = 1 + 1/sqrt(2), L-stable,
order 2):

    (I - gamma h J) k1 = f(y_n)
    (I - gamma h J) k2 = f(y_n + h k1) - 2 k1
    y_{n+1} = y_n + h (3 k1 + k2) / 2

with J the arrowhead Jacobian of the speed equations at y_n, built from each contact's
tangent dF/dw (no Newton iteration). A Rosenbrock step is exact only as far as the creep law
is linear over the step; where it is not -- the step crosses the adhesion peak, where the
tangent changes from stiff to 0 (into a slide) or back (re-adhesion) -- the step is redone as
two half steps, recursively (at most :data:`MAX_HALVINGS` times), until at every contact the
law at the stage point y_n + h k1 and at the step's end is within ``tolerance`` x mu N of its
tangent-line prediction from the step's start. So a wheel neither transmits more than mu N
while it breaks away nor is integrated explicitly across the stiff region when it re-adheres;
in adhesion and in a steady slide (F = mu N, dF/dw = 0) the law is linear over a step and the
step is taken whole. (Before issue 12 the Jacobian used the secant F/w past the peak: in a
slide that damped the wheel's acceleration, 108 instead of 154 rad/s^2 in the test of
tests/test_reference.py, 2.4 rad/s off after 0.5 s.)

The torque goes through the motor envelope at the step's start. The energy quadratures use
the trapezoidal rule over each (sub)step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from slipmj import native
from slipmj.contact import MIN_ROLLING_SPEED, creepage
from slipmj.errors import SimulationDiverged
from slipmj.motor import MotorEnvelope, motor_envelope
from slipmj.plant import SampleState
from slipmj.reference.model import ReferenceModel

GAMMA = 1.0 + 1.0 / math.sqrt(2.0)
"""ROS2's gamma (L-stable)."""

CREEP_TOLERANCE = 1e-4
"""Accept a (sub)step when |F(w_end) - (F + dF/dw dw + dF/dV dV)| <= this x mu N at every
contact [1]."""

MAX_HALVINGS = 12
"""Deepest sub-step: dt / 2^12 (0.24 us at dt = 1 ms, below the stiffest contact's time
constant, ~2 us at 1 rad/s)."""


class ReferencePlant:
    """The reference model stepped at a fixed ``dt`` [s] (see the module docstring).

    ``substeps`` counts the half steps taken since the reset (a diagnostic: transitions
    through the adhesion peak only).
    """

    def __init__(
        self,
        model: ReferenceModel,
        dt: float,
        *,
        envelope: MotorEnvelope | None = None,
        tolerance: float = CREEP_TOLERANCE,
    ) -> None:
        self.model = model
        self.dt = float(dt)
        self.tolerance = float(tolerance)
        self.envelope = envelope or motor_envelope(model.params, "ideal")
        self._h_constants: dict[float, tuple] = {}  # _constants(h), per (sub)step size
        # the C step loop (a picklable built-in), or None: not built, or SLIPMJ_NATIVE=off
        # when the plant is made
        kernel = native.kernel("ref")
        self._native_advance = kernel.advance if kernel is not None else None
        self.reset([0.0] * 4, 0.0)

    def reset(self, omega_wheel: Sequence[float], omega_rail: float) -> None:
        self.time = 0.0
        self.steps = 0
        self.substeps = 0
        self.omega = [float(x) for x in omega_wheel]
        self.omega5 = float(omega_rail)
        self.theta = [0.0] * 5
        self.torque = [0.0] * 4
        self.command = (0.0,) * 4
        self.motor_work = 0.0
        self.creep_dissipation = 0.0
        self.bearing_dissipation = 0.0
        self._fs = self.model.forces(self.omega, self.omega5)

    def set_friction(self, axle: int, friction: float) -> None:
        self.model.friction[axle - 1] = float(friction)
        self._fs = self.model.forces(self.omega, self.omega5)

    def set_law(self, axle: int, law) -> None:
        """Axle's (1-based) creep law from now on (a condition event, issue 11)."""
        from slipmj.contact.conditions import with_axle_law

        m = self.model
        m.law = with_axle_law(m.law, m.contacts, axle, law)
        self._fs = m.forces(self.omega, self.omega5)

    def advance(self, torque: Sequence[float], n_steps: int, sampler=None, sample_every=1) -> None:
        """``n_steps`` steps; a ``sampler`` replaces the commands as the rig's does
        (slipmj.engine.RigPlant.advance: every ``sample_every`` steps since the reset, not at
        the call's first step); the last commands are left in ``command``.

        The step loop runs in the C kernel ``_slipmj_ref`` (slipmj/csrc/ref.c) when it is
        built: the same doubles as :meth:`_advance_python` (tests/test_native_ref.py), the
        law, the sampler and the envelope still called as the Python callables they are.
        It reads the model's law, loads and friction once per call (events change them
        between calls, never a sampler or a law during one)."""
        native_advance = self._native_advance
        if native_advance is None:
            self._advance_python(torque, n_steps, sampler, sample_every)
            return
        m = self.model
        limits = (MIN_ROLLING_SPEED, MAX_HALVINGS)
        objects = (m.law, m.normal_load, m.friction, m.contacts, m.c, limits)
        if native_advance(self, torque, n_steps, sampler, sample_every, SampleState, objects):
            raise SimulationDiverged(self.time, self.steps, self._state())

    def _advance_python(self, torque, n_steps: int, sampler=None, sample_every=1) -> None:
        """:meth:`advance` in Python: the fallback (no C compiler) and the kernel's oracle."""
        h = self.dt
        env = self.envelope
        step, limit, isfinite = self._step, env.limit, math.isfinite
        new_state = tuple.__new__  # SampleState(...) without its Python-level __new__
        c1, c2, c3, c4 = (float(x) for x in torque)
        limited = env.enabled
        every = max(1, int(sample_every))
        next_sample = n_steps if sampler is None else every - self.steps % every
        steps = self.steps
        tq = [c1, c2, c3, c4]
        for n in range(n_steps):
            if n == next_sample:  # a controller sample: true speeds, last delivered torques
                next_sample += every
                o1, o2, o3, o4 = self.omega
                state = new_state(SampleState, ((o1, o2, o3, o4), self.omega5, tuple(tq)))
                c1, c2, c3, c4 = sampler(steps * h, state)
                c1, c2, c3, c4 = float(c1), float(c2), float(c3), float(c4)
            if limited:
                o1, o2, o3, o4 = self.omega
                tq = [limit(c1, o1), limit(c2, o2), limit(c3, o3), limit(c4, o4)]
            else:
                tq = [c1, c2, c3, c4]
            step(tq, h, 0)
            steps += 1
            o1, o2, o3, o4 = self.omega
            if not (isfinite(self.omega5) and isfinite(o1 + o2 + o3 + o4)):
                self.torque, self.steps, self.time = tq, steps, steps * h
                raise SimulationDiverged(self.time, self.steps, self._state())
        self.steps = steps
        self.time = steps * h
        if n_steps > 0:
            self.torque = tq
        self.command = (c1, c2, c3, c4)

    # -- one (sub)step ---------------------------------------------------------------------
    def _step(self, tq: list[float], h: float, depth: int) -> None:
        new, new5, fs1, linear = self._ros2(tq, h)
        if not linear and depth < MAX_HALVINGS:
            self.substeps += 2
            self._step(tq, 0.5 * h, depth + 1)
            self._step(tq, 0.5 * h, depth + 1)
            return
        o1, o2, o3, o4 = self.omega
        om5 = self.omega5
        n1, n2, n3, n4 = new
        (f1, _, w1, _), (f2, _, w2, _), (f3, _, w3, _), (f4, _, w4, _) = self._fs
        (F1, _, W1, _), (F2, _, W2, _), (F3, _, W3, _), (F4, _, W4, _) = fs1
        t1, t2, t3, t4 = tq
        half = 0.5 * h
        # the trapezoidal sums, in the order sum() over the four contacts adds them
        self.motor_work += half * (
            t1 * (o1 + n1) + t2 * (o2 + n2) + t3 * (o3 + n3) + t4 * (o4 + n4)
        )
        self.creep_dissipation += half * (
            (f1 * w1 + F1 * W1) + (f2 * w2 + F2 * W2) + (f3 * w3 + F3 * W3) + (f4 * w4 + F4 * W4)
        )
        self.bearing_dissipation += half * self.model.c * (om5 * om5 + new5 * new5)
        th = self.theta
        th[0] += half * (o1 + n1)
        th[1] += half * (o2 + n2)
        th[2] += half * (o3 + n3)
        th[3] += half * (o4 + n4)
        th[4] += half * (om5 + new5)
        self.omega, self.omega5, self._fs = new, new5, fs1

    def _constants(self, h: float) -> tuple:
        """What :meth:`_ros2` needs that depends only on the step ``h`` [s] and the model's
        radii, inertias and damping (fixed after construction): computed once per step size,
        by the same expressions (so the same bits) as written out in the step."""
        table = self._h_constants
        got = table.get(h)
        if got is None:
            m = self.model
            r1, r2, r3, r4 = m.r
            q1, q2, q3, q4 = m.R
            j1, j2, j3, j4 = m.j_w
            gh = GAMMA * h
            hj = gh / m.j_eq
            got = table[h] = (
                (r1, r2, r3, r4, q1, q2, q3, q4, j1, j2, j3, j4, m.j_eq, m.c),
                # h gamma r_i^2 / J_i
                (gh * r1 * r1 / j1, gh * r2 * r2 / j2, gh * r3 * r3 / j3, gh * r4 * r4 / j4),
                (gh * r1, gh * r2, gh * r3, gh * r4),  # the leading product of c_i
                (-hj * q1 * r1, -hj * q2 * r2, -hj * q3 * r3, -hj * q4 * r4),  # of b_i
                hj,
            )
        return got

    def _ros2(self, tq: list[float], h: float):
        """One ROS2 step of ``h`` from the current state: (omega (4), omega5, forces at the
        end, whether the law was linear enough over the step). Written out for the four
        contacts in plain floats: it is where a closed-loop reference run spends its time."""
        m = self.model
        law, loads, mus, cs = m.law, m.normal_load, m.friction, m.contacts
        hc = self._h_constants.get(h) or self._constants(h)
        consts, (g1, g2, g3, g4), (gr1, gr2, gr3, gr4), (nb1, nb2, nb3, nb4), hj = hc
        r1, r2, r3, r4, q1, q2, q3, q4, j1, j2, j3, j4, jeq, c = consts
        N1, N2, N3, N4 = loads
        m1, m2, m3, m4 = mus
        k1_, k2_, k3_, k4_ = cs
        t1, t2, t3, t4 = tq
        o1, o2, o3, o4 = self.omega
        o5 = self.omega5
        (f1, d1, w1, v1), (f2, d2, w2, v2), (f3, d3, w3, v3), (f4, d4, w4, v4) = self._fs
        # dF/dV = -(dF/dw) w / V (exact for a law of creepage alone); F is flat in V below
        # the laws' speed floor
        e1 = -w1 / v1 if abs(v1) > MIN_ROLLING_SPEED else 0.0
        e2 = -w2 / v2 if abs(v2) > MIN_ROLLING_SPEED else 0.0
        e3 = -w3 / v3 if abs(v3) > MIN_ROLLING_SPEED else 0.0
        e4 = -w4 / v4 if abs(v4) > MIN_ROLLING_SPEED else 0.0
        # g_i = h gamma r_i^2 / J_i; a falling branch (Polach) makes the diagonal of
        # I - gamma h J shrink: keep it >= 1/2
        x1, x2 = (d1 if d1 * g1 > -0.5 else -0.5 / g1), (d2 if d2 * g2 > -0.5 else -0.5 / g2)
        x3, x4 = (d3 if d3 * g3 > -0.5 else -0.5 / g3), (d4 if d4 * g4 > -0.5 else -0.5 / g4)
        dd1, dd2, dd3, dd4 = 1.0 + g1 * x1, 1.0 + g2 * x2, 1.0 + g3 * x3, 1.0 + g4 * x4
        # dF_i/d omega5 = R_i (-x_i + x_i e_i); column (wheel rows) and row (rail equation)
        p1, p2, p3, p4 = (
            q1 * x1 * (e1 - 1.0),
            q2 * x2 * (e2 - 1.0),
            q3 * x3 * (e3 - 1.0),
            q4 * x4 * (e4 - 1.0),
        )
        c1, c2, c3, c4 = gr1 * p1 / j1, gr2 * p2 / j2, gr3 * p3 / j3, gr4 * p4 / j4
        b1, b2, b3, b4 = nb1 * x1, nb2 * x2, nb3 * x3, nb4 * x4
        corner = 1.0 + hj * (c - q1 * p1 - q2 * p2 - q3 * p3 - q4 * p4)
        # Schur complement of the arrowhead: x5 = (b5 - sum row_i b_i / dd_i) / den
        u1, u2, u3, u4 = b1 / dd1, b2 / dd2, b3 / dd3, b4 / dd4
        den = corner - u1 * c1 - u2 * c2 - u3 * c3 - u4 * c4
        # stage 1
        a1, a2 = (t1 - r1 * f1) / j1, (t2 - r2 * f2) / j2
        a3, a4 = (t3 - r3 * f3) / j3, (t4 - r4 * f4) / j4
        a5 = (q1 * f1 + q2 * f2 + q3 * f3 + q4 * f4 - c * o5) / jeq
        k5 = (a5 - u1 * a1 - u2 * a2 - u3 * a3 - u4 * a4) / den
        k1, k2 = (a1 - c1 * k5) / dd1, (a2 - c2 * k5) / dd2
        k3, k4 = (a3 - c3 * k5) / dd3, (a4 - c4 * k5) / dd4
        # stage 2 at y + h k1
        s5 = o5 + h * k5
        s1, s2, s3, s4 = o1 + h * k1, o2 + h * k2, o3 + h * k3, o4 + h * k4
        V1, V2, V3, V4 = q1 * s5, q2 * s5, q3 * s5, q4 * s5
        W1, W2, W3, W4 = r1 * s1 - V1, r2 * s2 - V2, r3 * s3 - V3, r4 * s4 - V4
        F1 = law(W1, V1, N1, m1, k1_)[0]
        F2 = law(W2, V2, N2, m2, k2_)[0]
        F3 = law(W3, V3, N3, m3, k3_)[0]
        F4 = law(W4, V4, N4, m4, k4_)[0]
        tol = self.tolerance
        l1, l2, l3, l4 = tol * m1 * N1, tol * m2 * N2, tol * m3 * N3, tol * m4 * N4
        lin = (
            abs(F1 - f1 - d1 * (W1 - w1 + e1 * (V1 - v1))) <= l1
            and abs(F2 - f2 - d2 * (W2 - w2 + e2 * (V2 - v2))) <= l2
            and abs(F3 - f3 - d3 * (W3 - w3 + e3 * (V3 - v3))) <= l3
            and abs(F4 - f4 - d4 * (W4 - w4 + e4 * (V4 - v4))) <= l4
        )
        a1 = (t1 - r1 * F1) / j1 - 2.0 * k1
        a2 = (t2 - r2 * F2) / j2 - 2.0 * k2
        a3 = (t3 - r3 * F3) / j3 - 2.0 * k3
        a4 = (t4 - r4 * F4) / j4 - 2.0 * k4
        a5 = (q1 * F1 + q2 * F2 + q3 * F3 + q4 * F4 - c * s5) / jeq - 2.0 * k5
        l5 = (a5 - u1 * a1 - u2 * a2 - u3 * a3 - u4 * a4) / den
        hh = 0.5 * h
        n5 = o5 + hh * (3.0 * k5 + l5)
        n1 = o1 + hh * (3.0 * k1 + (a1 - c1 * l5) / dd1)
        n2 = o2 + hh * (3.0 * k2 + (a2 - c2 * l5) / dd2)
        n3 = o3 + hh * (3.0 * k3 + (a3 - c3 * l5) / dd3)
        n4 = o4 + hh * (3.0 * k4 + (a4 - c4 * l5) / dd4)
        # the law at the end (the next step's start)
        V1, V2, V3, V4 = q1 * n5, q2 * n5, q3 * n5, q4 * n5
        W1, W2, W3, W4 = r1 * n1 - V1, r2 * n2 - V2, r3 * n3 - V3, r4 * n4 - V4
        F1, D1 = law(W1, V1, N1, m1, k1_)
        F2, D2 = law(W2, V2, N2, m2, k2_)
        F3, D3 = law(W3, V3, N3, m3, k3_)
        F4, D4 = law(W4, V4, N4, m4, k4_)
        lin = (
            lin
            and abs(F1 - f1 - d1 * (W1 - w1 + e1 * (V1 - v1))) <= l1
            and abs(F2 - f2 - d2 * (W2 - w2 + e2 * (V2 - v2))) <= l2
            and abs(F3 - f3 - d3 * (W3 - w3 + e3 * (V3 - v3))) <= l3
            and abs(F4 - f4 - d4 * (W4 - w4 + e4 * (V4 - v4))) <= l4
        )
        fs1 = [(F1, D1, W1, V1), (F2, D2, W2, V2), (F3, D3, W3, V3), (F4, D4, W4, V4)]
        return [n1, n2, n3, n4], n5, fs1, lin

    # -- Plant protocol --------------------------------------------------------------------
    def _state(self) -> dict[str, object]:
        return {"omega_wheel": [round(x, 6) for x in self.omega], "omega_rail": self.omega5}

    def measured_speeds(self):
        o = self.omega
        return (o[0], o[1], o[2], o[3]), self.omega5

    def snapshot(self) -> tuple[float, ...]:
        fs = self._fs
        m = self.model
        return (
            self.time,
            *self.omega,
            self.omega5,
            *(creepage(fs[i][2], fs[i][3]) for i in range(4)),
            *(fs[i][0] for i in range(4)),
            *m.normal_load,
            *self.torque,
        )

    def kinetic_energy(self) -> float:
        m = self.model
        ke = 0.5 * m.j_eq * self.omega5**2
        return ke + sum(0.5 * m.j_w[i] * self.omega[i] ** 2 for i in range(4))
