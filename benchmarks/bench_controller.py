"""CPU time per controller sample: the shipped samplers against the code before issue 14's
controller work, interleaved in one process.

    PYTHONPATH=. python benchmarks/bench_controller.py [--old 4e69fb5] [--rounds 7] [--runs 20]

For each case a short closed-loop run (this tree's code) records every call the plant makes to
its sampler, ``sampler(t, state)``. Both samplers -- this tree's and the old one, built from
``git show OLD:slipmj/control/...`` loaded as a separate copy of the ``slipmj.control``
package -- then replay the same calls, alternately, ``--rounds`` times each; the script
prints CPU time (``time.process_time``) per sample, best and median of the rounds, their
ratio, and the load average. It also checks that both give the same commands and telemetry
after every sample (``np.array_equal``) and stops if not.

The replay measures the sampler alone (what a plant's step pays for its controller), not the
plant: the per-step cost of a run at one sample per step. ``--runs T`` adds whole
``simulate()`` runs of T s (reference model and rig) with either controllers, interleaved,
their series compared, as CPU us per physics step.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import importlib.util
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slipmj.api import configure  # noqa: E402

SIM = importlib.import_module("slipmj.run.simulate")
PACKAGE = "slipmj.control"

# name: (scenario, t_end, options)
CASES = {
    "paper-fuzzy axle": ("paper-case1", 2.0, {}),
    "paper-fuzzy bogie": ("paper-case1", 2.0, {"mechanism": "bogie"}),
    "paper-fuzzy vehicle": ("paper-case1", 2.0, {"mechanism": "vehicle"}),
    "paper-fuzzy axle, Polach (schedule)": (
        "paper-case1",
        2.0,
        {"model": "reference", "creep_law": "polach"},
    ),
    "fuzzy axle (drop-axle2)": ("drop-axle2", 2.0, {}),
    "pi axle (drop-axle2)": ("drop-axle2", 2.0, {"controller": "pi"}),
    "peak-seeking axle (drop-axle2)": ("drop-axle2", 2.0, {"controller": "peak-seeking"}),
    "fuzzy bogie (paper-case1 start)": (
        "paper-case1",
        2.0,
        {"controller": "fuzzy", "mechanism": "bogie", "model": "reference"},
    ),
    "braking-wsp (fuzzy, mirrored)": ("braking-wsp", 2.0, {}),
}


def _old_package(ref: str, folder: Path) -> dict:
    """The modules of ``slipmj.control`` at git ``ref``, imported from a copy in ``folder``
    under their own names; sys.modules is left as it was (this tree's modules)."""
    names = subprocess.run(
        ["git", "ls-tree", "-r", "--name-only", ref, "slipmj/control/"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    for name in names:
        blob = subprocess.run(
            ["git", "show", f"{ref}:{name}"], cwd=ROOT, check=True, capture_output=True
        ).stdout
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(blob)
    pkg_dir = folder / "slipmj" / "control"
    new = _swap_out()
    try:
        spec = importlib.util.spec_from_file_location(
            PACKAGE, pkg_dir / "__init__.py", submodule_search_locations=[str(pkg_dir)]
        )
        mod = importlib.util.module_from_spec(spec)
        sys.modules[PACKAGE] = mod
        spec.loader.exec_module(mod)
        for path in sorted(pkg_dir.glob("*.py")):
            if path.stem not in ("__init__", "compile"):
                importlib.import_module(f"{PACKAGE}.{path.stem}")
        return _swap_out()
    finally:
        _swap_in(new)


def _swap_out() -> dict:
    """Take the ``slipmj.control`` modules out of sys.modules; returns them."""
    mine = [k for k in sys.modules if k.split(".")[:2] == ["slipmj", "control"]]
    return {k: sys.modules.pop(k) for k in mine}


def _swap_in(mods: dict) -> None:
    sys.modules.update(mods)
    import slipmj

    slipmj.control = mods[PACKAGE]


@contextlib.contextmanager
def using(mods: dict):
    """Run with ``mods`` as the ``slipmj.control`` package (function-level imports see it)."""
    mine = _swap_out()
    _swap_in(mods)
    try:
        yield
    finally:
        _swap_out()
        _swap_in(mine)


def record_calls(config) -> list:
    """Every (t, state) the plant hands the sampler in a run of ``config``."""
    calls: list = []
    original = SIM.make_run_controller

    class Recorder:
        def __init__(self, inner) -> None:
            self.inner, self.telemetry_names = inner, inner.telemetry_names

        def reset(self, state, torque) -> None:
            self.inner.reset(state, torque)

        def __call__(self, t, state):
            calls.append((t, state))
            return self.inner(t, state)

        def telemetry(self):
            return self.inner.telemetry()

    SIM.make_run_controller = lambda cfg: Recorder(original(cfg))
    try:
        SIM.simulate(config, visual=False)
    finally:
        SIM.make_run_controller = original
    return calls


def fresh(config, first_state):
    sampler = SIM.make_run_controller(config)
    sampler.reset(first_state, tuple(config.scenario.torque))
    return sampler


def replay(sampler, calls) -> float:
    """CPU seconds per sample of ``sampler`` over ``calls``."""
    t0 = time.process_time()
    for t, state in calls:
        sampler(t, state)
    return (time.process_time() - t0) / len(calls)


def outputs(sampler, calls) -> tuple[np.ndarray, np.ndarray]:
    cmd, tele = [], []
    for t, state in calls:
        cmd.append(tuple(sampler(t, state)))
        tele.append(tuple(sampler.telemetry()))
    return np.array(cmd, dtype=float), np.array(tele, dtype=float)


RUNS = {
    "paper-case1 reference (paper-fuzzy axle)": ("paper-case1", {"model": "reference"}),
    "paper-case1 rig (paper-fuzzy axle)": ("paper-case1", {}),
    "drop-axle2 rig (fuzzy axle)": ("drop-axle2", {}),
}


def whole_runs(old: dict, t_end: float, rounds: int) -> None:
    """Whole ``simulate()`` runs with the old and the new controllers, interleaved: CPU
    seconds per physics step (plant, controller, records) and their difference."""
    print(f"\nwhole simulate() runs of {t_end:g} s, CPU us per step (best of {rounds})")
    for name, (scenario, options) in RUNS.items():
        config = configure(scenario, t_end=t_end, **options)
        times: dict[str, list[float]] = {"old": [], "new": []}
        series = {}
        for _ in range(rounds):
            for which in ("old", "new"):
                with using(old) if which == "old" else contextlib.nullcontext():
                    t0 = time.process_time()
                    result = SIM.simulate(config, visual=False)
                    times[which].append((time.process_time() - t0) / config.n_steps)
                series[which] = result.series
        same = all(np.array_equal(series["old"][k], series["new"][k]) for k in series["old"])
        if not same:
            sys.exit(f"{name}: the runs' series differ")
        a, b = 1e6 * min(times["old"]), 1e6 * min(times["new"])
        print(f"{name:45s} old {a:6.2f}  new {b:6.2f}  saved {a - b:5.2f} us/step")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--old", default="4e69fb5", help="git ref of the old controllers")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--only", default="", help="run the cases whose name contains this")
    ap.add_argument("--runs", type=float, default=0.0, help="also whole runs of this many s")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        old = _old_package(args.old, Path(folder))
        print(f"old: {args.old}; load average at start {os.getloadavg()[0]:.2f}")
        print(f"{'case':40s} {'samples':>7s} {'old us':>8s} {'new us':>8s} {'old/new':>8s}")
        for name, (scenario, t_end, options) in CASES.items():
            if args.only not in name:
                continue
            config = configure(scenario, t_end=t_end, **options)
            calls = record_calls(config)
            first = calls[0][1]
            with using(old):
                a = outputs(fresh(config, first), calls)
            b = outputs(fresh(config, first), calls)
            same = all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
            if not same:
                sys.exit(f"{name}: the new sampler's outputs differ from the old one's")
            t_old, t_new = [], []
            for _ in range(args.rounds):
                with using(old):
                    s_old = fresh(config, first)
                s_new = fresh(config, first)
                t_old.append(replay(s_old, calls))
                t_new.append(replay(s_new, calls))
            best = min(t_old) / min(t_new)
            med = statistics.median(t_old) / statistics.median(t_new)
            print(
                f"{name:40s} {len(calls):7d} {1e6 * min(t_old):8.2f} {1e6 * min(t_new):8.2f} "
                f"{best:8.2f}  (medians {1e6 * statistics.median(t_old):.2f} / "
                f"{1e6 * statistics.median(t_new):.2f}: {med:.2f}x)"
            )
        print(f"load average {os.getloadavg()[0]:.2f}; outputs identical in every case")
        if args.runs > 0:
            whole_runs(old, args.runs, max(1, args.rounds // 2))
            print(f"load average at end {os.getloadavg()[0]:.2f}; series identical")


if __name__ == "__main__":
    main()
