"""Scenario dataclasses, TOML loading and validation.

The file layout (``[experiment]``, ``[model]``, ``[control]``, ``[solver]``, ``[output]``) is
described in :mod:`slipmj.scenarios.layout`, with the converter from the old layout.

A run folder's ``inputs.toml`` is a scenario file too: it embeds the resolved parameter set as
``[model.parameter_set]`` (used instead of ``params``) and an informational ``[resolved]``
table of derived values, so ``slipmj simulate runs/<run>/inputs.toml`` reruns it.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from slipmj.errors import InputError
from slipmj.motor import MOTOR_MODES
from slipmj.params import read_toml
from slipmj.params.load import shipped_names, shipped_or_path
from slipmj.scenarios.events import (
    ConditionEvent,
    DemandProfile,
    FrictionEvent,
    events_to_dicts,
    parse_demand,
    parse_events,
)
from slipmj.scenarios.fields import choice as _choice
from slipmj.scenarios.fields import number as _num
from slipmj.scenarios.fields import only as _only
from slipmj.scenarios.fields import table as _table
from slipmj.scenarios.fields import text as _text
from slipmj.scenarios.fields import vec4 as _vec4
from slipmj.scenarios.layout import (
    DEFAULT_METHODS,
    DEPRECATION,
    INFO_TABLES,
    NEW_TABLES,
    SOLVER_METHODS,
    convert_old_layout,
    is_old_layout,
    old_key,
)

CONTROL_MODES = ("none", "vehicle", "bogie", "axle")
SELECTIONS = ("least-slip", "largest-slip")
MODELS = ("rig", "reference")
SHIPPED_CONTROLLERS = ("fuzzy", "pi", "peak-seeking", "paper-fuzzy", "none")
"""Controllers a scenario file may name (= slipmj.control.sampler.CONTROLLER_NAMES)."""
_DATA = "slipmj.scenarios.data"
SHIPPED_LAWS = ("she", "polach", "polach-dry", "polach-wet", "polach-leaf")
"""Creep laws a scenario file may name (slipmj.contact.CREEP_LAWS; tests check they agree).
A file names data, never code: a user's law comes from the command line or the API."""


@dataclass(frozen=True)
class ControlSettings:
    """How the slip controller runs: mode, selection rule, sample rate [Hz], slip target."""

    mode: str = "none"
    selection: str = "least-slip"
    sample_rate: float = 1000.0
    slip_target_fraction: float = 0.995
    controller: Any = "fuzzy"
    """A shipped controller name (slipmj.control.sampler.CONTROLLER_NAMES); through the API or
    ``--controller`` also a user's class or ``module:Class`` (never from a scenario file)."""
    gains: dict[str, Any] = field(default_factory=dict)
    """The controller's, sensors' and actuator's keyword settings ([control.gains])."""


@dataclass(frozen=True)
class Scenario:
    """A validated scenario. Speeds [rad/s], torques [N m], times [s]."""

    name: str
    description: str
    params: str
    model: str
    t_end: float
    dt: float
    record_dt: float
    motor: str
    creep_law: str
    omega_wheel: tuple[float, float, float, float]
    omega_rail: float
    torque: tuple[float, float, float, float]
    control: ControlSettings
    param_overrides: dict[str, Any] = field(default_factory=dict)
    events: tuple[FrictionEvent, ...] = ()
    source_file: Path | None = None
    inertias: str = "set"
    """The reference model's J_w, J_eq: 'set' (the parameter set) or 'rig' (the meshes)."""
    parameter_set: dict[str, Any] | None = None
    """A full parameter set embedded in the file (run folders' inputs.toml); replaces params."""
    solver_method: dict[str, str] = field(default_factory=lambda: dict(DEFAULT_METHODS))
    """The integration method for each model type ([solver] method), always explicit."""
    conditions: tuple[ConditionEvent, ...] = ()
    """Rail-condition changes (the creep law's shape; Polach laws only), time order."""
    demand: DemandProfile | None = None
    """The driver's brake demand ([experiment.demand]); None: a traction scenario."""
    old_layout: bool = field(default=False, compare=False)
    """Read from the old layout: messages name its keys (:func:`key_name`)."""

    def key_name(self, key: str) -> str:
        """A key of the current layout as this scenario's file spells it."""
        return old_key(key) if self.old_layout else key

    @property
    def method(self) -> str:
        """The method that runs this scenario's model."""
        return self.solver_method[self.model]

    def to_dict(self) -> dict[str, Any]:
        """The scenario as TOML-ready data in the current layout (what inputs.toml records)."""
        experiment: dict[str, Any] = {
            "t_end": self.t_end,
            "omega_wheel": list(self.omega_wheel),
            "omega_rail": self.omega_rail,
            "torque": list(self.torque),
        }
        if self.events or self.conditions:
            experiment["events"] = events_to_dicts(self.events, self.conditions)
        if self.demand is not None:
            experiment["demand"] = self.demand.to_dict()
        model: dict[str, Any] = {
            "type": self.model,
            "params": self.params,
            "creep_law": self.creep_law,
            "motor": self.motor,
            "inertias": self.inertias,
        }
        if self.param_overrides:
            model["overrides"] = dict(self.param_overrides)
        if self.parameter_set is not None:
            model["parameter_set"] = self.parameter_set
        return {
            "name": self.name,
            "description": self.description,
            "experiment": experiment,
            "model": model,
            "control": {
                "mode": self.control.mode,
                "selection": self.control.selection,
                "sample_rate": self.control.sample_rate,
                "slip_target_fraction": self.control.slip_target_fraction,
                "controller": _controller_text(self.control.controller),
                **({"gains": dict(self.control.gains)} if self.control.gains else {}),
            },
            "solver": {"dt": self.dt, "method": dict(self.solver_method)},
            "output": {"record_dt": self.record_dt},
        }


def _controller_text(spec: Any) -> str:
    """A controller as text: its name, or module:Class for a user's class or instance."""
    if isinstance(spec, str):
        return spec
    cls = spec if isinstance(spec, type) else type(spec)
    return f"{cls.__module__}:{cls.__qualname__}"


def _gains(table: Any, where: str) -> dict[str, Any]:
    """[control.gains]: names to numbers or short texts; the controller checks the names."""
    if not isinstance(table, dict):
        raise InputError(where, "control.gains", table, "a table of name = value")
    for k, v in table.items():
        ok = isinstance(v, str) or (
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        )
        if not ok:
            raise InputError(where, f"control.gains.{k}", v, "a finite number or a text")
    return dict(table)


def list_scenarios() -> list[str]:
    """Names of the shipped scenarios."""
    return shipped_names(_DATA)


def scenario_descriptions() -> dict[str, str]:
    """Shipped scenario name -> its one-line description."""
    return {name: load_scenario(name).description for name in list_scenarios()}


def scenario_path(name_or_path: str | Path) -> Path:
    """A shipped name or a path to a TOML file; an unknown name lists the valid ones."""
    return shipped_or_path(name_or_path, _DATA, "SCENARIO", "scenario")


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load and validate a shipped scenario by name or a scenario TOML by path."""
    path = scenario_path(name_or_path)
    return parse_scenario(read_toml(path), where=str(path), path=path)


def _creep_law_name(model: dict, where: str) -> str:
    """A shipped law's name, or a ``module:callable`` text kept as a name only: a file never
    imports code; the run refuses it unless --creep-law gives the law (slipmj.run.config)."""
    text = _text(model, "creep_law", where, "model", "she")
    module, sep, attr = text.partition(":")
    if text in SHIPPED_LAWS or (sep and module and attr):
        return text
    raise InputError(where, "model.creep_law", text, "one of " + ", ".join(SHIPPED_LAWS))


def _solver_method(solver: dict, where: str) -> dict[str, str]:
    raw = solver.get("method", {})
    if not isinstance(raw, dict):
        raise InputError(
            where,
            "solver.method",
            raw,
            'a table per model type, e.g. { rig = "mujoco+implicit-creep", '
            'reference = "ros2-fixed-step" }',
        )
    _only(raw, set(SOLVER_METHODS), where, "solver.method")
    out = dict(DEFAULT_METHODS)
    for kind, choices in SOLVER_METHODS.items():
        out[kind] = _choice(raw, kind, where, "solver.method", choices, DEFAULT_METHODS[kind])
    return out


def parse_scenario(data: dict[str, Any], *, where: str, path: Path | None = None) -> Scenario:
    """Validate raw scenario data; every error names the file and key. The old layout is
    converted first, with a one-line :class:`FutureWarning`."""
    if not isinstance(data, dict):
        raise InputError(where, "file", type(data).__name__, "a TOML table")
    if is_old_layout(data):
        warnings.warn(f"{where}: {DEPRECATION}", FutureWarning, stacklevel=2)
        try:
            return replace(_parse(convert_old_layout(data), where, path), old_layout=True)
        except InputError as exc:  # name the key as the old file spells it
            raise InputError(exc.where, old_key(exc.key), exc.value, exc.allowed) from None
    return _parse(data, where, path)


def _parse(data: dict[str, Any], where: str, path: Path | None) -> Scenario:
    _only(data, {*NEW_TABLES, *INFO_TABLES}, where, "")
    exp = _table(data, "experiment", where)
    mod = _table(data, "model", where)
    ctl = _table(data, "control", where)
    sol = _table(data, "solver", where)
    out = _table(data, "output", where)
    _only(
        exp,
        {"t_end", "omega_wheel", "omega_rail", "torque", "events", "demand"},
        where,
        "experiment",
    )
    _only(
        mod,
        {"type", "params", "creep_law", "motor", "inertias", "overrides", "parameter_set"},
        where,
        "model",
    )
    _only(
        ctl,
        {"mode", "selection", "sample_rate", "slip_target_fraction", "controller", "gains"},
        where,
        "control",
    )
    _only(sol, {"dt", "method"}, where, "solver")
    _only(out, {"record_dt"}, where, "output")

    name = _text(data, "name", where, "", path.stem if path else "scenario")
    description = _text(data, "description", where, "", "", empty=True)
    params = _text(mod, "params", where, "model", "molatefi2020")
    creep_law = _creep_law_name(mod, where)
    if path is not None and params.endswith(".toml") and not Path(params).is_absolute():
        params = str((path.parent / params).resolve())

    t_end = _num(
        exp, "t_end", where, "experiment", 200.0, positive=True, allowed="a finite time > 0 [s]"
    )
    dt = _num(sol, "dt", where, "solver", 1e-3, positive=True, allowed="a finite step > 0 [s]")
    if dt > t_end:
        raise InputError(where, "solver.dt", dt, f"at most experiment.t_end = {t_end} s")
    record_dt = _num(
        out,
        "record_dt",
        where,
        "output",
        max(dt, 0.01),
        positive=True,
        allowed="a finite interval > 0 [s], a multiple of dt",
    )
    motor = _choice(mod, "motor", where, "model", MOTOR_MODES, "ideal")
    model = _choice(mod, "type", where, "model", MODELS, "rig")
    inertias = _choice(mod, "inertias", where, "model", ("set", "rig"), "set")
    embedded = mod.get("parameter_set")
    if embedded is not None and not isinstance(embedded, dict):
        raise InputError(where, "model.parameter_set", embedded, "a full parameter set table")

    omega_wheel = _vec4(exp, "omega_wheel", where, "experiment")
    omega_rail = _num(exp, "omega_rail", where, "experiment", allowed="a finite speed [rad/s]")
    torque = _vec4(exp, "torque", where, "experiment", (0.0,) * 4)

    control = ControlSettings(
        mode=_choice(ctl, "mode", where, "control", CONTROL_MODES, "none"),
        selection=_choice(ctl, "selection", where, "control", SELECTIONS, "least-slip"),
        sample_rate=_num(
            ctl,
            "sample_rate",
            where,
            "control",
            1000.0,
            positive=True,
            allowed="a finite rate > 0 [Hz]",
        ),
        slip_target_fraction=_num(
            ctl,
            "slip_target_fraction",
            where,
            "control",
            0.995,
            low=0.5,
            high=0.999,
            allowed="a fraction in [0.5, 0.999]",
        ),
        controller=_choice(ctl, "controller", where, "control", SHIPPED_CONTROLLERS, "fuzzy"),
        gains=_gains(ctl.get("gains", {}), where),
    )
    overrides = mod.get("overrides", {})
    if not isinstance(overrides, dict):
        raise InputError(
            where, "model.overrides", overrides, 'a table of dotted keys, e.g. "contact.friction"'
        )
    events, conditions = parse_events(exp, where)
    return Scenario(
        name=name,
        description=description,
        params=params,
        model=model,
        t_end=t_end,
        dt=dt,
        record_dt=record_dt,
        motor=motor,
        creep_law=creep_law,
        omega_wheel=omega_wheel,
        omega_rail=omega_rail,
        torque=torque,
        control=control,
        param_overrides=dict(overrides),
        events=tuple(events),
        conditions=tuple(conditions),
        demand=parse_demand(exp, where),
        inertias=inertias,
        source_file=path,
        parameter_set=embedded,
        solver_method=_solver_method(sol, where),
    )
