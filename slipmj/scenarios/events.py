"""What a scenario does to the rig during a run: friction and condition events, a brake demand.

``[[experiment.events]]`` entries have ``t`` [s], ``axle`` (1-4), an optional ``ramp`` [s]
(the change is linear over it) and at least one of

- ``friction`` [1]: the axle's friction coefficient from then on (a :class:`FrictionEvent`);
- ``condition``: the rail's condition, ``dry``, ``wet`` or ``leaf``: the creep law's shape
  (Polach's presets, :mod:`slipmj.contact.conditions`; a :class:`ConditionEvent`). Only a
  Polach law has conditions.

``[experiment.demand]`` is the driver's torque demand (issue 11, braking): ``t`` [s] and
``torque`` [N m] (one value a time, the same on every motor, <= 0: a brake demand), linear
between the points and held after the last; ``stop_speed`` [m/s] (default
:data:`DEFAULT_STOP_SPEED`): the rail counts as stopped once its surface speed is below it,
and the brake is then released (a torque-source brake cannot hold a standstill; the run's
stopping time ends there). With a controller, a wheel-slide protection limits the demand
(:mod:`slipmj.control.braking`); under ``[control] mode = "none"`` the motors get the demand.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from slipmj.contact.conditions import CONDITION_NAMES
from slipmj.errors import InputError
from slipmj.params import N_AXLES
from slipmj.scenarios.fields import number as _num
from slipmj.scenarios.fields import only as _only

DEFAULT_STOP_SPEED = 0.3
"""[m/s] rail surface speed below which the rail counts as stopped (~1 km/h: below it a
wheel-slide protection has no slip signal left at 1 kHz with 2048-line encoders)."""


@dataclass(frozen=True)
class FrictionEvent:
    """At time t [s], axle (1-based) gets friction mu [1]."""

    t: float
    axle: int
    friction: float
    ramp: float = 0.0
    """[s] the change is linear over this time from t (0: a step)."""


@dataclass(frozen=True)
class ConditionEvent:
    """At time t [s], axle (1-based) gets the rail condition ``condition`` (dry, wet, leaf):
    the creep law's shape; over ``ramp`` [s] the parameters change linearly."""

    t: float
    axle: int
    condition: str
    ramp: float = 0.0


@dataclass(frozen=True)
class DemandProfile:
    """The driver's torque demand [N m] on every motor: piecewise linear through (t [s],
    torque [N m]), held after the last point; the brake is released once the rail surface
    speed is below ``stop_speed`` [m/s]."""

    t: tuple[float, ...]
    torque: tuple[float, ...]
    stop_speed: float = DEFAULT_STOP_SPEED

    def at(self, time: float) -> float:
        """The demand [N m] at ``time`` [s] (before the release)."""
        ts, qs = self.t, self.torque
        if time <= ts[0]:
            return qs[0]
        for k in range(1, len(ts)):
            if time <= ts[k]:
                span = ts[k] - ts[k - 1]
                f = (time - ts[k - 1]) / span if span > 0 else 1.0
                return qs[k - 1] + f * (qs[k] - qs[k - 1])
        return qs[-1]

    @property
    def start(self) -> float:
        """[s] when the demand first departs from zero (the stopping time counts from it)."""
        for k, q in enumerate(self.torque):
            if q != 0.0:
                return self.t[k - 1] if k > 0 else 0.0  # held from t = 0
        return math.inf

    def to_dict(self) -> dict:
        return {"t": list(self.t), "torque": list(self.torque), "stop_speed": self.stop_speed}


def parse_events(exp: dict, where: str) -> tuple[list[FrictionEvent], list[ConditionEvent]]:
    """[[experiment.events]], each list sorted by time; a time past t_end is checked by the
    run (which skips it with a note when t_end was shortened)."""
    raw_events = exp.get("events", [])
    if not isinstance(raw_events, list):
        raise InputError(
            where, "experiment.events", raw_events, "an array of tables [[experiment.events]]"
        )
    events, conditions = [], []
    for k, ev in enumerate(raw_events):
        p = f"experiment.events[{k}]"
        if not isinstance(ev, dict):
            raise InputError(where, p, ev, "a table with t, axle, friction and/or condition")
        _only(ev, {"t", "axle", "friction", "condition", "ramp"}, where, p)
        t = _num(ev, "t", where, p, low=0.0, allowed="a finite time >= 0 [s]")
        axle = ev.get("axle")
        if isinstance(axle, bool) or not isinstance(axle, int) or not 1 <= axle <= N_AXLES:
            raise InputError(where, f"{p}.axle", axle, f"an axle number 1..{N_AXLES}")
        ramp = _num(ev, "ramp", where, p, 0.0, low=0.0, allowed="a duration >= 0 [s]")
        if "friction" not in ev and "condition" not in ev:
            raise InputError(
                where,
                f"{p}.friction",
                None,
                "required: friction and/or condition (the event's change)",
            )
        if "friction" in ev:
            mu = _num(
                ev,
                "friction",
                where,
                p,
                low=1e-12,
                high=1.5,
                allowed="a friction coefficient in (0, 1.5]",
            )
            events.append(FrictionEvent(t=t, axle=axle, friction=mu, ramp=ramp))
        if "condition" in ev:
            cond = ev["condition"]
            if cond not in CONDITION_NAMES:
                raise InputError(
                    where, f"{p}.condition", cond, "one of " + ", ".join(CONDITION_NAMES)
                )
            conditions.append(ConditionEvent(t=t, axle=axle, condition=cond, ramp=ramp))
    events.sort(key=lambda e: e.t)
    conditions.sort(key=lambda e: e.t)
    return events, conditions


def parse_demand(exp: dict, where: str) -> DemandProfile | None:
    """[experiment.demand], or None."""
    raw = exp.get("demand")
    if raw is None:
        return None
    key = "experiment.demand"
    if not isinstance(raw, dict):
        raise InputError(where, key, raw, "a table with t = [...] and torque = [...]")
    _only(raw, {"t", "torque", "stop_speed"}, where, key)
    out = []
    for name in ("t", "torque"):
        x = raw.get(name)
        ok = (
            isinstance(x, list)
            and len(x) >= 1
            and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in x
            )
        )
        if not ok:
            raise InputError(where, f"{key}.{name}", x, "a non-empty list of finite numbers")
        out.append(tuple(float(v) for v in x))
    ts, qs = out
    if len(ts) != len(qs):
        raise InputError(where, f"{key}.torque", list(qs), f"{len(ts)} values, one per t")
    if any(b < a for a, b in zip(ts, ts[1:], strict=False)) or ts[0] < 0:
        raise InputError(where, f"{key}.t", list(ts), "times >= 0 in increasing order [s]")
    bad = [q for q in qs if q > 0.0]
    if bad:
        raise InputError(
            where, f"{key}.torque", bad[0], "a brake demand <= 0 [N m] (traction needs none)"
        )
    stop = _num(
        raw,
        "stop_speed",
        where,
        key,
        DEFAULT_STOP_SPEED,
        positive=True,
        allowed="a rail surface speed > 0 [m/s]",
    )
    return DemandProfile(t=ts, torque=qs, stop_speed=stop)


def events_to_dicts(events, conditions) -> list[dict]:
    """Both kinds of event as the file's [[experiment.events]] tables (time order)."""
    rows = [
        {"t": e.t, "axle": e.axle, "friction": e.friction} | ({"ramp": e.ramp} if e.ramp else {})
        for e in events
    ] + [
        {"t": c.t, "axle": c.axle, "condition": c.condition} | ({"ramp": c.ramp} if c.ramp else {})
        for c in conditions
    ]
    return sorted(rows, key=lambda r: r["t"])
