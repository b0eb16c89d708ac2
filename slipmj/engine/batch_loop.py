"""The step loop of :func:`slipmj.engine.batch.simulate_batch`: B rigs in one ``mujoco.batch``.

Per step, over all B x 4 contacts in numpy: the linearly-implicit creep solve of
:class:`slipmj.engine.RigPlant` (the same operations in the same order), the law at the
start and at the predicted end of the step, the acceptance test; a simulation whose step
crossed the adhesion peak is redone by its own plant's backward-Euler solve (scalar, rare).

With the C kernel built (slipmj/csrc/rigbatch.c; :mod:`slipmj.engine.batch_native`) the loop
body runs there, the same operations per element, and the paper's controller with it; this
numpy loop is the fallback (``SLIPMJ_NATIVE=off``, or no C compiler) and the kernel's oracle.
"""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np

from slipmj import native
from slipmj.contact import MIN_ROLLING_SPEED
from slipmj.contact.laws import contact_arrays
from slipmj.engine.batch_control import VectorSlipController
from slipmj.engine.batch_native import native_loop
from slipmj.engine.plant import RigPlant
from slipmj.errors import SimulationDiverged
from slipmj.plant import SNAPSHOT_WIDTH


def _index(ids) -> slice | list[int]:
    """Evenly spaced indices as a slice (a view into MuJoCo's arrays), else the list."""
    ids = [int(i) for i in ids]
    step = ids[1] - ids[0] if len(ids) > 1 else 1
    if step > 0 and ids == list(range(ids[0], ids[-1] + 1, step)):
        return slice(ids[0], ids[-1] + 1, step)
    return ids


class BatchRun:
    """The step loop of :func:`simulate_batch` (state and arrays of B simulations)."""

    def __init__(
        self, configs, plants: list[RigPlant], controllers, nthread: int, telemetry: bool = True
    ) -> None:
        self.want_telemetry = telemetry
        self.configs, self.plants = configs, plants
        p0 = plants[0]
        self.rig = p0.rig
        nb = len(plants)
        self.nb = nb
        models = [p.model for p in plants]
        self.batch = mujoco.batch.Batch(models[0], nsim=nb, nthread=nthread, persistent=True)
        if any(m is not models[0] for m in models):
            self.batch.set_models(models)
        self.law = configs[0].creep_law
        # one vectorised controller for every mode and selection (per compiled surface, in
        # practice one); mode none: no controller, torques held
        parts: dict = {}
        for b, (c, cfg) in enumerate(zip(controllers, configs, strict=True)):
            if c is not None:
                c = controllers[b] = c.controller  # OracleSampler -> its SlipController
                c.reset(tuple(cfg.scenario.torque))
                parts.setdefault(id(c.surface) if c.groups else None, []).append(b)
        self.ctl = [
            (np.array(sims), VectorSlipController([controllers[b] for b in sims]))
            for sims in parts.values()
        ]
        self.has_ctl = np.zeros(nb, dtype=bool)
        for sims, _c in self.ctl:
            self.has_ctl[sims] = True

        def arr(f) -> np.ndarray:
            return np.array([f(p) for p in plants], dtype=float)

        self.r, self.q = arr(lambda p: p.r), arr(lambda p: p.big_r)
        self.iw = 1.0 / arr(lambda p: p.wheel_mass)
        self.bw = arr(lambda p: p.wheel_damping)
        self.ir = 1.0 / arr(lambda p: p.rail_mass)
        self.br = arr(lambda p: p.rail_damping)
        self.h = p0.dt
        h = self.h
        self.ha = h * self.r * self.r * self.iw
        self.hb = h * self.q * self.ir[:, None]
        self.contacts = contact_arrays([p.contacts for p in plants])
        self.mu = arr(lambda p: p.friction)
        self.tol = arr(lambda p: [p.tolerance] * 4)
        envs = [p.envelope for p in plants]
        self.limited = envs[0].enabled
        self.t_rated = arr(lambda p: [p.envelope.rated_torque] * 4)
        self.p_rated = arr(lambda p: [p.envelope.rated_power] * 4)
        self.w_max = arr(lambda p: [p.envelope.max_speed] * 4)

    # -- the loop ------------------------------------------------------------------------------
    def run(self) -> None:
        from slipmj.run.metrics import friction_steps

        cfgs, rig, nb, h = self.configs, self.rig, self.nb, self.h
        c0 = cfgs[0]
        n_total, rec_every, ctl_every = c0.n_steps, c0.record_every, c0.control_every
        bt = self.batch
        qpos, qvel, qfrc = bt.bind("qpos"), bt.bind("qvel"), bt.bind("qfrc_applied")
        ctrl, sens = bt.bind("ctrl"), bt.bind("sensordata")
        # views, not fancy-index copies, where the indices are evenly spaced (the rig's are)
        wd, kr = _index(rig.wheel_dofs), rig.rail_dof
        motors, sadr = _index(rig.motor_ids), _index(rig.normal_force_adr)
        self.sadr_index = sadr
        bt.reset(keyframe=rig.home_key, stage=mujoco.mjtStage.mjSTAGE_NONE)
        for b, c in enumerate(cfgs):
            qvel[b, wd] = c.scenario.omega_wheel
            qvel[b, kr] = c.scenario.omega_rail
        qfrc[:] = 0.0
        bt.forward()
        self.ke0 = self._kinetic(qpos.copy())
        last_qpos = qpos.copy()
        o, o5 = qvel[:, wd].copy(), qvel[:, kr].copy()
        loads = sens[:, sadr].copy()
        u = np.array([c.scenario.torque for c in cfgs], dtype=float)
        t = u.copy() if not self.limited else np.zeros((nb, 4))
        # events per simulation: step -> [(sim, axle, friction)]
        events: dict[int, list] = {}
        for b, c in enumerate(cfgs):  # a ramped event: its steps, as the single run's
            for te, axle, mu in friction_steps(c):
                events.setdefault(int(round(te / c.scenario.dt)), []).append((b, axle, mu))
        self.energy = np.zeros((nb, 3))
        acc = np.zeros((nb, 3))
        n_rec = n_total // rec_every + 2
        # per simulation contiguous: each result's series are views of its block
        self.rows = np.full((nb, n_rec, SNAPSHOT_WIDTH), np.nan)
        self.tele = None
        if self.ctl and self.want_telemetry:
            self.tele = np.full((nb, n_rec, len(self.ctl[0][1].telemetry_names)), np.nan)
        self.n_rows = np.zeros(nb, dtype=int)
        self.steps = np.full(nb, n_total)
        self.status = ["ok"] * nb
        self.message = [""] * nb
        self.exc: list = [None] * nb
        alive = np.ones(nb, dtype=bool)
        # law state at the start: as RigPlant.reset/_evaluate_now (no cache: first step evaluates)
        V = self.q * o5[:, None]
        w = self.r * o - V
        E, H = self.law.vectorized(w, V, loads, self.mu, self.contacts)
        self.law_state = [E, w, V]
        cache_ok = np.zeros(nb, dtype=bool)
        cx, c5, cE, cH = w, o5, E, H
        self.torque = np.zeros((nb, 4))
        self._record(0, o, o5, loads, alive)
        if self.ctl:
            u = self._sample(u, o, o5)
            self._record_tele(alive)
        chunk_start = np.zeros(nb, dtype=int)
        kern = native.kernel("rigbatch")
        if kern is not None:  # the same loop in C (slipmj/csrc/rigbatch.c)
            state = (qpos, qvel, qfrc, ctrl, sens, last_qpos, o, o5, u, E, H, w, V)
            native_loop(self, kern, state, events, alive, chunk_start)
            self.ke1 = self._kinetic(last_qpos)
            return
        q, r, bw, br = self.q, self.r, self.bw, self.br
        law, mu, contacts, limited = self.law.vectorized, self.mu, self.contacts, self.limited
        step, vel = bt.step, mujoco.mjtStage.mjSTAGE_VEL
        ctl = bool(self.ctl)
        acc0, acc1, acc2 = acc[:, 0], acc[:, 1], acc[:, 2]
        for k in range(n_total):
            for b, axle, f in events.get(k, ()):
                mu[b, axle - 1] = f
                cache_ok[b] = False
            loads = sens[:, sadr]
            V = q * o5[:, None]
            w = r * o - V
            # the single run's cache test: sum |w - w_cached| <= 4e-12 and o5 unchanged
            dw = np.abs(w - cx)
            hit = (dw[:, 0] + dw[:, 1] + dw[:, 2] + dw[:, 3] <= 4e-12) & cache_ok
            hit &= np.abs(o5 - c5) <= 1e-12 * (1.0 + np.abs(o5))
            if hit.all():
                F, D = cE, cH
            else:
                F, D = law(w, V, loads, mu, contacts)
                if hit.any():
                    F = np.where(hit[:, None], cE, F)
                    D = np.where(hit[:, None], cH, D)
            t = self._limit(u, o) if limited else u
            ctrl[:, motors] = t
            G, p, p5, x, P, E, H = self._solve(o, o5, t, F, D, loads)
            qfrc[:, wd] = -r * G
            qG = q * G
            qfrc[:, kr] = qG[:, 0] + qG[:, 1] + qG[:, 2] + qG[:, 3]
            np.copyto(last_qpos, qpos, where=alive[:, None])
            step(stage=vel)
            s = p[:, 0] + p[:, 1] + p[:, 2] + p[:, 3] + p5
            # energy over the step, trapezoidal (RigPlant.advance's sums, in its order)
            tp = t * (o + p)
            gw = G * (w + x)
            bp = bw * p * (o + p)
            acc0 += tp[:, 0] + tp[:, 1] + tp[:, 2] + tp[:, 3]
            acc1 += gw[:, 0] + gw[:, 1] + gw[:, 2] + gw[:, 3]
            acc2 += br * p5 * (o5 + p5) + bp[:, 0] + bp[:, 1] + bp[:, 2] + bp[:, 3]
            cx, c5, cE, cH = x, p5, E, H
            cache_ok[:] = True
            o, o5 = qvel[:, wd].copy(), qvel[:, kr].copy()
            k1 = k + 1
            self.torque, self.law_state = t, [E, x, P]
            boundary = k1 % rec_every == 0 or k1 == n_total
            ev_next = events.get(k1)
            if not ((-1e9 < s) & (s < 1e9)).all():
                bad = alive & ~((-1e9 < s) & (s < 1e9))
                self._diverge(np.flatnonzero(bad), chunk_start, k1, o, o5)
                alive &= ~bad
                if not alive.any():
                    break
            if boundary or ev_next:
                # a diverged simulation's totals stop at its last whole chunk, as the single
                # run's (its advance() raised before adding the chunk)
                fold = alive.copy()
                if not boundary:
                    fold &= np.isin(np.arange(nb), [b for b, _a, _m in ev_next])  # type: ignore[union-attr]
                self.energy[fold] += 0.5 * h * acc[fold]
                acc[fold] = 0.0
                chunk_start[fold] = k1
            if ctl and k1 % ctl_every == 0 and k1 < n_total:
                u = self._sample(u, o, o5)
            if boundary:
                self._record(k1, o, o5, sens[:, sadr], alive)
                if ctl:
                    self._record_tele(alive)
        self.ke1 = self._kinetic(last_qpos)

    def _limit(self, u: np.ndarray, o: np.ndarray) -> np.ndarray:
        """MotorEnvelope.limit over arrays (same comparisons)."""
        w = np.abs(o)
        t_max = np.where(w * self.t_rated > self.p_rated, self.p_rated / w, self.t_rated)
        out = np.where(u > t_max, t_max, np.where(u < -t_max, -t_max, u))
        return np.where(w >= self.w_max, 0.0, out)

    def _solve(self, o, o5, t, F, D, loads):
        """RigPlant.advance's steps 3-4 for every simulation (see its docstring)."""
        h, r, q, iw, ir = self.h, self.r, self.q, self.iw, self.ir
        ha, hb = self.ha, self.hb
        g = (t - self.bw * o) * iw
        g5 = -self.br * o5 * ir
        d = np.maximum(D, -0.5 / ha)  # RigPlant: the same guard (a no-op where D >= 0)
        lv = 1.0 + d * ha
        y = (F + h * d * (r * g - q * g5[:, None])) / lv
        z = d * hb / lv
        qy, qz = q * y, q * z
        f = (qy[:, 0] + qy[:, 1] + qy[:, 2] + qy[:, 3]) / (
            1.0 + qz[:, 0] + qz[:, 1] + qz[:, 2] + qz[:, 3]
        )
        G = y - z * f[:, None]
        qG = q * G
        p5 = o5 + h * g5 + (qG[:, 0] + qG[:, 1] + qG[:, 2] + qG[:, 3]) * h * ir
        p = o + h * (g - r * G * iw)
        P = q * p5[:, None]
        x = r * p - P
        E, H = self.law.vectorized(x, P, loads, self.mu, self.contacts)
        redo = np.flatnonzero((np.abs(E - G) > self.tol * self.mu * loads).any(axis=1))
        for b in redo:  # crossed the adhesion peak: that simulation's backward-Euler step
            pl = self.plants[b]
            pl.friction = list(self.mu[b])
            Gb, pb, xb, Eb, Hb = pl._backward_euler(
                (*o[b], o5[b]), tuple(G[b]), tuple(t[b]), tuple(loads[b])
            )
            G[b], p[b], p5[b], x[b], E[b], H[b] = Gb, pb[:4], pb[4], xb, Eb, Hb
            P[b] = q[b] * p5[b]
        return G, p, p5, x, P, E, H

    def _record(self, k: int, o, o5, loads, alive) -> None:
        E, x, P = self.law_state
        v = np.abs(P)
        xi = x / np.where(v > MIN_ROLLING_SPEED, v, MIN_ROLLING_SPEED)
        row = np.concatenate(
            [np.full((self.nb, 1), k * self.h), o, o5[:, None], xi, E, loads, self.torque], axis=1
        )
        idx = self.n_rows
        sims = np.flatnonzero(alive)
        self.rows[sims, idx[sims]] = row[sims]
        self.n_rows[sims] += 1

    def _sample(self, u: np.ndarray, o: np.ndarray, o5: np.ndarray) -> np.ndarray:
        """New commands from every controller group (zero-order hold; none: held)."""
        u = u.copy()
        for sims, ctl in self.ctl:
            u[sims] = ctl.update(o[sims], o5[sims])
        return u

    def _record_tele(self, alive) -> None:
        if self.tele is None:
            return
        for sims, ctl in self.ctl:
            live = sims[alive[sims]]
            tele = ctl.telemetry()[alive[sims]]
            self.tele[live, self.n_rows[live] - 1] = tele

    def _diverge(self, sims, chunk_start, k1, o, o5) -> None:
        rec = self.configs[0].record_every
        for b in sims:
            end = min((chunk_start[b] // rec + 1) * rec, self.configs[b].n_steps)
            exc = SimulationDiverged(
                end * self.h,
                int(end),
                {"omega_wheel": [round(float(v), 6) for v in o[b]], "omega_rail": float(o5[b])},
            )
            self.status[b], self.message[b] = "diverged", str(exc)
            self.exc[b] = exc
            self.steps[b] = chunk_start[b]

    def _kinetic(self, mass_qpos: np.ndarray) -> np.ndarray:
        """1/2 qvel^T M qvel per simulation, M at ``mass_qpos`` (where the single run's last
        mj_step1 computed it: M is constant to round-off, this keeps the last bit)."""
        out = np.zeros(self.nb)
        qvel = self.batch.bind("qvel")
        for b, pl in enumerate(self.plants):
            d = pl.data
            d.qpos[:] = mass_qpos[b]
            d.qvel[:] = qvel[b]
            mujoco.mj_forward(pl.model, d)
            ke = np.zeros(pl.model.nv)
            mujoco.mj_mulM(pl.model, d, ke, d.qvel)
            out[b] = 0.5 * float(d.qvel @ ke)
        return out

    def result(self, b: int):
        """(series, energy, status, message, telemetry names, steps, (wheel inertias, rail
        inertia)) of simulation b."""
        from slipmj.run.simulate import _rows_to_series

        n = self.n_rows[b]
        series = _rows_to_series(self.rows[b, :n])
        names: tuple[str, ...] = ()
        if self.has_ctl[b]:
            names = tuple(self.ctl[0][1].telemetry_names)
        if self.tele is not None and self.has_ctl[b]:
            for j, name in enumerate(names):
                series[f"control_{name}"] = self.tele[b, :n, j]
        pl = self.plants[b]
        energy = {
            "motor_work": float(self.energy[b, 0]),
            "creep_dissipation": float(self.energy[b, 1]),
            "bearing_dissipation": float(self.energy[b, 2]),
            "kinetic_energy_start": float(self.ke0[b]),
            "kinetic_energy_end": float(self.ke1[b]),
        }
        inertias = (list(pl.inertias.wheel), pl.inertias.rail)
        return series, energy, self.status[b], self.message[b], names, int(self.steps[b]), inertias
