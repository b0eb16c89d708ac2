"""Headline numbers of a run, computed from its series (no re-simulation).

Definitions (also in README.md):

- **sliding**: axle i slides at a sample when |creepage_i| exceeds ``SLIDE_FACTOR`` times its
  peak creepage (the creepage where the law's force reaches 99.9 % of its maximum, at the
  axle's normal load, the friction in force at that time and the rail speed then) — well past
  the adhesion peak. ``sliding_axles`` lists the
  axles (1-based) that slide over the whole final window (the last ``min(1 s, 5 % of t_end)``).
- **re-adhesion time**: the first time after which no axle slides for the rest of the run
  (null if an axle still slides at the end; 0 if none ever slid).
- **adhesion utilisation**: sum F_i / sum mu_i N_i at the last sample (per axle F_i / mu_i N_i),
  mu_i the friction the law uses (Polach's presets carry their own mu0).
- **eq 56**: omega_5 = sum mu_i N_i R_i / c for this run's final mu, N, R and c.
- **energy audit**: motor work = delta kinetic energy + creep dissipation + bearing
  dissipation; the residual is relative to the motor work.
- ``adhesion`` (issue 11, :func:`adhesion_metrics`): **utilisation of the available force**
  sum F_i / sum F_peak,i per sample, F_peak the law's peak at that sample's friction, normal
  load and rail speed, time-averaged over the run and per axle; per friction event (a window
  from the event to the next): the same over the window (all axles, and the worst changed
  axle), from 2 s after the change (``utilisation_after_2s``), time sliding and slide starts
  of the changed axles, their peak slip velocity |r w - R w5| [m/s], slip energy
  int F w dt [J], re-adhesion (last sliding sample after the event), and
  ``torque_within_limit_after``: the first time every changed axle's torque is within
  r F_peak; over the run: time sliding, slide starts, peak slip velocity per axle, slip
  energy, torque total variation per second [N m/s] at the record rate. In a braking
  scenario (a brake demand) force and torque count in the braking direction (sign turned);
  its own metrics are ``braking`` (:mod:`slipmj.run.braking`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slipmj.contact import (
    contact_coefficients,
    effective_friction,
    peak_creepage_curve,
    peak_creepages,
    slip_targets,
)
from slipmj.motor import rating_excess
from slipmj.run.braking import braking_metrics
from slipmj.run.conditions import run_law_timeline
from slipmj.run.config import RunConfig
from slipmj.scenarios import FrictionEvent
from slipmj.scenarios.timeline import RAMP_STEP
from slipmj.scenarios.timeline import friction_timeline as scenario_friction

SLIDE_FACTOR = 2.0
"""Sliding threshold, in units of the axle's peak creepage."""


def friction_steps(config: RunConfig) -> list[tuple[float, int, float]]:
    """The friction changes as (t [s], axle 1-based, mu [1]) steps in time order: a ramped
    event becomes steps every RAMP_STEP from the friction then in force to its value."""
    now = {i + 1: a.friction for i, a in enumerate(config.params.axles)}
    out: list[tuple[float, int, float]] = []
    for ev in sorted(config.scenario.events, key=lambda e: e.t):
        n = int(math.ceil(ev.ramp / RAMP_STEP - 1e-9)) if ev.ramp > 0 else 0
        start = now[ev.axle]
        for k in range(1, n):
            out.append((ev.t + k * ev.ramp / n, ev.axle, start + (ev.friction - start) * k / n))
        out.append((ev.t + ev.ramp, ev.axle, ev.friction))
        now[ev.axle] = ev.friction
    out.sort(key=lambda s: s[0])
    return out


def friction_timeline(config: RunConfig, t: np.ndarray) -> np.ndarray:
    """Each axle's friction at each sample time (n, 4), the scenario's events applied (ramps
    as their steps, :func:`friction_steps`), by the one timeline rule of
    :mod:`slipmj.scenarios.timeline`."""
    steps = [FrictionEvent(t=te, axle=axle, friction=mu) for te, axle, mu in friction_steps(config)]
    return scenario_friction([a.friction for a in config.params.axles], steps, t)


def _law_cases(config: RunConfig, t: np.ndarray, i: int, mu_t: np.ndarray):
    """(rows, mu, law) of axle i (0-based): each friction and creep law in force together
    (the law changes only with condition events, :mod:`slipmj.run.conditions`)."""
    index, laws = run_law_timeline(config, t)
    for li in np.unique(index[:, i]):
        for mu in np.unique(mu_t[index[:, i] == li, i]):
            yield (index[:, i] == li) & (mu_t[:, i] == mu), float(mu), laws[li]


def sliding_thresholds(config: RunConfig, t: np.ndarray, omega_rail: np.ndarray) -> np.ndarray:
    """SLIDE_FACTOR x the peak creepage at each sample (n, 4): at the friction and creep law
    then in force and the rail speed then (interpolated on a log grid of speeds)."""
    mu_t = friction_timeline(config, t)
    out = np.empty_like(mu_t)
    for i, axle in enumerate(config.params.axles):
        speed = np.maximum(np.abs(axle.rail_radius * omega_rail), 0.01)
        for rows, mu, law in _law_cases(config, t, i, mu_t):
            v, xi = peak_creepage_curve(config.params, law, i, mu, float(speed.max()))
            out[rows, i] = SLIDE_FACTOR * np.interp(np.log(speed[rows]), np.log(v), xi)
    return out


def summarize(
    config: RunConfig,
    series: dict[str, np.ndarray],
    energy: dict[str, float],
    telemetry_names,
    *,
    inertias: tuple[list[float], float] | None = None,
) -> tuple[dict[str, Any], list[dict[str, Any]], dict[str, Any]]:
    """(summary, events, derived) of a run; see the module docstring for the definitions.
    ``inertias``: (J_w per axle, J_eq) [kg m^2] the plant used (default: the set's)."""
    peaks = peak_creepages(config.params, config.creep_law, config.scenario.omega_rail)

    sc = config.scenario
    p = config.params
    t = series["t"]
    xi = series["creepage"]
    force = series["creep_force"]
    load = series["normal_load"]
    law_index, laws = run_law_timeline(config, t[-1:])
    mu = [
        effective_friction(laws[law_index[0, i]], float(x))
        for i, x in enumerate(friction_timeline(config, t)[-1])
    ]
    thresholds = sliding_thresholds(config, t, series["omega_rail"])
    sliding = np.abs(xi) > thresholds

    window = min(1.0, 0.05 * sc.t_end)
    in_window = t >= t[-1] - window - 1e-12
    sliding_axles = [i + 1 for i in range(4) if sliding[in_window, i].all()]

    events: list[dict[str, Any]] = []
    for i in range(4):
        s = sliding[:, i]
        if s[0]:
            events.append({"t": float(t[0]), "axle": i + 1, "event": "sliding at start"})
        changes = np.flatnonzero(s[1:] != s[:-1]) + 1
        for j in changes:
            kind = "starts sliding" if s[j] else "re-adheres"
            events.append({"t": float(t[j]), "axle": i + 1, "event": kind})
    events.sort(key=lambda e: (e["t"], e["axle"]))

    any_slide = sliding.any(axis=1)
    if not any_slide.any():
        readhesion = 0.0
    elif any_slide[-1]:
        readhesion = None
    else:
        last = int(np.flatnonzero(any_slide)[-1])
        readhesion = float(t[last + 1])

    mu_n = np.asarray(mu) * load[-1]
    util_axle = (force[-1] / mu_n).tolist()
    util = float(force[-1].sum() / mu_n.sum())
    drive = sum(mu[i] * load[-1, i] * p.axles[i].rail_radius for i in range(4))
    eq56 = drive / p.shaft.damping if p.shaft.damping > 0 else math.inf  # c = 0: no limit

    rating = rating_excess(p, series["torque"], series["omega_wheel"])
    w = energy["motor_work"]
    dke = energy["kinetic_energy_end"] - energy["kinetic_energy_start"]
    residual = w - dke - energy["creep_dissipation"] - energy["bearing_dissipation"]
    om5 = series["omega_rail"]

    summary: dict[str, Any] = {
        "scenario": sc.name,
        "description": sc.description,
        "model": config.model,
        "control": config.control.mode,
        "selection": config.control.selection if config.control.mode != "none" else None,
        "motor": sc.motor,
        "creep_law": sc.creep_law,
        "params": p.name,
        "t_end": float(t[-1]),
        "t_end_requested": sc.t_end,
        "dt": sc.dt,
        "omega_rail_end": float(om5[-1]),
        "omega_wheel_end": [float(x) for x in series["omega_wheel"][-1]],
        "omega_rail_eq56": float(eq56),
        "omega_rail_end_over_eq56": float(om5[-1] / eq56) if eq56 else None,
        "t_95": None,  # defined and set by slipmj.run.checks.settle_summary
        "sliding_axles": sliding_axles,
        "sliding_threshold_creepage": [float(x) for x in thresholds[-1]],
        "readhesion_time": readhesion,
        "adhesion_utilization": util,
        "adhesion_utilization_per_axle": util_axle,
        "creepage_end": [float(x) for x in xi[-1]],
        "normal_load_end": [float(x) for x in load[-1]],
        "motor_rating_exceeded": bool(rating["exceeded"]),
        "motor_rating": {
            "rated_torque": p.motor.rated_torque,
            "rated_power": p.motor.rated_power,
            "synchronous_speed": p.motor.synchronous_speed,
            "torque_ratio_max": rating["torque_ratio_max"],
            "power_ratio_max": rating["power_ratio_max"],
            "speed_ratio_max": rating["speed_ratio_max"],
            "first_exceeded_t": (
                float(t[rating["first_exceeded_index"]])
                if rating["first_exceeded_index"] is not None
                else None
            ),
            "exceeded_fraction_of_run": rating["exceeded_fraction"],
        },
        "energy": {
            **{k: float(v) for k, v in energy.items()},
            "kinetic_energy_change": float(dke),
            "residual": float(residual),
            "residual_relative": float(residual / w) if w else None,
        },
    }
    coeffs = contact_coefficients(p)
    derived: dict[str, Any] = {
        "creep_coefficient": [c.creep_coefficient for c in coeffs],
        "contact_semi_axes": [[c.semi_axis_a, c.semi_axis_b] for c in coeffs],
        "kalker_c11": [c.c11 for c in coeffs],
        "peak_creepage": peaks,
        "wheel_inertia": inertias[0] if inertias else [a.wheel_inertia for a in p.axles],
        "rail_inertia": inertias[1] if inertias else p.rail_inertia,
    }
    if config.control.mode != "none":
        derived["slip_target"] = slip_targets(
            config.params,
            config.creep_law,
            config.control.slip_target_fraction,
            config.scenario.omega_rail,
        )
    summary["adhesion"] = adhesion_metrics(config, series, sliding)
    braking = braking_metrics(config, series, inertias, friction_steps(config))
    if braking is not None:  # a brake demand: stopping time, lock-ups, the best stop
        summary["braking"] = braking
    return summary, events, derived


# -- honest metrics: against the force the contact could give at each moment ---------------


def _peak_force(law, v: float, load: float, mu: float, contact) -> float:
    """The law's largest force [N] over creepage 1e-7..1 at rolling speed v [m/s] (the scan
    of :func:`slipmj.contact.creepage_at_force_fraction`)."""
    grid = np.geomspace(1e-7, 1.0, 701)
    if hasattr(law, "vectorized"):  # a shipped law: the same values in one call (~50x less)
        from slipmj.contact.laws import contact_arrays

        return float(law.vectorized(grid * v, v, load, mu, contact_arrays(contact))[0].max())
    return max(law(float(x) * v, v, load, mu, contact)[0] for x in grid)


def available_force(config: RunConfig, t: np.ndarray, omega_rail: np.ndarray, load) -> np.ndarray:
    """The law's peak force [N] (n, 4) at each sample's friction, normal load and rail speed:
    what a perfect controller could transmit then. Interpolated in log speed on 12 speeds per
    friction value in force (the law's peak moves smoothly with speed; exact for SHE, whose
    peak mu N does not move)."""
    from slipmj.contact import contact_coefficients

    coeffs = contact_coefficients(config.params)
    mu_t = friction_timeline(config, t)
    out = np.empty_like(mu_t)
    for i, axle in enumerate(config.params.axles):
        speed = np.maximum(np.abs(axle.rail_radius * omega_rail), 0.01)
        grid = np.geomspace(speed.min(), max(speed.max(), 1.001 * speed.min()), 12)
        n0 = float(np.median(load[:, i]))
        for rows, mu, law in _law_cases(config, t, i, mu_t):
            peak = [_peak_force(law, float(v), n0, mu, coeffs[i]) for v in grid]
            f = np.interp(np.log(speed[rows]), np.log(grid), peak)
            out[rows, i] = f * load[rows, i] / n0  # the peak scales with N at fixed mu
    return out


def _event_times(config: RunConfig) -> list[float]:
    return sorted({round(e.t, 9) for e in config.scenario.events})


def adhesion_metrics(config: RunConfig, series: dict[str, np.ndarray], sliding) -> dict:
    """Utilisation of the available force (over the run -- a brake's over its stop -- and per
    event window), sliding time, slide starts, peak slip velocity, slip energy, re-adhesion
    and torque-cut times per event, torque total variation. Computed from the series alone
    (see README.md)."""
    p = config.params
    t = series["t"]
    # braking (a brake demand): the force and torque that count are the retarding ones
    direction = -1.0 if getattr(config.scenario, "demand", None) is not None else 1.0
    force = direction * series["creep_force"]
    torque = direction * series["torque"]
    r = np.array([a.wheel_radius for a in p.axles])
    big_r = np.array([a.rail_radius for a in p.axles])
    slip = series["omega_wheel"] * r - series["omega_rail"][:, None] * big_r  # [m/s]
    avail = available_force(config, t, series["omega_rail"], series["normal_load"])
    dt = np.diff(t, prepend=t[0])
    util_t = force.sum(axis=1) / np.maximum(avail.sum(axis=1), 1e-12)
    util_axle_t = force / np.maximum(avail, 1e-12)
    starts = sliding[1:] & ~sliding[:-1]
    p_slip = np.abs(force * slip)
    span = max(t[-1] - t[0], 1e-12)

    def window(lo: float, hi: float, axles) -> dict:
        # the event's own sample was recorded just before the change: it is not in the window
        k = (t > lo + 1e-9) & (t < hi - 1e-12)
        if not k.any():
            return {}
        ax = list(axles)
        tk = t[k]
        s_any = sliding[k][:, ax].any(axis=1)
        last_slide = tk[s_any][-1] if s_any.any() else None
        return {
            "utilisation": float(np.average(util_t[k], weights=dt[k] + 1e-15)),
            "utilisation_worst_axle": float(
                min(np.average(util_axle_t[k, i], weights=dt[k] + 1e-15) for i in ax)
            ),
            "time_sliding": float((dt[k][:, None] * sliding[k][:, ax]).sum()),
            "slide_starts": int(starts[k[1:]][:, ax].sum()),
            "peak_slip_velocity": float(np.abs(slip[k][:, ax]).max()),
            "slip_energy": float((p_slip[k][:, ax].sum(axis=1) * dt[k]).sum()),
            "readhesion_after": None if last_slide is None else float(last_slide - lo),
        }

    events = []
    times = _event_times(config)
    for j, te in enumerate(times):
        hi = times[j + 1] if j + 1 < len(times) else float(t[-1]) + 1e-9
        evs = [e for e in config.scenario.events if abs(e.t - te) < 1e-9]
        ax = sorted({e.axle - 1 for e in evs})
        ramp = max(e.ramp for e in evs)
        w = {"t": te, "axles": [a + 1 for a in ax], "ramp": ramp, **window(te, hi, ax)}
        settled = window(te + 2.0, hi, range(4))
        w["utilisation_after_2s"] = settled.get("utilisation")
        # first time after the event that each changed axle's torque is within the new limit
        k = t >= te + ramp - 1e-12
        ok = (torque[k][:, ax] <= (r[ax] * avail[k][:, ax]) + 1e-9).all(axis=1)
        w["torque_within_limit_after"] = (
            float(t[k][np.argmax(ok)] - te - ramp) if ok.any() else None
        )
        events.append(w)
    tv = np.abs(np.diff(torque, axis=0)).sum(axis=0) / span
    # A brake's run mean counts the samples of the stop itself, as the stopping time does
    # (slipmj.run.braking): from the demand's start until the rail first reaches the stop
    # speed. Before, nothing is asked; after, no force is asked for and none is available to
    # use, so those samples would only dilute the mean (issue 11's table).
    demand = getattr(config.scenario, "demand", None)
    run_w = dt + 1e-15
    if demand is not None:
        braking = t >= demand.start - 1e-12
        stopped = braking & (series["omega_rail"] * float(p.rail.radius) <= demand.stop_speed)
        if stopped.any():
            braking[int(np.argmax(stopped)) :] = False
        if braking.any():
            run_w = run_w * braking
    return {
        "utilisation_mean": float(np.average(util_t, weights=run_w)),
        "utilisation_mean_per_axle": [
            float(np.average(util_axle_t[:, i], weights=dt + 1e-15)) for i in range(4)
        ],
        "time_sliding": [float(x) for x in (dt[:, None] * sliding).sum(axis=0)],
        "slide_starts": [int(x) for x in starts.sum(axis=0)],
        "peak_slip_velocity": [float(x) for x in np.abs(slip).max(axis=0)],
        "slip_energy": float((p_slip.sum(axis=1) * dt).sum()),
        "torque_total_variation_per_s": [float(x) for x in tv],
        "record_dt": config.scenario.record_dt,
        "events": events,
    }
