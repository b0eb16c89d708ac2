"""Where a creep law's adhesion peak lies: the queries the run, its controller and its metrics ask.

Pure functions of a creep law (the seam of :mod:`slipmj.contact.laws`) and a parameter set;
no MuJoCo, no run configuration. The peak is found by a coarse log scan refined with
scipy.optimize (bounded scalar minimisation), the creepage where the force reaches a fraction
of it by scipy.optimize.brentq.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from slipmj.contact.coefficients import contact_coefficients
from slipmj.contact.laws import (
    MIN_ROLLING_SPEED,
    ContactCoefficients,
    contact_arrays,
    effective_friction,
)
from slipmj.diskcache import canonical, memo
from slipmj.params import RigParameters

PEAK_FRACTION = 0.999
"""The 'peak creepage' is where the creep force reaches this fraction of its maximum."""

_SCAN = np.geomspace(1e-7, 1.0, 141)
"""Creepages [1] of the coarse scan for the force maximum (5 % apart, up to 100 % slip)."""


def creepage_at_force_fraction(
    law: Callable,
    fraction: float,
    rolling_speed: float,
    normal_load: float,
    friction: float,
    contact: ContactCoefficients,
) -> float:
    """Smallest positive creepage [1] at which the law's force reaches ``fraction`` of its
    maximum over creepages up to 1 (100 % slip), at ``rolling_speed`` [m/s], ``normal_load``
    [N] and ``friction`` [1].

    The maximum: the best point of a log scan, refined by a bounded minimisation between its
    neighbours (a saturating law's plateau is its maximum). The creepage: brentq between the
    scan points that bracket ``fraction`` x maximum.

    A shipped law (one with a vectorised form: a pure function of its arguments) is
    answered from a cache, so runs of a sweep that share a contact ask each question once.
    """
    if hasattr(law, "vectorized"):
        try:
            return _cached(law, fraction, rolling_speed, normal_load, friction, contact)
        except TypeError:  # an unhashable argument: no cache
            pass
    return _creepage_at_force_fraction(law, fraction, rolling_speed, normal_load, friction, contact)


def _finite_or_inf(f: float) -> float:
    """np.nan_to_num(f, nan=-inf) for a float, without its ~8 us per call."""
    if f != f:
        return -math.inf
    if f == math.inf:
        return sys.float_info.max
    if f == -math.inf:
        return -sys.float_info.max
    return f


@functools.lru_cache(maxsize=8192)
def _cached(law, fraction, rolling_speed, normal_load, friction, contact) -> float:
    return _creepage_at_force_fraction(law, fraction, rolling_speed, normal_load, friction, contact)


def _creepage_at_force_fraction(
    law: Callable,
    fraction: float,
    rolling_speed: float,
    normal_load: float,
    friction: float,
    contact: ContactCoefficients,
) -> float:
    # scipy.optimize is imported here, not at module import: it costs ~0.25 s of start-up
    # (issue 14) and only these queries need it
    from scipy.optimize import brentq, minimize_scalar

    v = max(abs(rolling_speed), 1e-9)

    def force(xi: float) -> float:
        return law(xi * v, v, normal_load, friction, contact)[0]

    # a user's law may be undefined (NaN) somewhere, e.g. in gross slip: skip those points
    if hasattr(law, "vectorized"):  # the same values (tests/test_batch_laws.py), one call
        forces = law.vectorized(_SCAN * v, v, normal_load, friction, contact_arrays(contact))[0]
    else:
        forces = np.array([force(x) for x in _SCAN])
    forces[~np.isfinite(forces)] = -np.inf
    i = int(np.argmax(forces))
    peak, x_peak = float(forces[i]), float(_SCAN[i])
    if 0 < i < len(_SCAN) - 1:
        best = minimize_scalar(
            lambda s: -_finite_or_inf(force(float(np.exp(s)))),
            bounds=(np.log(_SCAN[i - 1]), np.log(_SCAN[i + 1])),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -float(best.fun) > peak:
            peak, x_peak = -float(best.fun), float(np.exp(best.x))
    target = fraction * peak
    above = np.flatnonzero(forces >= target)
    b = min(float(_SCAN[above[0]]), x_peak) if above.size else x_peak
    below = _SCAN[_SCAN < b]
    a = float(below[-1]) if below.size else 0.0
    if force(a) >= target:  # a law with F(0) > 0 (a user's): the smallest creepage is a
        return a
    return float(brentq(lambda x: force(x) - target, a, b, xtol=1e-18, rtol=1e-15))


def axle_creepages(
    params: RigParameters,
    law: Callable,
    axle: int,
    fraction: float,
    speeds: Sequence[float] | np.ndarray,
    friction: float | None = None,
) -> np.ndarray:
    """Creepage [1] where axle ``axle``'s (0-based) creep force reaches ``fraction`` of its
    peak, at each rolling speed in ``speeds`` [m/s] and ``friction`` [1] (default: the set's),
    at the axle's normal load and contact."""
    a = params.axles[axle]
    c = contact_coefficients(params)[axle]
    mu = a.friction if friction is None else friction
    return np.asarray(
        [creepage_at_force_fraction(law, fraction, float(v), a.normal_load, mu, c) for v in speeds]
    )


def start_speed(params: RigParameters, axle: int, omega_rail: float) -> float:
    """Axle's (0-based) rail surface speed R omega_rail [m/s], floored as the laws floor it."""
    return max(abs(params.axles[axle].rail_radius * omega_rail), MIN_ROLLING_SPEED)


PEAK_CODE = ("slipmj/contact/*.py", "slipmj/params/*.py")
"""The modules a peak query's result comes from (its cache key, slipmj.diskcache)."""


def _law_key(law: Callable):
    """A shipped law (a slipmj dataclass: its class and field values) as a cache key part, or
    None for any other callable (a user's law: its results are never cached)."""
    kind = type(law)
    if dataclasses.is_dataclass(law) and kind.__module__.startswith("slipmj."):
        return [f"{kind.__module__}.{kind.__qualname__}", canonical(law)]
    return None


def _law_source(law: Callable) -> tuple[str, ...]:
    """The source file of the law's class (relative to the package's parent), for the key."""
    path = getattr(sys.modules.get(type(law).__module__), "__file__", None)
    root = Path(__file__).resolve().parents[2]
    try:
        return (Path(path).resolve().relative_to(root).as_posix(),) if path else ()
    except ValueError:
        return ()


def _on_disk(kind: str, params: RigParameters, law: Callable, args: tuple, compute: Callable):
    """``compute()`` through the user cache (slipmj.diskcache) for a shipped law: these
    queries (scipy.optimize, ~1 s with its import) are most of a short run's start-up. The
    key holds the set's values, the law's class and fields, the arguments and the source of
    slipmj.contact, slipmj.params and the law's own module."""
    law_key = _law_key(law)
    if law_key is None:
        return compute()
    key = {"params": canonical(params), "law": law_key, "args": canonical(args)}
    return memo(f"peaks-{kind}", key, compute, code=PEAK_CODE + _law_source(law))


def slip_targets(
    params: RigParameters, law: Callable, fraction: float, omega_rail: float
) -> list[float]:
    """Per axle, the creepage [1] where the force reaches ``fraction`` of its peak at the rail
    speed ``omega_rail`` [rad/s] (a slip controller's target, just under the adhesion peak)."""
    args = (float(fraction), float(omega_rail))
    return _on_disk(
        "targets", params, law, args, lambda: _slip_targets(params, law, fraction, omega_rail)
    )


def _slip_targets(
    params: RigParameters, law: Callable, fraction: float, omega_rail: float
) -> list[float]:
    return [
        float(axle_creepages(params, law, i, fraction, [start_speed(params, i, omega_rail)])[0])
        for i in range(len(params.axles))
    ]


def peak_creepages(params: RigParameters, law: Callable, omega_rail: float) -> list[float]:
    """Per axle, the peak creepage [1] (:data:`PEAK_FRACTION`) at ``omega_rail`` [rad/s]."""
    return slip_targets(params, law, PEAK_FRACTION, omega_rail)


def peak_creepage_curve(
    params: RigParameters, law: Callable, axle: int, friction: float, v_max: float
) -> tuple[np.ndarray, np.ndarray]:
    """(rolling speeds [m/s], peak creepage [1]) on a 16-point log grid from the laws' speed
    floor up to ``v_max`` [m/s] for one axle (0-based) at ``friction``: a law like Polach's
    moves its peak with speed."""

    def compute():
        v = np.geomspace(MIN_ROLLING_SPEED, max(v_max, 2 * MIN_ROLLING_SPEED), 16)
        return v.tolist(), axle_creepages(params, law, axle, PEAK_FRACTION, v, friction).tolist()

    args = (int(axle), float(friction), float(v_max))
    v, xi = _on_disk("curve", params, law, args, compute)
    return np.asarray(v, dtype=float), np.asarray(xi, dtype=float)


def slip_target_schedule(
    params: RigParameters, law: Callable, fraction: float, omega_rail: float
) -> list[tuple[tuple[float, ...], tuple[float, ...]]] | None:
    """Per axle (rail surface speeds [m/s], targets [1]) on a 24-point log grid up to 1.2 x
    the eq-56 rail speed (or ``omega_rail`` [rad/s] if higher), or None when the law's target
    does not move with speed (SHE: spread within 0.1 %)."""
    args = (float(fraction), float(omega_rail))
    table = _on_disk(
        "schedule",
        params,
        law,
        args,
        lambda: _slip_target_schedule(params, law, fraction, omega_rail),
    )
    if table is None:
        return None
    return [(tuple(v), tuple(x)) for v, x in table]


def _slip_target_schedule(params, law, fraction, omega_rail):
    mu = [effective_friction(law, a.friction) for a in params.axles]
    w5_max = sum(m * a.normal_load * a.rail_radius for m, a in zip(mu, params.axles, strict=True))
    w5_max = 1.2 * max(w5_max / max(params.shaft.damping, 1e-12), abs(omega_rail))
    table = []
    for i, a in enumerate(params.axles):
        v = np.geomspace(0.05, max(a.rail_radius * w5_max, 0.1), 24)
        x = axle_creepages(params, law, i, fraction, v)
        table.append((tuple(float(s) for s in v), tuple(float(y) for y in x)))
    spread = max(max(x) / min(x) for _v, x in table)
    return None if spread < 1.001 else table
