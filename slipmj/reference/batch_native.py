"""The reference batch's step loop through the C kernel ``_slipmj_refbatch``
(slipmj/csrc/refbatch.c): :meth:`ReferenceBatch.run`'s loop with the per-step arithmetic
(motor envelope, ROS2 step, acceptance test, energy sums, divergence test) in C over all B
runs, the same doubles as the numpy loop (which stays, for ``SLIPMJ_NATIVE=off`` and as the
oracle).

What stays Python: the creep law (its vectorised form, twice per step), the half steps of a
run whose step crossed the adhesion peak (its own plant, :meth:`ReferenceBatch._halve`),
friction events, records and divergence reports. The controller (paper-fuzzy over the batch,
every control sample) is the rig batch's C form of it when that kernel is built
(``_slipmj_rigbatch``), else the numpy
:class:`~slipmj.engine.batch_control.VectorSlipController`. The kernel works in place on the
arrays made here; it returns at each record boundary and event step and when a live run
stops being finite.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np

from slipmj import native
from slipmj.contact import MIN_ROLLING_SPEED
from slipmj.reference.batch_step import contact_row


def _buffer(x, shape) -> np.ndarray:
    """A C-contiguous float64 copy of x with this shape (the kernel writes into it)."""
    return np.array(np.broadcast_to(np.asarray(x, dtype=float), shape), dtype=float, order="C")


def run_native(bt, kernel: ModuleType, o, o5, fs, u, events: dict, chunk_start, alive):
    """The loop of ``bt.run()`` (a :class:`ReferenceBatch`) from its start state; returns the
    final (omega (B, 4), omega5 (B,))."""
    k, nb = bt.k, bt.nb
    c0 = bt.configs[0]
    n_total, rec_every, ctl_every = c0.n_steps, c0.record_every, c0.control_every
    b4 = (nb, 4)
    o, o5, u = _buffer(o, b4), _buffer(o5, (nb,)), _buffer(u, b4)
    fs = tuple(_buffer(x, b4) for x in fs)
    fs1 = tuple(np.zeros(b4) for _ in range(4))
    new, new5 = np.zeros(b4), np.zeros(nb)
    e_motor, e_creep, e_bear = np.zeros(nb), np.zeros(nb), np.zeros(nb)
    tq = np.zeros(b4)  # the torque delivered in the last step
    sw, sv = np.zeros(b4), np.zeros(b4)  # the law's arguments, written by the kernel
    mu = k.mu = _buffer(k.mu, b4)  # events write here; the kernel reads it at every step
    energy = bt.energy
    if not (alive.dtype == bool and alive.flags.c_contiguous and energy.flags.c_contiguous):
        raise ValueError("reference batch: alive and energy must be contiguous arrays")
    arrays = (
        *(_buffer(x, b4) for x in (k.r, k.q, k.j, k.g, k.ghr, k.loads)),
        mu,
        *(_buffer(x, (nb,)) for x in (k.jeq, k.c, k.hj)),
        *(_buffer(x, b4) for x in (bt.t_rated, bt.p_rated, bt.w_max)),
        u,
        tq,
        o,
        o5,
        *fs,
        new,
        new5,
        *fs1,
        e_motor,
        e_creep,
        e_bear,
        energy,
        alive,
        sw,
        sv,
    )
    law = k.law.vectorized  # type: ignore[attr-defined]
    law_args = (sw, sv, k.loads, mu, k.contacts)
    ctl, sims = bt.ctl, bt.sims
    # the paper's controller over the batch in C when the rig batch's kernel is built (the
    # same steps as VectorSlipController.update, tests/test_batch_native.py): its numpy
    # update is ~0.8 us of the ~1.8 us a simulation-step costs at B = 100
    rig_kernel = native.kernel("rigbatch") if ctl is not None else None
    fast = ctl.native(rig_kernel, sims, o5) if rig_kernel is not None else None  # type: ignore[union-attr]

    def control() -> None:
        if fast is not None:
            fast.update(o, o5, u)
        else:
            u[sims] = ctl.update(o[sims], o5[sims])  # type: ignore[union-attr]

    def halve(b: int) -> None:
        bt._halve(b, tq[b], o, o5, fs, new, new5, fs1, e_motor, e_creep, e_bear)

    scalars = (nb, k.h, k.tol, MIN_ROLLING_SPEED, bt.limited, ctl_every, n_total)
    callables = (law, law_args, control if ctl is not None else None, halve, np.ascontiguousarray)
    event_steps = sorted(events)
    next_event = 0
    n = 0
    while n < n_total:
        for b, axle, value in events.get(n, ()):
            mu[b, axle - 1] = value  # ReferencePlant.set_friction: the law again, here
            fb = law(fs[2][b], fs[3][b], k.loads[b], mu[b], contact_row(k.contacts, b))
            fs[0][b], fs[1][b] = fb
        while next_event < len(event_steps) and event_steps[next_event] <= n:
            next_event += 1
        stop = min(n_total, (n // rec_every + 1) * rec_every)
        if next_event < len(event_steps):
            stop = min(stop, event_steps[next_event])
        n1, diverged = kernel.steps(arrays, scalars, callables, n, stop)
        if diverged:
            bad = ~(np.isfinite(o5) & np.isfinite(o[:, 0] + o[:, 1] + o[:, 2] + o[:, 3]))
            bt._diverge(np.flatnonzero(bad & alive), n1, o, o5, chunk_start)
            alive &= ~bad
            if not alive.any():
                break
        boundary = n1 % rec_every == 0 or n1 == n_total
        if boundary or events.get(n1):
            chunk_start[:] = n1
        if ctl is not None and n1 % ctl_every == 0 and n1 < n_total:
            control()
        if boundary:
            bt._record(n1, o, o5, fs, tq, alive)
            bt._record_tele(alive)
        n = n1
    return o, o5
