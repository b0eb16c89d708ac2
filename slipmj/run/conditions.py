"""A run's events as the plant gets them, and the checks of issue 11's scenario extras.

- :func:`plant_event_steps`: friction steps (:func:`slipmj.run.metrics.friction_steps`) and
  creep-law steps (condition events, :func:`slipmj.scenarios.timeline.condition_steps`) as
  (physics step, plant method, axle, value), in step order: the run loop calls
  ``plant.set_friction(axle, mu)`` or ``plant.set_law(axle, law)``;
- :func:`run_law_timeline`: the law in force per sample and axle, for the metrics;
- :func:`check_run_extras`: a condition needs a law with a shape (Polach's); a brake demand
  needs a controller that can brake (not ``paper-fuzzy``, which is traction-only).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from slipmj.contact.conditions import has_conditions
from slipmj.contact.laws import law_name
from slipmj.errors import InputError
from slipmj.scenarios import Scenario
from slipmj.scenarios.timeline import condition_steps, law_timeline


def check_run_extras(sc: Scenario, law: Any, where: str, *, controller_given: bool = False) -> None:
    """Bad combinations of a resolved scenario and its law / controller, as input errors;
    ``controller_given``: the controller came from ``--controller`` (the API's
    ``controller=``), so the error names that option instead of the scenario's key."""
    if sc.conditions and not has_conditions(law):
        c = sc.conditions[0]
        raise InputError(
            where,
            sc.key_name("experiment.events.condition"),
            c.condition,
            f"a condition only with a Polach law (model.creep_law = polach, polach-dry, "
            f"polach-wet or polach-leaf): {law_name(law)} has no condition parameters",
        )
    if sc.demand is not None and sc.control.mode != "none":
        if sc.control.controller == "paper-fuzzy":
            raise InputError(
                "--controller" if controller_given else where,
                "controller" if controller_given else "control.controller",
                "paper-fuzzy",
                "fuzzy, pi, peak-seeking, none or your own for a brake demand "
                "([experiment.demand]): paper-fuzzy is traction-only",
            )


def run_law_steps(config) -> list[tuple[float, int, Any]]:
    """(t [s], axle 1-based, law) steps of the run's condition events."""
    return condition_steps(config.creep_law, config.scenario.conditions)


def plant_event_steps(config, friction: list) -> list[tuple[int, str, int, Any]]:
    """Every change the plant is given, as (physics step, method name, axle, value) in step
    order (friction before the law at the same step); ``friction``: the run's friction steps
    (:func:`slipmj.run.metrics.friction_steps`)."""
    dt = config.scenario.dt
    out = [(int(round(t / dt)), 0, "set_friction", axle, mu) for t, axle, mu in friction]
    out += [(int(round(t / dt)), 1, "set_law", axle, law) for t, axle, law in run_law_steps(config)]
    out.sort(key=lambda s: (s[0], s[1]))
    return [(k, name, axle, value) for k, _, name, axle, value in out]


def run_law_timeline(config, t: np.ndarray) -> tuple[np.ndarray, list]:
    """(index (n, 4) into the list, list of laws): the law in force at each sample."""
    return law_timeline(config.creep_law, run_law_steps(config), t)
