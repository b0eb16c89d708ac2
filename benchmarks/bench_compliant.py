"""The compliant rig's time per step against the rigid rig's (issue 12: at most 1.3x).

Default: the main job a user runs (paper-case1, per-axle paper-fuzzy in the loop, 1 ms
steps, ``--t-end`` s, whole ``simulate()`` without the 3D poses) on the rigid RigPlant and on
the CompliantRigPlant with the default catalogue coupling (slipmj.drivetrain.
catalogue_overrides: KTR ROTEX 19), timed alternately (interleaved, so a shared machine's load
hits both alike). ``--open-loop``: the plants alone, the paper's no-control run (1 N*m on disc
1 from rest), in chunks of ``--chunk`` steps. The ratio of each pair is printed with their
median. Exits 1 if the median is above --limit. Both plants run their C kernels where built
(slipmj/csrc/rig.c, compliant.c); ``--python-loops`` also times each pair on the Python loops
(``SLIPMJ_NATIVE=off``), interleaved, and prints the kernels' speed-up.

    python benchmarks/bench_compliant.py [--pairs 10 --t-end 20 --limit 1.3] [--open-loop]
        [--python-loops]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

from bench_main import python_loops  # a sibling script (benchmarks/ is on sys.path)

from slipmj import native
from slipmj.drivetrain import catalogue_overrides
from slipmj.engine import make_rig_plant
from slipmj.engine.compliant import make_compliant_plant
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml
from slipmj.run import resolve_run, simulate

START = ([0.0] * 4, 1.0)
TORQUE = [1.0, 0.0, 0.0, 0.0]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=10, help="interleaved timing pairs")
    ap.add_argument("--chunk", type=int, default=5000, help="steps per timed chunk")
    ap.add_argument("--limit", type=float, default=1.3, help="allowed median ratio")
    ap.add_argument("--t-end", type=float, default=20.0, help="main job's simulated time [s]")
    ap.add_argument("--open-loop", action="store_true", help="the plants alone, no controller")
    ap.add_argument("--python-loops", action="store_true", help="A/B against SLIPMJ_NATIVE=off")
    args = ap.parse_args()
    print(f"kernels: {native.status()}; load average {os.getloadavg()}")
    if not args.open_loop:
        return main_job(args)
    path = parameter_set_path("molatefi2020")
    rigid_p = parse_parameter_set(read_toml(path), where=str(path), path=path)
    comp_p = parse_parameter_set(
        read_toml(path), where=str(path), overrides=catalogue_overrides(rigid_p), path=path
    )
    legs = [False, True] if args.python_loops else [False]
    plants = {}
    for off in legs:
        with python_loops(off):
            plants[off] = (make_rig_plant(rigid_p), make_compliant_plant(comp_p))
        for plant in plants[off]:
            plant.reset(*START)
            plant.advance(TORQUE, 200)  # warm-up
    ratios, speedups = [], []
    for _ in range(args.pairs):
        took = {}
        for off in legs:
            rigid, comp = plants[off]
            t0 = time.perf_counter()
            rigid.advance(TORQUE, args.chunk)
            t1 = time.perf_counter()
            comp.advance(TORQUE, args.chunk)
            t2 = time.perf_counter()
            took[off] = (t1 - t0, t2 - t1)
        (tr, tc), us = took[False], 1e6 / args.chunk
        ratios.append(tc / tr)
        line = f"rigid {us * tr:7.1f} us/step  compliant {us * tc:7.1f} us/step  "
        line += f"ratio {ratios[-1]:.3f}"
        if args.python_loops:
            pr, pc = took[True]
            speedups.append(pc / tc)
            line += f"; Python loops: rigid {us * pr:7.1f}, compliant {us * pc:7.1f} us/step"
        print(line)
    if speedups:
        print(
            "median compliant speed-up, kernel over Python loop: "
            f"{statistics.median(speedups):.2f}x"
        )
    med = statistics.median(ratios)
    print(f"median ratio compliant / rigid: {med:.3f} (limit {args.limit})")
    return 0 if med <= args.limit else 1


def main_job(args) -> int:
    """Interleaved whole simulate() runs of paper-case1, rigid against compliant."""
    rigid = resolve_run("paper-case1", model="rig", t_end=args.t_end)
    compliant = resolve_run(
        "paper-case1",
        model="rig",
        t_end=args.t_end,
        set_overrides=catalogue_overrides(rigid.params),
    )
    simulate(rigid, visual=False), simulate(compliant, visual=False)  # warm-up, caches
    legs = [False, True] if args.python_loops else [False]
    ratios, speedups = [], []
    steps = rigid.n_steps
    for _ in range(args.pairs):
        took = {}
        for off in legs:
            with python_loops(off):
                t0 = time.perf_counter()
                simulate(rigid, visual=False)
                t1 = time.perf_counter()
                simulate(compliant, visual=False)
                t2 = time.perf_counter()
            took[off] = (t1 - t0, t2 - t1)
        (tr, tc), us = took[False], 1e6 / steps
        ratios.append(tc / tr)
        line = f"main job: rigid {us * tr:6.1f} us/step  compliant {us * tc:6.1f} us/step  "
        line += f"ratio {ratios[-1]:.3f}"
        if args.python_loops:
            pr, pc = took[True]
            speedups.append(pc / tc)
            line += f"; Python loops: rigid {us * pr:6.1f}, compliant {us * pc:6.1f} us/step"
        print(line)
    if speedups:
        print(
            "median compliant speed-up, kernel over Python loop: "
            f"{statistics.median(speedups):.2f}x"
        )
    med = statistics.median(ratios)
    print(f"median ratio compliant / rigid (main job): {med:.3f} (limit {args.limit})")
    return 0 if med <= args.limit else 1


if __name__ == "__main__":
    sys.exit(main())
