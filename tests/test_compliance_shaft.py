"""The elastic large shaft of the compliant rig (issue 12 item 1, ``shaft.torsion``)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from slipmj.drivetrain.shaft import chain_frequencies, segment_stiffnesses
from slipmj.engine.compliant import make_compliant_plant
from slipmj.mjcf.compliance import node_inertias, spin_inertias
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml

STEADY = ([120.0] * 4, 24.0)
"""paper-no-control's steady state: c Omega = (R/r) T at 1 N*m on disc 1 [rad/s]."""


def _params(**over):
    path = parameter_set_path("molatefi2020")
    return parse_parameter_set(read_toml(path), where=str(path), overrides=over, path=path)


@pytest.mark.parametrize("integrator", ["Euler", "implicit", "implicitfast"])
def test_mujoco_joint_stiffness_is_explicit(integrator):
    """Why the plant applies the shaft's springs itself: a hinge with MuJoCo joint stiffness
    k on inertia J stays bounded at w dt = 1.9 and blows up at w dt = 2.1 (w = sqrt(k/J)) in
    every integrator MuJoCo 4 offers for this -- the explicit spring's limit w dt < 2
    (analytic: symplectic Euler's amplification matrix has |lambda| = 1 only for w dt <= 2).
    Only damping is implicit there."""
    k, j = 1e4, 1.0
    for wdt, stable in ((1.9, True), (2.1, False)):
        xml = (
            f'<mujoco><option timestep="{wdt / 100.0}" integrator="{integrator}"/>'
            f'<worldbody><body><joint type="hinge" stiffness="{k}" armature="{j}"/>'
            '<geom type="sphere" size="0.01" mass="1e-9"/></body></worldbody></mujoco>'
        )
        m = mujoco.MjModel.from_xml_string(xml)
        d = mujoco.MjData(m)
        d.qpos[0] = 1e-3
        for _ in range(400):
            mujoco.mj_step(m, d)
        blew_up = d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > 0 or abs(d.qpos[0]) > 1.0
        assert blew_up != stable, (integrator, wdt)


def _elastic(dt=1e-3, **over):
    p = _params(**{"shaft.torsion": "elastic", "coupling.stiffness": "rigid", **over})
    return make_compliant_plant(p, dt=dt)


@pytest.mark.parametrize("dt", [1e-3, 1e-4])
def test_static_twist_carries_the_torque(dt):
    """paper-no-control's steady state: disc 1 takes R F1 from its contact, each journal
    (nodes 1 and 4) the bearing torque c/2 Omega, so every segment carries
    S = R F1 - c/2 Omega1 (nodes 2, 3 roll free) and twists by psi = -S / (G J / L).
    Within 1 %: the residual is the nodes' inertia torque J dOmega/dt (< 0.1 % here). At
    dt = 1 ms the shaft's modes have w dt = 7-18, far past an explicit spring's limit of 2:
    the implicit segments stay stable and give the same twist."""
    pl = _elastic(dt)
    pl.reset(*STEADY)
    pl.advance([1.0, 0.0, 0.0, 0.0], int(round(0.3 / dt)))
    k = segment_stiffnesses(pl.params)
    c = pl.params.shaft.damping
    omega1 = float(pl.data.qvel[pl.crig.rail_dofs[0]])
    s = pl.big_r[0] * pl.creep_force[0] - 0.5 * c * omega1
    assert s == pytest.approx(2.5, rel=0.01)  # c Omega / 2 at the steady state
    for psi, kj in zip(pl.shaft_twists(), k, strict=True):
        assert psi == pytest.approx(-s / kj, rel=0.01)


def test_shaft_modes_against_the_chain_closed_form():
    """Free-free chain of the node inertias, each with its small disc's inertia reflected,
    (R/r)^2 J_w (in adhesion the creep damper r^2 dF/dw >> J_w w locks the wheel to its
    node; rigid couplings), on the segments G J / L: its three modes against the plant's
    modes (linearised by the plant at h = 0.1 / w_max although it runs at 1 ms). Measured
    +0.26, +0.68, +0.93 % (1114 / 2068 / 2708 Hz): the lock is not perfect and loosens with
    frequency (J_w w against r^2 dF/dw, on an 8 % share of the inertia); tolerance 2 %."""
    pl = _elastic()
    pl.reset(*STEADY)
    pl.advance([1.0, 0.0, 0.0, 0.0], 300)
    j_rot, j_disc, _ = spin_inertias(pl.crig)
    a = pl.params.axles[0]
    refl = (a.rail_radius / a.wheel_radius) ** 2 * (j_rot + j_disc)
    expected = chain_frequencies(node_inertias(pl.crig) + refl, segment_stiffnesses(pl.params))
    shaft = sorted(m.frequency_hz for m in pl.modes() if m.frequency_hz > 500.0)[:3]
    assert pl.dt == 1e-3  # restored after the finer linearisation
    assert np.allclose(shaft, expected[1:], rtol=0.02), (shaft, expected)


def test_elastic_shaft_changes_no_result_here():
    """2 s of sec. 5's start (1 N*m on disc 1) with the shaft elastic and rigid: the speeds
    agree to 1e-7 (the twist is ~1e-8 rad; measured ~1e-10)."""
    runs = []
    for torsion in ("rigid", "elastic"):
        pl = make_compliant_plant(_params(**{"shaft.torsion": torsion}))
        pl.reset([0.0] * 4, 1.0)
        pl.advance([1.0, 0.0, 0.0, 0.0], 2000)
        w, o5 = pl.measured_speeds()
        runs.append(np.array([*w, o5]))
    assert np.allclose(runs[1], runs[0], rtol=1e-7, atol=0.0)


def test_bad_torsion_value_is_one_line():
    from slipmj.errors import InputError

    with pytest.raises(InputError, match="shaft.torsion.*rigid, elastic"):
        _params(**{"shaft.torsion": "soft"})


def test_elastic_loop_samples_the_controller_like_the_rigid_one():
    """The elastic loop's controller seam: sampled inside the loop every 2 steps equals
    advancing 2 steps at a time with the sampler called in between, to the bit."""
    from slipmj.plant import SampleState

    def sampler(t, state: SampleState):
        return [0.5 + 0.001 * state.omega_wheel[i] + 0.01 * state.omega_rail for i in range(4)]

    a, b = _elastic(), _elastic()
    for pl in (a, b):
        pl.reset([20.0] * 4, 4.0)
    a.advance([0.5] * 4, 200, sampler, 2)
    torque = [0.5] * 4
    for _ in range(100):
        b.advance(torque, 2)
        om, o5 = b.measured_speeds()
        torque = sampler(b.time, SampleState(om, o5, tuple(b.torque)))
    assert a.snapshot() == b.snapshot()
