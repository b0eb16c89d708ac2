"""Braking with wheel-slide protection (WSP): any traction controller, mirrored.

A braking scenario gives the driver's torque demand D(t) <= 0 on every motor
(``[experiment.demand]``, :class:`slipmj.scenarios.events.DemandProfile`). The rail is
slowed only through the four contacts; a wheel braked harder than its adhesion allows
slides and, with a torque source behind it, locks (and turns backwards). A wheel-slide
protection gives each motor as much of the demand as the contact can carry.

:class:`MirroredBrake` makes a *traction* controller (any of the protocol of
:mod:`slipmj.control.traction`: the shipped ``fuzzy``, ``pi``, ``peak-seeking`` or a user's
class) do that, unchanged: it shows the controller the mirror image of the braking wheel,
a wheel driving as hard as the brake retards, and mirrors its command back. Per axle, with
nominal radii r, R and inertia J (:class:`~slipmj.control.signals.RigInfo`):

- wheel speed omega' = 2 (R/r) omega_5 - omega, so the slip r omega' - R omega_5 is the
  braking slip with its sign turned (the rail speed stays as measured);
- delivered torque T' = -T + 2 J (R/r) alpha_5, alpha_5 the measured rail acceleration
  (filtered difference, :data:`RAIL_ACCEL_FILTER`): then the controller's disturbance
  observer (T' - J d omega'/dt) / r gives the braking creep force with its sign turned. Without
  the term it would be off by 2 J (R/r) alpha_5 / r (0.48 N m of 2 N m at mu 0.08 here);
- command T_cmd' = -T_cmd; available torque A' = min(A, |D|): the demand is the envelope,
  so a controller's own anti-windup keeps it from asking for more than the driver does;
- ``torque_demand`` = |D| (4).

Its command u' >= 0 comes back as -min(max(u', 0), |D|), and no brake torque goes to a wheel
whose measured speed is <= 0 (a drive does not motor a stopped wheel backwards). ``none``
(:class:`OpenLoop`) has no loop to mirror: it passes the demand through (no protection: the
baseline that locks). A
user's controller that sets ``brakes = True`` is given the true signals with
``torque_demand`` filled and its command clipped to [D, 0]. ``paper-fuzzy`` is traction-only
(it reads true speeds and a slip target from the law; a run refuses it, slipmj.run.conditions).

Below the demand's ``stop_speed`` of measured rail surface speed the rail counts as stopped
and the brake is released for the rest of the run (a torque source cannot hold a
standstill; the stopping time ends there).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from slipmj.control.signals import Measurements, RigInfo
from slipmj.control.traction import OpenLoop, telemetry_units
from slipmj.scenarios.events import DemandProfile

_new_tuple = tuple.__new__  # a NamedTuple made without its Python-level __new__

RAIL_ACCEL_FILTER = 0.02
"""[s] time constant of the low-pass on the measured rail acceleration (encoder-difference
noise is ~(count / Ts) / Ts at 1 kHz; the rail's deceleration changes over ~0.1 s)."""


MIN_BRAKING_SLIP = 2.0e-3
"""[1] the smallest creepage a shipped controller aims at while braking: twice the encoders'
creepage resolution (the M/T method's 1 us clock over a 1 ms sample resolves 1e-3 of the
speed, hence 1e-3 of creepage, per sample). Below it the slip signal is noise: on SHE at
mu = 0.08 the peak lies at 3.6e-4, where a target cannot be held; SHE transmits mu N at any
larger creepage, Polach's peak lies at 0.65-2.8 % (9-0.5 m/s), above it."""

BRAKING_GAINS: dict[str, dict[str, float]] = {
    "fuzzy": {
        "min_slip_target": MIN_BRAKING_SLIP,
        "initial_slip_target": MIN_BRAKING_SLIP,
        "rail_filter_time": 0.0,
    },
    "peak-seeking": {"slip_target": MIN_BRAKING_SLIP, "rail_filter_time": 0.0},
    "pi": {"rail_filter_time": 0.0},
}
"""Defaults the shipped controllers get in a braking scenario (a scenario's [control.gains]
or --gain still win): their slip targets kept above :data:`MIN_BRAKING_SLIP` (``pi``'s fixed
2e-3 already is); and the rail speed unfiltered: the mirrored wheel speed carries the
measured rail speed (omega' = 2 (R/r) omega_5 - omega), so the observer's rail tracker
(slipmj.control.observer) would filter one side of the slip only (measured: fuzzy's stop
1.17 x the best on SHE with it, 1.06 without)."""


class BrakeDemand:
    """D(t) [N m] from a :class:`DemandProfile`, latched to 0 once the measured rail surface
    speed is below ``stop_speed``."""

    def __init__(self, profile: DemandProfile, rail_radius: float) -> None:
        self.profile = profile
        self.rail_radius = float(rail_radius)
        self.released = False

    def __call__(self, t: float, omega_rail: float) -> float:
        if self.released or self.rail_radius * omega_rail < self.profile.stop_speed:
            self.released = self.released or t >= self.profile.start
            return 0.0
        return self.profile.at(t)


def _no_reverse(command: list[float], omega_wheel: Sequence[float]) -> list[float]:
    """No brake torque on a wheel that has stopped (measured speed <= 0): the drive would
    otherwise motor it backwards; so an unprotected wheel locks (chattering about 0 at the
    sample rate) instead of spinning up in reverse."""
    return [0.0 if w <= 0.0 else x for x, w in zip(command, omega_wheel, strict=True)]


class MirroredBrake:
    """A traction controller as a wheel-slide protection (see the module docstring)."""

    def __init__(self, inner, profile: DemandProfile) -> None:
        self.inner = inner
        self.profile = profile
        self.passthrough = isinstance(inner, OpenLoop)
        self.aware = bool(getattr(inner, "brakes", False))
        self.telemetry_names = (*tuple(getattr(inner, "telemetry_names", ())), "torque_demand")
        self.telemetry_units = {**telemetry_units(inner), "torque_demand": "N·m"}

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        self.info = info
        self.demand = BrakeDemand(self.profile, info.rail_radius[0])
        self._d = 0.0
        self._om5 = None
        self._acc = 0.0
        self._a = 1.0 - math.exp(-info.sample_period / RAIL_ACCEL_FILTER)
        # per axle, k = R / r: 2 k (omega' = 2 k omega_5 - omega) and 2 J k (T' = -T + 2 J k
        # alpha_5), each product taken once, in the order update() used to take it per sample
        ks = [info.rail_radius[i] / info.wheel_radius[i] for i in range(4)]
        self._two_k = tuple(2.0 * k for k in ks)
        self._two_jk = tuple(2.0 * info.wheel_inertia[i] * ks[i] for i in range(4))
        start = [float(x) for x in torque]
        self.inner.reset(info, start if self.aware else [-x for x in start])

    def update(self, m: Measurements) -> Sequence[float]:
        d = self.demand(m.t, m.omega_rail)
        self._d = d
        om5 = m.omega_rail
        if self._om5 is not None:
            self._acc += self._a * ((om5 - self._om5) / m.sample_period - self._acc)
        self._om5 = om5
        if self.passthrough:
            self.inner.update(m)
            return _no_reverse([d] * 4, m.omega_wheel)
        if self.aware:
            out = self.inner.update(m._replace(torque_demand=(d,) * 4))
            return _no_reverse([min(0.0, max(d, float(x))) for x in out], m.omega_wheel)
        mag = -d
        acc = self._acc
        omega, delivered, command, available = (
            m.omega_wheel,
            m.torque_delivered,
            m.torque_command,
            m.torque_available,
        )
        # per-sample cost (issue 14): the four axles written out, no lists
        k2, jk2 = self._two_k, self._two_jk
        om = (
            k2[0] * om5 - omega[0],
            k2[1] * om5 - omega[1],
            k2[2] * om5 - omega[2],
            k2[3] * om5 - omega[3],
        )
        tq = (
            -delivered[0] + jk2[0] * acc,
            -delivered[1] + jk2[1] * acc,
            -delivered[2] + jk2[2] * acc,
            -delivered[3] + jk2[3] * acc,
        )
        cmd = (-command[0], -command[1], -command[2], -command[3])
        a1, a2, a3, a4 = available  # min(a, mag) each, as the builtin compares
        avail = (
            mag if mag < a1 else a1,
            mag if mag < a2 else a2,
            mag if mag < a3 else a3,
            mag if mag < a4 else a4,
        )
        # m._replace(...) without namedtuple's Python-level _replace (per-sample cost)
        mirrored = _new_tuple(Measurements, (m[0], m[1], om, m[3], cmd, tq, avail, (mag,) * 4))
        out = []
        for x in self.inner.update(mirrored):
            x = float(x)
            x = 0.0 if 0.0 > x else x  # -min(max(x, 0.0), mag)
            out.append(-(mag if mag < x else x))
        return _no_reverse(out, omega)

    def telemetry(self) -> Sequence[float]:
        return (*tuple(self.inner.telemetry()), self._d)


def make_braking_sampler(config):
    """The run's sampler for a scenario with a brake demand: the scenario's controller (with
    its gains, or ``none`` under ``[control] mode = "none"``) inside :class:`MirroredBrake`,
    behind the usual encoders and actuator (:func:`slipmj.control.sampler.make_sampler`)."""
    from slipmj.control.sampler import build_controller, make_sampler, sensor_settings

    ctl = config.control
    _spec, _rise, _rail, gains = sensor_settings(ctl.gains)
    if isinstance(ctl.controller, str):
        gains = {**BRAKING_GAINS.get(ctl.controller, {}), **gains}
    inner = OpenLoop() if ctl.mode == "none" else build_controller(ctl.controller, gains)
    return make_sampler(config, controller=MirroredBrake(inner, config.scenario.demand))
