"""The shipped controllers' outputs, bit for bit, against fingerprints made by the code before
their per-sample cost was cut (issue 14, the controller part).

Each case runs a short closed-loop simulation and records every controller sample: the
plant's state handed to the sampler, the four commands it returned and its telemetry right
after. The SHA-256 of those arrays (float64, little endian) and of every recorded series is
compared with ``tests/data/controller_fingerprints.json``. The file was written by this
module (``python tests/test_controllers_bitwise.py --write 4e69fb5``) from main's
controllers at commit 4e69fb5, before any change here, loaded from git as a separate copy of
the package (benchmarks/bench_controller.py), so the expected values come from the old code,
not from the code under test. A mismatch says which array differs; when the sampler's inputs
already differ the plant (not the controller) moved.

Cases: the paper's controller (``paper-fuzzy``) in every mechanism and both selections, with
unequal radii (paper-case2), the Polach slip-target schedule, the rated motor, on the rig and
the reference model; ``fuzzy``, ``pi`` and ``peak-seeking`` on the library's drop-axle2 with
its friction events moved into the first second (so the cuts and the target rescaling run),
from the paper's 50 % start slip (protection), with encoder noise, delay and the
wheel-estimated rail speed; braking with wheel-slide protection (braking-wsp).
"""

from __future__ import annotations

import hashlib
import importlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from slipmj.api import configure

DATA = Path(__file__).parent / "data" / "controller_fingerprints.json"
_SIM = importlib.import_module("slipmj.run.simulate")

#: drop-axle2 with its events at 0.4 s and 0.9 s instead of 30 s and 60 s
_EARLY_EVENTS = (
    "events = [{ t = 0.4, axle = 2, friction = 0.15 }, { t = 0.9, axle = 2, friction = 0.3 }]"
)

# name: (scenario, t_end, options); scenario "drop-early" is drop-axle2 with _EARLY_EVENTS
CASES: dict[str, tuple[str, float, dict]] = {
    "paper1-axle-rig": ("paper-case1", 1.5, {}),
    "paper1-bogie-rig": ("paper-case1", 1.0, {"mechanism": "bogie"}),
    "paper1-vehicle-largest-rig": (
        "paper-case1",
        1.0,
        {"mechanism": "vehicle", "selection": "largest-slip"},
    ),
    "paper1-axle-rated-rig": ("paper-case1", 1.0, {"motor": "rated"}),
    "paper2-bogie-ref": ("paper-case2", 3.0, {"model": "reference", "mechanism": "bogie"}),
    "paper2-bogie-largest-ref": (
        "paper-case2",
        3.0,
        {"model": "reference", "mechanism": "bogie", "selection": "largest-slip"},
    ),
    "paper3-vehicle-ref": ("paper-case3", 3.0, {"model": "reference", "mechanism": "vehicle"}),
    "paper1-axle-polach-ref": ("paper-case1", 3.0, {"model": "reference", "creep_law": "polach"}),
    "paper1-axle-ref-sample250": (
        "paper-case1",
        2.0,
        {"model": "reference", "sample_rate": 250.0},
    ),
    "fuzzy-drop-rig": ("drop-early", 1.5, {}),
    "pi-drop-rig": ("drop-early", 1.5, {"controller": "pi"}),
    "seeking-drop-rig": ("drop-early", 1.5, {"controller": "peak-seeking"}),
    "fuzzy-paperstart-bogie-ref": (
        "paper-case1",
        3.0,
        {"model": "reference", "controller": "fuzzy", "mechanism": "bogie"},
    ),
    "fuzzy-paperstart-vehicle-largest-ref": (
        "paper-case1",
        2.0,
        {
            "model": "reference",
            "controller": "fuzzy",
            "mechanism": "vehicle",
            "selection": "largest-slip",
        },
    ),
    "pi-paperstart-bogie-rated-ref": (
        "paper-case1",
        2.0,
        {"model": "reference", "controller": "pi", "mechanism": "bogie", "motor": "rated"},
    ),
    "seeking-paperstart-vehicle-ref": (
        "paper-case1",
        3.0,
        {"model": "reference", "controller": "peak-seeking", "mechanism": "vehicle"},
    ),
    "fuzzy-sensors-ref": (
        "drop-early",
        1.5,
        {
            "model": "reference",
            "gains": {
                "encoder_noise": 0.05,
                "encoder_delay": 1,
                "rail_speed": "wheels",
                "pulses_per_rev": 1024,
            },
        },
    ),
    "fuzzy-polach-ref": ("drop-early", 1.5, {"model": "reference", "creep_law": "polach"}),
    "braking-fuzzy-rig": ("braking-wsp", 1.5, {}),
    "braking-pi-ref": ("braking-wsp", 2.0, {"model": "reference", "controller": "pi"}),
    "braking-seeking-ref": (
        "braking-wsp",
        2.0,
        {"model": "reference", "controller": "peak-seeking"},
    ),
    "braking-none-ref": ("braking-wsp", 1.0, {"model": "reference", "controller": "none"}),
}


def _scenario(name: str, folder: Path) -> str | Path:
    if name != "drop-early":
        return name
    from slipmj.scenarios.data import __file__ as data_init

    text = (Path(data_init).parent / "drop-axle2.toml").read_text()
    lines = [(_EARLY_EVENTS if ln.startswith("events = ") else ln) for ln in text.splitlines()]
    path = folder / "drop-early.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def _digest(rows) -> str:
    a = np.ascontiguousarray(np.asarray(rows, dtype=float), dtype="<f8")
    return hashlib.sha256(repr(a.shape).encode() + a.tobytes()).hexdigest()[:16]


class _Recorder:
    """The run's sampler, recording each sample's inputs, commands and telemetry."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.telemetry_names = inner.telemetry_names
        self.inputs: list[tuple[float, ...]] = []
        self.commands: list[tuple[float, ...]] = []
        self.telemetry_rows: list[tuple[float, ...]] = []

    def reset(self, state, torque) -> None:
        self.inner.reset(state, torque)

    def __call__(self, t, state):
        self.inputs.append((t, *state.omega_wheel, state.omega_rail, *state.torque))
        out = self.inner(t, state)
        self.commands.append(tuple(out))
        self.telemetry_rows.append(tuple(self.inner.telemetry()))
        return out

    def telemetry(self):
        return self.inner.telemetry()


def fingerprint(case: str, folder: Path) -> dict[str, str]:
    """SHA-256 per array of one case: the sampler's inputs, commands and telemetry at every
    sample, and every recorded series of the run."""
    scenario, t_end, options = CASES[case]
    config = configure(_scenario(scenario, folder), t_end=t_end, **options)
    made: list[_Recorder] = []
    original = _SIM.make_run_controller

    def recording(cfg):
        made.append(_Recorder(original(cfg)))
        return made[-1]

    _SIM.make_run_controller = recording
    try:
        result = _SIM.simulate(config, visual=False)
    finally:
        _SIM.make_run_controller = original
    assert result.status == "ok", result.message
    (rec,) = made
    out = {
        "sample_inputs": _digest(rec.inputs),
        "sample_commands": _digest(rec.commands),
        "sample_telemetry": _digest(rec.telemetry_rows),
    }
    for name in sorted(result.series):
        out[f"series:{name}"] = _digest(result.series[name])
    return out


# SlipController on its own (its public update(), not a run), over pseudo-random speeds that
# reach the surface's edges, the standstill floor, negative speeds and the torque limits:
# shapes the shipped scenarios do not use (odd, overlapping and reversed groups, unequal rail
# radii, a surface that is not a CompiledSurface, no rate filter), and a reset half-way.
UNIT_CASES: dict[str, tuple[tuple[tuple[int, ...], ...], dict]] = {
    "unit:axle": (((0,), (1,), (2,), (3,)), {}),
    "unit:bogie-largest": (((0, 1), (2, 3)), {"selection": "largest-slip"}),
    "unit:vehicle-unequal-rails": (
        ((0, 1, 2, 3),),
        {"rail_radii": [0.3, 0.31, 0.29, 0.3], "wheel_radii": [0.06, 0.061, 0.059, 0.056]},
    ),
    "unit:odd-groups": (((0, 2), (3, 1)), {"torque_max": 4.0, "torque_min": 1.0}),
    "unit:overlapping": (((0, 1), (1, 2), (3,)), {"rate_filter_time": 0.0}),
    "unit:reversed-largest": (((3, 2, 1, 0),), {"selection": "largest-slip"}),
    "unit:schedule-bogie": (
        ((0, 1), (2, 3)),
        {
            "slip_target_schedule": [
                ([0.5, 3.0, 40.0, 200.0], [1.2e-3, 1.0e-3, 2.0e-3, 4.0e-3]),
                ([0.5, 3.0, 40.0, 200.0], [1.1e-3, 1.0e-3, 2.0e-3, 4.0e-3]),
                ([1.0, 30.0], [1.0e-3, 3.0e-3]),
                ([1.0, 30.0], [9.0e-4, 3.0e-3]),
            ]
        },
    ),
    "unit:wrapped-surface": (((0,), (1,), (2, 3)), {"surface": "wrapped"}),
    "unit:none": ((), {}),
}


def unit_fingerprint(case: str) -> dict[str, str]:
    """SHA-256 of the commands and telemetry after every update() of one unit case (made
    with whatever ``slipmj.control`` is imported now: the writer swaps in the old one)."""
    import random

    mechanisms = importlib.import_module("slipmj.control.mechanisms")
    groups, options = UNIT_CASES[case]
    options = dict(options)
    if options.get("surface") == "wrapped":
        shipped = mechanisms.load_surface()
        options["surface"] = lambda e, r: shipped(e, r)  # a callable, not a CompiledSurface
    args = dict(wheel_radii=0.06, rail_radii=0.3, slip_target=1.0e-3, initial_torque=3.0)
    args.update(options)
    c = mechanisms.SlipController(groups, **args)
    rng = random.Random(14)
    commands, telemetry = [], []
    w5 = 12.0
    for n in range(3000):
        if n == 1700:
            c.reset([2.0, 2.5, 3.0, 3.5])
        kind = rng.random()
        if kind < 0.02:
            w5 = 0.0  # standstill: the creepage's floor
        elif kind < 0.04:
            w5 = -rng.uniform(0.0, 5.0)
        else:
            w5 = abs(w5) * rng.uniform(0.98, 1.03) + 0.05
        scale = rng.choice((1e-4, 1e-3, 1e-2, 0.3))
        wheels = [5.0 * w5 * (1.0 + rng.gauss(1e-3, scale)) for _ in range(4)]
        commands.append(c.update(n * 1e-3, wheels, w5))
        telemetry.append(c.telemetry())
    return {"commands": _digest(commands), "telemetry": _digest(telemetry)}


# The sensors and the actuator on their own, in the settings no run case reaches: the M speed
# method (not a scenario gain), an ideal sensor with noise, a long delay, a coarse timer, a
# rated envelope behind the actuator and one set after its reset. Added after the first
# fingerprints: written from the same old code (``--add``), not from the code under test.
SENSOR_CASES: dict[str, dict] = {
    "sensors:M": {"method": "M"},
    "sensors:M-noise-delay": {"method": "M", "noise": 0.3, "delay_samples": 2, "seed": 3},
    "sensors:ideal-noise": {"pulses_per_rev": 0, "noise": 0.1, "seed": 1},
    "sensors:MT-delay3-coarse-timer": {"delay_samples": 3, "timer_resolution": 1e-4},
    "sensors:MT-rated-envelope-late": {"pulses_per_rev": 512, "envelope": "late"},
}


def sensor_fingerprint(case: str) -> dict[str, str]:
    """SHA-256 of the encoders' readings and the actuator's outputs over pseudo-random speeds
    and commands (speeds through zero and negative, commands past the envelope)."""
    import random

    signals = importlib.import_module("slipmj.control.signals")
    from slipmj.motor import MotorEnvelope

    options = dict(SENSOR_CASES[case])
    late = options.pop("envelope", None) == "late"
    ts = 1e-3
    enc = signals.Encoders(signals.EncoderSpec(**options), ts)
    ideal = MotorEnvelope(False, 0.0, 0.0, 0.0)
    rated = MotorEnvelope(True, 8.0, 400.0, 90.0)
    act = signals.Actuator(ideal if late else rated, ts, 0.005)
    rng = random.Random(22)
    omega = [40.0, 41.0, -3.0, 0.0, 8.0]
    enc.reset(omega)
    act.reset([1.0, 2.0, 3.0, 4.0])
    readings, torques, available = [], [], []
    for n in range(3000):
        if late and n == 1000:
            act.envelope = rated
        omega = [w + rng.gauss(0.0, 0.8) for w in omega]
        if n % 700 == 0:
            omega[n % 5] = -omega[n % 5]
        readings.append(enc.read(omega))
        cmd = [rng.uniform(-12.0, 12.0) for _ in range(4)]
        torques.append(act.apply(cmd, omega[:4]))
        available.append(act.available(omega[:4]))
    return {
        "readings": _digest(readings),
        "torques": _digest(torques),
        "available": _digest(available),
    }


@pytest.mark.parametrize("case", sorted(SENSOR_CASES))
def test_sensors_and_actuator_bit_identical(case):
    expected = _expected()[case]
    got = sensor_fingerprint(case)
    differ = [k for k in sorted(expected) if got[k] != expected[k]]
    assert not differ, f"{case}: these arrays differ from the old sensors': {differ}"


@pytest.mark.parametrize("case", sorted(UNIT_CASES))
def test_slip_controller_update_bit_identical(case):
    expected = _expected()[case]
    got = unit_fingerprint(case)
    differ = [k for k in sorted(expected) if got[k] != expected[k]]
    assert not differ, f"{case}: these arrays differ from the old controller's: {differ}"


def test_sample_is_update_on_the_plant_state():
    # the plant's form (sample(t, state), no float() conversions) gives update()'s numbers
    from slipmj.control import make_controller
    from slipmj.plant import SampleState

    kw = dict(wheel_radii=0.06, rail_radii=0.3, slip_target=1.0e-3, initial_torque=3.0)
    a, b = make_controller("bogie", **kw), make_controller("bogie", **kw)
    for n in range(200):
        w5 = 12.0 + 0.01 * n
        wheels = (60.0 + 0.02 * n, 60.1, 60.0 + 0.05 * n, 60.3 - 0.01 * n)
        assert a.update(n * 1e-3, wheels, w5) == b.sample(
            n * 1e-3, SampleState(wheels, w5, (0.0,) * 4)
        )
        assert a.telemetry() == b.telemetry()


def test_a_pickled_controller_goes_on_from_the_same_state():
    # the compiled sample lives in closures: pickling keeps the settings and the state
    import copy
    import pickle

    from slipmj.control import make_controller

    kw = dict(wheel_radii=0.06, rail_radii=0.3, slip_target=1.0e-3, initial_torque=3.0)
    a = make_controller("bogie", selection="largest-slip", **kw)
    for n in range(50):
        a.update(n * 1e-3, (60.1 + 0.01 * n, 60.05, 60.2, 60.0 + 0.02 * n), 12.0)
    b = pickle.loads(pickle.dumps(a))
    c = copy.deepcopy(a)
    assert b.telemetry() == a.telemetry() == c.telemetry()
    for n in range(50, 120):
        args = (n * 1e-3, (60.1 + 0.01 * n, 60.05, 60.2 - 0.01 * n, 60.0 + 0.02 * n), 12.0)
        assert a.update(*args) == b.update(*args) == c.update(*args)
        assert a.telemetry() == b.telemetry() == c.telemetry()


def test_settings_the_compiled_sample_holds_are_fixed():
    # the loop read radii, targets, limits and the surface per sample; the compiled sample
    # holds them, so changing one afterwards is refused instead of silently ignored
    from slipmj.control import make_controller

    c = make_controller(
        "axle", wheel_radii=0.06, rail_radii=0.3, slip_target=1e-3, initial_torque=3.0
    )
    for name in ("wheel_radii", "slip_target", "torque_max", "surface", "groups"):
        with pytest.raises(AttributeError, match="fixed once the controller is made"):
            setattr(c, name, getattr(c, name))
    c.note = "other attributes are free"


def test_schedule_piece_is_interp_clamped_on_its_piece():
    # the compiled sample's cached schedule piece gives interp_clamped's value, bit for bit,
    # at every speed of its piece: nodes, both ends, between, and outside the table
    import math
    import random

    from slipmj.control.controller_settings import interp_clamped
    from slipmj.control.unrolled import schedule_piece

    rng = random.Random(5)
    speeds = (0.05, 0.07, 0.2, 0.9, 3.0, 11.0, 40.0, 200.0)
    values = (1.2e-3, 1.0e-3, 1.1e-3, 1.6e-3, 2.2e-3, 2.9e-3, 3.3e-3, 3.4e-3)
    probes = list(speeds) + [math.nextafter(x, d) for x in speeds for d in (0.0, 1e9)]
    probes += [rng.uniform(0.0, 250.0) for _ in range(2000)] + [0.0, 1e6]
    for v in probes:
        sv, sv_end, s0, span, p0, dp = schedule_piece(v, speeds, values)
        assert sv <= v < sv_end or v == speeds[0], v
        for x in [v] + [rng.uniform(max(sv, 0.0), min(sv_end, 300.0)) for _ in range(5)]:
            if sv <= x < sv_end:
                assert p0 + (x - s0) / span * dp == interp_clamped(x, speeds, values), x


def test_group_driver_written_out_picks_as_the_builtins():
    # adaptive._driver's max/min over (own[i], -i) and free_axles() are written out: against
    # the expressions they replace, over ties (equal values, one shared object), NaN, both
    # selections, 2-4 axles in any order and caps that hold some axles down
    import math
    import random

    from slipmj.control.adaptive import _driver, free_axles
    from slipmj.control.traction import group_driver

    def old_driver(own, xi, axles, selection):
        if len(axles) == 1:
            return axles[0]
        hi, lo = max(own[i] for i in axles), min(own[i] for i in axles)
        if hi - lo <= 0.01 * max(abs(hi), 1e-9):
            return group_driver(xi, axles, selection)
        pick = max if selection == "least-slip" else min
        return pick(axles, key=lambda i: (own[i], -i))

    rng = random.Random(3)
    shared = 2.5
    for _ in range(20000):
        pool = (0.0, 1.0, 2.0, shared, 3.0, math.nan, rng.uniform(0.0, 4.0))
        own = [rng.choice(pool) for _ in range(4)]
        xi = [rng.choice((1e-3, 2e-3, rng.uniform(0.0, 3e-3))) for _ in range(4)]
        cap = [rng.choice((math.inf, math.inf, 1.0, math.nan)) for _ in range(4)]
        group = tuple(rng.sample(range(4), rng.randint(1, 4)))
        free = [i for i in group if cap[i] == math.inf] or list(group)
        assert list(free_axles(group, cap)) == free
        for selection in ("least-slip", "largest-slip"):
            want = old_driver(own, xi, free, selection)
            assert _driver(own, xi, free, selection) == want, (own, free, selection)


def _expected() -> dict[str, dict[str, str]]:
    return json.loads(DATA.read_text())


@pytest.mark.parametrize("case", sorted(CASES))
def test_controller_outputs_bit_identical(case, tmp_path):
    expected = _expected()[case]
    got = fingerprint(case, tmp_path)
    assert sorted(got) == sorted(expected), "the run records other series than before"
    differ = [k for k in sorted(expected) if got[k] != expected[k]]
    assert not differ, f"{case}: these arrays differ from the old controllers' run: {differ}"


def _write(old: str) -> None:
    """Write the fingerprints from the controllers at git ``old`` (benchmarks/
    bench_controller.py loads them as a separate copy of slipmj.control)."""
    import tempfile

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    from bench_controller import _old_package, using

    with tempfile.TemporaryDirectory() as folder:
        modules = _old_package(old, Path(folder))
        with using(modules):
            table = {case: fingerprint(case, Path(folder)) for case in sorted(CASES)}
            table.update({case: unit_fingerprint(case) for case in sorted(UNIT_CASES)})
            table.update({case: sensor_fingerprint(case) for case in sorted(SENSOR_CASES)})
    DATA.parent.mkdir(exist_ok=True)
    DATA.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    print(f"wrote {DATA} ({len(table)} cases, from the controllers at {old})")


def _add(old: str) -> None:
    """Add the cases the file lacks (SENSOR_CASES), from the code at git ``old``; the cases
    it has stay as they were written."""
    import tempfile

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    from bench_controller import _old_package, using

    table = _expected()
    with tempfile.TemporaryDirectory() as folder:
        modules = _old_package(old, Path(folder))
        with using(modules):
            new = {c: sensor_fingerprint(c) for c in sorted(SENSOR_CASES) if c not in table}
    table.update(new)
    DATA.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    print(f"added {sorted(new)} to {DATA}, from the code at {old}")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("--write", "--add"):
        sys.exit("usage: python tests/test_controllers_bitwise.py --write|--add GIT_REF (4e69fb5)")
    (_write if sys.argv[1] == "--write" else _add)(sys.argv[2])
