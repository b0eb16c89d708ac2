"""The rig batch's C loop (slipmj/csrc/rigbatch.c) equals its numpy loop bit for bit.

The oracle is the same batch with ``SLIPMJ_NATIVE=off`` (slipmj/engine/batch_loop.py's
numpy loop, itself equal to the single runs: tests/test_batch.py): every series, every
summary value (energy totals included) and every status and message must be identical
(``np.array_equal``, floats compared exactly), because the kernel does the numpy loop's
operations in the same order in IEEE doubles.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from slipmj.engine import batch_loop, batch_native
from slipmj.engine.batch import simulate_batch
from slipmj.engine.plant import RigPlant
from slipmj.run import resolve_run
from slipmj.scenarios.model import FrictionEvent

pytest.importorskip("_slipmj_rigbatch")


@pytest.fixture(autouse=True, params=["vectorised law", "scalar law", "records in Python"])
def kernel_path(request, monkeypatch):
    """Every test through the kernel's paths: the law's vectorised form once per evaluation
    or the scalar law per contact (small batches); records and energy folds in the kernel or
    at chunk ends in Python."""
    below = 0 if request.param == "vectorised law" else 10**6
    monkeypatch.setattr(batch_native, "SCALAR_LAW_BELOW", below)
    monkeypatch.setattr(batch_native, "RECORDS_IN_KERNEL", request.param != "records in Python")


def _same(a, b, where: str) -> None:
    """Exact equality of summary values (NaN equal to NaN), recursively."""
    if isinstance(a, dict):
        assert set(a) == set(b), where
        for k in a:
            _same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and math.isnan(a):
        assert isinstance(b, float) and math.isnan(b), where
    else:
        assert a == b and type(a) is type(b), where


def _native_and_python(configs, monkeypatch, nthread: int = 1):
    """The batch through the kernel and through the numpy loop (and proof the kernel ran)."""
    calls = []
    real = batch_loop.native_loop

    def spy(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(batch_loop, "native_loop", spy)
    monkeypatch.delenv("SLIPMJ_NATIVE", raising=False)
    native = simulate_batch(configs, nthread=nthread)
    assert calls, "the C kernel did not run"
    monkeypatch.setenv("SLIPMJ_NATIVE", "off")
    python = simulate_batch(configs, nthread=nthread)
    assert len(calls) == 1, "the numpy loop should not call the kernel"
    for b, (n, p) in enumerate(zip(native, python, strict=True)):
        assert (n.status, n.message) == (p.status, p.message), b
        sn, sp = n.series.to_dict(), p.series.to_dict()
        assert set(sn) == set(sp)
        for key in sp:
            assert np.array_equal(sn[key], sp[key], equal_nan=True), (b, key)
        dn, dp = n.summary.to_dict(), p.summary.to_dict()
        dn.pop("wall_time_s"), dp.pop("wall_time_s")
        _same(dn, dp, f"run {b}")
    return native


@pytest.mark.parametrize("records_in_kernel", [True, False])
def test_mechanisms_parameters_and_events(monkeypatch, records_in_kernel):
    # records and energy folds in the kernel, or at chunk ends in Python (the path for a
    # controller without its C form)
    monkeypatch.setattr(batch_native, "RECORDS_IN_KERNEL", records_in_kernel)
    # every mechanism and selection in one batch, per-run friction, load and radius (other
    # compiled models), a step and a ramped friction event; sliding wheels (a saturated law
    # ignores the rolling speed) and re-adhered ones
    runs = [
        ("none", None, {}),
        ("axle", None, {"axles.2.friction": 0.2}),
        ("bogie", "largest-slip", {"axles.3.wheel_radius": 0.056}),
        ("vehicle", "least-slip", {"axles.1.normal_load": 380.0}),
        ("bogie", "least-slip", {"contact.friction": 0.15}),
        ("vehicle", "largest-slip", {}),
        ("axle", None, {"contact.friction": 0.4}),  # re-adheres: forces depend on every speed
        ("vehicle", "least-slip", {"contact.friction": 0.4}),
    ]
    configs = [
        resolve_run("paper-case1", t_end=1.2, control=m, selection=s, set_overrides=o)
        for m, s, o in runs
    ]
    events = {
        1: (FrictionEvent(t=0.4, axle=4, friction=0.12),),
        4: (FrictionEvent(t=0.3, axle=2, friction=0.3, ramp=0.5),),
    }
    for b, ev in events.items():
        configs[b] = replace(configs[b], scenario=replace(configs[b].scenario, events=ev))
    _native_and_python(configs, monkeypatch, nthread=2)


def test_rated_motor_and_redo_steps(monkeypatch):
    # the rated motor's envelope; the start transient (re-adhesion from 50 % creepage)
    # crosses the adhesion peak: the kernel hands those steps to the plant's backward Euler
    redo = []
    real = RigPlant._backward_euler

    def counted(self, *args):
        redo.append(1)
        return real(self, *args)

    monkeypatch.setattr(RigPlant, "_backward_euler", counted)
    configs = [
        resolve_run("paper-case3", t_end=1.0, control="bogie", motor="rated"),
        resolve_run(
            "paper-case1", t_end=1.0, motor="rated", set_overrides={"axles.1.friction": 0.25}
        ),
    ]
    _native_and_python(configs, monkeypatch)
    assert redo, "no redo step: this test would not cover the kernel's redo path"


def test_polach_slip_target_schedule(monkeypatch):
    # a law whose peak moves with speed: the controller's targets come from the schedules
    configs = [
        resolve_run("paper-case1", t_end=1.0, creep_law="polach", control=m)
        for m in ("axle", "vehicle")
    ]
    configs.append(
        resolve_run(
            "paper-case1", t_end=1.0, creep_law="polach", set_overrides={"contact.friction": 0.2}
        )
    )
    _native_and_python(configs, monkeypatch)


def test_a_run_that_fails_in_the_batch(monkeypatch):
    # a torque MuJoCo cannot integrate (its state is reset, the energy audit fails) next to
    # two ordinary runs: the same status, message and numbers as the numpy loop's
    bad = resolve_run("paper-case1", t_end=0.3, control="none")
    bad = replace(bad, scenario=replace(bad.scenario, torque=(1e8, 0.0, 0.0, 0.0)))
    good = resolve_run("paper-case1", t_end=0.3)
    out = _native_and_python([good, bad, good], monkeypatch)
    assert out[0].status == "ok" and out[1].status != "ok"
