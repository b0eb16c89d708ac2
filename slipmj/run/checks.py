"""A finished run's own checks and the summary fields that need a definition of their own.

- **Energy audit**: motor work = delta kinetic energy + creep + bearing dissipation. A residual
  above :data:`ENERGY_TOLERANCE` of the run's energy scale (the largest of |motor work|, the
  kinetic energies and the dissipations) fails the run: the integration is no longer what the
  model says (a blow-up gives residuals of 1e20 J). Measured: the rig's step balances to
  ~5e-15 (exact per step), Radau to ~2e-12; ROS2 loses a fixed ~0.056 J in the first steps
  of a start from rest with the rail turning (paper-no-control): 1.4e-2 of the scale at
  t_end = 0.2 s, 6e-3 at 1 s, 2e-5 at 50 s; under control 3e-4 at 0.2 s. The tolerance is
  ~7x the worst of those.
- **t_95**: the first time the rail speed covers 95 % of the way from its start value to its
  steady state omega_5,inf = sum_i R_i T_i / (r_i c), the speed where the bearings' damping c
  balances the held torques transmitted through adhering contacts (sec. 5 of the paper: 24
  rad/s). It applies to open-loop runs with the ideal motor, no events and every wheel able to
  adhere (|T_i| / r_i below mu_i N_i); elsewhere it is null with ``t_95_reason``. It is the same
  number whatever t_end is (null, with a reason, if t_end is too short to reach it).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from slipmj.contact import effective_friction
from slipmj.run.config import RunConfig
from slipmj.run.result import Failure

ENERGY_TOLERANCE = 0.1
"""Largest energy residual accepted, relative to the run's energy scale [1]."""
SETTLE_FRACTION = 0.95
"""t_95 is where the rail speed has covered this fraction of its way to the steady state."""


def audit_energy(summary: dict[str, Any]) -> Failure | None:
    """None when the energy of an otherwise finished run balances, else the failure."""
    e = summary["energy"]
    parts = ("motor_work", "kinetic_energy_start", "kinetic_energy_end")
    parts += ("creep_dissipation", "bearing_dissipation")
    values = [e.get(k) for k in parts]
    if not all(isinstance(v, float) and math.isfinite(v) for v in [*values, e["residual"]]):
        return _failure(summary, "the energy audit is not finite", {"energy": e})
    scale = max(abs(v) for v in values)
    relative = abs(e["residual"]) / scale if scale > 0 else 0.0
    e["residual_of_scale"] = relative
    e["residual_tolerance"] = ENERGY_TOLERANCE
    if relative <= ENERGY_TOLERANCE:
        return None
    return _failure(
        summary,
        f"energy residual {e['residual']:.3g} J is {relative:.2g} of the run's energy scale "
        f"{scale:.3g} J (tolerance {ENERGY_TOLERANCE:g}): the integration cannot be trusted",
        {"residual_of_scale": relative},
    )


def _failure(summary: dict[str, Any], message: str, state: dict[str, Any]) -> Failure:
    return Failure(
        time=summary["t_end"],
        step=None,
        quantity="energy residual",
        state=state,
        message=message,
        kind="energy-audit-failed",
    )


def steady_rail_speed(config: RunConfig) -> tuple[float | None, str]:
    """(omega_5,inf [rad/s], '') where t_95 applies, else (None, the reason)."""
    sc, p = config.scenario, config.params
    if config.control.mode != "none":
        return None, "under control the torques change: no fixed steady state"
    if sc.events:
        return None, "friction events change the steady state during the run"
    if sc.motor != "ideal":
        return None, "the rated motor's envelope makes the torque depend on speed"
    if p.shaft.damping <= 0:
        return None, "shaft.damping = 0: no steady state (the rail accelerates for ever)"
    total = 0.0
    for i, (t, a) in enumerate(zip(sc.torque, p.axles, strict=True)):
        force = t / a.wheel_radius
        if abs(force) >= effective_friction(config.creep_law, a.friction) * a.normal_load:
            return None, f"axle {i + 1}'s torque exceeds its adhesion: it slides, no steady state"
        total += a.rail_radius * force
    return total / p.shaft.damping, ""


def settle_summary(config: RunConfig, summary: dict[str, Any], series: dict) -> None:
    """Set ``t_95`` (and ``t_95_reason`` where it is null) in ``summary``."""
    target, reason = steady_rail_speed(config)
    summary["omega_rail_steady"] = target
    t95 = None
    if target is not None:
        t, om5 = series["t"], series["omega_rail"]
        start = float(om5[0])
        level = start + SETTLE_FRACTION * (target - start)
        if target == start:
            t95 = 0.0
        else:
            reached = om5 >= level if target > start else om5 <= level
            hit = np.flatnonzero(reached)
            if hit.size:
                t95 = float(t[hit[0]])
            else:
                reason = f"not reached by t_end = {float(t[-1]):g} s"
    summary["t_95"] = t95
    if t95 is None:
        summary["t_95_reason"] = reason


def close_summary(
    config: RunConfig,
    summary: dict[str, Any],
    series: dict,
    failure: Failure | None,
    **fields: Any,
) -> tuple[Failure | None, str, str]:
    """Finish a run's ``summary`` the one way every run does (single, rig batch, reference
    batch): the energy audit where the run itself did not fail, its status, message and
    failure, ``fields`` (steps, wall time, solver, ...) and ``t_95``. Returns (failure,
    status, message)."""
    if failure is None:
        failure = audit_energy(summary)
    status, message = ("ok", "") if failure is None else (failure.kind, failure.message)
    summary.update(
        {
            "status": status,
            "message": message,
            "failure": None if failure is None else failure.to_dict(),
            **fields,
        }
    )
    settle_summary(config, summary, series)
    return failure, status, message
