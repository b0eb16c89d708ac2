"""The reference plant's C step loop (slipmj/csrc/ref.c) gives the Python loop's bits.

The oracle is the same plant's Python loop (``SLIPMJ_NATIVE=off``, or
``ReferencePlant._advance_python``): every series, summary value and energy total must be
equal with ``np.array_equal`` (no tolerance: the kernel does the same IEEE operations in the
same order), on runs that go through each path of the loop: each control mechanism, the
rated motor's envelope, Polach's falling branch, friction and condition events, the
recursive half steps, a sampler every few steps, a law that raises and a run that diverges.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from slipmj import native
from slipmj.errors import SimulationDiverged
from slipmj.run import resolve_run, simulate
from slipmj.run.simulate import make_plant

pytestmark = pytest.mark.skipif(
    not native.enabled() or native.kernel("ref") is None,
    reason="the ref kernel is not built (or SLIPMJ_NATIVE=off): nothing to compare",
)

T_END = 1.0  # [s]: the start transient from 50 % creepage (half steps) and control
# the four contacts differ: a sum over them taken in another order would change the bits
ASYMMETRIC = {"axles.1.friction": 0.27, "axles.2.wheel_radius": 0.053, "axles.4.normal_load": 430.0}


def _run(monkeypatch, config, off: bool):
    if off:
        monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    else:
        monkeypatch.delenv("SLIPMJ_NATIVE", raising=False)
    return simulate(config, visual=False)


def _assert_identical(a, b) -> None:
    assert a.status == b.status
    assert a.message == b.message
    sa, sb = a.series.to_dict(), b.series.to_dict()
    assert set(sa) == set(sb)
    for key, x in sa.items():
        assert np.array_equal(x, sb[key], equal_nan=True), key
    ma, mb = a.summary.to_dict(), b.summary.to_dict()
    assert set(ma) == set(mb)
    for key, x in ma.items():
        if key == "wall_time_s":
            continue
        assert _equal(x, mb[key]), (key, x, mb[key])


def _equal(x, y) -> bool:
    """x == y through dicts and lists, a nan equal to a nan (a diverged run's totals)."""
    if isinstance(x, dict):
        return isinstance(y, dict) and x.keys() == y.keys() and all(_equal(x[k], y[k]) for k in x)
    if isinstance(x, (list, tuple)):
        return len(x) == len(y) and all(_equal(a, b) for a, b in zip(x, y, strict=True))
    if isinstance(x, float) and math.isnan(x):
        return isinstance(y, float) and math.isnan(y)
    return x == y and type(x) is type(y)


CASES = [
    ("paper-case1", {"control": "axle"}),
    ("paper-case1", {"control": "axle", "set_overrides": ASYMMETRIC}),
    ("paper-case1", {"control": "vehicle", "set_overrides": ASYMMETRIC, "creep_law": "polach"}),
    ("paper-case3", {"control": "bogie", "motor": "rated", "set_overrides": ASYMMETRIC}),
    ("paper-case1", {"control": "bogie", "selection": "largest-slip"}),
    ("paper-case2", {"control": "vehicle"}),
    ("paper-case1", {"control": "none"}),
    ("paper-case3", {"control": "bogie", "motor": "rated"}),  # the envelope's limit()
    ("paper-case1", {"creep_law": "polach"}),  # falling branch, clamped diagonal
    ("paper-case1", {"controller": "fuzzy"}),  # another sampler (encoders, actuator)
]


@pytest.mark.parametrize(("scenario", "kwargs"), CASES)
def test_kernel_equals_python_loop(monkeypatch, scenario, kwargs):
    config = resolve_run(scenario, model="reference", t_end=T_END, **kwargs)
    off = _run(monkeypatch, config, off=True)
    on = _run(monkeypatch, config, off=False)
    _assert_identical(off, on)


@pytest.mark.parametrize("scenario", ["drop-axle2", "ramp-wet"])
def test_kernel_equals_python_loop_through_events(monkeypatch, scenario):
    # the scenario's friction steps (drop-axle2) or ramped friction and Polach condition
    # changes (ramp-wet: AxleLaws, set_law) moved to the first seconds
    config = resolve_run(scenario, model="reference")
    sc = config.scenario
    first = min(e.t for e in (*sc.events, *sc.conditions))

    def early(e):
        return replace(e, t=0.3 + (e.t - first) / 20.0, ramp=e.ramp / 20.0)

    sc = replace(
        sc,
        t_end=4.0,
        events=tuple(map(early, sc.events)),
        conditions=tuple(map(early, sc.conditions)),
    )
    config = replace(config, scenario=sc)
    assert sc.events and (scenario != "ramp-wet" or sc.conditions)
    _assert_identical(_run(monkeypatch, config, True), _run(monkeypatch, config, False))


def _plants(monkeypatch, config):
    monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    py = make_plant(config)
    monkeypatch.delenv("SLIPMJ_NATIVE")
    c = make_plant(config)
    assert py._native_advance is None and c._native_advance is not None
    for p in (py, c):
        p.reset(config.scenario.omega_wheel, config.scenario.omega_rail)
    return py, c


STATE = (
    "omega",
    "omega5",
    "_fs",
    "theta",
    "torque",
    "command",
    "steps",
    "time",
    "substeps",
    "motor_work",
    "creep_dissipation",
    "bearing_dissipation",
)


def _assert_same_state(py, c) -> None:
    for name in STATE:
        a, b = getattr(py, name), getattr(c, name)
        assert np.array_equal(np.asarray(a, float), np.asarray(b, float), equal_nan=True), name


def test_half_steps_and_a_sampler_every_third_step(monkeypatch):
    config = resolve_run("paper-case1", model="reference", t_end=T_END, set_overrides=ASYMMETRIC)
    py, c = _plants(monkeypatch, config)
    calls = {id(py): [], id(c): []}

    def sampler_for(plant):
        def sampler(t, state):  # a plain function; returns a numpy array and ints
            calls[id(plant)].append((t, tuple(state.omega_wheel), state.omega_rail, state.torque))
            k = len(calls[id(plant)])
            return np.array([2.0 + 0.01 * k, 2, 2.5, 3.0 - 0.02 * k])

        return sampler

    for n in (1, 7, 10, 33, 0, 200):
        for p in (py, c):
            p.advance((2.0, 2.0, 2.0, 2.0), n, sampler_for(p), 3)
        _assert_same_state(py, c)
    assert calls[id(py)] == calls[id(c)] and calls[id(py)]
    assert c.substeps > 0  # the recursive half steps were taken (the transient)


def test_law_raising_leaves_the_python_loops_state(monkeypatch):
    config = resolve_run("paper-case1", model="reference", t_end=T_END, set_overrides=ASYMMETRIC)
    py, c = _plants(monkeypatch, config)
    for p in (py, c):
        p.advance(config.scenario.torque, 5)
        law = p.model.law
        count = [0]

        def failing(*args, law=law, count=count):
            count[0] += 1
            if count[0] == 8 * 3 + 5:  # in the fourth step's end-of-step evaluations
                raise RuntimeError("law failed")
            return law(*args)

        p.model.law = failing
        with pytest.raises(RuntimeError, match="law failed"):
            p.advance(config.scenario.torque, 10)
    _assert_same_state(py, c)


def test_diverging_run_raises_as_the_python_loop(monkeypatch):
    config = resolve_run("paper-case1", model="reference", t_end=T_END, set_overrides=ASYMMETRIC)
    py, c = _plants(monkeypatch, config)
    errors = []
    for p in (py, c):
        law = p.model.law

        count = [0]

        def blowing_up(w, v, n, mu, contact, law=law, count=count):
            count[0] += 1  # after 392 law calls, an infinite force: the speeds go inf/nan
            f, d = law(w, v, n, mu, contact)
            return (f * 1e300 * 1e300 if count[0] > 8 * 49 else f), d

        p.model.law = blowing_up
        with pytest.raises(SimulationDiverged) as info:
            p.advance(config.scenario.torque, 2000)
        errors.append(info.value)
    _assert_same_state(py, c)
    assert str(errors[0]) == str(errors[1])
    assert repr(errors[0].__dict__) == repr(errors[1].__dict__)  # nan != nan: compare text
    assert c.steps > 10  # not at the first step


def test_diverging_simulate_reports_the_same_failure(monkeypatch):
    def law(w, v, n, mu, contact):
        return (1e308 * 10.0 if v > 0.8 else 0.0), 0.0

    config = resolve_run(
        "paper-case1", model="reference", t_end=T_END, control="none", creep_law=law
    )
    off = _run(monkeypatch, config, True)
    on = _run(monkeypatch, config, False)
    assert off.status != "ok"
    _assert_identical(off, on)
