"""The reference batch's C step loop (slipmj/csrc/refbatch.c) gives the numpy loop's bits.

The oracle is the same batch's numpy loop (``SLIPMJ_NATIVE=off``): every recorded row, the
controller telemetry, the energy totals, the half-step counts and the failures must be equal
(``np.array_equal``, no tolerance), on batches that take each path of the loop: the four
mechanisms with per-run friction, loads and radii, step and ramped friction events, the rated
motor's envelope, Polach's law, the recursive half steps, and a run that diverges among
others that do not. (tests/test_batch_reference.py checks the batch against single runs.)
"""

from dataclasses import replace

import numpy as np
import pytest
from batch_equality import assert_same

from slipmj import native
from slipmj.reference.batch import ReferenceBatch, simulate_reference_batch
from slipmj.run import resolve_run, simulate
from slipmj.run.simulate import make_plant, make_run_controller
from slipmj.scenarios.model import FrictionEvent

pytestmark = pytest.mark.skipif(
    not native.enabled() or native.kernel("refbatch") is None,
    reason="the refbatch kernel is not built (or SLIPMJ_NATIVE=off): nothing to compare",
)

T_END = 1.0  # [s]: the start transient from 50 % creepage (half steps) and control
ASYMMETRIC = {"axles.1.friction": 0.27, "axles.2.wheel_radius": 0.053, "axles.4.normal_load": 430.0}


def _batch(monkeypatch, configs, off: bool) -> ReferenceBatch:
    if off:
        monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    else:
        monkeypatch.delenv("SLIPMJ_NATIVE", raising=False)
    plants = [make_plant(c) for c in configs]
    for c, p in zip(configs, plants, strict=True):
        p.reset(c.scenario.omega_wheel, c.scenario.omega_rail)
    run = ReferenceBatch(configs, plants, [make_run_controller(c) for c in configs], True)
    run.run()
    return run


def _assert_identical(a: ReferenceBatch, b: ReferenceBatch) -> None:
    for name in ("rows", "tele", "n_rows", "steps", "energy", "substeps", "o", "o5"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is not None:
            assert np.array_equal(x, y, equal_nan=True), name
    assert [str(f) for f in a.failure] == [str(f) for f in b.failure]
    assert a.frozen.keys() == b.frozen.keys()
    for key, (e, ke) in a.frozen.items():
        e2, ke2 = b.frozen[key]
        assert np.array_equal(e, e2, equal_nan=True) and repr(ke) == repr(ke2)


def _mixed_configs(open_loop: bool = False, **kwargs):
    # every run's four contacts differ (friction, load, radius): a sum over them taken in
    # another order would change the bits
    runs = [
        ("none", None, {}),
        ("vehicle", "least-slip", {"contact.friction": 0.15}),
        ("bogie", "largest-slip", {"axles.2.normal_load": 380.0}),
        ("axle", None, {"axles.3.wheel_radius": 0.056}),
        ("bogie", "least-slip", {"contact.friction": 0.25}),
    ]
    runs = [(m, s, {**o, **ASYMMETRIC}) for m, s, o in runs]
    configs = [
        resolve_run(
            "paper-case1",
            model="reference",
            t_end=T_END,
            control="none" if open_loop else m,
            selection=s,
            set_overrides=o,
            **kwargs,
        )
        for m, s, o in runs
    ]
    step = (FrictionEvent(t=0.3, axle=2, friction=0.1),)
    ramp = (FrictionEvent(t=0.2, axle=4, friction=0.12, ramp=0.3),)
    for b, ev in ((1, step), (3, ramp)):
        configs[b] = replace(configs[b], scenario=replace(configs[b].scenario, events=ev))
    return configs


@pytest.mark.parametrize(
    "kwargs", [{}, {"motor": "rated"}, {"creep_law": "polach"}], ids=["she", "rated", "polach"]
)
def test_kernel_equals_numpy_loop(monkeypatch, kwargs):
    configs = _mixed_configs(**kwargs)
    off = _batch(monkeypatch, configs, off=True)
    on = _batch(monkeypatch, configs, off=False)
    _assert_identical(off, on)
    assert on.substeps.sum() > 0  # the half steps were taken


def test_a_diverging_run_among_others(monkeypatch):
    configs = _mixed_configs(open_loop=True)[:3]
    sc = configs[1].scenario
    configs[1] = replace(configs[1], scenario=replace(sc, torque=(1e306, 0.0, 1e306, 0.0)))
    off = _batch(monkeypatch, configs, off=True)
    on = _batch(monkeypatch, configs, off=False)
    assert off.failure[1] is not None and off.failure[0] is None
    _assert_identical(off, on)
    alone = [configs[1]]  # every run of the batch diverged: the loop ends there
    _assert_identical(_batch(monkeypatch, alone, True), _batch(monkeypatch, alone, False))
    # and the kernel's batch still equals each single run, the diverged one included
    monkeypatch.delenv("SLIPMJ_NATIVE", raising=False)
    for config, result in zip(configs, simulate_reference_batch(configs), strict=True):
        single = simulate(config, visual=False)
        assert single.status == result.status
        if single.status == "ok":
            assert_same(single, result)
