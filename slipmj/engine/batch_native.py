"""The rig batch's step loop in C (slipmj/csrc/rigbatch.c, ``_slipmj_rigbatch.Loop``).

:meth:`slipmj.engine.batch_loop.BatchRun.run`'s loop body -- the cache test, the creep solve,
the prediction and acceptance test, the energy sums, MuJoCo's arrays, the record samples and
energy folds, the paper's controller (:meth:`VectorSlipController.native`) -- runs in the
kernel for all B x 4 contacts, one call from a friction event to the next; the events and a
diverged simulation's bookkeeping stay here, as the Python loop does them. The seams are
Python callables the kernel calls: MuJoCo's batch step (``mujoco.batch.Batch``), the creep law
(its vectorised form, or its scalar call per contact in small batches) and the rare
backward-Euler redo (the plant's own). Each simulation's numbers are the Python loop's, bit
for bit (tests/test_batch_native.py).
"""

from __future__ import annotations

from functools import partial

import mujoco
import numpy as np

from slipmj.contact import MIN_ROLLING_SPEED

RECORDS_IN_KERNEL = True
"""Record samples and energy folds in the kernel (set_records) where it has the controller's
telemetry; False: at chunk ends here (the tests check both)."""

SCALAR_LAW_BELOW = 12
"""Batches of fewer simulations call the law per contact (its scalar call) from the kernel;
larger ones its vectorised form once per evaluation. Measured in one process (CPU, rig loop,
load ~2): B = 8 scalar 10.4 vs vectorised 12.9 us per simulation-step; B = 16 10.1 vs 9.5;
B = 48 13.4 vs 10.3 (numpy's fixed cost per call is shared by B, the scalar call's is not).
Both give the same doubles (tests/test_batch_native.py)."""


def native_loop(run, kern, state, events: dict, alive: np.ndarray, chunk_start) -> None:
    """Steps 0 .. n_total of ``run`` (a BatchRun after its set-up) through the kernel.
    ``state``: MuJoCo's bound arrays, the last-step qpos copy and the start state
    (speeds, commands, the law's values and the slips where they were evaluated)."""
    qpos, qvel, qfrc, ctrl, sens, last_qpos, o, o5, u, E, H, w, V = state
    nb, rig, c0 = run.nb, run.rig, run.configs[0]
    n_total, rec_every, ctl_every = c0.n_steps, c0.record_every, c0.control_every

    def b4() -> np.ndarray:
        return np.zeros((nb, 4))

    arrays = {
        "qpos": qpos,
        "qvel": qvel,
        "qfrc": qfrc,
        "ctrl": ctrl,
        "sens": sens,
        "last_qpos": last_qpos,
        "r": run.r,
        "q": run.q,
        "iw": run.iw,
        "bw": run.bw,
        "ha": run.ha,
        "hb": np.ascontiguousarray(run.hb),
        "tol": run.tol,
        "t_rated": run.t_rated,
        "p_rated": run.p_rated,
        "w_max": run.w_max,
        "mu": run.mu,
        "ir": run.ir,
        "br": run.br,
        "o": np.array(o),
        "u": np.array(u, dtype=float),
        "t": b4(),
        "w": np.array(w),
        "V": np.array(V),
        "N": b4(),
        "F": b4(),
        "D": b4(),
        "G": b4(),
        "p": b4(),
        # the law state at the start (as RigPlant.reset): values E, H at slips w, speeds V
        "x": np.array(w),
        "P": np.array(V),
        "E": np.array(E),
        "H": np.array(H),
        "o5": np.array(o5),
        "p5": np.array(o5),
        "acc": np.zeros((nb, 3)),
        "cache_ok": np.zeros(nb),
        "alive": alive.astype(float),
        "bad": np.zeros(nb),
    }
    for name in ("r", "q", "iw", "bw", "ha", "tol", "t_rated", "p_rated", "w_max", "mu"):
        arrays[name] = np.array(np.broadcast_to(arrays[name], (nb, 4)), dtype=float)
    run.mu = arrays["mu"]
    a = arrays
    o, o5, u, t = a["o"], a["o5"], a["u"], a["t"]
    G, p, p5, x, P, Ea, Ha, N = a["G"], a["p"], a["p5"], a["x"], a["P"], a["E"], a["H"], a["N"]
    mu, q, cache_ok = a["mu"], a["q"], a["cache_ok"]
    alive_f, bad = a["alive"], a["bad"]
    run.torque, run.law_state = t, [Ea, x, P]

    def redo(b: int) -> None:  # crossed the adhesion peak: that simulation's backward-Euler step
        pl = run.plants[b]
        pl.friction = list(mu[b])
        Gb, pb, xb, Eb, Hb = pl._backward_euler(
            (*o[b], o5[b]), tuple(G[b]), tuple(t[b]), tuple(N[b])
        )
        G[b], p[b], p5[b], x[b], Ea[b], Ha[b] = Gb, pb[:4], pb[4], xb, Eb, Hb
        P[b] = q[b] * p5[b]

    def sample() -> None:
        u[:] = run._sample(u, o, o5)

    if len(run.ctl) == 1:  # one compiled surface (always, in practice): the C controller
        sims, vctl = run.ctl[0]
        sample = vctl.native(kern, sims, o5)  # type: ignore[assignment]

    step = partial(run.batch.step, stage=mujoco.mjtStage.mjSTAGE_VEL)
    idx = (
        [int(i) for i in rig.wheel_dofs],
        int(rig.rail_dof),
        [int(i) for i in rig.motor_ids],
        [int(i) for i in rig.normal_force_adr],
    )
    ctl = bool(run.ctl)
    if nb < SCALAR_LAW_BELOW:  # the law per contact (its scalar call): see SCALAR_LAW_BELOW
        law, contacts = run.law, [c for p in run.plants for c in p.contacts]
    else:
        law, contacts = run.law.vectorized, run.contacts
    loop = kern.Loop(
        step,
        law,
        contacts,
        sample if ctl else None,
        redo,
        idx,
        run.h,
        run.limited,
        arrays,
    )
    native_ctl = not callable(sample)
    # the records and energy folds in the kernel too, unless a Python controller's telemetry
    # is recorded here (more than one compiled surface: never in practice)
    in_kernel = RECORDS_IN_KERNEL and (native_ctl or not ctl)
    n_rows, chunk = np.zeros(nb), np.zeros(nb)
    ev_mask = np.zeros(nb)
    if in_kernel:
        tele = None if run.tele is None else run.tele.reshape(nb, -1)
        loop.set_records(
            run.rows.reshape(nb, -1),
            n_rows,
            run.energy,
            chunk,
            ev_mask,
            tele,
            rec_every,
            run.rows.shape[2],
            MIN_ROLLING_SPEED,
        )
        n_rows[:] = run.n_rows  # the start's record
    sample_now = loop.sample if native_ctl else sample
    k = 0
    while k < n_total:
        for b, axle, f in events.get(k, ()):
            mu[b, axle - 1] = f
            cache_ok[b] = 0.0
        kend = n_total if in_kernel else min(n_total, (k // rec_every + 1) * rec_every)
        ev = [s for s in events if k < s < kend]
        if ev:
            kend = min(ev)
        ev_next = events.get(kend)
        ev_mask[:] = 0.0
        if ev_next:
            ev_mask[[b for b, _a, _m in ev_next]] = 1.0
        k1 = loop.run(k, kend, n_total, ctl_every, bool(ev_next))
        if bad.any():
            sims = np.flatnonzero(bad)
            cs = chunk.astype(int) if in_kernel else chunk_start
            run._diverge(sims, cs, k1, o, o5)
            alive[sims] = False
            alive_f[sims] = 0.0
            bad[:] = 0.0
            if not alive.any():
                break
            if in_kernel:
                loop.finish(k1, kend, n_total, ctl_every, bool(ev_next))
        if not in_kernel:
            _chunk_end(run, a, k1, events.get(k1), alive, chunk_start, sample_now)
        k = k1
    if in_kernel:
        run.n_rows[:] = n_rows.astype(int)
        chunk_start[:] = chunk.astype(int)


def _chunk_end(run, a: dict, k1: int, ev_next, alive, chunk_start, sample) -> None:
    """What the kernel leaves at a chunk's end without set_records(): as BatchRun.run
    (``a``: the kernel's arrays)."""
    c0 = run.configs[0]
    n_total, rec_every, ctl_every = c0.n_steps, c0.record_every, c0.control_every
    boundary = k1 % rec_every == 0 or k1 == n_total
    acc = a["acc"]
    if boundary or ev_next:
        # a diverged simulation's totals stop at its last whole chunk, as the single
        # run's (its advance() raised before adding the chunk)
        fold = alive.copy()
        if not boundary:
            fold &= np.isin(np.arange(run.nb), [b for b, _a, _m in ev_next])
        run.energy[fold] += 0.5 * run.h * acc[fold]
        acc[fold] = 0.0
        chunk_start[fold] = k1
    if run.ctl and k1 % ctl_every == 0 and k1 < n_total:
        sample()
    if boundary:
        run._record(k1, a["o"], a["o5"], a["sens"][:, run.sadr_index], alive)
        run._record_tele(alive)
