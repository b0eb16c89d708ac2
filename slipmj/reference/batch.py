"""B fixed-step reference-model runs stepped together in numpy (a sweep's fast path).

Each run is the single run :func:`slipmj.run.simulate` makes of its
:class:`~slipmj.run.RunConfig` with ``model = "reference"`` and the fixed-step solver
(:class:`slipmj.reference.ReferencePlant`, ROS2): its own parameters (friction, loads, radii,
inertias), initial state, controller and friction events, and its results equal that run's
(tests/test_batch_reference.py: <= 1e-12 relative; measured identical). Per step, over all
runs: the motor envelope, the ROS2 step (:func:`slipmj.reference.batch_step.ros2_step`), the
energy sums; a run whose step crossed the adhesion peak is redone by its own plant's
recursive half steps (scalar, rare). Controllers: ``paper-fuzzy`` in every mode (vectorised,
:mod:`slipmj.engine.batch_control`) and no control; other controllers, brake demands and
condition events run one by one (:func:`reference_batch_key` says None).
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from slipmj import native
from slipmj.contact import MIN_ROLLING_SPEED
from slipmj.contact.laws import contact_arrays
from slipmj.errors import SimulationDiverged
from slipmj.plant import SNAPSHOT_WIDTH
from slipmj.reference.batch_step import Ros2Arrays, contact_row, ros2_step

FIXED_STEP = "ros2-fixed-step"


def reference_batch_key(config) -> tuple | None:
    """What reference configs must share to run in one batch, or None if this one cannot."""
    from slipmj.control.sampler import PAPER_FUZZY

    sc = config.scenario
    if config.model != "reference" or sc.method != FIXED_STEP:
        return None
    if not hasattr(config.creep_law, "vectorized"):
        return None
    if getattr(sc, "conditions", None) or getattr(sc, "demand", None) is not None:
        return None  # condition events (a law per axle) and brake demands: one by one
    if config.control.mode != "none" and config.control.controller != PAPER_FUZZY:
        return None
    return (
        "reference",
        sc.dt,
        config.n_steps,
        config.record_every,
        config.control_every,
        sc.motor,
        getattr(config.creep_law, "name", id(config.creep_law)),
    )


class ReferenceBatch:
    """The step loop over B reference plants (state as arrays; the plants redo rare steps)."""

    def __init__(self, configs: Sequence, plants: list, controllers: list, telemetry: bool):
        self.configs, self.plants, self.nb = configs, plants, len(plants)
        models = [p.model for p in plants]

        def arr(f) -> np.ndarray:
            return np.array([f(m) for m in models], dtype=float)

        self.k = Ros2Arrays(
            r=arr(lambda m: m.r),
            q=arr(lambda m: m.R),
            j=arr(lambda m: m.j_w),
            jeq=arr(lambda m: m.j_eq),
            c=arr(lambda m: m.c),
            loads=arr(lambda m: m.normal_load),
            mu=arr(lambda m: m.friction),
            contacts=contact_arrays([m.contacts for m in models]),
            law=models[0].law,
            tol=plants[0].tolerance,
            h=plants[0].dt,
        )
        envs = [p.envelope for p in plants]
        self.limited = envs[0].enabled
        self.t_rated = np.array([[e.rated_torque] * 4 for e in envs], dtype=float)
        self.p_rated = np.array([[e.rated_power] * 4 for e in envs], dtype=float)
        self.w_max = np.array([[e.max_speed] * 4 for e in envs], dtype=float)
        self.ctl = None
        self.sims = np.flatnonzero([c is not None for c in controllers])
        if len(self.sims):
            from slipmj.engine.batch_control import VectorSlipController

            for b in self.sims:
                controllers[b].controller.reset(tuple(configs[b].scenario.torque))
            self.ctl = VectorSlipController([controllers[b].controller for b in self.sims])
        self.telemetry = telemetry and self.ctl is not None

    def _limit(self, u: np.ndarray, o: np.ndarray) -> np.ndarray:
        """MotorEnvelope.limit over arrays (the same comparisons)."""
        w = np.abs(o)
        with np.errstate(divide="ignore", invalid="ignore"):
            t_max = np.where(w * self.t_rated > self.p_rated, self.p_rated / w, self.t_rated)
        out = np.where(u > t_max, t_max, np.where(u < -t_max, -t_max, u))
        return np.where(w >= self.w_max, 0.0, out)

    def run(self) -> None:
        from slipmj.run.metrics import friction_steps

        cfgs, nb, k = self.configs, self.nb, self.k
        c0 = cfgs[0]
        n_total, rec_every, ctl_every = c0.n_steps, c0.record_every, c0.control_every
        h = k.h
        o = np.array([c.scenario.omega_wheel for c in cfgs], dtype=float)
        o5 = np.array([c.scenario.omega_rail for c in cfgs], dtype=float)
        self.ke0 = self._kinetic(o, o5)
        V = k.q * o5[:, None]
        w = k.r * o - V
        F, D = k.law.vectorized(w, V, k.loads, k.mu, k.contacts)  # type: ignore[attr-defined]
        fs = (F, D, w, V)
        events: dict[int, list] = {}
        for b, c in enumerate(cfgs):
            for te, axle, mu in friction_steps(c):
                events.setdefault(int(round(te / c.scenario.dt)), []).append((b, axle, mu))
        n_rec = n_total // rec_every + 2
        self.rows = np.full((nb, n_rec, SNAPSHOT_WIDTH), np.nan)
        self.tele = np.full((nb, n_rec, 24), np.nan) if self.telemetry else None
        self.n_rows = np.zeros(nb, dtype=int)
        self.steps = np.full(nb, n_total)
        self.failure: list = [None] * nb
        self.frozen: dict[int, tuple] = {}
        self.energy = np.zeros((nb, 3))
        self.substeps = np.zeros(nb, dtype=int)
        alive = np.ones(nb, dtype=bool)
        u = np.array([c.scenario.torque for c in cfgs], dtype=float)
        tq = np.zeros((nb, 4))  # the torque delivered in the last step (0 before the first)
        self._record(0, o, o5, fs, tq, alive)
        if self.ctl is not None:
            u[self.sims] = self.ctl.update(o[self.sims], o5[self.sims])
            self._record_tele(alive)
        chunk_start = np.zeros(nb, dtype=int)
        limited, hh = self.limited, 0.5 * h
        em = self.energy
        hc = hh * k.c
        kernel = native.kernel("refbatch")
        if kernel is not None:  # the same loop with its per-step arithmetic in C
            from slipmj.reference.batch_native import run_native

            self.o, self.o5 = run_native(self, kernel, o, o5, fs, u, events, chunk_start, alive)
            return
        for n in range(n_total):
            for b, axle, mu in events.get(n, ()):
                k.mu[b, axle - 1] = mu  # ReferencePlant.set_friction: the law again, here
                fb = k.law.vectorized(  # type: ignore[attr-defined]
                    fs[2][b], fs[3][b], k.loads[b], k.mu[b], contact_row(k.contacts, b)
                )
                fs[0][b], fs[1][b] = fb
            tq = self._limit(u, o) if limited else u
            new, new5, fs1, lin = ros2_step(k, tq, o, o5, fs)
            # energy over the step, trapezoidal (ReferencePlant._step's sums, in its order)
            f0, f1 = fs[0] * fs[2], fs1[0] * fs1[2]
            tw = tq * (o + new)
            fw = f0 + f1
            e_motor = hh * (tw[:, 0] + tw[:, 1] + tw[:, 2] + tw[:, 3])
            e_creep = hh * (fw[:, 0] + fw[:, 1] + fw[:, 2] + fw[:, 3])
            e_bear = hc * (o5 * o5 + new5 * new5)
            if not lin.all():  # crossed the peak: that run's plant takes two half steps
                for b in np.flatnonzero(~lin & alive):
                    self._halve(b, tq[b], o, o5, fs, new, new5, fs1, e_motor, e_creep, e_bear)
            em[:, 0] += e_motor
            em[:, 1] += e_creep
            em[:, 2] += e_bear
            o, o5, fs = new, new5, fs1
            n1 = n + 1
            bad = ~(np.isfinite(o5) & np.isfinite(o[:, 0] + o[:, 1] + o[:, 2] + o[:, 3]))
            if bad.any():
                self._diverge(np.flatnonzero(bad & alive), n1, o, o5, chunk_start)
                alive &= ~bad
                if not alive.any():
                    break
            boundary = n1 % rec_every == 0 or n1 == n_total
            ev = events.get(n1)
            if boundary or ev:
                chunk_start[:] = n1
            if self.ctl is not None and n1 % ctl_every == 0 and n1 < n_total:
                u = u.copy()
                u[self.sims] = self.ctl.update(o[self.sims], o5[self.sims])
            if boundary:
                self._record(n1, o, o5, fs, tq, alive)
                self._record_tele(alive)
        self.o, self.o5 = o, o5

    def _halve(self, b, tq, o, o5, fs, new, new5, fs1, e_motor, e_creep, e_bear) -> None:
        """ReferencePlant._step's redo for run b: the plant takes the two half steps from
        the step's start; its state and energy terms replace the batch's for b."""
        pl = self.plants[b]
        pl.omega = [float(x) for x in o[b]]
        pl.omega5 = float(o5[b])
        pl._fs = [tuple(float(a[b, i]) for a in fs) for i in range(4)]
        pl.model.friction = [float(x) for x in self.k.mu[b]]
        e = self.energy[b]
        pl.motor_work, pl.creep_dissipation, pl.bearing_dissipation = e[0], e[1], e[2]
        t = [float(x) for x in tq]
        pl._step(t, 0.5 * self.k.h, 1)
        pl._step(t, 0.5 * self.k.h, 1)
        self.substeps[b] += 2
        new[b], new5[b] = pl.omega, pl.omega5
        for j in range(4):
            fs1[j][b] = [pl._fs[i][j] for i in range(4)]
        # the totals are the plant's now: the batch adds nothing for b this step
        e[0], e[1], e[2] = pl.motor_work, pl.creep_dissipation, pl.bearing_dissipation
        e_motor[b] = e_creep[b] = e_bear[b] = 0.0

    def _record(self, n: int, o, o5, fs, tq, alive) -> None:
        F, _D, W, V = fs
        v = np.abs(V)
        xi = W / np.where(v > MIN_ROLLING_SPEED, v, MIN_ROLLING_SPEED)
        row = np.concatenate(
            [np.full((self.nb, 1), n * self.k.h), o, o5[:, None], xi, F, self.k.loads, tq],
            axis=1,
        )
        sims = np.flatnonzero(alive)
        self.rows[sims, self.n_rows[sims]] = row[sims]
        self.n_rows[sims] += 1

    def _record_tele(self, alive) -> None:
        if self.tele is None:
            return
        live = alive[self.sims]
        sims = self.sims[live]
        self.tele[sims, self.n_rows[sims] - 1] = self.ctl.telemetry()[live]  # type: ignore[union-attr]

    def _diverge(self, sims, n1: int, o, o5, chunk_start) -> None:
        from slipmj.run.result import Failure

        for b in sims:
            state = {"omega_wheel": [round(float(x), 6) for x in o[b]], "omega_rail": float(o5[b])}
            exc = SimulationDiverged(n1 * self.k.h, n1, state)
            self.failure[b] = Failure.from_exception(exc)
            self.steps[b] = chunk_start[b]
            # the single run stops here: its totals and final kinetic energy are these
            self.frozen[b] = (self.energy[b].copy(), float(self._kinetic(o, o5)[b]))

    def _kinetic(self, o: np.ndarray, o5: np.ndarray) -> np.ndarray:
        """ReferencePlant.kinetic_energy per run (the same sum)."""
        out = np.empty(self.nb)
        for b, pl in enumerate(self.plants):
            m = pl.model
            ke = 0.5 * m.j_eq * float(o5[b]) ** 2
            out[b] = ke + sum(0.5 * m.j_w[i] * float(o[b, i]) ** 2 for i in range(4))
        return out


def simulate_reference_batch(configs: Sequence, *, telemetry: bool = True) -> list:
    """Run each config as :func:`slipmj.run.simulate` would; one
    :class:`~slipmj.run.RunResult` per config, in order. ``telemetry``: record the
    controller's telemetry series (the summaries do not use them)."""
    from slipmj.run.checks import close_summary
    from slipmj.run.metrics import summarize
    from slipmj.run.result import Series, telemetry_series_units
    from slipmj.run.simulate import RunResult, _rows_to_series, make_plant, make_run_controller

    keys = {reference_batch_key(c) for c in configs}
    if len(keys) != 1 or None in keys:
        raise ValueError("these configs cannot share a reference batch (slipmj.reference.batch)")
    wall0 = time.perf_counter()
    plants = [make_plant(c) for c in configs]
    for c, pl in zip(configs, plants, strict=True):
        pl.reset(c.scenario.omega_wheel, c.scenario.omega_rail)
    controllers = [make_run_controller(c) for c in configs]
    run = ReferenceBatch(configs, plants, controllers, telemetry)
    run.run()
    ke1 = run._kinetic(run.o, run.o5)
    for b, (e, ke) in run.frozen.items():
        run.energy[b], ke1[b] = e, ke
    wall = (time.perf_counter() - wall0) / len(configs)
    names = tuple(run.ctl.telemetry_names) if run.ctl is not None else ()
    col = {int(b): j for j, b in enumerate(run.sims)}
    out = []
    for b, c in enumerate(configs):
        nr = run.n_rows[b]
        series = _rows_to_series(run.rows[b, :nr])
        tele_names = names if b in col else ()
        units = {}
        if run.tele is not None and b in col:
            for j, name in enumerate(names):
                series[f"control_{name}"] = run.tele[b, :nr, j]
            units = telemetry_series_units(run.ctl)
        energy = {
            "motor_work": float(run.energy[b, 0]),
            "creep_dissipation": float(run.energy[b, 1]),
            "bearing_dissipation": float(run.energy[b, 2]),
            "kinetic_energy_start": float(run.ke0[b]),
            "kinetic_energy_end": float(ke1[b]),
        }
        model = plants[b].model
        inertias = (list(model.j_w), model.j_eq)
        summary, events, derived = summarize(c, series, energy, tele_names, inertias=inertias)
        failure, status, message = close_summary(
            c,
            summary,
            series,
            run.failure[b],
            steps=int(run.steps[b]),
            wall_time_s=wall,
            solver=c.scenario.method,
        )
        out.append(
            RunResult(
                config=c,
                series=Series(series, units=units),
                summary=summary,
                events=events,
                status=status,
                message=message,
                derived=derived,
                visual=None,
                failure=failure,
            )
        )
    return out


__all__ = ["ReferenceBatch", "reference_batch_key", "simulate_reference_batch"]
