"""Benchmark the single-run targets of issue 14 and print the ratios.

1. **Main job** (paper-case1, per-axle paper-fuzzy control, the 3D rig) against a bare
   ``mj_step`` loop of the shipped ``rig_mjcf/scene.xml`` over the same steps, timed
   alternately in one process (``--repeat`` rounds; the machine may be shared). The main job
   is timed as ``slipmj.run.simulate`` runs it (controller in the plant's step loop, record
   samples, no 3D poses: ``visual=False``, as ``--no-rrd``), between its first and last
   progress reports. Target: <= 2.0x. Each round also times the main job on the rig's Python
   loop (``SLIPMJ_NATIVE=off``), so the C kernel's gain (slipmj/csrc/rig.c) is an A/B in
   the same process. Then where a step's time goes (``--breakdown``, on by
   default): MuJoCo's physics-only step, the four creep-law calls, the controller sample,
   the plant's own Python (creep solve, prediction, energy, MuJoCo array I/O) and the run
   loop's share (record samples, snapshots, one ``advance()`` call per record interval).
2. **Start-up**: the whole ``python -m slipmj simulate paper-case1 --t-end 0.1`` process,
   with ``--no-rrd`` and with the default recording, cache warm (after one run that fills
   it) and cold (``SLIPMJ_CACHE_DIR`` pointing at an empty folder). Target: <= 1.5 s.
3. **Reference model**, controlled (paper-case1, paper-fuzzy), 200 s: ``simulate()``.
   Target: <= 1.5 s.

Run from the repository root: ``python benchmarks/bench_main.py [--t-end 100] [--repeat 3]``
(about a minute on an idle 2-core machine; ``--quick`` for a smoke run; ``--cpu`` times the
loops in CPU seconds of this process, for a shared machine; ``--main-only`` stops after the
main job's rounds).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this tree's slipmj, not another installed copy

import mujoco  # noqa: E402

from slipmj import native  # noqa: E402
from slipmj.mjcf import names  # noqa: E402
from slipmj.plant import SampleState  # noqa: E402
from slipmj.run import resolve_run  # noqa: E402
from slipmj.run.simulate import make_plant, make_run_controller, simulate  # noqa: E402

SCENE = ROOT / "rig_mjcf" / "scene.xml"

clock = time.perf_counter  # the loops' clock; --cpu: time.process_time


@contextlib.contextmanager
def python_loops(off: bool):
    """``SLIPMJ_NATIVE=off`` inside (the plants built there take their Python loops)."""
    old = os.environ.get("SLIPMJ_NATIVE")
    if off:
        os.environ["SLIPMJ_NATIVE"] = "off"
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("SLIPMJ_NATIVE", None)
        else:
            os.environ["SLIPMJ_NATIVE"] = old


def bare_loop(n: int, omega_wheel, omega_rail) -> float:
    """Seconds for n mj_step calls of scene.xml from the home keyframe at the start speeds."""
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)

    def dof(joint: str) -> int:
        return int(m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)])

    for i in range(4):
        d.qvel[dof(names.wheel_joint(i + 1))] = omega_wheel[i]
    d.qvel[dof(names.RAIL_JOINT)] = omega_rail
    step = mujoco.mj_step
    t0 = clock()
    for _ in range(n):
        step(m, d)
    return clock() - t0


def main_job(cfg, python_loop: bool = False) -> tuple[float, float]:
    """(whole simulate() seconds, loop seconds per step) of one run of cfg without 3D poses,
    on the rig's C kernel or (``python_loop``) its Python loop. The loop is timed between
    the run's first and last progress reports (every 1/200 of the run), so model loading,
    slip targets and the summary are left out."""
    marks: list[tuple[float, float]] = []

    def progress(t: float, _t_end: float) -> None:
        marks.append((clock(), t))

    t0 = clock()
    with python_loops(python_loop):
        result = simulate(cfg, progress=progress, visual=False)
    total = clock() - t0
    assert result.status == "ok", result.message
    (w0, s0), (w1, s1) = marks[0], marks[-1]
    return total, (w1 - w0) / round((s1 - s0) / cfg.scenario.dt)


def _fresh(cfg):
    sc = cfg.scenario
    plant = make_plant(cfg)
    plant.reset(sc.omega_wheel, sc.omega_rail)
    ctl = make_run_controller(cfg)
    om, om5 = plant.measured_speeds()
    ctl.reset(SampleState(om, om5, tuple(sc.torque)), tuple(sc.torque))
    return plant, ctl


def breakdown(cfg, n: int, rounds: int) -> dict[str, float]:
    """Seconds per step of each part of the main job's step (best of ``rounds``)."""
    sc = cfg.scenario
    every = cfg.record_every

    def advance(with_controller: bool) -> float:
        plant, ctl = _fresh(cfg)
        tq = tuple(sc.torque)
        t0 = clock()
        for _ in range(n // every):
            if with_controller:
                plant.advance(tq, every, ctl, cfg.control_every)
                tq = plant.command
            else:
                plant.advance(tq, every)
        return (clock() - t0) / n

    def physics() -> float:
        plant, _ = _fresh(cfg)
        m, d = plant.model, mujoco.MjData(plant.model)
        mujoco.mj_resetDataKeyframe(m, d, plant.rig.home_key)
        s1, s2 = mujoco.mj_step1, mujoco.mj_step2
        t0 = clock()
        for _ in range(n):
            s1(m, d)
            s2(m, d)
        return (clock() - t0) / n

    def law() -> float:
        plant, _ = _fresh(cfg)
        f, c, load = plant.law, plant.contacts[0], plant.normal_loads()[0]
        t0 = clock()
        for k in range(n):
            f(1e-4 + 1e-9 * k, 18.0, load, 0.3, c)
            f(2e-4, 18.0, load, 0.3, c)
            f(-1e-4, 18.0, load, 0.3, c)
            f(1e-3, 18.0, load, 0.3, c)
        return (clock() - t0) / n

    def controller() -> float:
        plant, ctl = _fresh(cfg)
        om, om5 = plant.measured_speeds()
        t0 = clock()
        for k in range(n):
            ctl(k * 1e-3, tuple.__new__(SampleState, (om, om5, (3.0, 3.0, 3.0, 3.0))))
        return (clock() - t0) / n

    parts = {"physics": physics, "law x4": law, "controller": controller}
    parts |= {
        "advance, open loop": lambda: advance(False),
        "advance + controller": lambda: advance(True),
    }
    times: dict[str, list[float]] = {k: [] for k in parts}
    for _ in range(rounds):  # the parts interleaved, so that a load change hits them alike
        for k, f in parts.items():
            times[k].append(f())
    return {k: min(v) for k, v in times.items()}


def startup(runs: int) -> dict[str, float]:
    """Best wall seconds of the whole ``slipmj simulate paper-case1 --t-end 0.1`` process."""
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        cold_dir = Path(tmp) / "cold"

        def run(extra: list[str], env: dict) -> float:
            folder = Path(tempfile.mkdtemp(dir=tmp)) / "run"
            cmd = [sys.executable, "-m", "slipmj", "simulate", "paper-case1", "--t-end", "0.1"]
            t0 = time.perf_counter()
            subprocess.run(
                [*cmd, "--out", str(folder), *extra],
                check=True,
                cwd=ROOT,
                env={**os.environ, "PYTHONPATH": str(ROOT), **env},
                stdout=subprocess.DEVNULL,
            )
            return time.perf_counter() - t0

        for label, extra in (("--no-rrd", ["--no-rrd"]), ("with the recording", [])):
            run(extra, {})  # fill the user cache (if it is not already)
            out[f"warm cache, {label}"] = min(run(extra, {}) for _ in range(runs))
            cold = []
            for k in range(runs):
                cold.append(run(extra, {"SLIPMJ_CACHE_DIR": str(cold_dir / f"{label}{k}")}))
            out[f"cold cache, {label}"] = min(cold)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=100.0, help="main job's simulated time [s]")
    ap.add_argument("--repeat", type=int, default=3, help="interleaved rounds")
    ap.add_argument("--no-breakdown", action="store_true", help="skip the per-part timing")
    ap.add_argument("--quick", action="store_true", help="smoke run: short and one round")
    ap.add_argument("--cpu", action="store_true", help="time the loops in CPU seconds")
    ap.add_argument("--main-only", action="store_true", help="only the main job's rounds")
    args = ap.parse_args()
    global clock
    if args.cpu:
        clock = time.process_time
    t_end, repeat, ref_t_end = args.t_end, args.repeat, 200.0
    if args.quick:
        t_end, repeat, ref_t_end = 5.0, 1, 5.0
    cfg = resolve_run("paper-case1", t_end=t_end)
    sc, n = cfg.scenario, cfg.n_steps
    kernel = native.kernel("rig") is not None
    print(f"main job: {sc.name}, control {cfg.control.mode}, {n} steps of {sc.dt} s")
    print(f"clock: {'CPU' if args.cpu else 'wall'}; rig kernel: {native.status()['rig']}")
    rows = []
    for r in range(repeat):  # interleaved: bare, kernel, Python loop
        bare = bare_loop(n, sc.omega_wheel, sc.omega_rail) / n
        total, loop = main_job(cfg)
        _, py_loop = main_job(cfg, python_loop=True)
        rows.append((bare, total, loop, py_loop))
        print(
            f"round {r + 1}: bare mj_step {bare * 1e6:6.2f} us/step, main job loop "
            f"{loop * 1e6:6.2f} us/step (whole simulate() {total:.2f} s): ratio {loop / bare:.2f}"
            f"; Python loop {py_loop * 1e6:6.2f} us/step: ratio {py_loop / bare:.2f}"
        )
    bare = min(x[0] for x in rows)
    loop = min(x[2] for x in rows)
    py_loop = min(x[3] for x in rows)
    print(f"best: bare {bare * 1e6:.2f} us/step, main job {loop * 1e6:.2f} us/step")
    print(f"ratio main job / bare mj_step (best of each): {loop / bare:.2f}  (target <= 2.0)")
    print(f"ratio per round: {', '.join(f'{x[2] / x[0]:.2f}' for x in rows)}")
    print(
        f"A/B kernel vs Python loop (best of each): {loop * 1e6:.2f} vs {py_loop * 1e6:.2f} "
        f"us/step, Python loop / bare {py_loop / bare:.2f}, speed-up {py_loop / loop:.2f}x"
        + ("" if kernel else "  (no kernel: both legs ran the Python loop)")
    )
    print(f"load average: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if args.main_only:
        return

    if not args.no_breakdown:
        b = breakdown(cfg, min(n, 20000), max(repeat, 3))
        plant_py = b["advance, open loop"] - b["physics"] - b["law x4"]
        loop_share = loop - b["advance + controller"]
        items = [
            ("MuJoCo step1 + step2 (physics-only model)", b["physics"]),
            ("creep law, 4 calls", b["law x4"]),
            ("controller sample (OracleSampler, paper-fuzzy)", b["controller"]),
            (
                f"plant's own ({'C kernel' if kernel else 'Python'}): creep solve, prediction, "
                "energy, array I/O, seam calls",
                plant_py,
            ),
            ("rest: run loop's records, snapshots (+ noise of separate timings)", loop_share),
        ]
        print("where a main-job step goes (us/step, best of rounds; parts measured apart):")
        for name, sec in items:
            print(f"  {sec * 1e6:6.2f}  {name}")
        parts_sum = sum(s for _, s in items)
        print(f"  {loop * 1e6:6.2f}  main job loop (sum of the parts {parts_sum * 1e6:.2f})")

    for name, sec in startup(1 if args.quick else 3).items():
        print(f"start-up, whole process, {name}: {sec:.2f} s  (target <= 1.5 s)")

    ref = resolve_run("paper-case1", t_end=ref_t_end, model="reference")
    times = []
    for _ in range(1 if args.quick else 2):
        t0 = time.perf_counter()
        simulate(ref)
        times.append(time.perf_counter() - t0)
    print(
        f"reference model, controlled, {ref_t_end:g} s: simulate() {min(times):.2f} s "
        f"({min(times) / ref.n_steps * 1e6:.1f} us/step; target <= 1.5 s at 200 s)"
    )


if __name__ == "__main__":
    main()
