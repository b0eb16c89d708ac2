"""Batched reference runs (slipmj.reference.batch) equal their single runs (slipmj.run.simulate)."""

from dataclasses import replace

import pytest
from batch_equality import assert_same

from slipmj.reference.batch import ReferenceBatch, reference_batch_key, simulate_reference_batch
from slipmj.run import resolve_run, simulate
from slipmj.run.simulate import make_plant, make_run_controller
from slipmj.scenarios.model import FrictionEvent

T_END = 1.0  # [s]: the start transient from 50 % creepage (half steps) and control


def test_mechanisms_parameters_and_events_equal_single_runs():
    # every mechanism and both selections in one batch, per-run friction, load and radius,
    # a step event and a ramped one (its steps), initial speeds
    runs = [
        ("none", None, {}),
        ("vehicle", "least-slip", {"contact.friction": 0.15}),
        ("bogie", "largest-slip", {"axles.2.normal_load": 380.0}),
        ("axle", None, {"axles.3.wheel_radius": 0.056}),
        ("bogie", "least-slip", {"contact.friction": 0.25}),
    ]
    configs = [
        resolve_run(
            "paper-case1", model="reference", t_end=T_END, control=m, selection=s, set_overrides=o
        )
        for m, s, o in runs
    ]
    step = (FrictionEvent(t=0.3, axle=2, friction=0.1),)
    ramp = (FrictionEvent(t=0.2, axle=4, friction=0.12, ramp=0.3),)
    for b, ev in ((1, step), (3, ramp)):
        configs[b] = replace(configs[b], scenario=replace(configs[b].scenario, events=ev))
    assert len({reference_batch_key(c) for c in configs}) == 1
    for config, result in zip(configs, simulate_reference_batch(configs), strict=True):
        assert_same(simulate(config, visual=False), result)


@pytest.mark.parametrize(
    ("scenario", "kwargs"),
    [
        ("paper-case3", {"control": "bogie", "motor": "rated"}),  # the motor envelope
        ("paper-case1", {"creep_law": "polach"}),  # falling branch, slip-target schedule
    ],
)
def test_motor_and_law_equal_single_runs(scenario, kwargs):
    configs = [
        resolve_run(scenario, model="reference", t_end=T_END, **kwargs),
        resolve_run(
            scenario,
            model="reference",
            t_end=T_END,
            set_overrides={"axles.1.friction": 0.2},
            **kwargs,
        ),
    ]
    for config, result in zip(configs, simulate_reference_batch(configs), strict=True):
        assert_same(simulate(config, visual=False), result)


def test_the_half_steps_are_exercised():
    # the equality above covers the redo path only if some step crossed the adhesion peak
    c = resolve_run("paper-case1", model="reference", t_end=0.5)
    plants = [make_plant(c)]
    plants[0].reset(c.scenario.omega_wheel, c.scenario.omega_rail)
    run = ReferenceBatch([c], plants, [make_run_controller(c)], telemetry=False)
    run.run()
    assert run.substeps[0] > 0


def test_what_cannot_share_a_reference_batch():
    assert reference_batch_key(resolve_run("paper-case1", t_end=1.0)) is None  # the rig
    fuzzy = resolve_run("paper-case1", model="reference", t_end=1.0, controller="fuzzy")
    assert reference_batch_key(fuzzy) is None  # no vectorised form: one by one
    user = resolve_run("paper-case1", model="reference", t_end=1.0, creep_law=lambda *x: (0.0, 0.0))
    assert reference_batch_key(user) is None
    a = resolve_run("paper-case1", model="reference", t_end=1.0)
    with pytest.raises(ValueError, match="cannot share"):
        simulate_reference_batch([a, resolve_run("paper-case1", model="reference", t_end=2.0)])


def test_braking_and_conditions_stay_off_the_reference_batch():
    # a brake demand (wheel-slide protection) and condition events (a law per axle) have no
    # vectorised form here: those runs go the per-simulation way
    for name, controller in (("braking-wsp", "fuzzy"), ("ramp-wet", "paper-fuzzy")):
        cfg = resolve_run(name, model="reference", controller=controller, t_end=1.0)
        assert reference_batch_key(cfg) is None
    # ramp-wet's only obstacle is its condition events (it uses the paper's controller)
    ramp = resolve_run("ramp-wet", model="reference", controller="paper-fuzzy", t_end=1.0)
    plain = replace(ramp, scenario=replace(ramp.scenario, conditions=()))
    assert reference_batch_key(plain) is not None
    control = resolve_run("drop-axle2", model="reference", controller="paper-fuzzy", t_end=1.0)
    assert reference_batch_key(control) is not None
