"""The compliant rig's step loop, written out for the four axles in plain floats.

Called by :meth:`slipmj.engine.compliant.CompliantRigPlant.advance` (read the module
docstring of slipmj.engine.compliant for the step). Per axle the eliminated coupling is
S1 = A phi + B (Delta + h (g_r - g_w)) + K F1 with constants A, B, K (compliant: A = k/lam,
B = c/lam, K = h c r/(m_w lam), lam = 1 + h c (1/m_r + 1/m_w); rigid: A = 0,
B = 1/(h (1/m_r + 1/m_w)), K = r/(m_w (1/m_r + 1/m_w)), which makes u1 = omega1). This file
is generated-style repetitive on purpose: it is where the run's time goes (no lists, no numpy
per step).
"""

from __future__ import annotations

import mujoco

from slipmj.plant import SampleState


def run_steps(plant, cmd, n_steps: int, sampler=None, every: int = 1) -> None:  # noqa: C901, PLR0915
    """Advance ``plant`` by ``n_steps`` from ``cmd`` [N m]; with a ``sampler`` the commands
    become ``sampler(t, state)`` at every step whose index since the reset is a multiple of
    ``every`` (except the call's first), as RigPlant.advance; updates its accumulators."""
    m, d, rig, crig = plant.model, plant.data, plant.rig, plant.crig
    law, h = plant.law, plant.dt
    step1, step2 = mujoco.mj_step1, mujoco.mj_step2
    qpos, qvel, qfrc, ctrl, sens = d.qpos, d.qvel, d.qfrc_applied, d.ctrl, d.sensordata
    w1d, w2d, w3d, w4d = rig.wheel_dofs
    u1d, u2d, u3d, u4d = crig.rotor_dofs
    w1q, w2q, w3q, w4q = rig.wheel_qpos
    u1q, u2q, u3q, u4q = crig.rotor_qpos
    a1, a2, a3, a4 = rig.motor_ids
    s1, s2, s3, s4 = rig.normal_force_adr
    kr = rig.rail_dof
    r1, r2, r3, r4 = plant.r
    q1, q2, q3, q4 = plant.big_r
    mu1, mu2, mu3, mu4 = plant.friction
    c1, c2, c3, c4 = plant.contacts
    e1, e2, e3, e4 = (plant.tolerance * x for x in plant.friction)
    mw1, mw2, mw3, mw4 = plant.m_w
    mr1, mr2, mr3, mr4 = plant.m_rot
    bw1, bw2, bw3, bw4 = plant.b_w
    bu1, bu2, bu3, bu4 = plant.b_rot
    cc1, cc2, cc3, cc4 = plant.damping_c
    A1, A2, A3, A4 = plant.coef_a
    B1, B2, B3, B4 = plant.coef_b
    K1, K2, K3, K4 = plant.coef_k
    ae1, ae2, ae3, ae4 = plant.coef_ae
    ir, br = 1.0 / plant.m_rail, plant.b_rail
    hb1 = h * q1 * ir
    hb2 = h * q2 * ir
    hb3 = h * q3 * ir
    hb4 = h * q4 * ir
    mot, env = plant.induction, plant.envelope
    t1, t2, t3, t4 = plant.motor_state
    cm1, cm2, cm3, cm4 = cmd
    cache = plant._cache
    e_motor = e_creep = e_bear = e_damp = 0.0
    G1 = G2 = G3 = G4 = S1 = S2 = S3 = S4 = E1 = E2 = E3 = E4 = 0.0
    fric = plant.shaft_friction
    pre = plant.pre_step  # screws and runout (None: force preload, round discs)
    every = max(1, int(every))
    next_sample = n_steps if sampler is None else every - plant.steps % every
    k0 = plant.steps
    for n in range(n_steps):
        if pre is not None:
            pre()
        step1(m, d)
        v = qvel.tolist()
        x = qpos.tolist()
        sv = sens.tolist()
        o5 = v[kr]
        o1, u1, n1 = v[w1d], v[u1d], sv[s1]
        o2, u2, n2 = v[w2d], v[u2d], sv[s2]
        o3, u3, n3 = v[w3d], v[u3d], sv[s3]
        o4, u4, n4 = v[w4d], v[u4d], sv[s4]
        if n == next_sample:  # a controller sample: encoder speeds, last delivered torques
            next_sample += every
            cm1, cm2, cm3, cm4 = sampler(
                (k0 + n) * h, SampleState((o1, o2, o3, o4), o5, (t1, t2, t3, t4))
            )
        w1 = r1 * o1 - q1 * o5
        w2 = r2 * o2 - q2 * o5
        w3 = r3 * o3 - q3 * o5
        w4 = r4 * o4 - q4 * o5
        if (
            cache is not None
            and abs(w1 - cache[0]) + abs(w2 - cache[1]) + abs(w3 - cache[2]) + abs(w4 - cache[3])
            <= 4e-12
            and abs(o5 - cache[4]) <= 1e-12 * (1.0 + abs(o5))
        ):
            F1, D1, F2, D2, F3, D3, F4, D4 = cache[5]
        else:
            F1, D1 = law(w1, q1 * o5, n1, mu1, c1)
            F2, D2 = law(w2, q2 * o5, n2, mu2, c2)
            F3, D3 = law(w3, q3 * o5, n3, mu3, c3)
            F4, D4 = law(w4, q4 * o5, n4, mu4, c4)
        if mot is None:
            t1 = env.limit(cm1, u1)
            t2 = env.limit(cm2, u2)
            t3 = env.limit(cm3, u3)
            t4 = env.limit(cm4, u4)
        tb = 0.0 if fric is None else fric(o5)  # bearing friction torque, explicit
        g5 = (tb - br * o5) * ir
        gr1 = (t1 - bu1 * u1) / mr1
        gr2 = (t2 - bu2 * u2) / mr2
        gr3 = (t3 - bu3 * u3) / mr3
        gr4 = (t4 - bu4 * u4) / mr4
        gw1 = -bw1 * o1 / mw1
        gw2 = -bw2 * o2 / mw2
        gw3 = -bw3 * o3 / mw3
        gw4 = -bw4 * o4 / mw4
        sg1 = A1 * (x[u1q] - x[w1q]) + B1 * (u1 - o1 + h * (gr1 - gw1))
        sg2 = A2 * (x[u2q] - x[w2q]) + B2 * (u2 - o2 + h * (gr2 - gw2))
        sg3 = A3 * (x[u3q] - x[w3q]) + B3 * (u3 - o3 + h * (gr3 - gw3))
        sg4 = A4 * (x[u4q] - x[w4q]) + B4 * (u4 - o4 + h * (gr4 - gw4))
        ge1 = gw1 + sg1 / mw1
        ge2 = gw2 + sg2 / mw2
        ge3 = gw3 + sg3 / mw3
        ge4 = gw4 + sg4 / mw4
        d1, d2, d3, d4 = D1, D2, D3, D4
        if d1 < 0.0 or d2 < 0.0 or d3 < 0.0 or d4 < 0.0:  # falling branch: stay posed
            d1 = max(d1, -0.5 / ae1)
            d2 = max(d2, -0.5 / ae2)
            d3 = max(d3, -0.5 / ae3)
            d4 = max(d4, -0.5 / ae4)
        l1 = 1.0 + d1 * ae1
        l2 = 1.0 + d2 * ae2
        l3 = 1.0 + d3 * ae3
        l4 = 1.0 + d4 * ae4
        y1 = (F1 + h * d1 * (r1 * ge1 - q1 * g5)) / l1
        y2 = (F2 + h * d2 * (r2 * ge2 - q2 * g5)) / l2
        y3 = (F3 + h * d3 * (r3 * ge3 - q3 * g5)) / l3
        y4 = (F4 + h * d4 * (r4 * ge4 - q4 * g5)) / l4
        z1 = d1 * hb1 / l1
        z2 = d2 * hb2 / l2
        z3 = d3 * hb3 / l3
        z4 = d4 * hb4 / l4
        f = (q1 * y1 + q2 * y2 + q3 * y3 + q4 * y4) / (1.0 + q1 * z1 + q2 * z2 + q3 * z3 + q4 * z4)
        G1 = y1 - z1 * f
        G2 = y2 - z2 * f
        G3 = y3 - z3 * f
        G4 = y4 - z4 * f
        p5 = o5 + h * g5 + (q1 * G1 + q2 * G2 + q3 * G3 + q4 * G4) * h * ir
        p1 = o1 + h * ge1 - ae1 * G1 / r1
        p2 = o2 + h * ge2 - ae2 * G2 / r2
        p3 = o3 + h * ge3 - ae3 * G3 / r3
        p4 = o4 + h * ge4 - ae4 * G4 / r4
        x1 = r1 * p1 - q1 * p5
        x2 = r2 * p2 - q2 * p5
        x3 = r3 * p3 - q3 * p5
        x4 = r4 * p4 - q4 * p5
        E1, H1 = law(x1, q1 * p5, n1, mu1, c1)
        E2, H2 = law(x2, q2 * p5, n2, mu2, c2)
        E3, H3 = law(x3, q3 * p5, n3, mu3, c3)
        E4, H4 = law(x4, q4 * p5, n4, mu4, c4)
        if (
            abs(E1 - G1) > e1 * n1
            or abs(E2 - G2) > e2 * n2
            or abs(E3 - G3) > e3 * n3
            or abs(E4 - G4) > e4 * n4
        ):
            G, p5, pw, xs, EH = plant._backward_euler(
                [o1, o2, o3, o4],
                o5,
                [ge1, ge2, ge3, ge4],
                [ae1, ae2, ae3, ae4],
                g5,
                [G1, G2, G3, G4],
                [n1, n2, n3, n4],
            )
            G1, G2, G3, G4 = G
            p1, p2, p3, p4 = pw
            x1, x2, x3, x4 = xs
            (E1, H1), (E2, H2), (E3, H3), (E4, H4) = EH
        S1 = sg1 + K1 * G1
        S2 = sg2 + K2 * G2
        S3 = sg3 + K3 * G3
        S4 = sg4 + K4 * G4
        pu1 = u1 + h * (gr1 - S1 / mr1)
        pu2 = u2 + h * (gr2 - S2 / mr2)
        pu3 = u3 + h * (gr3 - S3 / mr3)
        pu4 = u4 + h * (gr4 - S4 / mr4)
        ctrl[a1] = t1
        ctrl[a2] = t2
        ctrl[a3] = t3
        ctrl[a4] = t4
        qfrc[u1d] = -S1
        qfrc[u2d] = -S2
        qfrc[u3d] = -S3
        qfrc[u4d] = -S4
        qfrc[w1d] = S1 - r1 * G1
        qfrc[w2d] = S2 - r2 * G2
        qfrc[w3d] = S3 - r3 * G3
        qfrc[w4d] = S4 - r4 * G4
        qfrc[kr] = q1 * G1 + q2 * G2 + q3 * G3 + q4 * G4 + tb
        step2(m, d)
        e_motor += t1 * (u1 + pu1) + t2 * (u2 + pu2) + t3 * (u3 + pu3) + t4 * (u4 + pu4)
        e_creep += G1 * (w1 + x1) + G2 * (w2 + x2) + G3 * (w3 + x3) + G4 * (w4 + x4)
        e_bear += br * p5 * (o5 + p5) - tb * (o5 + p5)
        e_bear += bw1 * p1 * (o1 + p1) + bu1 * pu1 * (u1 + pu1)
        e_bear += bw2 * p2 * (o2 + p2) + bu2 * pu2 * (u2 + pu2)
        e_bear += bw3 * p3 * (o3 + p3) + bu3 * pu3 * (u3 + pu3)
        e_bear += bw4 * p4 * (o4 + p4) + bu4 * pu4 * (u4 + pu4)
        e_damp += cc1 * (pu1 - p1) * (u1 - o1 + pu1 - p1)
        e_damp += cc2 * (pu2 - p2) * (u2 - o2 + pu2 - p2)
        e_damp += cc3 * (pu3 - p3) * (u3 - o3 + pu3 - p3)
        e_damp += cc4 * (pu4 - p4) * (u4 - o4 + pu4 - p4)
        if mot is not None:
            k_lag = h / mot.time_constant
            t1 += k_lag * (mot.steady_torque(u1) - t1)
            t2 += k_lag * (mot.steady_torque(u2) - t2)
            t3 += k_lag * (mot.steady_torque(u3) - t3)
            t4 += k_lag * (mot.steady_torque(u4) - t4)
        cache = (x1, x2, x3, x4, p5, (E1, H1, E2, H2, E3, H3, E4, H4))
        if not -1e9 < p1 + p2 + p3 + p4 + p5 + pu1 + pu2 + pu3 + pu4 < 1e9:
            plant._diverged()
    plant.motor_work += 0.5 * h * e_motor
    plant.creep_dissipation += 0.5 * h * e_creep
    plant.bearing_dissipation += 0.5 * h * (e_bear + e_damp)
    plant.coupling_dissipation += 0.5 * h * e_damp
    plant.command = (cm1, cm2, cm3, cm4)
    if n_steps > 0:
        plant._cache = cache
        plant.motor_state = [t1, t2, t3, t4]
        plant.torque = [t1, t2, t3, t4]
        plant.creep_force = [G1, G2, G3, G4]
        plant.coupling_torque = [S1, S2, S3, S4]
        plant._law_state = (
            [E1, E2, E3, E4],
            [x1, x2, x3, x4],
            [q1 * p5, q2 * p5, q3 * p5, q4 * p5],
        )
