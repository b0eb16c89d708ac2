"""Batched runs (slipmj.engine.batch) equal their single runs (slipmj.run.simulate)."""

from dataclasses import replace

import numpy as np
import pytest
from batch_equality import assert_same

from slipmj.engine.batch import batch_key, can_batch, simulate_batch
from slipmj.run import resolve_run, simulate
from slipmj.scenarios.model import FrictionEvent

T_END = 1.5  # [s]: the start transient (re-adhesion from 50 % creepage, redo steps) and control


def test_batch_of_per_simulation_parameters_equals_single_runs():
    # friction, normal load and radius per simulation (radius and load: other compiled models
    # in one batch), initial speeds, and a friction event in one of them
    overrides = [
        {},
        {"axles.2.friction": 0.2},
        {"axles.3.wheel_radius": 0.056, "axles.1.normal_load": 380.0},
    ]
    configs = [resolve_run("paper-case1", t_end=T_END, set_overrides=o) for o in overrides]
    ev = (FrictionEvent(t=0.5, axle=4, friction=0.15),)
    configs[1] = replace(configs[1], scenario=replace(configs[1].scenario, events=ev))
    assert can_batch(configs)
    batched = simulate_batch(configs, nthread=2)
    for config, result in zip(configs, batched, strict=True):
        assert_same(simulate(config, visual=False), result)


@pytest.mark.parametrize(
    ("scenario", "kwargs"),
    [
        ("paper-case3", {"control": "bogie", "motor": "rated"}),
        ("paper-case2", {"control": "vehicle", "selection": "largest-slip"}),
        ("paper-case1", {"creep_law": "polach"}),  # slip-target schedule (peak moves)
        ("paper-no-control", {}),
    ],
)
def test_modes_motors_and_laws_equal_single_runs(scenario, kwargs):
    configs = [
        resolve_run(scenario, t_end=T_END, **kwargs),
        resolve_run(scenario, t_end=T_END, set_overrides={"axles.1.friction": 0.25}, **kwargs),
    ]
    batched = simulate_batch(configs, nthread=1)
    for config, result in zip(configs, batched, strict=True):
        assert_same(simulate(config, visual=False), result)


def test_mechanisms_mixed_in_one_batch_equal_single_runs():
    configs = [
        resolve_run("paper-case3", t_end=1.0, control=mode, selection=sel)
        for mode, sel in (
            ("none", None),
            ("axle", None),
            ("bogie", "largest-slip"),
            ("vehicle", "least-slip"),
            ("bogie", "least-slip"),
        )
    ]
    assert can_batch(configs)
    for config, result in zip(configs, simulate_batch(configs, nthread=2), strict=True):
        assert_same(simulate(config, visual=False), result)


def test_what_cannot_share_a_batch():
    a = resolve_run("paper-case1", t_end=1.0)
    assert batch_key(resolve_run("paper-case1", model="reference", t_end=1.0)) is None
    assert batch_key(resolve_run("paper-case1", t_end=1.0, creep_law=lambda *x: (0.0, 0.0))) is None
    assert not can_batch([a, resolve_run("paper-case1", t_end=1.0, motor="rated")])
    with pytest.raises(ValueError, match="cannot share"):
        simulate_batch([a, resolve_run("paper-case1", t_end=2.0)])


def test_vectorised_slip_target_schedule_equals_the_scalar_lookup():
    from slipmj.control.controller_settings import interp_clamped, slip_schedule
    from slipmj.engine.batch_control import VectorSchedule

    rng = np.random.default_rng(3)
    tables = []
    for n in (2, 5, 24):  # rows of different lengths share one padded table
        v = np.sort(rng.uniform(0.05, 30.0, n))
        tables.append(
            slip_schedule([(v * (1 + 0.1 * i), rng.uniform(1e-3, 5e-3, n)) for i in range(4)])
        )
    schedules = [tables[0], None, tables[1], tables[2]]
    sched = VectorSchedule(schedules)
    speeds = rng.uniform(0.0, 40.0, (3, 4))
    speeds[0, 0] = tables[0][0][0][1]  # exactly on a node
    speeds[1, 1] = 0.01  # below the first speed, above the last: clamped
    speeds[2, 2] = 1e3
    got = sched(speeds)
    for row, b in enumerate(sched.sims):
        for i in range(4):
            # the same bisection interval and arithmetic: equal to the last bit
            assert got[row, i] == interp_clamped(speeds[row, i], *schedules[b][i])
