"""Benchmark the reference model's C kernels (slipmj/csrc/ref.c, refbatch.c) against their
Python loops, interleaved in one process (``SLIPMJ_NATIVE=off`` for the Python side).

1. Single run: ``simulate()`` of paper-case1 on the reference model under the paper's
   controller (paper-fuzzy, per axle), ``--t-end`` s (default 200: issue 14's <= 1.5 s).
2. Batch: ``simulate_reference_batch`` of ``--batch`` runs (paper-case1, the four
   mechanisms x friction 0.1-0.4) of ``--batch-t-end`` s; the step loop's CPU per
   simulation-step split into the vectorised law, the vectorised controller, the half steps
   and the rest, and what 1000 runs of 200 s would take on 2 cores at that rate (a
   projection: the sweep's own benchmark is benchmarks/bench_sweep.py --model reference).

Prints CPU seconds (time.process_time) and wall seconds with the load average: on a shared
machine read the ratios, not the absolute times.

    PYTHONPATH=. python benchmarks/bench_reference.py [--t-end 200] [--rounds 2]
        [--batch 100] [--batch-t-end 10] [--skip-single] [--skip-batch]
"""

from __future__ import annotations

import argparse
import os
import time
from contextlib import contextmanager

import numpy as np

from slipmj import native
from slipmj.contact.laws import PolachLaw, SheLaw
from slipmj.engine.batch_control import VectorSlipController
from slipmj.reference import batch as ref_batch
from slipmj.run import resolve_run, simulate

MODES = ("axle", "bogie", "vehicle", "none")


@contextmanager
def python_loops(off: bool):
    old = os.environ.get("SLIPMJ_NATIVE")
    if off:
        os.environ["SLIPMJ_NATIVE"] = "off"
    else:
        os.environ.pop("SLIPMJ_NATIVE", None)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SLIPMJ_NATIVE", None)
        else:
            os.environ["SLIPMJ_NATIVE"] = old


def load() -> str:
    return f"load {os.getloadavg()[0]:.2f}"


def single(t_end: float, rounds: int) -> None:
    config = resolve_run("paper-case1", model="reference", t_end=t_end)
    steps = config.n_steps
    print(
        f"single run: paper-case1, reference, {config.control.controller} per "
        f"{config.control.mode}, {t_end:g} s ({steps} steps); kernel: {native.status()['ref']}"
    )
    best = {}
    for r in range(rounds):
        for off in (False, True):
            with python_loops(off):
                c0, w0 = time.process_time(), time.perf_counter()
                simulate(config, visual=False)
                cpu, wall = time.process_time() - c0, time.perf_counter() - w0
            name = "python" if off else "kernel"
            best[name] = min(best.get(name, cpu), cpu)
            print(
                f"  round {r + 1} {name:6s}: {cpu:6.2f} s CPU, {wall:6.2f} s wall, "
                f"{cpu / steps * 1e6:5.2f} us/step ({load()})"
            )
    print(
        f"  best: kernel {best['kernel']:.2f} s, python {best['python']:.2f} s CPU, "
        f"ratio {best['python'] / best['kernel']:.2f}x (target: <= 1.5 s)"
    )


class Split:
    """CPU time inside the batch loop's Python seams (wrapped for the measurement)."""

    def __init__(self) -> None:
        self.acc: dict[str, float] = {}
        self.undo: list = []
        self.inside: list[str] = []

    def wrap(self, cls, name: str, label: str) -> None:
        """Time cls.name; only inside the step loop (label 'loop' marks it) for the others:
        the set-up's law and controller calls (slip targets) are not the loop's."""
        f = getattr(cls, name)
        acc = self.acc
        inside = self.inside

        def timed(*a, **k):
            if label != "loop" and not inside:
                return f(*a, **k)
            inside.append(label)
            t = time.process_time()
            try:
                return f(*a, **k)
            finally:
                inside.pop()
                acc[label] = acc.get(label, 0.0) + time.process_time() - t

        setattr(cls, name, timed)
        self.undo.append((cls, name, f))

    def restore(self) -> None:
        for cls, name, f in reversed(self.undo):
            setattr(cls, name, f)
        self.undo.clear()


def batch(n_runs: int, t_end: float, rounds: int) -> None:
    mus = np.linspace(0.1, 0.4, max(1, n_runs // len(MODES)))
    configs = [
        resolve_run(
            "paper-case1",
            model="reference",
            t_end=t_end,
            control=MODES[i % len(MODES)],
            set_overrides={"contact.friction": float(mus[(i // len(MODES)) % len(mus)])},
        )
        for i in range(n_runs)
    ]
    sim_steps = n_runs * configs[0].n_steps
    print(
        f"\nbatch: {n_runs} runs of {t_end:g} s ({sim_steps} simulation-steps); "
        f"kernel: {native.status()['refbatch']}"
    )
    per = {}
    for r in range(rounds):
        for off in (False, True):
            split = Split()
            split.wrap(ref_batch.ReferenceBatch, "run", "loop")
            for law in (SheLaw, PolachLaw):
                split.wrap(law, "vectorized", "law")
            split.wrap(VectorSlipController, "update", "controller")
            split.wrap(ref_batch.ReferenceBatch, "_halve", "half steps")
            try:
                with python_loops(off):
                    c0, w0 = time.process_time(), time.perf_counter()
                    ref_batch.simulate_reference_batch(configs, telemetry=False)
                    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
            finally:
                split.restore()
            a = split.acc
            loop = a.get("loop", 0.0)
            # the law and controller calls of the set-up (slip targets) are outside the loop
            rest = loop - sum(a.get(k, 0.0) for k in ("law", "controller", "half steps"))
            name = "numpy" if off else "kernel"
            us = {k: v / sim_steps * 1e6 for k, v in a.items()}
            per[name] = min(per.get(name, loop), loop)
            print(
                f"  round {r + 1} {name:6s}: {cpu:6.2f} s CPU ({wall:.2f} wall), loop "
                f"{us.get('loop', 0):.2f} us/sim-step = law {us.get('law', 0):.2f} + controller "
                f"{us.get('controller', 0):.2f} + half steps {us.get('half steps', 0):.2f} + "
                f"rest {rest / sim_steps * 1e6:.2f}; set-up and summaries "
                f"{(cpu - loop) / n_runs * 1e3:.1f} ms/run ({load()})"
            )
            if not off:
                setup = (cpu - loop) / n_runs
                proj = (1000 * 200_000 * loop / sim_steps + 1000 * setup) / 2
    print(
        f"  loop ratio numpy / kernel {per['numpy'] / per['kernel']:.2f}x; at the kernel's "
        f"rate above ({load()}) 1000 runs x 200 s would take ~{proj:.0f} s on 2 cores "
        "with nothing else running (target <= 120 s; a short run's half steps, all in its "
        "start transient, make its rate dearer than a 200 s run's)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--t-end", type=float, default=200.0)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--batch", type=int, default=100)
    ap.add_argument("--batch-t-end", type=float, default=10.0)
    ap.add_argument("--skip-single", action="store_true")
    ap.add_argument("--skip-batch", action="store_true")
    args = ap.parse_args()
    if not args.skip_single:
        single(args.t_end, args.rounds)
    if not args.skip_batch:
        batch(args.batch, args.batch_t_end, args.rounds)


if __name__ == "__main__":
    main()
