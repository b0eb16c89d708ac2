"""What a rig's controller can measure, and the actuator between its command and the motor.

The controller seam (:class:`TractionController`) sees only :class:`Measurements`: encoder
speeds, the rail speed (measured, or estimated from the wheels), the torque it commanded and
the torque the drive reports delivering, the envelope the drive can give now (anti-windup),
the sample time; and once, at reset, :class:`RigInfo`: nominal radii and inertias, limits,
the mechanism's axle groups. Never the friction, the creep law or the true radii.

Encoder (:class:`EncoderSpec`, defaults)
-----------------------------------------
An incremental encoder of ``pulses_per_rev`` = 2048 lines read in x4 quadrature (8192 counts a
revolution) on each wheel shaft and on the rail shaft. 1024 and 2048 ppr are the common
resolutions of hollow-shaft encoders for IEC 71-90 frame motors (e.g. Kuebler Sendix 5020,
Heidenhain ERN 1020/1120 data sheets list 1024 and 2048 lines); x4 evaluation is standard in
drive encoder inputs. Two speed methods (``method``):

- ``"MT"`` (default): edges counted and their times latched by a ``timer_resolution`` = 1 us
  clock; speed = angle between the last edges of this and the previous sample over the time
  between them (the M/T method of Ohmae et al., IEEE Trans. Ind. Electron. 29(3), 1982,
  used by drive speed inputs); no new edge in a sample: the previous value;
- ``"M"``: the count difference over the sample period, resolution 2 pi / (counts Ts):
  0.77 rad/s at 1 kHz, 0.038 rad/s at 50 Hz (0.23 m/s of rail surface speed per count at
  1 kHz: too coarse for creepages of 1e-3 at low speed).

Optional Gaussian noise [rad/s] and a delay of whole samples model the drive's speed path.
The shaft angle is integrated from the sampled true speeds (trapezoid), since the plant hands
the sampler speeds, not angles.

Actuator (:class:`Actuator`)
-----------------------------
A first-order torque response of ``rise_time`` (10-90 %) = 5 ms, sampled: the field-oriented
or direct-torque drive of an induction motor reaches a torque step in a few ms (ABB Technical
Guide No. 1, Direct Torque Control, 2011: torque response typically < 5 ms); then the motor
envelope of :mod:`slipmj.motor` (rated torque, constant power, synchronous speed). It reports
the torque available at the present speed, which a controller uses to stop winding up.
"""

from __future__ import annotations

import math
import random
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

from slipmj.errors import InputError
from slipmj.motor import MotorEnvelope
from slipmj.plant import SampleState

_WHERE = "controller sensors"

DEFAULT_PULSES_PER_REV = 2048
"""Encoder lines per revolution (a common resolution; see the module docstring)."""
QUADRATURE = 4
DEFAULT_RISE_TIME = 0.005
"""Actuator torque rise time 10-90 % [s] (see the module docstring)."""


PlantState = SampleState
"""What the plant hands the sampler each sample: TRUE wheel speeds [rad/s] (4), rail speed
[rad/s] and the delivered torque [N m] (4) — the plant's own :class:`slipmj.plant.SampleState`.
The sampler's sensors turn it into :class:`Measurements`; the controller never sees it."""


@dataclass(frozen=True)
class RigInfo:
    """Static facts a controller may know (given at reset).

    sample_period [s]; wheel_radius, rail_radius [m] (4, nominal: the drawing's, not the
    worn wheel's); wheel_inertia [kg m^2] (4, nominal, wheel + rotor); torque_max [N m]
    (the command's absolute limit); max_wheel_speed [rad/s] (overspeed limit);
    groups: the mechanism's axle groups (0-based) sharing one loop; selection: which axle of a
    group drives its command ("least-slip" or "largest-slip"); mode: the mechanism's name;
    actuator_rise_time [s]: the drive's nominal 10-90 % torque rise (0: unknown or none)."""

    sample_period: float
    wheel_radius: tuple[float, float, float, float]
    rail_radius: tuple[float, float, float, float]
    wheel_inertia: tuple[float, float, float, float]
    torque_max: float
    max_wheel_speed: float
    groups: tuple[tuple[int, ...], ...]
    selection: str
    mode: str
    actuator_rise_time: float = 0.0


class Measurements(NamedTuple):
    """One sample as the controller sees it. t, sample_period [s]; omega_wheel [rad/s] (4,
    encoder); omega_rail [rad/s] (encoder, or estimated from the wheels); torque_command
    [N m] (4, last command sent); torque_delivered [N m] (4, the drive's torque estimate);
    torque_available [N m] (4, what the motor can give at its present speed: anti-windup);
    torque_demand [N m] (4, the driver's demand in a braking scenario, <= 0; None in
    traction: a controller written before it existed never sees it, see
    :mod:`slipmj.control.braking`)."""

    t: float
    sample_period: float
    omega_wheel: tuple[float, float, float, float]
    omega_rail: float
    torque_command: tuple[float, float, float, float]
    torque_delivered: tuple[float, float, float, float]
    torque_available: tuple[float, float, float, float]
    torque_demand: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class EncoderSpec:
    """pulses_per_rev [1] (x4 quadrature), noise [rad/s] (std of Gaussian speed noise),
    delay_samples [1], seed (noise generator). ``pulses_per_rev`` 0 makes an ideal sensor."""

    pulses_per_rev: int = DEFAULT_PULSES_PER_REV
    noise: float = 0.0
    delay_samples: int = 0
    seed: int = 0
    method: str = "MT"
    timer_resolution: float = 1e-6  # [s]

    def __post_init__(self) -> None:
        ppr = self.pulses_per_rev
        if isinstance(ppr, bool) or not isinstance(ppr, int) or ppr < 0:
            raise InputError(_WHERE, "pulses_per_rev", ppr, "a whole number >= 0 (0: ideal)")
        if not (isinstance(self.noise, (int, float)) and math.isfinite(self.noise)) or (
            self.noise < 0
        ):
            raise InputError(_WHERE, "encoder_noise", self.noise, "a speed >= 0 [rad/s]")
        if self.method not in ("MT", "M"):
            raise InputError(_WHERE, "encoder_method", self.method, "MT or M")
        d = self.delay_samples
        if isinstance(d, bool) or not isinstance(d, int) or d < 0:
            raise InputError(_WHERE, "encoder_delay", d, "a whole number of samples >= 0")


class Encoders:
    """The five speed sensors (4 wheels, then the rail) of one run."""

    def __init__(self, spec: EncoderSpec, sample_period: float) -> None:
        self.spec = spec
        self.ts = float(sample_period)
        self._count = spec.pulses_per_rev * QUADRATURE
        self._step = 2.0 * math.pi / self._count if self._count else 0.0
        self._rng = random.Random(spec.seed)
        self.reset([0.0] * 5)

    def reset(self, omega: Sequence[float]) -> None:
        """Start at rest angle 0 with the (true) speeds ``omega`` (5) [rad/s]."""
        self._theta = [0.0] * 5
        self._last_true = [float(x) for x in omega]
        self._counts = [0] * 5
        self._t = 0.0
        self._edge_t = [0.0] * 5
        self._speed = [float(x) for x in omega]
        spec = self.spec
        self._mt = spec.method == "MT"
        self._res = spec.timer_resolution
        # _noisy() is the identity without noise: read() calls it only with
        self._noisy_or_none = self._noisy if spec.noise else None
        self._no_delay = spec.delay_samples == 0
        self._queue: deque = deque(maxlen=self.spec.delay_samples + 1)
        first = tuple(self._noisy(float(x)) for x in omega)
        for _ in range(self.spec.delay_samples + 1):
            self._queue.append(first)

    def _noisy(self, x: float) -> float:
        return x + self._rng.gauss(0.0, self.spec.noise) if self.spec.noise else x

    def read(self, omega: Sequence[float]) -> tuple[float, ...]:
        """Speeds (5) [rad/s] as measured now, from the true speeds ``omega`` (5)."""
        # Per-sample cost (issue 14): the state lists and constants in locals (the spec's
        # fields read once, in reset()).
        ts = self.ts
        step = self._step
        count = self._count
        mt = self._mt
        res = self._res
        noisy = self._noisy_or_none
        theta, last, counts = self._theta, self._last_true, self._counts
        edge_t, speed = self._edge_t, self._speed
        floor = math.floor
        t0 = self._t
        self._t += ts
        half_ts = 0.5 * ts  # 0.5 * ts * x evaluates (0.5 * ts) * x
        out = []
        for i in range(5):
            w = float(omega[i])
            th0 = theta[i]
            th1 = th0 + half_ts * (w + last[i])
            theta[i] = th1
            last[i] = w
            if not count:
                out.append(w if noisy is None else noisy(w))
                continue
            c = floor(th1 / step)
            k0 = counts[i]
            if not mt:
                x = (c - k0) * step / ts
                out.append(x if noisy is None else noisy(x))
                counts[i] = c
                continue
            if c != k0 and th1 != th0:
                # the time the last edge was crossed (linear within the sample), latched
                edge = c * step if th1 > th0 else (c + 1) * step
                te = t0 + ts * (edge - th0) / (th1 - th0)
                te = round(te / res) * res
                dt = te - edge_t[i]
                if dt > 0:
                    speed[i] = (c - k0) * step / dt
                counts[i] = c
                edge_t[i] = te
            out.append(speed[i] if noisy is None else noisy(speed[i]))
        if self._no_delay:  # the queue of one would hand back what it was just given
            return tuple(out)
        queue = self._queue
        queue.append(tuple(out))
        return queue[0]


class Actuator:
    """Torque command -> motor torque: a sampled first-order rise, then the motor envelope
    (see the module docstring). ``rise_time`` 0 passes the command through."""

    def __init__(self, envelope: MotorEnvelope, sample_period: float, rise_time: float) -> None:
        if not (math.isfinite(rise_time) and rise_time >= 0):
            raise InputError(_WHERE, "rise_time", rise_time, "a time >= 0 [s]")
        self.envelope = envelope
        self.rise_time = float(rise_time)
        # 10-90 % rise of a first-order lag is tau ln 9
        tau = self.rise_time / math.log(9.0)
        self._a = 1.0 - math.exp(-sample_period / tau) if tau > 0 else 1.0
        self.output = [0.0] * 4
        self._bind_envelope()

    def _bind_envelope(self) -> None:
        # per-sample cost: what available() and apply() decide from the (frozen) envelope
        env = self.envelope
        ideal = type(env) is MotorEnvelope and not env.enabled
        # an ideal source's limit() returns the command itself: apply() skips the call
        self._limit = None if ideal else env.limit
        self._bound = env

    def reset(self, torque: Sequence[float]) -> None:
        self.output = [float(x) for x in torque]
        self._bind_envelope()

    def available(self, omega_wheel: Sequence[float]) -> tuple[float, float, float, float]:
        """Largest |torque| [N m] the motor can deliver at each speed (inf: ideal source)."""
        env = self.envelope
        if not env.enabled:
            return (math.inf,) * 4  # type: ignore[return-value]
        return tuple(env.limit(math.inf, w) for w in omega_wheel)  # type: ignore[return-value]

    def apply(self, command: Sequence[float], omega_wheel: Sequence[float]) -> list[float]:
        """The torque [N m] (4) sent to the plant for the next sample period."""
        a = self._a
        out = self.output
        if self.envelope is not self._bound:  # an envelope set since the reset
            self._bind_envelope()
        limit = self._limit
        for i in range(4):
            x = out[i] + a * (float(command[i]) - out[i])
            # flush to zero: a decaying lag reaches subnormal floats, 100x slower arithmetic
            x = x if x > 1e-12 or x < -1e-12 else 0.0  # abs(x) > 1e-12
            out[i] = x if limit is None else limit(x, omega_wheel[i])
        return list(out)
