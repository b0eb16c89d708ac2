"""One simulation: model + scenario + controller -> :class:`RunResult` (in memory).

The loop steps a :class:`slipmj.plant.Plant` (the 3D rig or the reference model) in chunks
between events: controller samples (zero-order hold), record samples and friction events.
No Python runs per physics step here; the plant's ``advance`` owns the step loop.
"""

from __future__ import annotations

import inspect
import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from slipmj.contact import slip_target_schedule, slip_targets
from slipmj.errors import SimulationDiverged
from slipmj.motor import motor_envelope
from slipmj.plant import SNAPSHOT_FIELDS, Plant, SampleState, VisualRecord
from slipmj.reference import ReferenceModel, ReferencePlant
from slipmj.run.checks import close_summary
from slipmj.run.conditions import plant_event_steps
from slipmj.run.config import RunConfig
from slipmj.run.metrics import friction_steps, summarize
from slipmj.run.result import Failure, RunResult, Series, telemetry_series_units

ProgressFn = Callable[[float, float], None]
LiveFn = Callable[..., None]
"""Called at every record sample with (plant, telemetry names, rows, telemetry rows, visual
times, visual frames) so far: e.g. :class:`slipmj.viz.live.LiveStream` streams them."""

VISUAL_DT = 0.04
"""Interval of the 3D poses kept for recordings [s] (25 frames/s, a multiple of record_dt)."""


def reference_model(config: RunConfig) -> ReferenceModel:
    """The 10-state model of the run: J_w, J_eq from the set, or (``inertias='rig'``) the
    3D rig's mesh mass properties, so that it is the rig's independent twin."""
    if config.inertias == "rig":
        from slipmj.mjcf.cache import cached_rig  # the compiled rig, from the user cache
        from slipmj.mjcf.inertia import rig_inertias

        j = rig_inertias(cached_rig(config.params).model)
        return ReferenceModel(
            config.params, config.creep_law, wheel_inertia=j.wheel, rail_inertia=j.rail
        )
    return ReferenceModel(config.params, config.creep_law)


def make_plant(config: RunConfig) -> Plant:
    """The plant for ``config.model``: the MuJoCo rig or the reference model."""
    sc = config.scenario
    if config.model == "reference":
        model = reference_model(config)
        return ReferencePlant(model, sc.dt, envelope=motor_envelope(config.params, sc.motor))
    from slipmj.engine.compliant import make_compliant_plant, needs_compliant_plant

    if needs_compliant_plant(config.params, sc.motor):  # issue 12: the compliant rig
        return make_compliant_plant(
            config.params, creep_law=config.creep_law, dt=sc.dt, motor=sc.motor
        )
    from slipmj.engine import make_rig_plant

    return make_rig_plant(config.params, creep_law=config.creep_law, dt=sc.dt, motor=sc.motor)


def make_run_controller(config: RunConfig):
    """The scenario's sampled controller (sensors + controller + actuator, called as
    ``sampler(t, PlantState)``), or None for open loop (torques held)."""
    ctl = config.control
    if config.scenario.demand is not None:  # braking: wheel-slide protection (issue 11)
        from slipmj.control.braking import make_braking_sampler

        return make_braking_sampler(config)
    if ctl.mode == "none":
        return None
    from slipmj.control.sampler import PAPER_FUZZY, OracleSampler, make_sampler

    if ctl.controller != PAPER_FUZZY:
        return make_sampler(config)
    from slipmj.control import make_controller

    p, law, omega_rail = config.params, config.creep_law, config.scenario.omega_rail
    axles = p.axles
    return OracleSampler(
        make_controller(
            ctl.mode,
            wheel_radii=[a.wheel_radius for a in axles],
            rail_radii=[a.rail_radius for a in axles],
            slip_target=slip_targets(p, law, ctl.slip_target_fraction, omega_rail),
            initial_torque=list(config.scenario.torque),
            selection=ctl.selection,
            sample_rate=ctl.sample_rate,
            slip_target_schedule=slip_target_schedule(p, law, ctl.slip_target_fraction, omega_rail),
        )
    )


def simulate(
    config: RunConfig,
    *,
    progress: ProgressFn | None = None,
    live: LiveFn | None = None,
    visual: bool = True,
) -> RunResult:
    """Run the scenario of ``config``; a numerical blow-up stops the run and is reported
    (status 'diverged', with the time and state) with the series recorded so far.
    ``live`` (optional) sees the samples as they are recorded (a live viewer).
    ``visual``: keep the 3D poses a recording needs (the rig; False saves their cost)."""
    sc = config.scenario
    wall0 = time.perf_counter()
    want_visual, visual = visual, None
    if sc.method == "radau":  # [solver] method, explicit in the scenario
        series, energy, nfev, inertias = _solve_reference_open_loop(config)
        units: dict[str, str] = {}
        telemetry_names, failure, modes = (), None, None
        effort = {"rhs_evaluations": nfev}  # variable step: no fixed steps to count
    else:
        loop = _step_loop(config, progress, live, want_visual)
        series, energy, failure, telemetry_names, steps, visual = loop[:6]
        inertias, modes = loop.inertias, loop.modes
        units = loop.units
        effort = {"steps": steps}  # physics steps of dt taken
    wall = time.perf_counter() - wall0
    summary, events, derived = summarize(config, series, energy, telemetry_names, inertias=inertias)
    if modes is not None:
        summary["modes"] = modes
    failure, status, message = close_summary(
        config, summary, series, failure, **effort, wall_time_s=wall, solver=sc.method
    )
    return RunResult(
        config=config,
        series=Series(series, units=units),
        summary=summary,
        events=events,
        status=status,
        message=message,
        derived=derived,
        visual=visual,
        failure=failure,
    )


def _solve_reference_open_loop(config: RunConfig):
    """No control, no events: the stiff solve of the 10-state model (Radau, analytic J)."""
    sc = config.scenario
    model = reference_model(config)
    n_rec = config.n_steps // config.record_every
    t_eval = np.arange(n_rec + 1) * sc.record_dt
    if sc.t_end - t_eval[-1] > 1e-9 * sc.t_end:
        t_eval = np.append(t_eval, sc.t_end)  # the final state is always recorded
    t_eval[-1] = min(t_eval[-1], sc.t_end)
    sol = model.solve(
        sc.omega_wheel,
        sc.omega_rail,
        sc.torque,
        sc.t_end,
        t_eval,
        envelope=motor_envelope(config.params, sc.motor),
    )
    series = {
        "t": sol.t,
        "omega_wheel": sol.omega_wheel,
        "omega_rail": sol.omega_rail,
        "creepage": sol.creepage,
        "creep_force": sol.creep_force,
        "normal_load": sol.normal_load,
        "torque": sol.torque,
    }
    ke = 0.5 * model.j_eq * sol.omega_rail**2 + (
        0.5 * np.asarray(model.j_w) * sol.omega_wheel**2
    ).sum(axis=1)
    energy = {
        "motor_work": float(sol.motor_work[-1]),
        "creep_dissipation": float(sol.creep_dissipation[-1]),
        "bearing_dissipation": float(sol.bearing_dissipation[-1]),
        "kinetic_energy_start": float(ke[0]),
        "kinetic_energy_end": float(ke[-1]),
    }
    return series, energy, int(sol.nfev), (list(model.j_w), model.j_eq)


def _step_loop(
    config: RunConfig,
    progress: ProgressFn | None,
    live: LiveFn | None = None,
    visual: bool = True,
):
    # The plant's own loop calls the controller every sample (Sampler seam, slipmj.plant);
    # this loop stops it only at record samples and friction events.
    sc = config.scenario
    plant = make_plant(config)
    plant.reset(sc.omega_wheel, sc.omega_rail)
    ke0 = plant.kinetic_energy()
    controller = make_run_controller(config)
    torque = tuple(sc.torque)
    if controller is not None:
        om, om5 = plant.measured_speeds()
        controller.reset(SampleState(om, om5, torque), torque)
    sampler = controller  # sensors + controller + actuator, called as sampler(t, state)
    telemetry_names = tuple(sampler.telemetry_names) if sampler is not None else ()

    n_total = config.n_steps
    rec_every = config.record_every
    ctl_every = config.control_every if sampler is not None else n_total + 1
    # friction and creep-law (condition) changes: (step, plant method, axle, value)
    event_steps = plant_event_steps(config, friction_steps(config))
    fields = SNAPSHOT_FIELDS + tuple(getattr(plant, "extra_fields", ()))
    rows: list[tuple[float, ...]] = [plant.snapshot()]
    tele_rows: list[tuple[float, ...]] = []
    has_visual = (visual or live is not None) and hasattr(plant, "visual_frame")
    vis_every = max(1, int(round(VISUAL_DT / sc.record_dt)))
    vis_t: list[float] = []
    vis_frames: list[tuple] = []
    if has_visual:
        vis_t.append(0.0)
        vis_frames.append(plant.visual_frame())
    failure: Failure | None = None
    k = 0
    next_event = 0
    report_every = max(1, n_total // 200)
    next_report = report_every

    # the plant calls the sampler in its own step loop if its advance() takes one
    in_loop = "sampler" in inspect.signature(plant.advance).parameters

    def sample(t: float, delivered: tuple[float, ...]):
        om, om5 = plant.measured_speeds()
        if not (math.isfinite(om5) and all(math.isfinite(x) for x in om)):
            raise SimulationDiverged(t, round(t / sc.dt), _named_state(plant.snapshot()))
        return sampler(t, SampleState(om, om5, delivered))  # type: ignore[misc]

    if sampler is not None:
        # At t = 0 the motors deliver the scenario's start torque (the plant has applied
        # nothing yet); a controller's observer starts from it.
        torque = sample(0.0, tuple(sc.torque))
        tele_rows.append(tuple(sampler.telemetry()))
    try:
        while k < n_total:
            while next_event < len(event_steps) and event_steps[next_event][0] <= k:
                _, setter, axle, value = event_steps[next_event]
                getattr(plant, setter)(axle, value)
                next_event += 1
            stop = min(n_total, (k // rec_every + 1) * rec_every)
            if sampler is not None and not in_loop:  # a plant without a sampler: stop per sample
                stop = min(stop, (k // ctl_every + 1) * ctl_every)
            if next_event < len(event_steps):
                stop = min(stop, max(event_steps[next_event][0], k + 1))
            if in_loop:
                plant.advance(torque, stop - k, sampler, ctl_every)
                torque = plant.command
            else:
                plant.advance(torque, stop - k)
            k = stop
            if sampler is not None and k % ctl_every == 0 and k < n_total:
                torque = sample(k * sc.dt, tuple(plant.torque))
            if k % rec_every == 0 or k == n_total:
                snap = plant.snapshot()
                if not all(math.isfinite(x) for x in snap):
                    raise SimulationDiverged(k * sc.dt, k, _named_state(snap), "series")
                rows.append(snap)
                if sampler is not None:
                    tele_rows.append(tuple(sampler.telemetry()))
                if has_visual and (len(rows) - 1) % vis_every == 0:
                    vis_t.append(k * sc.dt)
                    vis_frames.append(plant.visual_frame())
                if live is not None:
                    live(plant, telemetry_names, rows, tele_rows, vis_t, vis_frames)
            if progress is not None and k >= next_report:
                progress(k * sc.dt, sc.t_end)
                next_report += report_every
    except SimulationDiverged as exc:
        failure = Failure.from_exception(exc)
    series = _rows_to_series(rows, fields)
    if telemetry_names:
        tele = np.asarray(tele_rows[: len(rows)], dtype=float)
        for j, name in enumerate(telemetry_names):
            series[f"control_{name}"] = tele[:, j]
    energy = {
        "motor_work": plant.motor_work,
        "creep_dissipation": plant.creep_dissipation,
        "bearing_dissipation": plant.bearing_dissipation,
        "kinetic_energy_start": ke0,
        "kinetic_energy_end": plant.kinetic_energy(),
    }
    modes = None
    if hasattr(plant, "modes") and failure is None:  # issue 12: modes at the final state
        modes = [md.to_dict() for md in plant.modes()]
    inertias = None
    rig_inertias = getattr(plant, "inertias", None)
    if rig_inertias is not None:  # the rig: its meshes' mass properties, not the set's
        inertias = (list(rig_inertias.wheel), rig_inertias.rail)
    elif hasattr(plant, "model"):  # the reference plant: what it was given
        inertias = (list(plant.model.j_w), plant.model.j_eq)
    visual = None
    if has_visual and vis_frames:
        visual = VisualRecord(
            bodies=plant.visual_bodies(),
            t=np.asarray(vis_t),
            poses=np.stack([f[0] for f in vis_frames]),
            contact_pos=np.stack([f[1] for f in vis_frames]),
            contact_tangent=np.stack([f[2] for f in vis_frames]),
            contact_normal=np.stack([f[3] for f in vis_frames]),
        )
    units = telemetry_series_units(sampler)
    return _LoopOutcome(series, energy, failure, telemetry_names, k, visual, inertias, modes, units)


class _LoopOutcome(NamedTuple):
    """What :func:`_step_loop` hands back to :func:`simulate`."""

    series: dict[str, np.ndarray]
    energy: dict[str, float]
    failure: Failure | None
    telemetry_names: tuple[str, ...]
    steps: int
    visual: VisualRecord | None
    inertias: tuple[list[float], float] | None
    """(J_w per axle [kg m^2], J_eq [kg m^2]) the plant used, when it says."""
    modes: list[dict] | None
    units: dict[str, str] = {}
    """The telemetry series' units (``control_<name>``: the controller's own)."""


def _named_state(snap: tuple[float, ...]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    i = 0
    for name, width in SNAPSHOT_FIELDS:
        out[name] = snap[i] if width == 1 else list(snap[i : i + width])
        i += width
    return out


def _rows_to_series(rows: list[tuple[float, ...]], fields=SNAPSHOT_FIELDS) -> dict[str, np.ndarray]:
    arr = np.asarray(rows, dtype=float)
    out: dict[str, np.ndarray] = {}
    i = 0
    for name, width in fields:
        out[name] = arr[:, i] if width == 1 else arr[:, i : i + width]
        i += width
    return out
