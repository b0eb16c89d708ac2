"""Resolve a run: scenario + parameter set + command-line overrides -> :class:`RunConfig`.

Every value a user can give is checked here, once, and errors name the option or key.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from slipmj.contact import law_name, resolve_creep_law
from slipmj.errors import InputError, SlipmjNote
from slipmj.params import RigParameters, load_parameter_set, parse_parameter_set
from slipmj.run.conditions import check_run_extras
from slipmj.run.ranges import check_rig_limits, check_start_state
from slipmj.scenarios import CONTROL_MODES, SELECTIONS, Scenario, load_scenario
from slipmj.scenarios.layout import SOLVER_METHODS
from slipmj.scenarios.model import MODELS, MOTOR_MODES, SHIPPED_CONTROLLERS, SHIPPED_LAWS

INERTIA_SOURCES = ("set", "rig")
MAX_STEPS = 50_000_000
"""Most physics steps one run may take (about an hour on the rig)."""


@dataclass(frozen=True)
class RunConfig:
    """Everything one simulation needs, resolved and validated."""

    scenario: Scenario
    params: RigParameters
    params_spec: str
    model: str
    creep_law: Any
    set_overrides: dict[str, Any]
    inertias: str = "set"
    """Where the reference model's J_w, J_eq come from: 'set' or 'rig' (the meshes)."""

    @property
    def control(self):
        return self.scenario.control

    @property
    def n_steps(self) -> int:
        """Physics steps: t_end / dt, rounded."""
        return int(round(self.scenario.t_end / self.scenario.dt))

    @property
    def record_every(self) -> int:
        return int(round(self.scenario.record_dt / self.scenario.dt))

    @property
    def control_every(self) -> int:
        return int(round(1.0 / (self.scenario.control.sample_rate * self.scenario.dt)))


def _finite_positive(option: str, value: float | None, allowed: str) -> None:
    if value is None:
        return
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not (math.isfinite(value) and value > 0)
    ):
        raise InputError(option, option.lstrip("-").replace("-", "_"), value, allowed)


def _multiple(option: str, key: str, value: float, dt: float, what: str) -> None:
    n = value / dt
    if n < 1.0 - 1e-9 or abs(n - round(n)) > 1e-6 * max(1.0, n):
        raise InputError(option, key, value, f"{what} a whole multiple of dt = {dt} s")


def parse_set_overrides(items: list[str] | None, option: str = "--set") -> dict[str, Any]:
    """``--set key=value`` items -> dict; values parsed as TOML scalars or lists."""
    import tomllib

    out: dict[str, Any] = {}
    for item in items or []:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError(option, "item", item, "key=value, e.g. contact.friction=0.25")
        try:
            value = tomllib.loads(f"v = {text.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            raise InputError(
                option, key, text, "a number, a list [a, b, c, d] or a quoted text"
            ) from None
        out[key] = value
    return out


def resolve_run(
    scenario: str | Path | Scenario,
    *,
    model: str | None = None,
    control: str | None = None,
    selection: str | None = None,
    t_end: float | None = None,
    dt: float | None = None,
    record_dt: float | None = None,
    sample_rate: float | None = None,
    params: str | None = None,
    set_overrides: dict[str, Any] | None = None,
    motor: str | None = None,
    creep_law: Any = None,
    inertias: str | None = None,
    controller: Any = None,
    gains: dict[str, Any] | None = None,
    solver: str | None = None,
) -> RunConfig:
    """Load the scenario, apply the options given (None = the scenario's value), validate.

    ``creep_law`` may name a user's law (``module:callable``) or be a callable: only here
    (the command line, the API), never from a scenario file. ``controller``: a shipped name,
    ``module:Class``, a class or an instance (the scenario's when None); ``gains``: keyword
    settings merged over the scenario's [control.gains]. ``solver`` sets the method for the
    run's model type (``[solver] method``)."""
    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    for option, value, choices in (
        ("--model", model, MODELS),
        ("--control", control, CONTROL_MODES),
        ("--selection", selection, SELECTIONS),
        ("--motor", motor, MOTOR_MODES),
        ("--inertias", inertias, INERTIA_SOURCES),
    ):
        if value is not None and value not in choices:
            raise InputError(option, option[2:], value, "one of " + ", ".join(choices))
    _finite_positive("--t-end", t_end, "a finite time > 0 [s]")
    _finite_positive("--dt", dt, "a finite step > 0 [s]")
    _finite_positive("--record-dt", record_dt, "a finite interval > 0 [s]")
    _finite_positive("--sample-rate", sample_rate, "a finite rate > 0 [Hz]")

    ctl = replace(
        sc.control,
        mode=control or sc.control.mode,
        selection=selection or sc.control.selection,
        sample_rate=sample_rate or sc.control.sample_rate,
        controller=controller if controller is not None else sc.control.controller,
        gains={**sc.control.gains, **(gains or {})},
    )
    if isinstance(ctl.controller, str) and ctl.controller not in SHIPPED_CONTROLLERS:
        from slipmj.control.sampler import load_user_controller

        load_user_controller(ctl.controller)  # fails early, naming --controller
    new_dt = dt or sc.dt
    new_t_end = t_end or sc.t_end
    new_record = record_dt or max(sc.record_dt, new_dt)
    if new_dt > new_t_end:
        raise InputError("--dt", "dt", new_dt, f"at most t_end = {new_t_end} s")
    sc = replace(
        sc,
        model=model or sc.model,
        t_end=new_t_end,
        dt=new_dt,
        record_dt=new_record,
        motor=motor or sc.motor,
        control=ctl,
    )
    if sc.t_end / sc.dt > MAX_STEPS:
        raise InputError(
            "--t-end / --dt",
            "t_end / dt",
            f"{sc.t_end:g} / {sc.dt:g}",
            f"at most {MAX_STEPS:.0e} steps a run: a shorter --t-end or a longer --dt",
        )
    _multiple("--record-dt", "record_dt", sc.record_dt, sc.dt, "the record interval must be")
    if ctl.mode != "none":
        _multiple(
            "--sample-rate",
            "sample_period",
            1.0 / ctl.sample_rate,
            sc.dt,
            "the controller period 1/sample_rate must be",
        )

    if ctl.mode != "none":
        from slipmj.control.mechanisms import DEFAULT_TORQUE_MAX

        for i, t0 in enumerate(sc.torque):
            if not 0.0 <= t0 <= DEFAULT_TORQUE_MAX:
                raise InputError(
                    str(sc.source_file or "scenario"),
                    sc.key_name(f"experiment.torque[{i}]"),
                    t0,
                    f"a start torque in [0, {DEFAULT_TORQUE_MAX}] N m under control",
                )
    where = str(sc.source_file) if sc.source_file else "scenario"
    spec, rig = _load_params(sc, params, set_overrides or {}, where)
    sc = _events_within(sc, where, shortened=t_end is not None)
    if sc.model == "rig":
        for key, value in (
            ("wheel.inertia", rig.wheel.inertia),
            ("shaft.inertia", rig.shaft.inertia),
        ):
            if value is not None:
                raise InputError(
                    spec,
                    key,
                    value,
                    "only with --model reference: the 3D rig takes its inertias from its meshes",
                )
    law = _creep_law(sc, creep_law, where)
    # conditions need Polach; braking needs a braking controller (named as the user gave it)
    check_run_extras(sc, law, where, controller_given=controller is not None)
    sc = replace(sc, creep_law=law_name(law))
    sc = _with_solver(sc, solver)
    check_start_state(sc, rig, where)
    if sc.model == "rig":
        check_rig_limits(rig, spec, set_overrides or {}, sc.param_overrides, where)
    sc = replace(sc, inertias=inertias or sc.inertias)
    if sc.inertias == "rig" and sc.model != "reference":
        raise InputError(
            "--inertias",
            "inertias",
            inertias,
            "only with --model reference (the rig always uses its meshes')",
        )
    return RunConfig(
        scenario=sc,
        params=rig,
        params_spec=spec,
        model=sc.model,
        creep_law=law,
        set_overrides=dict(set_overrides or {}),
        inertias=sc.inertias,
    )


def _load_params(
    sc: Scenario, params: str | None, set_overrides: dict[str, Any], where: str
) -> tuple[str, RigParameters]:
    """(spec, parameter set) with the overrides applied; a bad override is blamed on where it
    came from (--set or the scenario's [model.overrides]), not on the set's file."""
    overrides = dict(sc.param_overrides)
    overrides.update(set_overrides)
    src = "--set / scenario [model.overrides]"
    try:
        if params is not None:
            return params, load_parameter_set(params, overrides, override_source=src)
        if sc.parameter_set is not None:
            spec = f"{where} [model.parameter_set]"
            rig = parse_parameter_set(
                sc.parameter_set, where=spec, overrides=overrides, override_source=src
            )
            return spec, rig
        return sc.params, load_parameter_set(sc.params, overrides, override_source=src)
    except InputError as exc:
        base = exc.key.split(".value")[0].split("[")[0]
        if base in set_overrides:
            raise InputError("--set", exc.key, exc.value, exc.allowed) from None
        if base in sc.param_overrides:
            raise InputError(
                f"{where} [model.overrides]", exc.key, exc.value, exc.allowed
            ) from None
        raise


def _creep_law(sc: Scenario, option: Any, where: str):
    """The run's law: --creep-law / the API's callable first; a file's name only if shipped
    (a scenario file is data and never imports code)."""
    if option is not None:
        return resolve_creep_law(option, where="--creep-law")
    if sc.creep_law not in SHIPPED_LAWS:
        raise InputError(
            where,
            sc.key_name("model.creep_law"),
            sc.creep_law,
            "a shipped law (" + ", ".join(SHIPPED_LAWS) + "): a scenario file never imports "
            f"code; to run your own law add --creep-law {sc.creep_law} on the command line",
        )
    return resolve_creep_law(sc.creep_law, where=where)


def _with_solver(sc: Scenario, solver: str | None) -> Scenario:
    """The scenario with --solver applied to its model type; checks what the method can do."""
    methods = dict(sc.solver_method)
    if solver is not None:
        choices = SOLVER_METHODS[sc.model]
        if solver not in choices:
            raise InputError(
                "--solver", "solver", solver, f"for --model {sc.model} one of " + ", ".join(choices)
            )
        methods[sc.model] = solver
    sc = replace(sc, solver_method=methods)
    if sc.method == "radau" and (sc.control.mode != "none" or sc.events):
        why = "a controller" if sc.control.mode != "none" else "friction events"
        raise InputError(
            "--solver" if solver else str(sc.source_file or "scenario"),
            "solver.method.reference",
            "radau",
            f"ros2-fixed-step for a run with {why} (Radau integrates an open loop without "
            "events): --solver ros2-fixed-step",
        )
    return sc


def _events_within(sc: Scenario, where: str, *, shortened: bool) -> Scenario:
    """Events past t_end: an error in the file's own t_end; skipped with a note after a
    shorter --t-end (a quick trial of any scenario)."""
    later = [ev for ev in sc.events if ev.t > sc.t_end]
    if not later:
        return sc
    if not shortened:
        raise InputError(
            where,
            sc.key_name("experiment.events.t"),
            later[0].t,
            f"a time within t_end = {sc.t_end} s",
        )
    times = ", ".join(f"{ev.t:g}" for ev in later)
    warnings.warn(
        f"--t-end {sc.t_end:g}: skipping {len(later)} event(s) after it (t = {times} s)",
        SlipmjNote,
        stacklevel=3,
    )
    return replace(sc, events=tuple(ev for ev in sc.events if ev.t <= sc.t_end))
