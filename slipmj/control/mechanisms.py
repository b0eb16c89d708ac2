"""The controller seam and the paper's three fuzzy mechanisms (per vehicle, bogie, axle).

A controller reads the four wheel speeds and the rail speed, and returns four motor torque
commands. It knows nothing of the simulator behind it (3D rig or reference model). The caller
calls :meth:`Controller.update` once per ``sample_period`` and holds the returned commands
until the next sample (zero-order hold); the controller's rate is independent of the physics
step (see :func:`slipmj.control.controller_settings.steps_per_sample`).

Per sample, for every axle i (radii as the controller believes them):

- creepage  xi_i = (r_i w_i - R_i w5) / max(R_i w5, v_min)   (eq 45, guarded at standstill:
  ``min_rail_speed`` v_min = 0.01 m/s by default, i.e. w5 = 0.033 rad/s on R = 0.3 m);
- slip error e_i = (xi_i - xi*_i) / xi*_i                       [1];
- slip rate  de_i/dt: backward difference of e_i over the sample period, through a
  first-order low-pass y += a (x - y), a = Ts / (tau + Ts) (``rate_filter_time`` tau = 5 ms by
  default; 0 disables it). The first sample after reset has rate 0.

Each group of axles has one fuzzy loop. Its driving axle is chosen by ``selection``:
``"least-slip"`` takes the group's axle with the smallest creepage (this reproduces the
paper, whose shared command 'is applied to the least amount of force'), ``"largest-slip"`` the
largest (the safe rule: no axle of the group can slide). Ties go to the lower axle number. The
driver's (e, de/dt / rate_scale) enter the compiled fuzzy surface, whose output u in [-1, 1]
is a torque rate: every motor of the group integrates it,

    T_i <- clip(T_i + Ts * torque_gain * u, torque_min, torque_max).

With equal initial torques (the paper's scenarios) the group's motors get one command.

Default gains (see RULES.md, "Gains", for the measurements behind them)
-----------------------------------------------------------------------
Near the target the slip responds to torque with the quasi-static gain
h = de/dT = 1 / (xi* r dF/dxi(xi*)); on the Shen-Hedrick-Elkins law with xi* = f xi_peak that
is 1 / (3 r mu N f (1 - f)^2): 4.9 per N m at f = 0.9, mu = 0.3, N = 417 N (15 at mu = 0.1,
19 at f = 0.95), against 0.06 per N m far below target. The wheel follows torque with the lag
tau_w = R w5 J_w / (r^2 dF/dxi): 2 ms at w5 = 12 rad/s but 0.13 s at 720 rad/s near the peak.
With the surface's slopes near the origin (du/de ~ 0.8 below, ~1.8 above target;
du/d(rate) ~ 0.8) one sample changes the error by a = h Ts G du/de through the integral path
and b = h G (du/drate) / rate_scale through the rate path; a quasi-static loop is stable for
a + 2 b < 2. ``torque_gain`` G = 20 N m/s and ``rate_scale`` = 300 1/s give a + 2 b = 0.7 at
the nominal point (a 3x margin) and keep every test case of RULES.md inside +-5 % of xi*
(f = 0.8-0.95, mu = 0.1-0.3, w5 = 0.3-720 rad/s); the full-rate ramp is 0.9 G = 18 N m/s and
a 3 -> 7.5 N m rise takes about 0.75 s (the rate tapers near the target). Below 1 kHz keep
Ts G <= 0.02 N m per sample. ``torque_max`` = 10 N m is about the motors' breakdown torque
(2.5 x 4.1 N m) and above r mu N = 7.5 N m, so the controller, not the limit, decides.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from slipmj.control.controller_settings import (
    WHERE,
    interp_clamped,
    per_axle,
    positive,
    slip_schedule,
    steps_per_sample,
)
from slipmj.control.surface import CompiledSurface, load_surface
from slipmj.control.unrolled import bind_sample
from slipmj.errors import InputError
from slipmj.scenarios import CONTROL_MODES, SELECTIONS

MODES = CONTROL_MODES  # one list of names, shared with the scenario files

#: Axle groups (0-based) that share one fuzzy loop, per mode.
GROUPS: dict[str, tuple[tuple[int, ...], ...]] = {
    "none": (),
    "vehicle": ((0, 1, 2, 3),),
    "bogie": ((0, 1), (2, 3)),
    "axle": ((0,), (1,), (2,), (3,)),
}

DEFAULT_SAMPLE_RATE = 1000.0  # [Hz]
DEFAULT_TORQUE_GAIN = 20.0  # [N m/s] torque rate at u = 1
DEFAULT_TORQUE_MAX = 10.0  # [N m]
DEFAULT_RATE_SCALE = 300.0  # [1/s] slip-error rate that maps to slip_rate = 1
DEFAULT_RATE_FILTER_TIME = 0.005  # [s] low-pass time constant on the slip rate
DEFAULT_MIN_RAIL_SPEED = 0.01  # [m/s] floor on R*w5 in the creepage's denominator

_interp = interp_clamped  # slipmj.engine.batch_control imports it from here
__all__ = [
    "GROUPS",
    "MODES",
    "SELECTIONS",
    "TELEMETRY_NAMES",
    "Controller",
    "SlipController",
    "make_controller",
    "steps_per_sample",
]

_QUANTITIES = ("creepage", "slip_error", "slip_rate", "torque", "torque_rate", "driver")
#: Telemetry, per axle 1..4: creepage [1], slip error e [1], filtered slip rate de/dt [1/s],
#: torque command [N m], fuzzy output u applied to the axle [1], and the axle number (1-4) whose
#: signal drove the axle's command (0: no control).
TELEMETRY_NAMES: tuple[str, ...] = tuple(f"{q}_{i}" for q in _QUANTITIES for i in range(1, 5))


@runtime_checkable
class Controller(Protocol):
    """The controller seam: measured speeds in, torque commands out."""

    sample_period: float  # [s]
    telemetry_names: tuple[str, ...]

    def reset(self, torque: Sequence[float]) -> None:
        """Start again from these torques [N m], one per axle."""
        ...

    def update(
        self, t: float, omega_wheel: Sequence[float], omega_rail: float
    ) -> tuple[float, float, float, float]:
        """One sample at time t [s]: wheel speeds (4) and rail speed [rad/s] in, the four
        torque commands [N m] out, to be held until the next sample."""
        ...

    def telemetry(self) -> tuple[float, ...]:
        """Values from the last update, matching ``telemetry_names``."""
        ...


class SlipController:
    """Measures the four creepages and runs one fuzzy loop per axle group (see module doc).

    ``groups`` empty means no control: the initial torques are held, the slip still measured.
    Build it with :func:`make_controller`. Its sample runs as code compiled for its groups
    (:mod:`slipmj.control.unrolled`): ``update`` and ``sample`` are per-instance closures,
    the per-sample state lives in them (``creepage``, ``torque``, ... are read-only copies).
    """

    telemetry_names = TELEMETRY_NAMES

    def __init__(
        self,
        groups: tuple[tuple[int, ...], ...],
        *,
        wheel_radii: Sequence[float],
        rail_radii: Sequence[float] | float,
        slip_target: Sequence[float] | float,
        initial_torque: Sequence[float] | float,
        selection: str = "least-slip",
        sample_rate: float = DEFAULT_SAMPLE_RATE,
        torque_gain: float = DEFAULT_TORQUE_GAIN,
        torque_max: float = DEFAULT_TORQUE_MAX,
        torque_min: float = 0.0,
        rate_scale: float = DEFAULT_RATE_SCALE,
        rate_filter_time: float = DEFAULT_RATE_FILTER_TIME,
        min_rail_speed: float = DEFAULT_MIN_RAIL_SPEED,
        surface: CompiledSurface | None = None,
        slip_target_schedule: Sequence[tuple[Sequence[float], Sequence[float]]] | None = None,
    ) -> None:
        if selection not in SELECTIONS:
            raise InputError(WHERE, "selection", selection, f"one of {', '.join(SELECTIONS)}")
        self.groups = tuple(tuple(g) for g in groups)
        self.selection = selection
        self.sample_rate = positive("sample_rate", sample_rate, "a finite rate > 0 [Hz]")
        self.sample_period = 1.0 / self.sample_rate
        self.torque_gain = positive("torque_gain", torque_gain, "a finite gain > 0 [N m/s]")
        self.rate_scale = positive("rate_scale", rate_scale, "a finite rate > 0 [1/s]")
        self.min_rail_speed = positive("min_rail_speed", min_rail_speed, "a speed > 0 [m/s]")
        try:
            tau = float(rate_filter_time)
        except (TypeError, ValueError):
            tau = math.nan
        if not (math.isfinite(tau) and tau >= 0.0):
            raise InputError(WHERE, "rate_filter_time", rate_filter_time, "a time >= 0 [s]")
        self.rate_filter_time = tau
        try:
            lo, hi = float(torque_min), float(torque_max)
        except (TypeError, ValueError):
            lo, hi = math.nan, math.nan
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
            raise InputError(
                WHERE,
                "torque_min, torque_max",
                (torque_min, torque_max),
                "finite torques [N m] with torque_min < torque_max",
            )
        self.torque_min, self.torque_max = lo, hi
        self.wheel_radii = per_axle("wheel_radii", wheel_radii, positive)
        self.rail_radii = per_axle("rail_radii", rail_radii, positive)
        self.slip_target = per_axle("slip_target", slip_target, positive)
        self.surface = surface if surface is not None or not self.groups else load_surface()

        self._schedule = None
        if slip_target_schedule is not None:
            self._schedule = slip_schedule(slip_target_schedule)
        self._least = selection == "least-slip"
        # the sample as straight-line code over closure variables (slipmj.control.unrolled:
        # the same operations as a loop over the axles, a third of its cost); the instance's
        # ``update`` is that closure, ``sample(t, state)`` the plant's form of it
        self._bind()
        self.reset(per_axle("initial_torque", initial_torque, self._torque))

    _CLOSURES = ("update", "sample", "_reset", "_telemetry", "_inverse_targets", "_time")
    _CLOSURES += ("_save", "_restore")
    #: settings the compiled sample holds: fixed once it is made (a new value would not act)
    _FIXED = frozenset(
        (
            "groups",
            "selection",
            "sample_rate",
            "sample_period",
            "torque_gain",
            "rate_scale",
            "min_rail_speed",
            "rate_filter_time",
            "torque_min",
            "torque_max",
            "wheel_radii",
            "rail_radii",
            "slip_target",
            "surface",
        )
    )

    def __setattr__(self, name: str, value) -> None:
        if name in self._FIXED and "_save" in vars(self):
            raise AttributeError(
                f"SlipController.{name} is fixed once the controller is made (its compiled "
                "sample holds it): make a new controller with the new value"
            )
        object.__setattr__(self, name, value)

    def _bind(self) -> None:
        for name, fn in zip(self._CLOSURES, bind_sample(self, self._schedule), strict=True):
            setattr(self, name, fn)

    def __getstate__(self) -> dict:
        # closures do not pickle: the settings and the per-sample state's values do
        state = {k: v for k, v in vars(self).items() if k not in self._CLOSURES}
        state["_sample_state"] = self._save()
        return state

    def __setstate__(self, state: dict) -> None:
        state = dict(state)
        values = state.pop("_sample_state")
        vars(self).update(state)
        self._bind()
        self._restore(values)

    def _torque(self, key: str, value) -> float:
        try:
            x = float(value)
        except (TypeError, ValueError):
            x = math.nan
        if not (math.isfinite(x) and self.torque_min <= x <= self.torque_max):
            allowed = f"a torque in [{self.torque_min:g}, {self.torque_max:g}] N m"
            raise InputError(WHERE, key, value, allowed)
        return x

    def reset(self, torque: Sequence[float]) -> None:
        """Start from ``torque`` [N m] (4, inside [torque_min, torque_max]); clears the slip
        history so the next sample has slip rate 0."""
        self._reset(per_axle("torque", torque, self._torque))

    def update(
        self, t: float, omega_wheel: Sequence[float], omega_rail: float
    ) -> tuple[float, float, float, float]:
        """One sample; see the module docstring. Plain floats; returns the 4 commands [N m].
        (Each instance replaces this by its compiled sample, slipmj.control.unrolled.)"""
        return vars(self)["update"](t, omega_wheel, omega_rail)

    def sample(self, t: float, state) -> tuple[float, float, float, float]:
        """:meth:`update` on a :class:`slipmj.plant.SampleState` of plain floats (the
        plant's Sampler form, without the float() conversions). Shadowed like update."""
        return vars(self)["sample"](t, state)

    # the last sample's values, as the loop kept them in lists (read-only copies now)
    creepage = property(lambda self: list(self._telemetry()[0:4]), doc="creepage [1] (4)")
    slip_error = property(lambda self: list(self._telemetry()[4:8]), doc="slip error e (4)")
    slip_rate = property(lambda self: list(self._telemetry()[8:12]), doc="de/dt [1/s] (4)")
    torque = property(lambda self: list(self._telemetry()[12:16]), doc="commands [N m] (4)")
    torque_rate = property(lambda self: list(self._telemetry()[16:20]), doc="fuzzy u (4)")
    driver = property(lambda self: list(self._telemetry()[20:24]), doc="driving axle (4)")
    time = property(lambda self: self._time(), doc="the last sample's time [s] (nan: none)")

    def sample_constants(self) -> dict[str, object]:
        """The constants :meth:`update` uses per sample, as it uses them (for a vectorised
        form over many controllers, slipmj.engine.batch_control): sample_period [s],
        torque_step (Ts x torque_gain) [N m], rate_alpha (the low-pass a) [1],
        inv_rate_scale [s], inv_slip_target (4) [1], slip_target_schedule (the checked
        table, or None), least_slip (the selection rule) [bool]."""
        ts = self.sample_period
        return {
            "sample_period": ts,
            "torque_step": ts * self.torque_gain,
            "rate_alpha": ts / (self.rate_filter_time + ts),
            "inv_rate_scale": 1.0 / self.rate_scale,
            "inv_slip_target": self._inverse_targets(),
            "slip_target_schedule": self._schedule,
            "least_slip": self._least,
        }

    def telemetry(self) -> tuple[float, ...]:
        """(creepage, slip_error, slip_rate [1/s], torque [N m], torque_rate, driver) x 4."""
        return self._telemetry()


def make_controller(
    mode: str,
    *,
    wheel_radii: Sequence[float] | float,
    rail_radii: Sequence[float] | float,
    slip_target: Sequence[float] | float,
    initial_torque: Sequence[float] | float,
    selection: str = "least-slip",
    sample_rate: float = DEFAULT_SAMPLE_RATE,
    torque_gain: float = DEFAULT_TORQUE_GAIN,
    torque_max: float = DEFAULT_TORQUE_MAX,
    torque_min: float = 0.0,
    rate_scale: float = DEFAULT_RATE_SCALE,
    rate_filter_time: float = DEFAULT_RATE_FILTER_TIME,
    min_rail_speed: float = DEFAULT_MIN_RAIL_SPEED,
    surface: CompiledSurface | None = None,
    slip_target_schedule: Sequence[tuple[Sequence[float], Sequence[float]]] | None = None,
) -> Controller:
    """A controller for ``mode`` in {"none", "vehicle", "bogie", "axle"}.

    wheel_radii r_i and rail_radii R_i [m] (a number or 4), slip_target xi*_i [1] (a number or
    4; e.g. 0.9 of each axle's adhesion-peak creepage), initial_torque [N m] (a number or 4).
    selection: "least-slip" or "largest-slip" (ignored by "none" and "axle").
    sample_rate [Hz]; torque_gain [N m/s] (torque rate at fuzzy output 1); torque_max,
    torque_min [N m]; rate_scale [1/s]; rate_filter_time [s]; min_rail_speed [m/s];
    surface: a compiled surface (default: the shipped one, see :func:`load_surface`).
    slip_target_schedule: optional, per axle (rail surface speeds R_i w5 [m/s] ascending,
    targets [1]): the target follows the measured speed (piecewise linear, clamped) for a
    law whose adhesion peak moves with speed (Polach's); it replaces slip_target.
    "none" holds the initial torques (and still measures the slip for telemetry).

    Example: ``make_controller("bogie", wheel_radii=0.06, rail_radii=0.3,
    slip_target=1.16e-3, initial_torque=3.0)``.
    """
    if mode not in GROUPS:
        raise InputError(WHERE, "mode", mode, f"one of {', '.join(MODES)}")
    return SlipController(
        GROUPS[mode],
        wheel_radii=wheel_radii,
        rail_radii=rail_radii,
        slip_target=slip_target,
        initial_torque=initial_torque,
        selection=selection,
        sample_rate=sample_rate,
        torque_gain=torque_gain,
        torque_max=torque_max,
        torque_min=torque_min,
        rate_scale=rate_scale,
        rate_filter_time=rate_filter_time,
        min_rail_speed=min_rail_speed,
        surface=surface,
        slip_target_schedule=slip_target_schedule,
    )
