"""What a scenario's events make of a quantity over time: the one friction timeline.

The run's metrics (sliding thresholds, the final mu) and the recording (mu N beside the creep
force, the arrows' scale) both read friction over time from :func:`friction_timeline`, and
the creep law in force (a condition event changes its shape) from :func:`law_timeline` over
:func:`condition_steps`, the same steps the plant is given; so none of them can disagree about
when an event takes effect.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from slipmj.scenarios.events import ConditionEvent, FrictionEvent

EVENT_TIME_TOL = 1e-12
"""[s] A sample at the event's time already shows the new friction (times are sums of dt, so
a sample meant to be at the event time may be short of it by rounding)."""


def friction_timeline(
    initial: Sequence[float], events: Iterable[FrictionEvent], t: np.ndarray
) -> np.ndarray:
    """Each axle's friction [1] at each time of ``t`` [s] (n,) as an (n, 4) array: ``initial``
    (per axle, the parameter set's) until an event, then the event's value from the first
    sample at or after its time; later events win."""
    t = np.asarray(t, dtype=float)
    mu = np.tile(np.asarray(initial, dtype=float), (t.shape[0], 1))
    for ev in sorted(events, key=lambda e: e.t):
        mu[t >= ev.t - EVENT_TIME_TOL, ev.axle - 1] = ev.friction
    return mu


RAMP_STEP = 0.02
"""[s] a ramped event is applied as steps this far apart (the plant changes mu or the law
between steps only; the metrics and the recording read the same steps)."""


def ramp_fractions(ramp: float) -> list[float]:
    """The fractions (0, 1] of a ramp's steps, RAMP_STEP apart (a step: [1.0])."""
    n = int(math.ceil(ramp / RAMP_STEP - 1e-9)) if ramp > 0 else 0
    return [k / n for k in range(1, n)] + [1.0]


def condition_steps(base_law, conditions: Iterable[ConditionEvent]) -> list[tuple[float, int, Any]]:
    """The creep-law changes as (t [s], axle 1-based, law) steps in time order: each
    condition event's law (:func:`slipmj.contact.conditions.condition_law` of ``base_law``),
    a ramped one as steps every RAMP_STEP blending from the law then in force."""
    from slipmj.contact.conditions import blend, condition_law

    now = {axle: base_law for axle in range(1, 5)}
    out: list[tuple[float, int, Any]] = []
    for ev in sorted(conditions, key=lambda e: e.t):
        start, end = now[ev.axle], condition_law(base_law, ev.condition)
        for f in ramp_fractions(ev.ramp):
            out.append((ev.t + f * ev.ramp, ev.axle, blend(start, end, f)))
        now[ev.axle] = end
    out.sort(key=lambda s: s[0])
    return out


def law_timeline(
    base_law, steps: Sequence[tuple[float, int, Any]], t: np.ndarray
) -> tuple[np.ndarray, list]:
    """Each axle's creep law at each time of ``t`` [s] as (an (n, 4) array of indices into
    the returned list of laws, that list): ``base_law`` (index 0) until a step, then the
    step's law from the first sample at or after its time (the rule of
    :func:`friction_timeline`)."""
    t = np.asarray(t, dtype=float)
    laws = [base_law]
    index = np.zeros((t.shape[0], 4), dtype=int)
    for te, axle, law in sorted(steps, key=lambda s: s[0]):
        laws.append(law)
        index[t >= te - EVENT_TIME_TOL, axle - 1] = len(laws) - 1
    return index, laws
