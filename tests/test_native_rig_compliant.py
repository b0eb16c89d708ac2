"""The compliant rig's C step loop (slipmj/csrc/compliant.c) equals its Python loop bit for bit.

As tests/test_native_rig.py for the rigid rig: the oracle is
slipmj.engine.compliant_loop.run_steps (``SLIPMJ_NATIVE=off``, or a plant whose ``_native``
is None), and every series, summary number, energy total, redo count, mode and error message
must be equal. The library scenarios run on this plant by default (the catalogue coupling);
the options that add per-step Python (induction motor, bearing friction, position-set screws
and runout) are each run once. The elastic shaft keeps its Python loop (no kernel).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
from test_native_rig import (
    EVENTS_SCENARIO,
    Stepper,
    _assert_same_run,
    _both,
    _leak_run,
    _nan_above,
    same,
)

from slipmj import native
from slipmj.engine.compliant import make_compliant_plant
from slipmj.errors import SimulationDiverged
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml

KERNEL = native.kernel("compliant")
needs_kernel = pytest.mark.skipif(
    KERNEL is None, reason="compliant kernel not built or SLIPMJ_NATIVE=off: nothing to compare"
)

CATALOGUE = {}  # the parameter set's default: the catalogue flexible coupling (KTR ROTEX 19)
STIFF = {"coupling.stiffness": 1280.0, "coupling.damping": 0.005}  # drive-torsion's coupling
FRICTION = {"bearing.lubricant_viscosity": 100.0}  # Palmgren bearing friction, a callable
SCREWS = {"screw.mode": "position", "screw.stiffness": 2.0e6, "axles.1.wheel_runout": 2e-5}


def _params(overrides: dict):
    path = parameter_set_path("molatefi2020")
    return parse_parameter_set(read_toml(path), where=str(path), overrides=overrides, path=path)


@pytest.mark.skipif(not native.enabled(), reason="SLIPMJ_NATIVE=off: the Python loops")
def test_compliant_kernel_is_built_and_the_plant_takes_it():
    assert KERNEL is not None, native.status()
    assert make_compliant_plant(_params(CATALOGUE))._native is not None
    elastic = make_compliant_plant(_params({"shaft.torsion": "elastic"}))
    assert elastic._native is None  # its own Python loop (compliant_shaft.py)


# -- whole runs ------------------------------------------------------------------------------


@needs_kernel
@pytest.mark.parametrize(
    "args",
    [
        dict(scenario="drop-axle2", t_end=2.0),  # fuzzy controller, per axle
        dict(scenario="drop-axle2", t_end=2.0, control="bogie", motor="rated"),
        dict(scenario="paper-case1", t_end=2.0, set_overrides=STIFF),  # paper-fuzzy
        dict(scenario="paper-case1", t_end=2.0, control="vehicle", set_overrides=FRICTION),
        dict(scenario="paper-no-control", t_end=2.0, set_overrides=SCREWS),
        dict(scenario="drive-torsion", t_end=1.0),  # induction motors, falling branch
        dict(scenario="braking-wsp", t_end=2.0),  # wheel-slide protection sampler
        dict(scenario="leaf-contamination", t_end=1.0),  # Polach
    ],
    ids=lambda a: "-".join(str(v) for v in a.values() if not isinstance(v, dict)),
)
def test_runs_equal_the_python_loop(monkeypatch, args):
    result, plant = _assert_same_run(monkeypatch, **args)
    assert "coupling_torque" in result.series  # it ran on the compliant plant
    for attr in ("coupling_dissipation", "motor_state", "coupling_torque"):
        assert getattr(plant, attr) is not None


@needs_kernel
@pytest.mark.parametrize(
    ("law", "events"),
    [
        (
            "she",
            "{ t = 0.3, axle = 2, friction = 0.1 }, { t = 0.6, axle = 1, friction = 0.05, "
            "ramp = 0.2 }",
        ),
        (
            "polach",
            '{ t = 0.4, axle = 3, condition = "wet" }, { t = 0.8, axle = 1, friction '
            '= 0.1, condition = "leaf", ramp = 0.1 }',
        ),
    ],
    ids=["friction", "conditions"],
)
def test_event_runs_equal_the_python_loop(monkeypatch, tmp_path, law, events):
    # the events scenario without its rigid override: the catalogue coupling, this plant
    text = EVENTS_SCENARIO.format(t_end=1.2, events=events, law=law, controller="fuzzy")
    path = tmp_path / "events.toml"
    path.write_text(text.replace('"coupling.stiffness" = "rigid"', ""))
    result, plant = _assert_same_run(monkeypatch, scenario=str(path))
    assert result.status == "ok" and "coupling_torque" in result.series
    assert plant.iterations > 0  # the redo path ran


@needs_kernel
def test_diverging_run_fails_with_the_same_message(monkeypatch):
    result, _ = _assert_same_run(
        monkeypatch,
        scenario="paper-no-control",
        t_end=3.0,
        creep_law=_nan_above(0.6),
        set_overrides=STIFF,
    )
    assert result.status == "diverged" and "diverged at t =" in result.message


# -- twin plants -----------------------------------------------------------------------------

ATTRS = ("steps", "time", "motor_work", "creep_dissipation", "bearing_dissipation", "command")
ATTRS += ("torque", "creep_force", "_cache", "_law_state", "iterations", "coupling_torque")
ATTRS += ("coupling_dissipation", "motor_state", "_cmd")


def _twins(overrides: dict, **kwargs):
    p = _params(overrides)
    fast, slow = make_compliant_plant(p, **kwargs), make_compliant_plant(p, **kwargs)
    slow._native = None  # the Python loop, the oracle
    return fast, slow


def _assert_twins_equal(fast, slow):
    for attr in ATTRS:
        assert same(getattr(fast, attr), getattr(slow, attr)), attr
    assert same(fast.snapshot(), slow.snapshot())
    for field in ("qpos", "qvel", "qacc", "qfrc_applied", "ctrl", "sensordata", "time"):
        assert np.array_equal(getattr(fast.data, field), getattr(slow.data, field)), field


@needs_kernel
@pytest.mark.parametrize(
    ("overrides", "motor"),
    [
        (CATALOGUE, "ideal"),
        (STIFF, "rated"),
        (FRICTION, "ideal"),
        (SCREWS, "ideal"),
        (STIFF, "induction"),
    ],
    ids=["catalogue", "stiff-rated", "bearing-friction", "screws-runout", "induction"],
)
def test_twin_plants_through_transitions_events_and_modes(overrides, motor):
    fast, slow = _twins(overrides, motor=motor)
    levels = [(9.0, 2.0, 0.0, 7.0), (1.0, 8.0, 3.0, -2.0), (12.0, 12.0, 12.0, 12.0)]
    samplers = (Stepper(levels), Stepper(levels))
    for p in (fast, slow):
        p.reset([150.0, 90.0, 40.0, 0.0], 20.0)
    for k in range(40):
        if k == 15:
            assert _both(fast, slow, "set_friction", 2, 0.1) == [None, None]
        for p, s in zip((fast, slow), samplers, strict=True):
            p.advance(p.command if k else (3.0,) * 4, 1 + (k * 7) % 23, s, 1 + k % 3)
        _assert_twins_equal(fast, slow)
    assert samplers[0].seen == samplers[1].seen
    if motor != "induction":
        assert fast.iterations > 0  # the redo path ran
    # the modes: central differences of one advance() step about the state
    ma, mb = fast.modes(), slow.modes()
    assert [m.to_dict() for m in ma] == [m.to_dict() for m in mb]
    _assert_twins_equal(fast, slow)


@needs_kernel
@pytest.mark.parametrize(
    ("bad", "error"),
    [
        (lambda t, s: (1.0, 2.0, 3.0), ValueError),
        (lambda t, s: None, TypeError),
        (lambda t, s: (1.0, 2.0, 3.0, "x"), TypeError),  # the envelope compares "x" with floats
    ],
)
def test_sampler_errors_propagate_as_in_python(bad, error):
    fast, slow = _twins(CATALOGUE)
    for p in (fast, slow):
        p.reset([90.0] * 4, 12.0)
    exc = _both(fast, slow, "advance", [3.0] * 4, 10, bad, 3)
    assert all(isinstance(e, error) for e in exc), exc
    _assert_twins_equal(fast, slow)


@needs_kernel
def test_divergence_and_mujoco_warning_messages():
    fast, slow = _twins(STIFF, creep_law=_nan_above(0.6))
    for p in (fast, slow):
        p.reset([0.0] * 4, 1.0)
    for _ in range(100):
        exc = _both(fast, slow, "advance", [3.0] * 4, 50)
        if exc[0] is not None:
            break
    assert all(isinstance(e, SimulationDiverged) for e in exc)
    assert str(exc[0]) == str(exc[1])
    _assert_twins_equal(fast, slow)
    fast, slow = _twins(CATALOGUE)
    for p in (fast, slow):
        p.reset([1e12, 0.0, 0.0, 0.0], 0.0)
    exc = _both(fast, slow, "advance", [1.0, 0.0, 0.0, 0.0], 5)
    assert exc[0].quantity == exc[1].quantity == "mjWARN_BADQVEL"
    assert str(exc[0]) == str(exc[1])


@needs_kernel
@pytest.mark.parametrize(
    ("overrides", "motor"),
    [(CATALOGUE, "ideal"), (FRICTION, "rated"), (STIFF, "induction")],
    ids=["catalogue-ideal", "friction-rated", "induction"],
)
def test_no_reference_leak_per_step(overrides, motor):
    plant = make_compliant_plant(_params(overrides), motor=motor)
    plant.reset([90.0] * 4, 12.0)
    _leak_run(plant, 200)
    refs = (sys.getrefcount(plant.law), [sys.getrefcount(c) for c in plant.contacts])
    blocks = sys.getallocatedblocks()
    redo0 = plant.iterations
    _leak_run(plant, 2000)  # 20 000 steps
    assert plant.iterations > redo0 or motor == "induction"  # (its torque ignores commands)
    assert sys.getallocatedblocks() - blocks < 500
    assert (sys.getrefcount(plant.law), [sys.getrefcount(c) for c in plant.contacts]) == refs
