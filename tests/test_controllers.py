"""The controller seam (sensors, actuator, protocol, sampler) and the shipped controllers,
on short reference-model runs. Expectations come from the sensor and actuator models'
closed forms or from the runs' own series (never from the controllers' telemetry)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slipmj.control.sampler import CONTROLLER_NAMES, build_controller, load_user_controller
from slipmj.control.signals import Actuator, Encoders, EncoderSpec
from slipmj.errors import InputError
from slipmj.motor import MotorEnvelope
from slipmj.run import resolve_run, simulate
from slipmj.run.metrics import available_force, friction_steps

TS = 1e-3


def test_m_method_quantises_to_one_count_per_sample():
    # M method: counts/Ts, so each reading is a whole number of counts (2 pi / 8192 rad)
    # over Ts, and the mean over many samples is exact (the angle is).
    enc = Encoders(EncoderSpec(method="M"), TS)
    w = 123.456
    enc.reset([w] * 5)
    step = 2 * math.pi / 8192 / TS
    got = np.array([enc.read([w] * 5)[0] for _ in range(2000)])
    counts = got / step
    assert np.allclose(counts, np.round(counts), atol=1e-9)
    assert np.abs(got - w).max() <= step + 1e-9
    assert abs(got.mean() - w) < step / 2000 * 2  # angle error <= 1 count over the run


def test_mt_method_error_bounded_by_timer_resolution():
    # M/T: angle between edges (exact) over time between edges (1 us clock): relative error
    # <= 2 x 1 us / (time between the edges ~ Ts) at constant speed.
    enc = Encoders(EncoderSpec(), TS)
    w = 40.0
    enc.reset([w] * 5)
    got = np.array([enc.read([w] * 5)[4] for _ in range(500)])[5:]
    assert np.abs(got / w - 1).max() <= 2 * 1e-6 / (TS * 0.9)


def test_encoder_delay_and_noise():
    enc = Encoders(EncoderSpec(pulses_per_rev=0, delay_samples=3), TS)
    enc.reset([0.0] * 5)
    out = [enc.read([float(k)] * 5)[0] for k in range(1, 8)]
    assert out[3:] == [1.0, 2.0, 3.0, 4.0]  # three samples late
    noisy = Encoders(EncoderSpec(pulses_per_rev=0, noise=0.5, seed=3), TS)
    noisy.reset([10.0] * 5)
    x = np.array([noisy.read([10.0] * 5)[1] for _ in range(4000)])
    assert abs(x.std() - 0.5) < 0.05  # sample std of 4000 Gaussian draws: +-3 %
    with pytest.raises(InputError, match="pulses_per_rev"):
        EncoderSpec(pulses_per_rev=-1)


def test_actuator_rise_time_and_envelope():
    # first-order lag with tau = rise / ln 9: after n samples 1 - exp(-n Ts / tau) of a step
    env = MotorEnvelope(enabled=True, rated_torque=4.1, rated_power=750.0, max_speed=188.5)
    act = Actuator(env, TS, 0.005)
    act.reset([0.0] * 4)
    out = [act.apply([2.0] * 4, [10.0] * 4)[0] for _ in range(5)]
    assert out[-1] == pytest.approx(2.0 * (1 - math.exp(-5 * TS * math.log(9) / 0.005)))
    # 10-90 % in the rise time = tau ln 9: from 0, 1 - 1/9 of the step after it
    assert out[-1] == pytest.approx(2.0 * 8 / 9, rel=1e-9)
    for _ in range(50):
        x = act.apply([9.0] * 4, [100.0] * 4)
    assert x[0] == pytest.approx(min(4.1, 750.0 / 100.0))  # the envelope caps it
    assert act.available([100.0] * 4)[0] == pytest.approx(4.1)


def test_ramped_event_becomes_steps(tmp_path):
    p = tmp_path / "ramp.toml"
    p.write_text(
        "[scenario]\nt_end = 5.0\n[initial]\nomega_wheel = [60.0, 60.0, 60.0, 60.0]\n"
        "omega_rail = 12.0\ntorque = [1.0, 1.0, 1.0, 1.0]\n"
        "[[events]]\nt = 1.0\naxle = 2\nfriction = 0.1\nramp = 1.0\n"
    )
    cfg = resolve_run(p, model="reference")
    steps = friction_steps(cfg)
    assert steps[0][0] == pytest.approx(1.02) and steps[-1] == (2.0, 2, 0.1)
    mu = [s[2] for s in steps]
    assert mu == sorted(mu, reverse=True) and len(steps) == 50  # 1 s / 20 ms
    assert mu[24] == pytest.approx(0.3 - 0.2 * 25 / 50)  # linear from 0.3


def test_available_force_is_mu_n_for_she(params):
    # SHE saturates at mu N (eq 49): the available force is exactly mu N at any speed
    cfg = resolve_run("drop-axle2", model="reference")
    t = np.array([0.0, 29.0, 31.0, 61.0])
    load = np.full((4, 4), params.axles[0].normal_load)
    f = available_force(cfg, t, np.array([12.0, 400.0, 420.0, 600.0]), load)
    n = params.axles[0].normal_load
    assert f[:, 0] == pytest.approx([0.3 * n] * 4, rel=1e-6)
    assert f[:, 1] == pytest.approx([0.3 * n, 0.3 * n, 0.15 * n, 0.3 * n], rel=1e-6)


def test_controller_names_and_bad_specs():
    assert set(CONTROLLER_NAMES) == {"fuzzy", "pi", "peak-seeking", "paper-fuzzy", "none"}
    with pytest.raises(InputError, match="--controller"):
        load_user_controller("no_such_module_xyz:Thing")
    with pytest.raises(InputError, match="--controller"):
        resolve_run("paper-case1", model="reference", controller="nonsense")
    with pytest.raises(InputError, match="kp_typo"):
        build_controller("pi", {"kp_typo": 1.0})


def _run(scenario, controller, t_end, **kw):
    cfg = resolve_run(scenario, model="reference", controller=controller, t_end=t_end, **kw)
    return simulate(cfg)


@pytest.mark.parametrize("name", ["fuzzy", "pi", "peak-seeking"])
def test_shipped_controllers_take_the_paper_start(name):
    # From 50 % creepage at 3 N m every controller re-adheres and drives harder than the
    # start torque held would
    r = _run("paper-case1", name, 5.0)
    assert r.status == "ok"
    s = r.series
    assert (np.abs(s["creepage"][-50:]) < 0.01).all()  # in adhesion at the end
    assert s["torque"][-1].min() > 3.0  # and pulling more than it started with
    # holding 3 N m would use (3 / r) / (mu N) = 50 / 125 = 0.4 of the available force
    assert r.summary["adhesion"]["utilisation_mean"] > 1.1 * 0.4


def test_user_controller_from_examples():
    r = _run("paper-case1", "examples.user_controller:SlipVelocityLimiter", 3.0)
    assert r.status == "ok" and "control_slip_velocity_1" in r.series
    from examples.user_controller import SlipVelocityLimiter

    r2 = _run("paper-case1", SlipVelocityLimiter(ramp=1.0), 3.0)
    assert r2.summary["scenario"] == "paper-case1"
    # a class the API hands over is recorded as module:Class in the inputs
    assert r2.config.scenario.to_dict()["control"]["controller"].endswith(":SlipVelocityLimiter")


def test_paper_fuzzy_is_todays_controller():
    # The oracle path must be the old controller on the true speeds: its torque history is
    # the one SlipController.update gives on the recorded speeds (the same numbers).
    from slipmj.contact import slip_targets
    from slipmj.control import make_controller

    cfg = resolve_run("paper-case1", model="reference", t_end=0.5, record_dt=0.001)
    assert cfg.control.controller == "paper-fuzzy"
    r = simulate(cfg)
    c = make_controller(
        "axle",
        wheel_radii=0.06,
        rail_radii=0.3,
        slip_target=slip_targets(cfg.params, cfg.creep_law, 0.995, 12.0),
        initial_torque=3.0,
    )
    s = r.series
    for k in range(len(s["t"]) - 1):
        cmd = c.update(s["t"][k], s["omega_wheel"][k], s["omega_rail"][k])
        assert s["torque"][k + 1] == pytest.approx(cmd, abs=1e-12)


def test_rated_motor_no_windup_no_switching():
    # rated envelope: the command stays within the available torque + the 0.2 N m margin
    # (+ the 2 % perturbation); no 0 <-> 4 N m switching (paper-fuzzy: ~200 jumps a second)
    r = _run("paper-case1", "fuzzy", 8.0, motor="rated", record_dt=0.001)
    s = r.series
    late = s["t"] > 4.0
    assert s["control_torque_command_1"][late].max() <= 4.1 + 0.2 + 0.02 * 4.3
    jumps = (np.abs(np.diff(s["torque"][late], axis=0)) > 0.5).sum()
    assert jumps == 0


def test_cli_prints_the_honest_utilisation(tmp_path, capsys):
    # issue 11: the simulate line reports summary.adhesion.utilisation_mean (the force over
    # the law's peak, averaged over the run), labelled as such, not the final sum F / sum mu N
    # (which rewards a sliding SHE wheel); the number is read back from summary.json
    import json
    import re

    from slipmj.cli import main

    out = tmp_path / "r"
    argv = ["simulate", "paper-case1", "--model", "reference", "--t-end", "0.5"]
    assert main([*argv, "--out", str(out), "--no-rrd", "--quiet"]) == 0
    line = capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    found = re.search(r"use of available adhesion ([0-9.]+) \(run mean\)", line)
    assert found, line
    # printed to 3 decimals: equal to within the rounding
    assert float(found.group(1)) == pytest.approx(summary["adhesion"]["utilisation_mean"], abs=5e-4)
    assert "adhesion use" not in line


def test_peak_seeking_finds_the_peak_at_constant_friction():
    # paper-case1: SHE, mu = 0.3 on every axle, constant. The perturb-and-observe search
    # stops where the law's elasticity d ln F / d ln xi falls to 0.1: computed from the law
    # itself at the run's mean speed and load, F there is 0.9916 of the peak
    from slipmj.contact import contact_coefficients
    from slipmj.run.metrics import available_force

    r = _run("paper-case1", "peak-seeking", 15.0)
    cfg = r.config
    s = r.series
    t = s["t"]
    use = s["creep_force"] / available_force(cfg, t, s["omega_rail"], s["normal_load"])
    k = t > 8.0  # after the start transient (the search climbs from 3 N m in ~5 s)
    ax = cfg.params.axles[0]
    v = float(ax.rail_radius * s["omega_rail"][k].mean())
    law, contact = cfg.creep_law, contact_coefficients(cfg.params)[0]
    xi = np.geomspace(1e-6, 0.05, 20000)
    f = np.array([law(x * v, v, ax.normal_load, ax.friction, contact)[0] for x in xi])
    el = np.gradient(np.log(f), np.log(xi))
    expected = f[np.flatnonzero(el < 0.1)[0]] / f.max()
    # measured 0.99 (10-30 s); the search steps 1 % of the torque around the point, so
    # 2 % below it is where it would have lost the peak
    assert use[k].mean(axis=0).min() >= expected - 0.02
    # and it does not run past it: slip velocity stays within the peak's (0.35 m/s)
    slip = np.abs(s["omega_wheel"][k] * ax.wheel_radius - s["omega_rail"][k, None] * ax.rail_radius)
    assert slip.max() <= 0.5


def test_observer_without_the_lock_in_gives_the_same_estimates():
    # pi and peak-seeking never read the slope, so their observer skips the lock-in
    # (track_slope=False); every other estimate must be what the full observer gives, and
    # the slope can then never be told (None)
    import random

    from slipmj.control.adaptive import FuzzyController
    from slipmj.control.observer import AxleObserver
    from slipmj.control.sampler import rig_info
    from slipmj.control.seeking import PeakSeekingController
    from slipmj.control.signals import Measurements
    from slipmj.control.traction import PiController
    from slipmj.params import load_parameter_set

    assert not PiController.uses_slope and not PeakSeekingController.uses_slope
    assert FuzzyController.uses_slope
    info = rig_info(load_parameter_set("molatefi2020"), "axle", "least-slip", 1000.0, 10.0)
    full, lean = AxleObserver(info), AxleObserver(info, track_slope=False)
    rng = random.Random(8)
    om5 = 12.0
    for n in range(3000):
        om5 += rng.gauss(0.0, 0.01)
        wheels = tuple(5.0 * om5 * (1.0 + rng.gauss(2e-3, 1e-3)) for _ in range(4))
        tq = tuple(rng.uniform(0.0, 3.0) for _ in range(4))
        m = Measurements(n * TS, TS, wheels, om5, tq, tq, (math.inf,) * 4)
        full.update(m)
        lean.update(m)
        for name in ("slip", "creepage", "force", "accel", "accel_fast", "bias", "omega_filtered"):
            assert getattr(full, name) == getattr(lean, name), name
        assert full.phase == lean.phase
    assert full.slope_elasticity(0, 1e-3, 0.0) is not None
    assert lean.slope_elasticity(0, 1e-3, 0.0) is None
