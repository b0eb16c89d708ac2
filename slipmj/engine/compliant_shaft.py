"""The compliant rig's step with an elastic large shaft (``shaft.torsion = "elastic"``).

The four large discs are nodes on their own hinges (slipmj.mjcf.compliance), joined by the
shaft's segments, springs k_j with dampers c_j (slipmj.drivetrain.shaft). Their lowest mode is
~1.2 kHz, above the 500 Hz Nyquist of a 1 ms step, and MuJoCo's joint stiffness is explicit
in every integrator (stable only for w dt < 2; tests/test_compliance_shaft.py), so the plant
treats the segments implicitly: each spring's torque is taken at the end of the step,

    S_j = k_j psi_j + (h k_j + c_j) (P_{j+1} - P_j),   psi_j = theta_{j+1} - theta_j,

P the nodes' end-of-step speeds (MuJoCo's Euler step then moves qpos with exactly those). With
each contact's creep force linearised in its own node's speed, G_i = alpha_i - beta_i P_i (the
rigid rig's implicit creep, coupling eliminated as in slipmj.engine.compliant_loop), the four
node equations are one tridiagonal system, solved per step by the Thomas algorithm. Backward
Euler on the springs is stable at any step and gives the static twist exactly; it damps the
shaft's own modes numerically when w dt is not small (at 1 ms, w dt = 7-18), so the shaft's
vibration is resolved only at dt << 1/w_max (~6e-5 s), and :meth:`CompliantRigPlant.modes`
linearises at such a step. The backward-Euler redo at adhesion-peak crossings iterates the
same system with the forces held.

Cost: this loop keeps per-axle lists (it is the elastic option's path, not the default's).
"""

from __future__ import annotations

import mujoco

from slipmj.engine.redo import solve_contact
from slipmj.params import N_AXLES
from slipmj.plant import SampleState


def tridiagonal(diag: list[float], off: list[float], rhs: list[float]) -> list[float]:
    """Solve the symmetric tridiagonal system (diag on the diagonal, off[j] between j and
    j+1) by the Thomas algorithm (diagonally dominant here: no pivoting needed)."""
    n = len(diag)
    c, y = [0.0] * n, [0.0] * n
    den = diag[0]
    c[0] = off[0] / den if n > 1 else 0.0
    y[0] = rhs[0] / den
    for j in range(1, n):
        den = diag[j] - off[j - 1] * c[j - 1]
        c[j] = off[j] / den if j < n - 1 else 0.0
        y[j] = (rhs[j] - off[j - 1] * y[j - 1]) / den
    for j in range(n - 2, -1, -1):
        y[j] -= c[j] * y[j + 1]
    return y


def _node_speeds(plant, base, extra_diag, extra_rhs, psi):
    """End-of-step node speeds P [rad/s] given the creep terms on the diagonal and rhs."""
    h, mn, ks = plant.dt, plant.m_nodes, plant.shaft.stiffness
    kap = plant._kappa
    diag, rhs = [], []
    for j in range(N_AXLES):
        left = kap[j - 1] if j > 0 else 0.0
        right = kap[j] if j < N_AXLES - 1 else 0.0
        spring = (ks[j] * psi[j] if j < N_AXLES - 1 else 0.0) - (
            ks[j - 1] * psi[j - 1] if j > 0 else 0.0
        )
        diag.append(mn[j] + h * (left + right) + extra_diag[j])
        rhs.append(base[j] + extra_rhs[j] + h * spring)
    return tridiagonal(diag, [-h * k for k in kap], rhs)


def _redo(plant, om, ge, base, psi, guess, loads):
    """Backward Euler through a peak crossing: the creep forces iterated with the node
    speeds they produce (the rigid rig's step-4 redo, per node)."""
    h, law, r, q, ae = plant.dt, plant.law, plant.r, plant.big_r, plant.coef_ae
    n = N_AXLES
    tol = [1e-10 * plant.friction[i] * loads[i] + 1e-12 for i in range(n)]
    zero = [0.0] * n
    g = list(guess)
    for _ in range(50):
        p_n = _node_speeds(plant, base, zero, [h * q[i] * g[i] for i in range(n)], psi)
        new = [
            solve_contact(
                law,
                plant.friction[i],
                plant.contacts[i],
                r[i] * (om[i] + h * ge[i]) - q[i] * p_n[i],
                ae[i],
                q[i] * p_n[i],
                loads[i],
                g[i],
                tol[i],
            )
            for i in range(n)
        ]
        change = max(abs(new[i] - g[i]) - tol[i] for i in range(n))
        g = new
        if change <= 0.0:
            break
    plant.iterations += 1
    return g, _node_speeds(plant, base, zero, [h * q[i] * g[i] for i in range(n)], psi)


def run_steps_elastic(plant, cmd, n_steps: int, sampler=None, every: int = 1) -> None:  # noqa: C901, PLR0912, PLR0915
    """Advance ``plant`` (elastic shaft) by ``n_steps``; arguments as
    slipmj.engine.compliant_loop.run_steps."""
    m, d, rig, crig = plant.model, plant.data, plant.rig, plant.crig
    law, h, n_ax = plant.law, plant.dt, N_AXLES
    ax = range(n_ax)
    qpos, qvel, qfrc, ctrl, sens = d.qpos, d.qvel, d.qfrc_applied, d.ctrl, d.sensordata
    wd, ud, wq, uq = rig.wheel_dofs, crig.rotor_dofs, rig.wheel_qpos, crig.rotor_qpos
    nd, nq, acts, sadr = crig.rail_dofs, crig.rail_qpos, rig.motor_ids, rig.normal_force_adr
    r, q, mu, cc = plant.r, plant.big_r, plant.friction, plant.contacts
    tol = [plant.tolerance * x for x in mu]
    mw, mr, bw, bu, bn, mn = (
        plant.m_w,
        plant.m_rot,
        plant.b_w,
        plant.b_rot,
        plant.b_nodes,
        plant.m_nodes,
    )
    cdamp, a_c, b_c, k_c, ae = (
        plant.damping_c,
        plant.coef_a,
        plant.coef_b,
        plant.coef_k,
        plant.coef_ae,
    )
    ks = plant.shaft.stiffness
    plant._kappa = kap = [h * ks[j] + plant.shaft.damping[j] for j in range(n_ax - 1)]
    mot, env, fric, pre = plant.induction, plant.envelope, plant.shaft_friction, plant.pre_step
    t, cm = list(plant.motor_state), list(cmd)
    cache = plant._cache
    e_motor = e_creep = e_bear = e_damp = e_shaft = 0.0
    G = S = E = xs = p_n = [0.0] * n_ax
    every = max(1, int(every))
    next_sample = n_steps if sampler is None else every - plant.steps % every
    k0 = plant.steps
    for n in range(n_steps):
        if pre is not None:
            pre()
        mujoco.mj_step1(m, d)
        v, x, sv = qvel.tolist(), qpos.tolist(), sens.tolist()
        om = [v[j] for j in wd]
        uu = [v[j] for j in ud]
        rn = [v[j] for j in nd]
        nl = [sv[a] for a in sadr]
        if n == next_sample:
            next_sample += every
            cm = list(sampler((k0 + n) * h, SampleState(tuple(om), rn[0], tuple(t))))
        w = [r[i] * om[i] - q[i] * rn[i] for i in ax]
        if (
            cache is not None
            and sum(abs(w[i] - cache[0][i]) for i in ax) <= 4e-12
            and all(abs(rn[i] - cache[1][i]) <= 1e-12 * (1.0 + abs(rn[i])) for i in ax)
        ):
            fd = cache[2]
        else:
            fd = [law(w[i], q[i] * rn[i], nl[i], mu[i], cc[i]) for i in ax]
        if mot is None:
            t = [env.limit(cm[i], uu[i]) for i in ax]
        tb = 0.0 if fric is None else 0.5 * fric(rn[0])  # Palmgren: half at each journal
        tbn = [tb, 0.0, 0.0, tb]
        base = [mn[j] * rn[j] + h * (tbn[j] - bn[j] * rn[j]) for j in ax]
        gr = [(t[i] - bu[i] * uu[i]) / mr[i] for i in ax]
        gw = [-bw[i] * om[i] / mw[i] for i in ax]
        sg = [
            a_c[i] * (x[uq[i]] - x[wq[i]]) + b_c[i] * (uu[i] - om[i] + h * (gr[i] - gw[i]))
            for i in ax
        ]
        ge = [gw[i] + sg[i] / mw[i] for i in ax]
        dd = [max(fd[i][1], -0.5 / ae[i]) for i in ax]  # falling branch: stay posed
        lam = [1.0 + dd[i] * ae[i] for i in ax]
        alpha = [(fd[i][0] + h * dd[i] * r[i] * ge[i] + dd[i] * q[i] * rn[i]) / lam[i] for i in ax]
        beta = [dd[i] * q[i] / lam[i] for i in ax]
        psi = [x[nq[j + 1]] - x[nq[j]] for j in range(n_ax - 1)]
        p_n = _node_speeds(
            plant, base, [h * q[i] * beta[i] for i in ax], [h * q[i] * alpha[i] for i in ax], psi
        )
        G = [alpha[i] - beta[i] * p_n[i] for i in ax]
        pw = [om[i] + h * ge[i] - ae[i] * G[i] / r[i] for i in ax]
        xs = [r[i] * pw[i] - q[i] * p_n[i] for i in ax]
        eh = [law(xs[i], q[i] * p_n[i], nl[i], mu[i], cc[i]) for i in ax]
        if any(abs(eh[i][0] - G[i]) > tol[i] * nl[i] for i in ax):
            G, p_n = _redo(plant, om, ge, base, psi, G, nl)
            pw = [om[i] + h * ge[i] - ae[i] * G[i] / r[i] for i in ax]
            xs = [r[i] * pw[i] - q[i] * p_n[i] for i in ax]
            eh = [law(xs[i], q[i] * p_n[i], nl[i], mu[i], cc[i]) for i in ax]
        S = [sg[i] + k_c[i] * G[i] for i in ax]
        pu = [uu[i] + h * (gr[i] - S[i] / mr[i]) for i in ax]
        ssh = [ks[j] * psi[j] + kap[j] * (p_n[j + 1] - p_n[j]) for j in range(n_ax - 1)] + [0.0]
        for i in ax:
            ctrl[acts[i]] = t[i]
            qfrc[ud[i]] = -S[i]
            qfrc[wd[i]] = S[i] - r[i] * G[i]
            qfrc[nd[i]] = q[i] * G[i] + tbn[i] + ssh[i] - (ssh[i - 1] if i > 0 else 0.0)
        mujoco.mj_step2(m, d)
        for i in ax:
            e_motor += t[i] * (uu[i] + pu[i])
            e_creep += G[i] * (w[i] + xs[i])
            e_bear += bn[i] * p_n[i] * (rn[i] + p_n[i]) - tbn[i] * (rn[i] + p_n[i])
            e_bear += bw[i] * pw[i] * (om[i] + pw[i]) + bu[i] * pu[i] * (uu[i] + pu[i])
            e_damp += cdamp[i] * (pu[i] - pw[i]) * (uu[i] - om[i] + pu[i] - pw[i])
        for j in range(n_ax - 1):  # what flows into the shaft (springs, dampers, implicit loss)
            e_shaft += ssh[j] * (p_n[j + 1] - p_n[j] + rn[j + 1] - rn[j])
        if mot is not None:
            k_lag = h / mot.time_constant
            t = [t[i] + k_lag * (mot.steady_torque(uu[i]) - t[i]) for i in ax]
        cache = (xs, p_n, eh)
        E = [e[0] for e in eh]
        if not -1e9 < sum(pw) + sum(p_n) + sum(pu) < 1e9:
            plant._diverged()
    plant.motor_work += 0.5 * h * e_motor
    plant.creep_dissipation += 0.5 * h * e_creep
    plant.bearing_dissipation += 0.5 * h * (e_bear + e_damp + e_shaft)
    plant.coupling_dissipation += 0.5 * h * e_damp
    plant.shaft_work = getattr(plant, "shaft_work", 0.0) + 0.5 * h * e_shaft
    plant.command = tuple(cm)
    if n_steps > 0:
        plant._cache = cache
        plant.motor_state = list(t)
        plant.torque = list(t)
        plant.creep_force = list(G)
        plant.coupling_torque = list(S)
        plant._law_state = (list(E), list(xs), [q[i] * p_n[i] for i in ax])
