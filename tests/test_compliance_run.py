"""The compliant rig through the run layer and the CLI (issue 12)."""

from __future__ import annotations

import numpy as np
import pytest

from slipmj.api import configure
from slipmj.cli import main
from slipmj.drivetrain import catalogue_overrides
from slipmj.engine import RigPlant
from slipmj.engine.compliant import CompliantRigPlant
from slipmj.run.simulate import make_plant, simulate


def test_plant_choice_follows_the_parameter_set():
    """The paper's scenarios ("rigid" coupling): the rigid RigPlant, unchanged; the shipped
    set's catalogue coupling (the adhesion library), a coupling stiffness or the induction
    motor: the compliant plant."""
    assert isinstance(make_plant(configure("paper-case1", t_end=0.01)), RigPlant)
    assert isinstance(make_plant(configure("drop-axle2", t_end=0.01)), CompliantRigPlant)
    stiff = configure("paper-case1", t_end=0.01, overrides={"coupling.stiffness": 1280.0})
    assert isinstance(make_plant(stiff), CompliantRigPlant)
    assert isinstance(make_plant(configure("drive-torsion", t_end=0.01)), CompliantRigPlant)


def test_compliant_run_records_coupling_torque_and_modes():
    """drive-torsion for 20 ms: series coupling_torque (n x 4) starts at 0 (zero twist) and
    swings around the motor's torque; summary 'modes' is least damped first with the keys
    the issue names."""
    res = simulate(configure("drive-torsion", t_end=0.02))
    s = res.series["coupling_torque"]
    assert s.shape == (len(res.series["t"]), 4)
    assert np.all(s[0] == 0.0)
    motor = res.series["torque"][-1]
    assert np.all(np.abs(s[1:].mean(axis=0) - motor) < 0.5 * np.abs(motor))
    modes = res.summary["modes"]
    assert modes and {"frequency_hz", "damping_ratio", "shape"} <= set(modes[0])
    z = [m["damping_ratio"] for m in modes]
    assert z == sorted(z)


def test_sampler_inside_the_loop_equals_sampling_between_calls():
    """The controller seam: a sampler called by the compliant loop every 3 steps gives the
    same trajectory, to the bit, as advancing 3 steps at a time and sampling in between
    (what the run loop did before); the sampler sees the encoder speeds and delivered torque."""
    from slipmj.plant import SampleState

    def sampler(t, state: SampleState):
        return [1.0 + 0.01 * state.omega_wheel[i] - 0.001 * state.torque[i] for i in range(4)]

    plants = [make_plant(configure("drop-axle2", t_end=0.1)) for _ in range(2)]
    for pl in plants:
        pl.reset([90.0] * 4, 12.0)
    plants[0].advance([3.0] * 4, 300, sampler, 3)
    b, torque = plants[1], [3.0] * 4
    for _ in range(100):
        b.advance(torque, 3)
        om, o5 = b.measured_speeds()
        torque = sampler(b.time, SampleState(om, o5, tuple(b.torque)))
    assert plants[0].snapshot() == b.snapshot()


def test_modes_command_prints_and_rejects_bad_input(capsys):
    assert main(["modes", "drive-torsion", "--t-end", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "least damped first" in out and "rotor_1" in out
    assert main(["modes", "drive-torsion", "--set", "coupling.damping=-1"]) == 2
    err = capsys.readouterr().err
    assert "coupling.damping" in err and "Traceback" not in err


def test_induction_motor_refused_on_the_reference_model(capsys):
    code = main(["simulate", "drive-torsion", "--model", "reference", "--t-end", "0.01"])
    assert code == 2
    assert "induction" in capsys.readouterr().err


# 2 x 200 s runs (~1-4 min): in CI's slow step
@pytest.mark.slow
def test_default_coupling_keeps_the_paper_answer():
    """paper-no-control, 200 s: the default catalogue coupling (ROTEX 19) within 0.5 % of the
    rigid rig (issue 12's acceptance); measured 1.4e-10 (docs/compliant-rig.md)."""
    rigid = simulate(configure("paper-no-control"))
    base = configure("paper-no-control")
    comp = simulate(configure("paper-no-control", overrides=catalogue_overrides(base.params)))
    w_r, w_c = rigid.series["omega_rail"][-1], comp.series["omega_rail"][-1]
    assert abs(w_c / w_r - 1.0) < 5e-3
    assert np.allclose(comp.series["omega_wheel"][-1], rigid.series["omega_wheel"][-1], rtol=5e-3)


# 2 x 90 s closed-loop runs (~1-2 min): in CI's slow step
@pytest.mark.slow
def test_adhesion_drop_on_the_compliant_rig_stays_close_to_the_rigid_one():
    """drop-axle2 (shipped compliant, the catalogue coupling) against the same scenario with
    the rigid drive train, 90 s: final speeds within 1e-3 (measured 6e-5: the `fuzzy`
    controller's observer sees the coupling's ringing, docs/compliant-rig.md), and the run's
    series has the coupling torque."""
    rigid = simulate(
        configure("drop-axle2", overrides={"coupling.stiffness": "rigid"}), visual=False
    )
    comp = simulate(configure("drop-axle2"), visual=False)
    assert "coupling_torque" in comp.series and "coupling_torque" not in rigid.series
    w_r, w_c = rigid.series["omega_wheel"][-1], comp.series["omega_wheel"][-1]
    assert np.allclose(w_c, w_r, rtol=1e-3)
    assert comp.summary.status == "ok" and rigid.summary.status == "ok"
