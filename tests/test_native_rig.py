"""The rigid rig's C step loop (slipmj/csrc/rig.c) equals its Python loop bit for bit.

The oracle is RigPlant.advance's own Python loop (``SLIPMJ_NATIVE=off``, or a plant whose
``_native`` is None): the kernel does the same operations in the same order in C doubles,
so every series, summary number, energy total, redo count and error message must be
*equal* (np.array_equal, ==), not close. Two layers: whole runs through ``simulate`` (the
controllers, events and summaries as users get them) and twin plants advanced side by side
(the paths a run rarely takes: the rated envelope, redo steps, exceptions from the seams,
MuJoCo warnings, a sampler's odd return values). Then a leak check.
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from slipmj import native
from slipmj.contact import SheLaw
from slipmj.engine import make_rig_plant
from slipmj.errors import SimulationDiverged
from slipmj.run import resolve_run, simulate

KERNEL = native.kernel("rig")
needs_kernel = pytest.mark.skipif(
    KERNEL is None, reason="rig kernel not built or SLIPMJ_NATIVE=off: nothing to compare"
)
sim_module = sys.modules["slipmj.run.simulate"]  # the module (slipmj.run.simulate is the function)


@pytest.mark.skipif(not native.enabled(), reason="SLIPMJ_NATIVE=off: the Python loops")
def test_rig_kernel_is_built_and_the_plant_takes_it(params):
    assert KERNEL is not None, native.status()
    assert make_rig_plant(params)._native is not None


def test_off_switch_gives_the_python_loop(params, monkeypatch):
    monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    assert make_rig_plant(params)._native is None


# -- whole runs ------------------------------------------------------------------------------


def _run(monkeypatch, cfg_args: dict, *, off: bool):
    """simulate() of resolve_run(**cfg_args) with the kernel (off=False) or the Python loop;
    returns the result and the plant it ran on."""
    plants = []
    real = sim_module.make_plant

    def spy(config):
        plants.append(real(config))
        return plants[-1]

    with monkeypatch.context() as mp:
        if off:
            mp.setenv("SLIPMJ_NATIVE", "off")
        mp.setattr(sim_module, "make_plant", spy)
        result = simulate(resolve_run(**cfg_args), visual=False)
    (plant,) = plants
    assert (plant._native is None) == off  # the leg ran the loop it was meant to
    return result, plant


def _canonical(summary: dict) -> str:
    """The summary as exact text (floats by repr, NaN included), the wall time left out."""
    return json.dumps({k: v for k, v in summary.items() if k != "wall_time_s"}, default=repr)


def _assert_same_run(monkeypatch, **cfg_args):
    a, pa = _run(monkeypatch, cfg_args, off=False)
    b, pb = _run(monkeypatch, cfg_args, off=True)
    assert list(a.series) == list(b.series)
    for name in a.series:
        assert np.array_equal(a.series[name], b.series[name], equal_nan=True), name
    assert _canonical(a.summary.to_dict()) == _canonical(b.summary.to_dict())
    assert (a.status, a.message) == (b.status, b.message)
    for attr in ("motor_work", "creep_dissipation", "bearing_dissipation", "steps", "iterations"):
        assert getattr(pa, attr) == getattr(pb, attr), attr
    return a, pa


EVENTS_SCENARIO = """
[experiment]
t_end = {t_end}
omega_wheel = [90.0, 90.0, 90.0, 90.0]
omega_rail = 12.0
torque = [3.0, 3.0, 3.0, 3.0]
events = [{events}]
[model]
type = "rig"
creep_law = "{law}"
[model.overrides]
"coupling.stiffness" = "rigid"
[control]
mode = "axle"
selection = "least-slip"
sample_rate = 1000.0
controller = "{controller}"
[solver]
dt = 0.001
[output]
record_dt = 0.002
"""


@needs_kernel
@pytest.mark.parametrize(
    "args",
    [
        dict(scenario="paper-case1", t_end=4.0),  # per axle, least-slip, paper-fuzzy, SHE
        dict(scenario="paper-case1", t_end=3.0, control="bogie"),
        dict(scenario="paper-case1", t_end=3.0, control="vehicle", selection="largest-slip"),
        dict(scenario="paper-case2", t_end=3.0),
        dict(scenario="paper-case3", t_end=3.0),
        dict(scenario="paper-no-control", t_end=3.0),  # no sampler: torques held
        dict(scenario="paper-case1", t_end=3.0, motor="rated"),
        dict(scenario="paper-case1", t_end=3.0, creep_law="polach"),
        dict(scenario="paper-case1", t_end=2.0, controller="fuzzy"),
        dict(scenario="paper-case1", t_end=2.0, controller="pi"),
        dict(scenario="paper-case1", t_end=2.0, sample_rate=250.0),  # held between samples
    ],
    ids=lambda a: "-".join(str(v) for v in a.values()),
)
def test_runs_equal_the_python_loop(monkeypatch, args):
    _, plant = _assert_same_run(monkeypatch, **args)
    if args.get("control") is None and args["scenario"] == "paper-case1":
        assert plant.iterations > 0  # the start's re-adhesion took the redo path


@needs_kernel
@pytest.mark.parametrize(
    ("law", "events"),
    [
        ("she", "{ t = 0.5, axle = 2, friction = 0.1 }, { t = 1.0, axle = 2, friction = 0.3 }"),
        (
            "she",
            "{ t = 0.3, axle = 1, friction = 0.05, ramp = 0.2 }, { t = 0.4, axle = 4, "
            "friction = 0.08 }",
        ),
        (
            "polach",
            '{ t = 0.4, axle = 3, condition = "wet" }, { t = 0.8, axle = 1, friction '
            '= 0.1, condition = "leaf", ramp = 0.1 }',
        ),
    ],
    ids=["friction-steps", "friction-ramp", "conditions"],
)
def test_event_runs_equal_the_python_loop(monkeypatch, tmp_path, law, events):
    path = tmp_path / "events.toml"
    text = EVENTS_SCENARIO.format(t_end=1.5, events=events, law=law, controller="fuzzy")
    path.write_text(text)
    result, plant = _assert_same_run(monkeypatch, scenario=str(path))
    assert result.status == "ok" and plant.iterations > 0


def _nan_above(speed: float):
    """SHE's law, but a NaN force above the rolling speed ``speed`` [m/s]: a run that
    diverges once the rail disc is that fast."""
    she = SheLaw()

    def law(w, v, n, mu, c):
        f, d = she(w, v, n, mu, c)
        return (math.nan, d) if v > speed else (f, d)

    return law


@needs_kernel
def test_diverging_run_fails_with_the_same_message(monkeypatch):
    # paper-no-control's rail disc (0.3 m/s at the start) passes 0.6 m/s after ~2 s: the
    # law turns NaN, the step's sum is no longer finite, the plant raises SimulationDiverged
    # mid-call; the run records its failure
    result, _ = _assert_same_run(
        monkeypatch, scenario="paper-no-control", t_end=3.0, creep_law=_nan_above(0.6)
    )
    assert result.status == "diverged" and "diverged at t =" in result.message
    assert result.failure is not None


# -- twin plants: the rare paths -------------------------------------------------------------

ATTRS = ("steps", "time", "motor_work", "creep_dissipation", "bearing_dissipation", "command")
ATTRS += ("torque", "creep_force", "_cache", "_law_state", "iterations")


def same(a, b) -> bool:
    """a == b, nested tuples and lists element by element, NaN equal to NaN (a diverging
    run's law values)."""
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _twins(params, **kwargs):
    fast = make_rig_plant(params, **kwargs)
    slow = make_rig_plant(params, **kwargs)
    slow._native = None  # the Python loop, the oracle
    return fast, slow


def _assert_twins_equal(fast, slow):
    for attr in ATTRS:
        assert same(getattr(fast, attr), getattr(slow, attr)), attr
    assert same(fast.snapshot(), slow.snapshot())
    for field in ("qpos", "qvel", "qacc", "qfrc_applied", "ctrl", "sensordata", "time"):
        assert np.array_equal(getattr(fast.data, field), getattr(slow.data, field)), field


def _both(fast, slow, method, *args):
    """The same call on both plants; returns the exceptions they raised (or None each)."""
    out = []
    for p in (fast, slow):
        try:
            getattr(p, method)(*args)
            out.append(None)
        except Exception as exc:  # noqa: BLE001 - compared below
            out.append(exc)
    return out


class Stepper:
    """A deterministic sampler: commands stepping through ``levels`` every ``hold`` calls,
    recording what it was given (the states must be equal too)."""

    def __init__(self, levels, hold=7, kind=tuple):
        self.levels, self.hold, self.kind, self.seen = levels, hold, kind, []

    def __call__(self, t, state):
        self.seen.append((t, state))
        level = self.levels[(len(self.seen) // self.hold) % len(self.levels)]
        return self.kind(level)


@needs_kernel
@pytest.mark.parametrize("motor", ["ideal", "rated"])
def test_twin_plants_through_transitions_events_and_redo(params, motor):
    fast, slow = _twins(params, motor=motor)
    levels = [(9.0, 2.0, 0.0, 7.0), (1.0, 8.0, 3.0, -2.0), (12.0, 12.0, 12.0, 12.0)]
    samplers = (Stepper(levels), Stepper(levels))
    for p in (fast, slow):
        p.reset([150.0, 90.0, 40.0, 0.0], 20.0)
    tq = (3.0, 3.0, 3.0, 3.0)
    for k in range(60):
        if k == 20:
            assert _both(fast, slow, "set_friction", 2, 0.1) == [None, None]
        if k == 35:
            assert _both(fast, slow, "set_law", 3, SheLaw(min_rolling_speed=0.5)) == [None, None]
        every = 1 + k % 3
        for p, s in zip((fast, slow), samplers, strict=True):
            p.advance(p.command if k else tq, 1 + (k * 7) % 23, s, every)
        _assert_twins_equal(fast, slow)
    assert samplers[0].seen == samplers[1].seen
    assert fast.iterations > 0  # the redo path ran


@needs_kernel
def test_rated_envelope_limits_and_equals(params):
    fast, slow = _twins(params, motor="rated")
    for p in (fast, slow):
        p.reset([300.0, 150.0, 0.0, -200.0], 30.0)
        p.advance([8.0, -8.0, 8.0, 8.0], 50)
    _assert_twins_equal(fast, slow)
    assert fast.torque != [8.0, -8.0, 8.0, 8.0]  # above base speed: P / omega


@needs_kernel
def test_sampler_return_kinds_and_held_objects(params):
    # a list, a numpy array or ints from a sampler: the commands and delivered torques are
    # the objects returned (held as the Python loop holds them), the arithmetic the same
    # doubles (the Python loop's numpy scalars elsewhere are the same values)
    for kind in (list, np.array, lambda x: tuple(int(round(v)) for v in x)):
        fast, slow = _twins(params)
        samplers = [Stepper([(2.0, 1.0, 0.0, 5.0), (9.0, 0.0, 1.0, 1.0)], kind=kind) for _ in "ab"]
        for p, s in zip((fast, slow), samplers, strict=True):
            p.reset([90.0] * 4, 12.0)
            p.advance((3, 3.0, np.float64(3.0), 3.0), 25, s, 2)
        for attr in ("command", "torque"):  # the same objects' types (values: below)
            assert str(getattr(fast, attr)) == str(getattr(slow, attr)), attr
        _assert_twins_equal(fast, slow)


@needs_kernel
@pytest.mark.parametrize(
    ("bad", "error"),
    [
        (lambda t, s: (1.0, 2.0, 3.0), ValueError),  # three commands
        (lambda t, s: 1.0, TypeError),  # not iterable
        (lambda t, s: (1.0, 2.0, 3.0, "x"), TypeError),
        (lambda t, s: 1 / 0, ZeroDivisionError),
    ],
)
def test_sampler_errors_propagate_as_in_python(params, bad, error):
    fast, slow = _twins(params)
    for p in (fast, slow):
        p.reset([90.0] * 4, 12.0)
    exc = _both(fast, slow, "advance", [3.0] * 4, 10, bad, 3)
    assert all(isinstance(e, error) for e in exc), exc
    # the plants' bookkeeping did not move; MuJoCo stepped as far as the Python loop's did
    _assert_twins_equal(fast, slow)


def _flaky_law():
    """SHE's law that raises at every 37th call."""
    calls = [0]

    def law(w, v, n, mu, c):
        calls[0] += 1
        if calls[0] % 37 == 0:
            raise RuntimeError("law failed")
        return SheLaw()(w, v, n, mu, c)

    return law


@needs_kernel
def test_law_errors_and_bad_arguments_propagate(params):
    fast, slow = (make_rig_plant(params, creep_law=_flaky_law()) for _ in range(2))
    slow._native = None
    for p in (fast, slow):
        p.reset([90.0] * 4, 12.0)
    exc = _both(fast, slow, "advance", [3.0] * 4, 20)
    assert all(isinstance(e, RuntimeError) for e in exc), exc
    _assert_twins_equal(fast, slow)  # stopped in the same step, bookkeeping untouched
    for args in (([1.0, 2.0], 5), (None, 5), ([1.0, 2.0, 3.0, "a"], 5), ([1.0] * 4, 2.5)):
        exc = _both(fast, slow, "advance", *args)
        assert exc[0] is not None and type(exc[0]) is type(exc[1]), (args, exc)


@needs_kernel
def test_divergence_and_mujoco_warning_messages(params):
    fast, slow = _twins(params, creep_law=_nan_above(0.6))
    for p in (fast, slow):
        p.reset([0.0] * 4, 1.0)
    for _ in range(100):
        exc = _both(fast, slow, "advance", [3.0] * 4, 50)
        if exc[0] is not None:
            break
    assert all(isinstance(e, SimulationDiverged) for e in exc)
    assert str(exc[0]) == str(exc[1]) and exc[0].quantity == exc[1].quantity
    _assert_twins_equal(fast, slow)
    # a MuJoCo warning (bad qvel resets the state): the same report, after the same steps
    fast, slow = _twins(params)
    for p in (fast, slow):
        p.reset([1e12, 0.0, 0.0, 0.0], 0.0)
    exc = _both(fast, slow, "advance", [1.0, 0.0, 0.0, 0.0], 5)
    assert exc[0].quantity == exc[1].quantity == "mjWARN_BADQVEL"
    assert str(exc[0]) == str(exc[1])
    _assert_twins_equal(fast, slow)


@needs_kernel
def test_zero_and_handover_between_loops(params):
    # n = 0 sets the command only; the kernel and the Python loop take turns on one plant
    # (their state lives in the plant) and give what either gives alone
    fast, slow = _twins(params)
    for p in (fast, slow):
        p.reset([90.0] * 4, 12.0)
        p.advance([2.0, 2.0, 2.0, 2.0], 0)
    _assert_twins_equal(fast, slow)
    kernel = fast._native
    for k in range(12):
        fast._native = kernel if k % 2 else None
        fast.advance([3.0 + k, 1.0, 0.0, 2.0], 17)
        slow.advance([3.0 + k, 1.0, 0.0, 2.0], 17)
    _assert_twins_equal(fast, slow)


# -- leaks -----------------------------------------------------------------------------------


def _leak_run(plant, n_calls: int):
    """n_calls record intervals of 10 steps, the sampler every step, commands alternating
    between sliding and adhering levels every 50 ms (transitions: the redo path), friction
    events every 1 s."""
    levels = ((9.0, 2.0, 0.0, 7.0), (1.0, 8.0, 3.0, -2.0))

    def sampler(t, state):
        return levels[int(t * 1000.0) // 50 % 2]

    for k in range(n_calls):
        if k % 100 == 50:
            plant.set_friction(1 + k % 4, 0.1 if k % 200 == 50 else 0.3)
        plant.advance(plant.command, 10, sampler, 1)


@needs_kernel
@pytest.mark.parametrize("motor", ["ideal", "rated"])
def test_no_reference_leak_per_step(params, motor):
    plant = make_rig_plant(params, motor=motor)
    plant.reset([90.0] * 4, 12.0)
    _leak_run(plant, 200)  # warm up: caches, free lists
    law, contacts = plant.law, plant.contacts
    refs = (sys.getrefcount(law), [sys.getrefcount(c) for c in contacts])
    blocks = sys.getallocatedblocks()
    redo0 = plant.iterations
    _leak_run(plant, 2000)  # 20 000 steps: one leaked object a step would be 20 000 blocks
    assert plant.iterations > redo0  # the redo path ran in the measured part
    assert sys.getallocatedblocks() - blocks < 500
    assert (sys.getrefcount(law), [sys.getrefcount(c) for c in contacts]) == refs


def _rss_kib() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


@needs_kernel
@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/statm")
def test_rss_does_not_grow_over_200k_steps(params):
    plant = make_rig_plant(params)  # ideal motor: redo in ~15 % of the steps here
    plant.reset([90.0] * 4, 12.0)
    _leak_run(plant, 2000)
    rss = _rss_kib()
    _leak_run(plant, 20000)  # 200 000 steps
    assert _rss_kib() - rss < 2048  # KiB; a 24-byte object a step would be ~4.7 MiB
