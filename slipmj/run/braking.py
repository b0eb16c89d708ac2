"""Braking metrics (issue 11): stopping time, lock-ups, and the best stop the adhesion allows.

For a scenario with a brake demand (``[experiment.demand]``), from the run's series:

- **stopping time**: from the demand's start (when it first departs from 0) to the first
  sample where the rail's surface speed R omega_5 is at or below the demand's
  ``stop_speed`` (linear between the samples around it); null if the rail does not stop;
- **lock-up**: a wheel is locked while its creepage is at or below -:data:`LOCK_CREEPAGE`
  (its surface turns at 10 % of the rail's or less, or backwards) and the rail still moves
  (R omega_5 above the stop speed); the longest lock-up per axle is the longest run of such
  samples (from the first to the last, plus one record interval);
- **best achievable stopping time**: an independent calculation, not a run of any
  controller: the rail's equation J_eq d omega_5/dt = -sum_i R_i F_i - c omega_5 integrated
  (scipy's solve_ivp, RK45, an event at the stop speed) with every wheel at the most its
  contact can transmit at that moment -- the law's peak force (the law and friction then in
  force, the run's median normal load, the rail speed) -- or at what the driver's demand
  gives, if that is less: a wheel that follows the rail (omega = (R/r) omega_5) on demand
  D transmits (|D| - J_w (R/r) |d omega_5/dt|) / r. The plant's own inertias and the set's
  c. No controller can stop the rail sooner (the demand is the most the motors are asked).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slipmj.contact import contact_coefficients
from slipmj.run.conditions import run_law_steps
from slipmj.scenarios import FrictionEvent
from slipmj.scenarios.timeline import friction_timeline, law_timeline

LOCK_CREEPAGE = 0.9
"""[1] a wheel is locked at creepage <= -0.9: its surface speed is at most 10 % of the
rail's ("wheel speed ~ 0"; a wheel turning backwards counts too)."""

_PEAK_GRID = np.geomspace(1e-7, 1.0, 701)
"""Creepages of the peak-force scan (as slipmj.run.metrics scans the available force)."""


def _peak_force(law, v: float, load: float, mu: float, contact) -> float:
    return max(law(float(x) * v, v, load, mu, contact)[0] for x in _PEAK_GRID)


class _PeakTable:
    """Axle i's peak force [N] against rail surface speed, per (law, friction) in force;
    interpolated in log speed on 24 speeds (the peak moves smoothly with speed)."""

    def __init__(self, config, i: int, load: float, v_max: float) -> None:
        self.config, self.i, self.load = config, i, load
        self.contact = contact_coefficients(config.params)[i]
        self.grid = np.geomspace(0.01, max(v_max, 0.02), 24)
        self._cache: dict = {}

    def __call__(self, law, mu: float, v: float) -> float:
        key = (id(law), mu)
        if key not in self._cache:
            self._cache[key] = [
                _peak_force(law, float(s), self.load, mu, self.contact) for s in self.grid
            ]
        lv = math.log(min(max(v, self.grid[0]), self.grid[-1]))
        return float(np.interp(lv, np.log(self.grid), self._cache[key]))


def best_stopping_time(config, series: dict, inertias, friction_steps) -> float | None:
    """The best achievable stopping time [s] (module docstring), from the demand's start.
    ``friction_steps``: the run's (t, axle, mu) steps (slipmj.run.metrics.friction_steps)."""
    from scipy.integrate import solve_ivp

    sc, p = config.scenario, config.params
    demand = sc.demand
    if not math.isfinite(demand.start):
        return None  # a demand that stays 0: no braking to time
    axles = p.axles
    j_w, j_eq = inertias if inertias else ([a.wheel_inertia for a in axles], p.rail_inertia)
    c = p.shaft.damping
    big_r = np.array([a.rail_radius for a in axles])
    r = np.array([a.wheel_radius for a in axles])
    k = big_r / r
    loads = np.median(series["normal_load"], axis=0)
    w0 = float(series["omega_rail"][0])
    tables = [_PeakTable(config, i, float(loads[i]), big_r[i] * abs(w0) * 1.05) for i in range(4)]
    f_steps = [FrictionEvent(t=te, axle=ax, friction=mu) for te, ax, mu in friction_steps]
    l_steps = run_law_steps(config)
    mu0 = [a.friction for a in axles]
    stop_w = demand.stop_speed / float(p.rail.radius)

    def accel(t: float, w5: float) -> float:
        tt = np.array([t])
        mu = friction_timeline(mu0, f_steps, tt)[0]
        li, laws = law_timeline(config.creep_law, l_steps, tt)
        d = abs(demand.at(t))
        peak = [tables[i](laws[li[0, i]], float(mu[i]), big_r[i] * w5) for i in range(4)]
        # demand-limited wheels follow the rail: their inertia joins the rail's
        limited = [d / r[i] < peak[i] for i in range(4)]
        for _ in range(3):
            num = -c * w5 - sum(big_r[i] * (d / r[i] if limited[i] else peak[i]) for i in range(4))
            den = j_eq + sum(j_w[i] * k[i] ** 2 for i in range(4) if limited[i])
            a = num / den
            new = [(d + j_w[i] * k[i] * a) / r[i] < peak[i] for i in range(4)]
            if new == limited:
                break
            limited = new
        return a

    def stopped(t, y):
        return y[0] - stop_w

    stopped.terminal = True
    t0 = 0.0
    t_max = float(series["t"][-1]) * 4 + 10.0
    sol = solve_ivp(
        lambda t, y: [accel(t, y[0])],
        (t0, t_max),
        [w0],
        method="RK45",
        events=stopped,
        max_step=0.005,
        rtol=1e-8,
        atol=1e-9,
    )
    if not sol.t_events[0].size:
        return None
    return float(sol.t_events[0][0] - demand.start)


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) indices of each run of True in a 1-D mask."""
    edges = np.diff(np.concatenate(([0], mask.astype(int), [0])))
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1) - 1
    return list(zip(starts.tolist(), ends.tolist(), strict=True))


def braking_metrics(config, series: dict, inertias, friction_steps) -> dict[str, Any] | None:
    """``summary['braking']`` of a run with a brake demand (module docstring), else None."""
    demand = config.scenario.demand
    if demand is None:
        return None
    t = series["t"]
    v = float(config.params.rail.radius) * series["omega_rail"]
    t0 = demand.start
    after = np.flatnonzero((t >= t0 - 1e-12) & (v <= demand.stop_speed))
    t_stop = None
    if after.size:
        j = int(after[0])
        if j > 0 and v[j - 1] > v[j]:  # linear between the samples around the crossing
            f = (v[j - 1] - demand.stop_speed) / (v[j - 1] - v[j])
            t_stop = float(t[j - 1] + f * (t[j] - t[j - 1]))
        else:
            t_stop = float(t[j])
    moving = v > demand.stop_speed
    if t_stop is not None:
        moving &= t < t_stop
    locked = (series["creepage"] <= -LOCK_CREEPAGE) & moving[:, None]
    record_dt = config.scenario.record_dt
    longest, lock_time = [], []
    for i in range(4):
        spans = [t[b] - t[a] + record_dt for a, b in _runs(locked[:, i])]
        longest.append(float(max(spans)) if spans else 0.0)
        lock_time.append(float(sum(spans)))
    best = best_stopping_time(config, series, inertias, friction_steps)
    stopping = None if t_stop is None else t_stop - t0
    return {
        "demand_start": t0,
        "stop_speed": demand.stop_speed,
        "stopping_time": stopping,
        "best_stopping_time": best,
        "stopping_time_over_best": (stopping / best) if stopping and best else None,
        "lock_creepage": -LOCK_CREEPAGE,
        "longest_lockup": longest,
        "time_locked": lock_time,
    }
