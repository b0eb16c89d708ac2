"""B runs of the 3D rig stepped together by ``mujoco.batch.Batch`` (MuJoCo 4's thread pool).

Each simulation is the single run :func:`slipmj.run.simulate` would make of its
:class:`~slipmj.run.RunConfig` -- its own parameters (friction, normal loads, radii: one
compiled physics-only model per distinct geometry, :meth:`mujoco.batch.Batch.set_models`),
initial state, controller (gains, targets) and friction events -- and its results equal that
run's (tests/test_batch.py: <= 1e-12 relative; measured identical); control modes and
selections may differ (one vectorised controller per mode). What is shared: the step
``dt``, ``t_end``, the record and sample intervals, the motor mode and a shipped creep law
(one with a ``vectorized`` form; a user's scalar law runs on the per-simulation path,
:func:`can_batch` says so).

The step loop is :class:`slipmj.engine.batch_loop.BatchRun`; this module groups the configs,
builds the plants and controllers and assembles each simulation's result as a single run's.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from slipmj.control.sampler import PAPER_FUZZY
from slipmj.engine.batch_loop import BatchRun
from slipmj.engine.compliant import needs_compliant_plant
from slipmj.engine.plant import RigPlant
from slipmj.mjcf.cache import cached_rig, model_params
from slipmj.motor import motor_envelope
from slipmj.params import RigParameters

_MODELS: dict = {}


def _rig_model(params: RigParameters, dt: float, limited: bool):
    """The compiled physics-only rig (from the user cache, as single runs get it), shared in
    this process by configs that differ only in friction (the MuJoCo model holds no friction:
    creep is computed here; slipmj.mjcf.cache.model_params)."""
    key = (model_params(params), dt, limited)
    if key not in _MODELS:
        _MODELS[key] = cached_rig(params, timestep=dt, motor_ctrllimited=limited)
    return _MODELS[key]


def batch_key(config) -> tuple | None:
    """What configs must share to run in one batch, or None if this one cannot be batched."""
    sc = config.scenario
    if config.model != "rig" or not hasattr(config.creep_law, "vectorized"):
        return None
    if needs_compliant_plant(config.params, sc.motor):
        return None  # the compliant rig has more bodies than this loop steps
    if sc.conditions or sc.demand is not None:
        return None  # condition events and brake demands run on the per-simulation path
    if config.control.mode != "none" and config.control.controller != PAPER_FUZZY:
        return None  # only the paper's fuzzy controller has a vectorised form here
    return (
        sc.dt,
        config.n_steps,
        config.record_every,
        config.control_every,
        sc.motor,
        getattr(config.creep_law, "name", id(config.creep_law)),
    )


def can_batch(configs: Sequence) -> bool:
    """True if the configs can run in one batch (see the module docstring)."""
    keys = {batch_key(c) for c in configs}
    return len(keys) == 1 and None not in keys


def simulate_batch(configs: Sequence, *, nthread: int = 0, telemetry: bool = True) -> list:
    """Run each config as :func:`slipmj.run.simulate` would (without 3D poses); returns one
    :class:`~slipmj.run.RunResult` per config, in order. ``nthread``: MuJoCo's batch threads
    (0: all CPUs); ``telemetry``: record the controllers' telemetry series (the summaries
    do not use them; a sweep without ``--keep-series`` saves their memory)."""
    from slipmj.run.checks import close_summary
    from slipmj.run.metrics import summarize
    from slipmj.run.result import Failure, Series, telemetry_series_units
    from slipmj.run.simulate import RunResult, make_run_controller

    if not can_batch(configs):
        raise ValueError("these configs cannot share a batch (see slipmj.engine.batch)")
    wall0 = time.perf_counter()
    c0 = configs[0]
    sc0 = c0.scenario
    limited = sc0.motor == "rated"
    plants = []
    for c in configs:
        rig = _rig_model(c.params, sc0.dt, limited)
        env = motor_envelope(c.params, sc0.motor)
        plants.append(RigPlant(rig, c.params, c.creep_law, env))
    controllers = [make_run_controller(c) for c in configs]
    run = BatchRun(configs, plants, controllers, nthread, telemetry)
    run.run()
    wall = (time.perf_counter() - wall0) / len(configs)
    out = []
    for b, c in enumerate(configs):
        series, energy, _status, _message, tele_names, steps, inertias = run.result(b)
        summary, events, derived = summarize(c, series, energy, tele_names, inertias=inertias)
        failure = None if run.exc[b] is None else Failure.from_exception(run.exc[b])
        units = telemetry_series_units(controllers[b])
        failure, status, message = close_summary(
            c, summary, series, failure, steps=steps, wall_time_s=wall, solver=c.scenario.method
        )
        out.append(
            RunResult(
                c,
                Series(series, units=units),
                summary,
                events,
                status,
                message,
                derived=derived,
                visual=None,
                failure=failure,
            )
        )
    return out
