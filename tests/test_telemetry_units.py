"""Every recorded series has a unit: the controllers state their telemetry's
(``telemetry_units``, slipmj.control.traction); a user's controller that states none gets ""."""

import pytest

import slipmj
from slipmj.control.traction import telemetry_units


@pytest.mark.parametrize("controller", ["paper-fuzzy", "fuzzy", "pi", "peak-seeking", "none"])
def test_shipped_controllers_state_every_telemetry_unit(controller):
    r = slipmj.simulate("paper-case1", model="reference", t_end=0.02, controller=controller)
    missing = [k for k, u in r.series.units.items() if not u]
    assert missing == []


def test_a_brake_adds_its_demand_in_newton_metres():
    r = slipmj.simulate("braking-wsp", model="reference", t_end=0.02)
    assert r.series.units["control_torque_demand"] == "N·m"
    assert all(r.series.units.values())


def test_units_by_name_then_by_quantity_else_none():
    class Mine:
        telemetry_names = ("gain_1", "gain_2", "odd", "mode")
        telemetry_units = {"gain": "N·m/s", "mode": "1"}

    assert telemetry_units(Mine()) == {"gain_1": "N·m/s", "gain_2": "N·m/s", "odd": "", "mode": "1"}

    class Silent:
        telemetry_names = ("x_1",)

    assert telemetry_units(Silent()) == {"x_1": ""}


def test_batched_runs_carry_the_same_units_as_single_runs():
    from slipmj.engine.batch import simulate_batch
    from slipmj.reference.batch import simulate_reference_batch
    from slipmj.run import resolve_run, simulate

    for model, batch in (("rig", simulate_batch), ("reference", simulate_reference_batch)):
        cfgs = [
            resolve_run("paper-case1", model=model, t_end=0.02, control=m)
            for m in ("axle", "bogie", "vehicle", "axle")
        ]
        single = simulate(cfgs[0])
        for r in batch(cfgs):
            assert r.series.units == single.series.units
