"""The sampled controller the run calls: sensors + controller + actuator behind one callable.

``sampler = make_sampler(config)``; then, every sample period, ``torque = sampler(t, state)``
with ``state`` a :class:`~slipmj.control.signals.PlantState` (TRUE wheel speeds, rail speed,
delivered torque). The returned torques are held until the next sample. The plant never sees
the controller; the controller never sees the plant.

Controllers by name (:data:`CONTROLLERS`): ``fuzzy`` (the default), ``pi``, ``peak-seeking``,
``none``, and ``paper-fuzzy``: the paper's controller exactly as before (true speeds, true
radii, slip target from the creep law at the set's friction -- the oracle the paper's sec. 7
results come from), kept so those results do not move. A user's class: ``module:Class``
(command line) or a class / instance through the Python API; never from a scenario file.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable, Sequence

from slipmj.control.adaptive import FuzzyController
from slipmj.control.mechanisms import GROUPS, SlipController
from slipmj.control.seeking import PeakSeekingController
from slipmj.control.signals import (
    DEFAULT_RISE_TIME,
    Actuator,
    Encoders,
    EncoderSpec,
    Measurements,
    PlantState,
    RigInfo,
)
from slipmj.control.traction import (
    OpenLoop,
    PiController,
    TractionController,
    gain,
    telemetry_units,
)
from slipmj.errors import InputError
from slipmj.motor import MotorEnvelope

_new_tuple = tuple.__new__  # a NamedTuple made without its Python-level __new__
_finite = math.isfinite
_IDEAL = (math.inf,) * 4  # Actuator.available() of an ideal torque source

CONTROLLERS: dict[str, Callable[..., TractionController]] = {
    "fuzzy": FuzzyController,
    "pi": PiController,
    "peak-seeking": PeakSeekingController,
    "none": OpenLoop,
}
PAPER_FUZZY = "paper-fuzzy"
CONTROLLER_NAMES = (*CONTROLLERS, PAPER_FUZZY)
DEFAULT_CONTROLLER = "fuzzy"

SENSOR_GAINS = ("pulses_per_rev", "encoder_noise", "encoder_delay", "rise_time", "rail_speed")
RAIL_SPEED_SOURCES = ("measured", "wheels")


def load_user_controller(spec: str, where: str = "--controller") -> type:
    """``module:Class`` -> the class; errors name the option and what is allowed."""
    module_name, sep, attr = spec.partition(":")
    allowed = "one of " + ", ".join(CONTROLLER_NAMES) + " or module:Class"
    if not sep or not module_name or not attr:
        raise InputError(where, "controller", spec, allowed)
    try:
        obj = getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise InputError(where, "controller", spec, f"an importable module:Class ({exc})") from None
    if not callable(obj):
        raise InputError(where, "controller", spec, "a class")
    return obj


def build_controller(spec, gains: dict | None = None, where: str = "--controller"):
    """A controller from a shipped name, ``module:Class``, a class or an instance."""
    gains = dict(gains or {})
    if isinstance(spec, str):
        if spec in CONTROLLERS:
            return CONTROLLERS[spec](**gains)
        if spec == PAPER_FUZZY:
            raise InputError(where, "controller", spec, "built by make_sampler")
        spec = load_user_controller(spec, where)
    obj = spec(**gains) if isinstance(spec, type) else spec
    for name in ("reset", "update", "telemetry"):
        if not callable(getattr(obj, name, None)):
            raise InputError(where, "controller", spec, f"a controller with {name}()")
    return obj


class Sampler:
    """Encoders -> controller -> actuator (see the module docstring). ``telemetry_names``:
    the measured speeds, the command and the actuator output, then the controller's own."""

    def __init__(
        self,
        controller: TractionController,
        info: RigInfo,
        *,
        encoder: EncoderSpec,
        envelope: MotorEnvelope,
        rise_time: float = DEFAULT_RISE_TIME,
        rail_speed: str = "measured",
    ) -> None:
        if rail_speed not in RAIL_SPEED_SOURCES:
            raise InputError("[control]", "rail_speed", rail_speed, "measured or wheels")
        self.controller = controller
        self.info = info
        self.encoders = Encoders(encoder, info.sample_period)
        self.actuator = Actuator(envelope, info.sample_period, rise_time)
        self.rail_speed = rail_speed
        own = tuple(getattr(controller, "telemetry_names", ()))
        self.telemetry_names = (
            *(f"measured_omega_wheel_{i}" for i in range(1, 5)),
            "measured_omega_rail",
            *(f"torque_command_{i}" for i in range(1, 5)),
            *(f"actuator_torque_{i}" for i in range(1, 5)),
            *own,
        )
        self._n_own = len(own)
        own_units = telemetry_units(controller)
        self.telemetry_units = {
            "measured_omega_wheel": "rad/s",
            "measured_omega_rail": "rad/s",
            "torque_command": "N·m",
            "actuator_torque": "N·m",
            **own_units,
        }

    def reset(self, state: PlantState, torque: Sequence[float]) -> None:
        self.encoders.reset([*state.omega_wheel, state.omega_rail])
        self.actuator.reset(torque)
        self.command = [float(x) for x in torque]
        self.controller.reset(self.info, list(self.command))
        self._meas = (*state.omega_wheel, state.omega_rail)

    def __call__(self, t: float, state: PlantState) -> list[float]:
        # Per-sample cost (issue 14): the Measurements tuple made without NamedTuple's
        # keyword __new__, the four-element loops written out; an ideal drive's available
        # torque (always inf) as one tuple made once.
        om_true = state[0]
        w1, w2, w3, w4, om5 = self.encoders.read((*om_true, state[1]))
        info = self.info
        if self.rail_speed == "wheels":  # a locomotive: the least-slipping wheel's speed
            r, big_r = info.wheel_radius, info.rail_radius
            om5 = min(r[i] * w / big_r[i] for i, w in enumerate((w1, w2, w3, w4)))
        om = (w1, w2, w3, w4)
        d1, d2, d3, d4 = state[2]
        actuator = self.actuator
        ideal = actuator._limit is None and actuator.envelope is actuator._bound
        available = _IDEAL if ideal else actuator.available(om)
        m = _new_tuple(
            Measurements,
            (
                t,
                info.sample_period,
                om,
                om5,
                tuple(self.command),
                (float(d1), float(d2), float(d3), float(d4)),
                available,
                None,
            ),
        )
        out = self.controller.update(m)
        cmd = list(map(float, out))
        if len(cmd) != 4:
            raise InputError("controller", "update()", out, "4 finite torques [N m]")
        c1, c2, c3, c4 = cmd
        if not (_finite(c1) and _finite(c2) and _finite(c3) and _finite(c4)):
            raise InputError("controller", "update()", out, "4 finite torques [N m]")
        hi = info.torque_max
        lo = -hi
        # max(lo, min(hi, x)) per command, as the builtins compare
        c1 = c1 if c1 < hi else hi
        c2 = c2 if c2 < hi else hi
        c3 = c3 if c3 < hi else hi
        c4 = c4 if c4 < hi else hi
        cmd = [
            c1 if c1 > lo else lo,
            c2 if c2 > lo else lo,
            c3 if c3 > lo else lo,
            c4 if c4 > lo else lo,
        ]
        self.command = cmd
        self._meas = (w1, w2, w3, w4, om5)
        return actuator.apply(cmd, om_true)

    def telemetry(self) -> tuple[float, ...]:
        own = tuple(float(x) for x in self.controller.telemetry())
        if len(own) != self._n_own:
            own = (own + (math.nan,) * self._n_own)[: self._n_own]
        return (*self._meas, *self.command, *self.actuator.output, *own)


class OracleSampler:
    """``paper-fuzzy``: today's :class:`SlipController` on the true speeds, unchanged."""

    def __init__(self, controller: SlipController) -> None:
        self.controller = controller
        self.telemetry_names = tuple(controller.telemetry_names)
        self.telemetry_units = telemetry_units(controller)
        # the controller's sample on the plant's state as it comes (its compiled closure)
        self._sample = controller.sample

    def reset(self, state: PlantState, torque: Sequence[float]) -> None:
        self.controller.reset(torque)

    def __call__(self, t: float, state: PlantState):
        return self._sample(t, state)

    def telemetry(self) -> tuple[float, ...]:
        return self.controller.telemetry()


def rig_info(
    params,
    mode: str,
    selection: str,
    sample_rate: float,
    torque_max: float,
    max_wheel_speed: float = math.inf,
    rise_time: float = 0.0,
) -> RigInfo:
    """The static facts of the rig a controller may know: nominal radii (the set's drawing
    values ``wheel.radius``, ``rail.radius``, not per-axle wear) and nominal inertias."""
    r = params.wheel.radius
    big_r = params.rail.radius
    return RigInfo(
        sample_period=1.0 / sample_rate,
        wheel_radius=(r,) * 4,
        rail_radius=(big_r,) * 4,
        wheel_inertia=tuple(a.wheel_inertia for a in params.axles),  # type: ignore[arg-type]
        torque_max=torque_max,
        max_wheel_speed=max_wheel_speed,
        groups=GROUPS[mode],
        selection=selection,
        mode=mode,
        actuator_rise_time=rise_time,
    )


def sensor_settings(gains: dict) -> tuple[EncoderSpec, float, str, dict]:
    """Split the sensor and actuator keys off a controller's gains."""
    g = dict(gains)
    ppr = g.pop("pulses_per_rev", EncoderSpec.pulses_per_rev)
    delay = g.pop("encoder_delay", 0)
    spec = EncoderSpec(
        pulses_per_rev=ppr,
        noise=gain(g, "encoder_noise", 0.0),
        delay_samples=delay,
    )
    rise = gain(g, "rise_time", DEFAULT_RISE_TIME)
    rail = g.pop("rail_speed", "measured")
    return spec, rise, rail, g


def make_sampler(config, controller=None) -> Sampler:
    """The run's sampler for ``config`` (a :class:`slipmj.run.config.RunConfig`): the
    scenario's controller (or ``controller``: a name, ``module:Class``, class or instance)
    with its gains, 2048-ppr encoders, the 5 ms actuator and the run's motor envelope."""
    from slipmj.control.mechanisms import DEFAULT_TORQUE_MAX
    from slipmj.motor import motor_envelope

    ctl = config.control
    spec, rise, rail, gains = sensor_settings(ctl.gains)
    obj = build_controller(controller if controller is not None else ctl.controller, gains)
    # 'induction' (rig only): the plant models the motor itself; the actuator adds its lag
    # and passes the torque on (no envelope of its own)
    motor = config.scenario.motor
    envelope = motor_envelope(config.params, "ideal" if motor == "induction" else motor)
    # overspeed: the rated motor's synchronous speed (an ideal torque source has none)
    w_max = envelope.max_speed if envelope.enabled else math.inf
    info = rig_info(
        config.params, ctl.mode, ctl.selection, ctl.sample_rate, DEFAULT_TORQUE_MAX, w_max, rise
    )
    return Sampler(obj, info, encoder=spec, envelope=envelope, rise_time=rise, rail_speed=rail)
