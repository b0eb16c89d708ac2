"""Benchmark ``slipmj sweep``: a mu x mechanism grid of main-job runs against the same runs one
by one in this process, and against one run per worker task.

The grid: ``--runs`` runs = runs/4 friction values (0.1-0.4) x the four mechanisms
none/vehicle/bogie/axle of paper-case1 (paper-fuzzy), ``--t-end`` s each, on ``--model``
(rig or reference). Timed whole, from the spec to results.parquet, with ``--workers`` local
processes:

- the sweep as shipped (batches as slipmj.sweep.run.plan_tasks makes them: one per worker, rig
  batches of at most RIG_BATCH; ``--batch-size N`` to force);
- with ``--per-run`` also the same sweep with one run per task (``--batch-size 1``): what a
  process pool alone gives;
- one by one: :func:`slipmj.run.simulate` of the same configs in this process; with
  ``--sample K`` only every K-th run is timed, the mechanisms in turn (half before, half
  after the sweeps, so both see the same machine load), and the total is extrapolated --
  the script says so.

The one-by-one runs take the single run's C kernel (slipmj/csrc/rig.c) when it is built, as
``simulate`` does; ``--python-single`` also times them with ``SLIPMJ_NATIVE=off`` (the Python
loop) for the ratio against that. Every line gives the load average (1 min) at its end: on a
shared machine read the CPU ratios, not the wall times.

Peak memory: the largest resident set of this process and of any worker. ``--full`` is the
issue's acceptance case: 100 rig runs of 200 s (sample 10), then 1000 reference runs of
200 s. Run from the repository root: ``PYTHONPATH=. python benchmarks/bench_sweep.py``
(default: a short case, 40 runs of 10 s, minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

from slipmj.run import simulate
from slipmj.sweep import load_spec, run_specs, run_sweep
from slipmj.sweep.spec import resolve

MODES = ["none", "vehicle", "bogie", "axle"]


def spec_text(mu: list[float], t_end: float, model: str) -> str:
    return (
        f'[sweep]\nscenario = "paper-case1"\nmodel = "{model}"\nt_end = {t_end}\n[grid]\n'
        f'"params.contact.friction" = {mu}\n"control.mode" = {MODES}\n'
    ).replace("'", '"')


def _cpu() -> float:
    """CPU seconds of this process and its finished children (the sweep's workers)."""
    s = resource.getrusage(resource.RUSAGE_SELF)
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime


def one_by_one(runs, native: bool = True) -> tuple[float, float]:
    """(wall, CPU) seconds for simulate() of these runs in this process (``native`` False:
    with SLIPMJ_NATIVE=off, the single run's Python loop)."""
    before = os.environ.get("SLIPMJ_NATIVE")
    if not native:
        os.environ["SLIPMJ_NATIVE"] = "off"
    try:
        t0, c0 = time.perf_counter(), _cpu()
        for r in runs:
            simulate(resolve(r), visual=False)
        return time.perf_counter() - t0, _cpu() - c0
    finally:
        if before is None:
            os.environ.pop("SLIPMJ_NATIVE", None)
        else:
            os.environ["SLIPMJ_NATIVE"] = before


def _load() -> str:
    return f"load {os.getloadavg()[0]:.1f}"


def timed_sweep(spec: Path, out: Path, workers: int, batch_size: int | None):
    """(wall, CPU of this process and the workers, info) of one sweep."""
    t0, c0 = time.perf_counter(), _cpu()
    info = run_sweep(spec, out, workers=workers, progress=False, batch_size=batch_size)
    return time.perf_counter() - t0, _cpu() - c0, info


def bench(model: str, n_runs: int, t_end: float, workers: int, sample: int, args) -> None:
    k = max(1, n_runs // len(MODES))
    mu = [round(float(x), 6) for x in np.linspace(0.1, 0.4, k)]
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "mu.toml"
        spec.write_text(spec_text(mu, t_end, model))
        runs = run_specs(load_spec(spec))
        n = len(runs)
        print(f"\n{n} {model} runs of {t_end:g} s (paper-case1, {k} mu x {len(MODES)} mechanisms)")
        # every K-th run, shifted by one each time so that the mechanisms (the grid's inner
        # key, period 4) come in turn: runs[::K] alone would time only one or two of them
        picked = sorted({min(n - 1, j * sample + j % len(MODES)) for j in range(-(-n // sample))})
        timed_runs = [runs[i] for i in picked]
        first, second = timed_runs[::2], timed_runs[1::2]
        a, ca = one_by_one(first)
        if args.python_single:
            pa, pca = one_by_one(first, native=False)
        sweep, cpu, info = timed_sweep(spec, Path(tmp) / "out", workers, args.batch_size)
        print(
            f"  sweep, batches ({args.batch_size or 'the default plan'}): {sweep:.1f} s wall, "
            f"{cpu:.1f} s CPU, {workers} workers ({info['counts']}); {_load()}"
        )
        per_run = None
        if args.per_run:
            per_run, cpu_pr, _ = timed_sweep(spec, Path(tmp) / "per-run", workers, 1)
            print(f"  sweep, one run per task: {per_run:.1f} s wall, {cpu_pr:.1f} s CPU")
        b, cb = one_by_one(second)
        timed = len(first) + len(second)
        serial, serial_cpu = (a + b) / timed * n, (ca + cb) / timed * n
        est = "" if sample == 1 else f" (extrapolated from {timed} runs timed)"
        print(
            f"  one by one in this process: {(a + b) / timed:.2f} s/run -> {serial:.1f} s wall, "
            f"{serial_cpu:.1f} s CPU{est}; {_load()}"
        )
        if args.python_single:
            pb, pcb = one_by_one(second, native=False)
            p_wall, p_cpu = (pa + pb) / timed * n, (pca + pcb) / timed * n
            print(
                f"  one by one, the single run's Python loop (SLIPMJ_NATIVE=off): "
                f"{(pa + pb) / timed:.2f} s/run -> {p_wall:.1f} s wall, {p_cpu:.1f} s CPU: "
                f"{p_wall / sweep:.2f}x wall, {p_cpu / cpu:.2f}x CPU the sweep's; {_load()}"
            )
        print(f"  ratio one-by-one / sweep: {serial / sweep:.2f}x wall")
        # on a machine with nothing else running, the workers' CPU divides over the cores
        print(
            f"  CPU ratio one-by-one / sweep: {serial_cpu / cpu:.2f}x; with {workers} idle "
            f"cores the sweep's wall would be ~{cpu / workers:.0f} s, "
            f"{serial_cpu / (cpu / workers):.2f}x one by one"
        )
        if per_run is not None:
            print(
                f"  ratio one-by-one / per-run tasks: {serial / per_run:.2f}x wall; "
                f"per-run tasks / batches: {per_run / sweep:.2f}x wall, {cpu_pr / cpu:.2f}x CPU"
            )
    rss_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    rss_child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(
        f"  peak resident memory: this process {rss_self:.0f} MB, largest worker "
        f"{rss_child:.0f} MB, bound {rss_self + workers * rss_child:.0f} MB"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=40, help="runs (a multiple of 4)")
    ap.add_argument("--t-end", type=float, default=10.0, help="simulated time per run [s]")
    ap.add_argument("--model", choices=("rig", "reference"), default="rig")
    ap.add_argument("--workers", type=int, default=2, help="local worker processes")
    ap.add_argument("--sample", type=int, default=4, help="time every K-th run one by one")
    ap.add_argument("--batch-size", type=int, default=None, help="default: plan_tasks' plan")
    ap.add_argument("--per-run", action="store_true", help="also one run per worker task")
    ap.add_argument(
        "--python-single", action="store_true", help="also one by one with SLIPMJ_NATIVE=off"
    )
    ap.add_argument("--reference", type=int, default=0, help="then N reference-model runs")
    ap.add_argument("--full", action="store_true", help="the acceptance case (see above)")
    args = ap.parse_args()
    if args.full:
        args.runs, args.t_end, args.model, args.sample = 100, 200.0, "rig", 10
        args.reference = args.reference or 1000
    bench(args.model, args.runs, args.t_end, args.workers, args.sample, args)
    if args.reference:
        bench("reference", args.reference, args.t_end, args.workers, max(args.sample, 25), args)


if __name__ == "__main__":
    main()
