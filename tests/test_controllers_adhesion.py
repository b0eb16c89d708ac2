"""Issue 11's acceptance on the reference model (and Polach on the 3D rig): the default
controller through friction drops (SHE and Polach), every mechanism, 50 Hz sampling; the
peak-seeking baseline finds the adhesion peak. Long runs (90 s each): opt in with
``pytest -m slow``. Every number is read from the run's own series (slipmj.run.metrics,
computed from omega, F, T and the friction timeline), not from the controller's telemetry."""

from __future__ import annotations

import pytest

from slipmj.run import resolve_run, simulate

pytestmark = pytest.mark.slow

# Issue 11's limits: torque under the new limit within 50 ms, slip velocity <= 0.5 m/s,
# <= 0.2 s sliding per axle and event, utilisation of the available force >= 0.95 in each
# window and from 2 s after each change, <= 2 slide starts per axle and event (Polach).
TORQUE_CUT_S = 0.05
PEAK_SLIP = 0.5
SLIDING_S = 0.2
UTILISATION = 0.95
STARTS = 2


def _events(scenario, mode="axle", selection="least-slip", law=None, rate=None, model="reference"):
    cfg = resolve_run(
        scenario,
        model=model,
        control=mode,
        selection=selection,
        creep_law=law,
        sample_rate=rate,
    )
    r = simulate(cfg)
    assert r.status == "ok"
    return r, r.summary["adhesion"]["events"]


@pytest.mark.parametrize("law", ["she", "polach"])
@pytest.mark.parametrize("scenario", ["drop-axle2", "drop-all"])
def test_friction_drop_default_controller(scenario, law):
    r, events = _events(scenario, law=law)
    assert r.config.control.controller == "fuzzy"
    drop, back = events
    n_axles = len(drop["axles"])
    assert drop["torque_within_limit_after"] <= TORQUE_CUT_S
    for ev in (drop, back):
        assert ev["peak_slip_velocity"] <= PEAK_SLIP
        assert ev["time_sliding"] <= SLIDING_S * n_axles
        assert ev["slide_starts"] <= STARTS * n_axles
        assert ev["utilisation_worst_axle"] >= UTILISATION
        assert ev["utilisation_after_2s"] >= UTILISATION


@pytest.mark.parametrize("scenario", ["drop-axle2", "drop-all"])
def test_friction_drop_on_the_rig_polach(scenario):
    # the same limits on the 3D MuJoCo rig (Polach dry: the falling branch, the harder case)
    r, events = _events(scenario, law="polach", model="rig")
    drop, back = events
    n_axles = len(drop["axles"])
    assert drop["torque_within_limit_after"] <= TORQUE_CUT_S
    for ev in (drop, back):
        assert ev["peak_slip_velocity"] <= PEAK_SLIP
        assert ev["time_sliding"] <= SLIDING_S * n_axles
        assert ev["slide_starts"] <= STARTS * n_axles
        assert ev["utilisation_worst_axle"] >= UTILISATION
        assert ev["utilisation_after_2s"] >= UTILISATION


@pytest.mark.parametrize(
    "mode,selection",
    [("vehicle", "least-slip"), ("vehicle", "largest-slip"), ("bogie", "least-slip")],
)
def test_group_mechanisms_protect_the_sliding_axle(mode, selection):
    # a shared command that let axle 2 run away would show metres per second of slip
    r, events = _events("drop-axle2", mode, selection)
    for ev in events:
        assert ev["peak_slip_velocity"] <= PEAK_SLIP
        assert ev["time_sliding"] <= SLIDING_S
    if selection == "least-slip":  # the group follows its best axle: nothing lost
        assert events[0]["utilisation"] >= UTILISATION


def test_50_hz_within_2_percent_of_1_khz():
    fast, _ = _events("drop-axle2")
    slow, _ = _events("drop-axle2", rate=50.0)
    a, b = fast.summary, slow.summary
    assert b["omega_rail_end"] == pytest.approx(a["omega_rail_end"], rel=0.02)
    ua, ub = a["adhesion"]["utilisation_mean"], b["adhesion"]["utilisation_mean"]
    assert ub == pytest.approx(ua, rel=0.02)


def _elasticity_point_use(config, axle: int, mu: float, speed: float, eta: float) -> float:
    """F / F_max of the creep law at the creepage where its elasticity d ln F / d ln xi
    falls to ``eta`` (the point peak-seeking stops at), at ``speed`` [m/s] and the axle's
    load: computed from the law on a creepage scan, independently of any run."""
    import numpy as np

    from slipmj.contact import contact_coefficients

    law = config.creep_law
    contact = contact_coefficients(config.params)[axle]
    load = config.params.axles[axle].normal_load
    xi = np.geomspace(1e-6, 0.05, 20000)
    force = np.array([law(x * speed, speed, load, mu, contact)[0] for x in xi])
    el = np.gradient(np.log(force), np.log(xi))
    return float(force[np.flatnonzero(el < eta)[0]] / force.max())


def test_peak_seeking_finds_the_peak_through_a_drop_polach():
    import numpy as np

    from slipmj.run.metrics import available_force

    cfg = resolve_run(
        "drop-axle2", model="reference", creep_law="polach", controller="peak-seeking"
    )
    r = simulate(cfg)
    assert r.status == "ok"
    s = r.series
    t = s["t"]
    use = s["creep_force"] / available_force(cfg, t, s["omega_rail"], s["normal_load"])
    k = (t > 40.0) & (t < 59.9)  # the low-friction window from 10 s after the drop
    speed = float(cfg.params.axles[1].rail_radius * s["omega_rail"][k].mean())
    expected = _elasticity_point_use(cfg, 1, 0.15, speed, 0.1)  # 0.974 at 122 m/s
    # the search steps 1 % of the torque around that point: measured 0.979; 2 % below it
    # is where it would have lost the point
    assert use[k, 1].mean() >= expected - 0.02
    # no runaway: a wheel that ran away would slide for the rest of the 30 s window;
    # measured 0.14 s of sliding (one slide, 0.8 m/s, re-adhered) in the low window
    ev = r.summary["adhesion"]["events"]
    assert all(e["time_sliding"] <= SLIDING_S * 5 for e in ev)
    # and at the end of each window the wheel is back at the peak's slip (0.3-0.4 m/s)
    ax = cfg.params.axles[1]
    slip = np.abs(s["omega_wheel"][:, 1] * ax.wheel_radius - s["omega_rail"] * ax.rail_radius)
    for lo, hi in ((50.0, 59.9), (80.0, 90.0)):
        assert slip[(t > lo) & (t < hi)].max() <= PEAK_SLIP
