"""The scenario file's layout, and the converter from the old (0.1) layout.

A scenario splits, as PyBaMM splits model, parameters, experiment and solver, into::

    name = "paper-case1"            # defaults to the file name
    description = "one line"

    [experiment]                    # what is done to the rig
    t_end = 200.0                   # [s]
    omega_wheel = [90, 90, 90, 90]  # initial wheel speeds [rad/s]
    omega_rail = 12.0               # initial rail speed [rad/s]
    torque = [3, 3, 3, 3]           # demand [N m]: held (no control) or the controller's start
    [[experiment.events]]           # friction / rail-condition changes during the run
    t = 100.0                       # [s]
    axle = 4
    friction = 0.15                 # and/or condition = "dry" | "wet" | "leaf" (Polach laws)
    ramp = 0.0                      # [s] linear over this time (0: a step)
    [experiment.demand]             # optional: the driver's brake demand (braking scenarios)
    t = [0.0, 0.1, 0.4]             # [s]
    torque = [0.0, 0.0, -4.0]       # [N m] <= 0, linear between the points, held after
    stop_speed = 0.3                # [m/s] rail surface speed counted as stopped

    [model]                         # what is simulated
    type = "rig"                    # "rig" (MuJoCo 3D rig) | "reference" (10-state model)
    params = "molatefi2020"         # a shipped set name or a path (relative to this file)
    creep_law = "she"               # a shipped law's name (never code: see below)
    motor = "ideal"                 # "ideal" torque source | "rated" envelope
    inertias = "set"                # reference model's J_w, J_eq: "set" | "rig" (meshes)
    [model.overrides]               # overrides of the parameter set, dotted keys
    "axles.4.friction" = 0.2

    [control]                       # the slip controller
    mode = "axle"                   # none | vehicle | bogie | axle
    selection = "least-slip"
    sample_rate = 1000.0            # [Hz]
    slip_target_fraction = 0.995

    [solver]                        # how it is integrated, explicitly per model type
    dt = 0.001                      # [s] physics step
    method = { rig = "mujoco+implicit-creep", reference = "ros2-fixed-step" }

    [output]
    record_dt = 0.01                # [s] series interval (a multiple of dt)

A scenario file is data: ``creep_law`` names a shipped law only. A user's own law comes from
the Python API or the command line (``--creep-law module:callable``), never from a file.

The old layout (``[scenario]``, ``[initial]``, ``[control]``, ``[params]``, ``[[events]]``)
is read for one release with a one-line deprecation note; :func:`convert_old_layout` turns
it into the new one (it makes the old implicit solver choice explicit).
"""

from __future__ import annotations

from typing import Any

NEW_TABLES = ("name", "description", "experiment", "model", "control", "solver", "output")
OLD_TABLES = ("scenario", "initial", "params", "events")
"""Tables only the old layout has ([control] is in both)."""
INFO_TABLES = ("resolved",)
"""Informational tables a run's inputs.toml adds (read and ignored)."""

SOLVER_METHODS: dict[str, tuple[str, ...]] = {
    "rig": ("mujoco+implicit-creep",),
    "reference": ("radau", "ros2-fixed-step"),
}
"""Methods per model type: MuJoCo's step with the implicit creep solve; for the 10-state
model SciPy's Radau (variable step, open loop without events only) or ROS2 at the step dt."""

DEFAULT_METHODS = {"rig": "mujoco+implicit-creep", "reference": "ros2-fixed-step"}
"""What a new-layout file that leaves ``solver.method`` out gets (the method that runs every
scenario)."""

DEPRECATION = (
    "old scenario layout ([scenario]/[initial]/[params]/[[events]]), read for one more "
    "release: convert it with slipmj.scenarios.convert_old_layout (see the README)"
)


def is_old_layout(data: dict[str, Any]) -> bool:
    """Whether raw scenario data uses the old layout (any of its own tables present)."""
    return any(k in data for k in OLD_TABLES)


def _old_reference_method(control: dict, events: list) -> str:
    """The old loader's choice, made explicit: Radau when nothing changes during the run."""
    mode = control.get("mode", "none") if isinstance(control, dict) else "none"
    return "radau" if mode == "none" and not events else "ros2-fixed-step"


def convert_old_layout(data: dict[str, Any]) -> dict[str, Any]:
    """Old-layout scenario data -> new-layout data (a new dict; values are not validated,
    unknown keys travel along so that the new parser names them)."""
    out: dict[str, Any] = {}
    sc = dict(data.get("scenario", {})) if isinstance(data.get("scenario"), dict) else {}
    ini = data.get("initial", {})
    events = data.get("events", [])
    control = data.get("control", {})
    for key in ("name", "description"):
        if key in sc:
            out[key] = sc.pop(key)
    experiment: dict[str, Any] = {}
    if "t_end" in sc:
        experiment["t_end"] = sc.pop("t_end")
    experiment.update(ini if isinstance(ini, dict) else {"initial": ini})
    if events:
        experiment["events"] = events
    out["experiment"] = experiment
    model: dict[str, Any] = {}
    if "model" in sc:
        model["type"] = sc.pop("model")
    for key in ("params", "creep_law", "motor", "inertias"):
        if key in sc:
            model[key] = sc.pop(key)
    if "params" in data:
        model["overrides"] = data["params"]
    if "parameter_set" in data:
        model["parameter_set"] = data["parameter_set"]
    out["model"] = model
    if isinstance(control, dict) and "controller" not in control:
        # Old-layout files predate the controller choice (issue 11): they ran the paper's
        # controller, and read this way they still do.
        control = {**control, "controller": "paper-fuzzy"}
    out["control"] = control
    solver: dict[str, Any] = {}
    if "dt" in sc:
        solver["dt"] = sc.pop("dt")
    solver["method"] = {
        "rig": DEFAULT_METHODS["rig"],
        "reference": _old_reference_method(control, events if isinstance(events, list) else []),
    }
    out["solver"] = solver
    output: dict[str, Any] = {}
    if "record_dt" in sc:
        output["record_dt"] = sc.pop("record_dt")
    out["output"] = output
    if sc:  # keys the old [scenario] did not know: keep them where the parser will name them
        out["experiment"].update(sc)
    for key in data:
        if key not in (*OLD_TABLES, "control", "parameter_set"):
            out[key] = data[key]
    return out


_OLD_NAMES = (
    ("experiment.t_end", "scenario.t_end"),
    ("experiment.events", "events"),
    ("experiment.", "initial."),
    ("model.type", "scenario.model"),
    ("model.overrides", "params"),
    ("model.parameter_set", "parameter_set"),
    ("model.", "scenario."),
    ("solver.dt", "scenario.dt"),
    ("output.record_dt", "scenario.record_dt"),
    ("name", "scenario.name"),
    ("description", "scenario.description"),
)


def old_key(key: str) -> str:
    """The old layout's name of a key of the new one (for messages about an old file)."""
    for new, old in _OLD_NAMES:
        if key == new or (new.endswith(".") and key.startswith(new)):
            return old + key[len(new) :] if new.endswith(".") else old
        if key.startswith(new + ".") or key.startswith(new + "["):
            return old + key[len(new) :]
    return key
