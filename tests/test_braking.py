"""Braking on low adhesion with wheel-slide protection (issue 11, ``braking-wsp``).

Acceptance (reference model and rig, SHE and Polach dry): no lock-up longer than 0.1 s and a
stopping time within 10 % of the best achievable with the available adhesion. Lock-ups and
stopping times are read from the runs' own series (slipmj.run.braking), never from a
controller's telemetry; the best achievable is computed by integrating the rail's equation
with every wheel at its law's peak (not by a run), and checked here against a closed form.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from slipmj.control.braking import MirroredBrake
from slipmj.control.signals import Measurements, RigInfo
from slipmj.run import resolve_run, simulate
from slipmj.run.braking import LOCK_CREEPAGE, best_stopping_time
from slipmj.scenarios import load_scenario
from slipmj.scenarios.events import DemandProfile

ACCEPT_LOCKUP = 0.1  # [s] issue 11
ACCEPT_STOP_RATIO = 1.10  # issue 11: within 10 % of the best achievable


def _run(**kw):
    cfg = resolve_run("braking-wsp", **{"model": "reference", **kw})
    return cfg, simulate(cfg, visual=False)


def _lockups(result) -> list[float]:
    """Longest lock-up per axle [s] recomputed from the series here (creepage <= -0.9 while
    the rail's surface moves faster than the stop speed): a second reading of the metric."""
    s = result.series
    t, xi = s["t"], s["creepage"]
    v = result.config.params.rail.radius * s["omega_rail"]
    moving = v > result.config.scenario.demand.stop_speed
    out = []
    for i in range(4):
        locked = (xi[:, i] <= -LOCK_CREEPAGE) & moving
        longest, start = 0.0, None
        for k, lk in enumerate(locked):
            if lk and start is None:
                start = k
            if start is not None and (not lk or k == len(locked) - 1):
                end = k if lk else k - 1
                longest = max(longest, t[end] - t[start] + result.config.scenario.record_dt)
                start = None
        out.append(longest)
    return out


def _stop_time(result) -> float:
    """First time the rail's surface speed is at or below the stop speed, from the series."""
    s = result.series
    d = result.config.scenario.demand
    k = np.flatnonzero(result.config.params.rail.radius * s["omega_rail"] <= d.stop_speed)
    return float(s["t"][k[0]]) - d.start


def test_braking_scenario_is_shipped_and_listed():
    from slipmj.scenarios import list_scenarios

    assert "braking-wsp" in list_scenarios()
    sc = load_scenario("braking-wsp")
    assert sc.demand is not None and sc.demand.start == pytest.approx(0.1)
    assert sc.demand.at(0.25) == pytest.approx(-2.0)  # halfway up the 0.1-0.4 s ramp to -4


def test_best_stopping_time_closed_form():
    """A step demand stronger than the adhesion from t = 0 on SHE (peak mu N at every speed):
    J dw/dt = -(4 R mu N + c w) has w(t) = (w0 + A) exp(-c t / J) - A, A = 4 R mu N / c, so
    the stop at w_s comes at t = (J / c) ln((w0 + A) / (w_s + A)). The integrator's rtol is
    1e-8; 1e-6 relative covers the event location."""
    cfg = resolve_run("braking-wsp", model="reference", creep_law="she")
    demand = DemandProfile(t=(0.0,), torque=(-4.0,), stop_speed=0.3)
    cfg = replace(cfg, scenario=replace(cfg.scenario, demand=demand))
    p = cfg.params
    n = 416.6666667
    series = {"t": np.array([0.0, 1.0]), "omega_rail": np.array([30.0, 30.0])}
    series["normal_load"] = np.full((2, 4), n)
    j_w, j_eq = [a.wheel_inertia for a in p.axles], p.rail_inertia
    got = best_stopping_time(cfg, series, (j_w, j_eq), [])
    c, big_r, mu = p.shaft.damping, p.rail.radius, 0.08
    a = 4 * big_r * mu * n / c
    expected = (j_eq / c) * math.log((30.0 + a) / (0.3 / big_r + a))
    assert got == pytest.approx(expected, rel=1e-6)


def test_open_loop_on_she_locks_and_stops_at_the_best():
    """Without protection ('none') every wheel locks (measured: at 0.76 s, 0.5 s after the
    demand passes the adhesion); on SHE a sliding wheel still transmits mu N, the law's
    peak, so the rail stops as fast as the best achievable: an independent check of that
    computation (measured 0.05 % apart; 0.5 % allows for the wheels' inertia in the ramp)."""
    _cfg, r = _run(creep_law="she", controller="none")
    b = r.summary["braking"]
    assert r.summary["status"] == "ok"  # the energy audit and guards accept braking
    assert b["stopping_time"] == pytest.approx(b["best_stopping_time"], rel=5e-3)
    assert b["stopping_time"] == pytest.approx(_stop_time(r), abs=2 * r.config.scenario.record_dt)
    assert min(b["longest_lockup"]) > 3.0  # locked for most of the stop: the metric fails
    assert b["longest_lockup"] == pytest.approx(_lockups(r), abs=1e-9)


@pytest.mark.parametrize("law", ["she", "polach"])
def test_fuzzy_wsp_reference(law):
    """Acceptance on the reference model, per axle (measured: no lock-up; stopping time 1.079
    x the best on SHE, 1.051 on Polach)."""
    _cfg, r = _run(creep_law=law, controller="fuzzy")
    b = r.summary["braking"]
    assert r.summary["status"] == "ok"
    assert max(_lockups(r)) <= ACCEPT_LOCKUP
    stop = _stop_time(r)
    assert stop <= ACCEPT_STOP_RATIO * b["best_stopping_time"]
    # the best is a bound no controller beats (the run's own stop, from the series)
    assert stop >= b["best_stopping_time"] - 2 * r.config.scenario.record_dt


def test_polach_open_loop_slides_and_stops_late():
    """Polach's falling branch: a locked wheel transmits ~40 % of the peak (A = 0.4), so
    without protection the rail is not stopped within the scenario's 8 s (the best: 4.5 s)."""
    _cfg, r = _run(creep_law="polach", controller="none")
    b = r.summary["braking"]
    assert b["stopping_time"] is None
    assert min(b["longest_lockup"]) > 5.0


def test_mirror_gives_the_controller_the_braking_force():
    """The mirrored observer input: a wheel braked by F on a rail decelerating at alpha. The
    true signals satisfy J dw/dt = T - r F; a disturbance observer on the mirrored wheel
    (T' - J dw'/dt) / r must give -F (a traction force of the same size), exactly once the
    rail-acceleration filter has settled (constant alpha: its difference is exact)."""
    seen = []

    class Probe:
        telemetry_names = ()

        def reset(self, info, torque):
            pass

        def update(self, m):
            seen.append(m)
            return [1.0, 1.0, 1.0, 1.0]

        def telemetry(self):
            return ()

    r, big_r, j, ts = 0.06, 0.3, 0.0065, 1e-3
    info = RigInfo(
        ts, (r,) * 4, (big_r,) * 4, (j,) * 4, 10.0, math.inf, ((0,),), "least-slip", "axle"
    )
    brake = MirroredBrake(Probe(), DemandProfile(t=(0.0,), torque=(-4.0,), stop_speed=0.3))
    brake.reset(info, [0.0] * 4)
    alpha, force, xi = -7.0, -30.0, -2e-3  # rail decel [rad/s^2], braking force [N], creepage
    k = big_r / r
    out = None
    for n in range(400):
        t = n * ts
        w5 = 30.0 + alpha * t
        w = k * w5 * (1 + xi)
        torque = r * force + j * k * alpha * (1 + xi)  # J dw/dt = T - r F
        m = Measurements(t, ts, (w,) * 4, w5, (torque,) * 4, (torque,) * 4, (math.inf,) * 4)
        out = brake.update(m)
    a, b = seen[-2], seen[-1]
    dw = (b.omega_wheel[0] - a.omega_wheel[0]) / ts
    f_hat = (b.torque_delivered[0] - j * dw) / r
    assert f_hat == pytest.approx(-force, rel=1e-6)
    assert b.omega_wheel[0] * r - big_r * b.omega_rail == pytest.approx(-xi * big_r * w5, rel=1e-9)
    assert b.torque_available[0] == 4.0 and b.torque_demand == (4.0,) * 4
    assert out == [-1.0] * 4  # its traction command 1 N m comes back as a 1 N m brake


def test_measurements_without_demand_still_build():
    """A user's code that builds Measurements positionally (7 fields) is unchanged."""
    m = Measurements(0.0, 1e-3, (1.0,) * 4, 1.0, (0.0,) * 4, (0.0,) * 4, (1.0,) * 4)
    assert m.torque_demand is None


PEAK_SEEKING_SHE_MISS = pytest.mark.xfail(
    strict=True,
    reason=(
        "known miss: peak-seeking (perturb-and-observe) brakes on SHE at 1.38 x the best "
        "stopping time (limit 1.1), no lock-up. SHE has no falling branch and saturates at "
        "a creepage of ~2e-4 at mu 0.08, below the 2e-3 braking creepage floor, so the "
        "search finds the limit only by sliding past it and steps back 1 % a period; the "
        "protection's cuts after re-adhesion cost the rest. Polach: 1.08. See "
        "docs/controllers.md."
    ),
)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pi", "peak-seeking"])
@pytest.mark.parametrize("law", ["she", "polach"])
def test_baselines_brake_without_locking(controller, law, request):
    """The other shipped controllers, mirrored (measured: pi 1.010 / 1.047, peak-seeking
    1.38 (a known miss, marked) / 1.08 x the best on SHE / Polach; no lock-up)."""
    if controller == "peak-seeking" and law == "she":
        request.applymarker(PEAK_SEEKING_SHE_MISS)
    _cfg, r = _run(creep_law=law, controller=controller)
    assert max(_lockups(r)) <= ACCEPT_LOCKUP
    assert _stop_time(r) <= ACCEPT_STOP_RATIO * r.summary["braking"]["best_stopping_time"]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("mode", "selection"), [("vehicle", "least-slip"), ("bogie", "least-slip")]
)
@pytest.mark.parametrize("law", ["she", "polach"])
def test_groups_protect_a_weak_axle(mode, selection, law):
    """Axle 2 on mu 0.05, the others 0.08: a shared group command must not lock it (the
    group's own axle protection). Measured: no lock-up; stopping time 1.085-1.10 x the best
    (which counts axle 2's lower peak). Only the lock-up is the acceptance here."""
    _cfg, r = _run(
        creep_law=law,
        controller="fuzzy",
        control=mode,
        selection=selection,
        set_overrides={"axles.2.friction": 0.05},
    )
    assert r.summary["status"] == "ok"
    assert max(_lockups(r)) <= ACCEPT_LOCKUP
    assert r.summary["braking"]["stopping_time"] is not None


@pytest.mark.slow
def test_rated_motor_brakes_within_the_envelope():
    """The rated motor's envelope is symmetric (|T| <= 4.1 N m, P/|w|): the 4 N m demand
    fits, the run is not flagged (status ok, rating not exceeded) and the WSP still holds."""
    _cfg, r = _run(creep_law="polach", controller="fuzzy", motor="rated")
    assert r.summary["status"] == "ok"
    assert not r.summary["motor_rating_exceeded"]
    assert max(_lockups(r)) <= ACCEPT_LOCKUP
    assert _stop_time(r) <= ACCEPT_STOP_RATIO * r.summary["braking"]["best_stopping_time"]


@pytest.mark.slow
@pytest.mark.parametrize("law", ["she", "polach"])
def test_fuzzy_wsp_rig(law):
    """Acceptance on the 3D rig (J_eq 7.48 from its meshes: the best is 5.09 / 5.22 s;
    measured 1.076 / 1.051 x the best, no lock-up)."""
    _cfg, r = _run(model="rig", creep_law=law, controller="fuzzy")
    assert r.summary["status"] == "ok"
    assert max(_lockups(r)) <= ACCEPT_LOCKUP
    assert _stop_time(r) <= ACCEPT_STOP_RATIO * r.summary["braking"]["best_stopping_time"]


def test_comparison_reports_braking(tmp_path):
    """slipmj compare-controllers puts the braking metrics in its CSV and a braking table in
    its markdown, the same numbers as the run's summary; paper-fuzzy (traction-only) is
    skipped for a braking scenario instead of failing the comparison."""
    import csv

    from slipmj.compare import compare

    rows = compare(
        ["braking-wsp"],
        ["pi", "paper-fuzzy"],
        [("axle", "least-slip")],
        tmp_path,
        jobs=1,
        progress=False,
    )
    assert [r["controller"] for r in rows] == ["pi"]
    _cfg, r = _run(controller="pi")
    b = r.summary["braking"]
    with open(tmp_path / "comparison.csv") as f:
        row = next(csv.DictReader(f))
    assert float(row["stopping_time"]) == pytest.approx(b["stopping_time"], rel=1e-12)
    assert float(row["stopping_time_over_best"]) == pytest.approx(
        b["stopping_time_over_best"], rel=1e-12
    )
    md = (tmp_path / "comparison.md").read_text()
    assert "Braking (wheel-slide protection)" in md and "| braking-wsp | pi | axle |" in md


def test_braking_and_conditions_stay_off_the_batch_path():
    """The batched rig loop has neither a brake demand nor per-axle laws: such runs go the
    per-simulation way (slipmj.engine.batch.batch_key None). The rigid drive train is set
    throughout, since the compliant rig (the library's default) never batches: the control
    case shows that braking or a condition event is then the only reason."""
    from slipmj.engine.batch import batch_key

    rigid = {"coupling.stiffness": "rigid"}
    for name in ("braking-wsp", "ramp-wet"):
        cfg = resolve_run(
            name,
            model="rig",
            controller="paper-fuzzy" if name == "ramp-wet" else "fuzzy",
            set_overrides=rigid,
        )
        assert batch_key(cfg) is None
    control = resolve_run("drop-axle2", model="rig", controller="paper-fuzzy", set_overrides=rigid)
    assert batch_key(control) is not None


def test_brake_run_mean_use_counts_the_stop_only():
    # The run-mean use of a brake counts the samples from the demand's start to the stop (as
    # the stopping time does): running on after the stop, when nothing is asked for, must not
    # change it: the same run 3 s longer gives the same mean (rel 1e-12: the same samples and
    # weights, the extra ones weighted 0; the run stops at ~4.7 s).
    import slipmj

    short = slipmj.simulate("braking-wsp", model="reference", t_end=6.0)
    longer = slipmj.simulate("braking-wsp", model="reference", t_end=9.0)
    assert short.summary.braking["stopping_time"] is not None
    a, b = short.summary.adhesion["utilisation_mean"], longer.summary.adhesion["utilisation_mean"]
    assert a == pytest.approx(b, rel=1e-12)
    assert 0.5 < a <= 1.0 + 1e-9
