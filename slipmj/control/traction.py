"""The controller protocol (what a user's controller implements) and the baselines.

A traction controller is a Python class with

- ``telemetry_names``: a tuple of names (recorded as ``control_<name>`` series);
- ``telemetry_units`` (optional): a mapping from a name, or from a quantity (a name less its
  ``_<axle>`` suffix), to its unit as text (``"N·m"``, ``"1"``); the series' ``units`` show
  it (:func:`telemetry_units`), a name it does not cover has no unit ("");
- ``reset(info: RigInfo, torque: Sequence[float]) -> None``: start from these torques [N m];
- ``update(m: Measurements) -> Sequence[float]``: one sample in, four torque commands [N m]
  out (held until the next sample; an actuator lag and the motor envelope come after);
- ``telemetry() -> Sequence[float]``: values from the last update, matching the names.

It is constructed with keyword gains (the scenario's ``[control]`` extra keys, or ``--gain``);
:mod:`slipmj.control.sampler` adds the sensors and the actuator around it. See
``examples/user_controller.py``.

Shipped here: :class:`OpenLoop` (``none``) and :class:`PiController` (``pi``: constant
creepage, fixed target). ``peak-seeking`` (perturb-and-observe on the creep force around this
PI loop) is in :mod:`slipmj.control.seeking`, the fuzzy controller in
:mod:`slipmj.control.adaptive`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import Protocol, runtime_checkable

from slipmj.control.observer import AxleObserver, Protection
from slipmj.control.signals import Measurements, RigInfo
from slipmj.errors import InputError


@runtime_checkable
class TractionController(Protocol):
    """The seam a user's controller implements (see the module docstring)."""

    telemetry_names: tuple[str, ...]

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None: ...

    def update(self, m: Measurements) -> Sequence[float]: ...

    def telemetry(self) -> Sequence[float]: ...


def gain(gains: dict, key: str, default: float, *, low: float = 0.0, where: str = "[control]"):
    """gains[key] (popped) as a finite float >= low, else ``default``."""
    if key not in gains:
        return default
    x = gains.pop(key)
    ok = isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x >= low
    if not ok:
        raise InputError(where, key, x, f"a finite number >= {low:g}")
    return float(x)


def no_extra_gains(gains: dict, name: str, where: str = "[control]") -> None:
    if gains:
        key = sorted(gains)[0]
        raise InputError(where, key, gains[key], f"a gain of the {name} controller")


OBSERVER_GAINS = (
    "slip_filter_time",
    "force_filter_time",
    "accel_filter_time",
    "fast_accel_filter_time",
    "rail_filter_time",
    "slope_memory",
    "min_rail_speed",
    "coast_torque",
    "calibration_time",
)
PROTECTION_GAINS = (
    "cut_slip_acceleration",
    "cut_fast_acceleration",
    "cut_slip",
    "cut_depth",
    "cut_ratio",
    "cut_hold",
    "cut_release",
    "cut_kick",
    "windup_margin",
)


def split_gains(gains: dict) -> tuple[dict, dict]:
    """Pop the observer's and the protection's keys out of ``gains``."""
    obs = {k: gain(gains, k, 0.0) for k in OBSERVER_GAINS if k in gains}
    prot = {k: gain(gains, k, 0.0) for k in PROTECTION_GAINS if k in gains}
    return obs, prot


def group_driver(creepage: Sequence[float], group: Sequence[int], selection: str) -> int:
    """The axle of ``group`` whose creepage drives its command (ties: lower number)."""
    k = group[0]
    for j in group[1:]:
        if (
            (creepage[j] < creepage[k])
            if selection == "least-slip"
            else (creepage[j] > creepage[k])
        ):
            k = j
    return k


def telemetry_units(controller: object) -> dict[str, str]:
    """``{name: unit}`` for each of ``controller.telemetry_names``, from its
    ``telemetry_units`` (by name, else by the name less its ``_<axle>`` suffix; "" where it
    states none)."""
    given: Mapping[str, str] = getattr(controller, "telemetry_units", None) or {}
    out = {}
    for name in getattr(controller, "telemetry_names", ()):
        unit = given.get(name)
        if unit is None:
            unit = given.get(re.sub(r"_\d+$", "", name), "")
        out[name] = str(unit)
    return out


class OpenLoop:
    """``none``: hold the start torques."""

    telemetry_names: tuple[str, ...] = ()

    def __init__(self, **gains) -> None:
        no_extra_gains(dict(gains), "none")

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        self.torque = [float(x) for x in torque]

    def update(self, m: Measurements) -> Sequence[float]:
        return self.torque

    def telemetry(self) -> Sequence[float]:
        return ()


_TELE = ("creepage", "force_estimate", "slip_target", "command")


class _SlipLoop:
    """Shared parts of the creepage-tracking baselines: observer, groups, protection."""

    telemetry_names = tuple(f"{q}_{i}" for q in _TELE for i in range(1, 5))
    telemetry_units = {
        "creepage": "1",  # the observer's estimate
        "force_estimate": "N",
        "slip_target": "1",  # creepage
        "command": "N·m",
    }

    #: whether the controller reads the observer's slope (slope_elasticity): the lock-in
    #: runs only then (its per-sample cost); a subclass that reads it sets True
    uses_slope = False

    def __init__(self, obs: dict, prot: dict) -> None:
        self._obs_kw, self._prot_kw = obs, prot

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        self.info = info
        self.obs = AxleObserver(info, track_slope=self.uses_slope, **self._obs_kw)
        self.protection = Protection(info, **self._prot_kw)
        self.torque = [float(x) for x in torque]
        self.group_torque = [float(x) for x in torque]
        self.command = list(self.torque)
        self.target = [1.0] * 4

    def _finish(self, m: Measurements, group_cmd: list[float], dither: float = 0.0) -> list[float]:
        out = self.protection.limit(m, self.obs, group_cmd, self.target)
        lim = self.protection.limited
        own = self.group_torque
        # anti-windup: a loop's integrator never sits above what its axles can get
        for g in self.info.groups:
            if len(g) == 1:  # the general branch below for one axle
                i = g[0]
                if own[i] > lim[i]:
                    own[i] = lim[i]
                continue
            top = lim[g[0]]  # max() over the group, written out (the same comparisons)
            for i in g[1:]:
                if lim[i] > top:
                    top = lim[i]
            for i in g:
                if own[i] > top:
                    own[i] = top
        if dither:  # the perturbation rides on top, at least 0.5 N m x its relative size
            for i in range(len(out)):
                x = out[i]
                a = x if x > 0.0 else -x  # abs(x) wherever the max below takes it
                out[i] = x + dither * (0.5 if 0.5 > a else a)  # max(abs(x), 0.5)
        self.command = out
        return out

    def telemetry(self) -> Sequence[float]:
        o = self.obs
        return (*o.creepage, *o.force, *self.target, *self.command)


class PiController(_SlipLoop):
    """``pi``: constant-creepage PI, T = T0 + kp e + ki int e, e = xi* - xi (a fixed target
    ``slip_target``, a design value that cannot follow friction), then the protection.

    Gains: slip_target [1] (2e-3: about the SHE law's peak creepage at mu = 0.3), kp [N m]
    (torque per unit creepage error), ki [N m/s]."""

    def __init__(self, **gains) -> None:
        g = dict(gains)
        obs, prot = split_gains(g)
        self.slip_target = gain(g, "slip_target", 2.0e-3, low=1e-9)
        self.kp = gain(g, "kp", 300.0)
        self.ki = gain(g, "ki", 6000.0)
        no_extra_gains(g, "pi")
        super().__init__(obs, prot)

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        super().reset(info, torque)
        self.target = [self.slip_target] * 4
        self._prev_e = [0.0] * 4
        self._uncontrolled = [i for i in range(4) if not any(i in g for g in info.groups)]

    def update(self, m: Measurements) -> Sequence[float]:
        self.obs.update(m)
        ts = m.sample_period
        xi = self.obs.creepage
        cmd = [0.0] * 4
        info = self.info
        own, prev_e = self.group_torque, self._prev_e
        # per-sample cost (issue 14): the gains in locals
        target, kp, ki_ts = self.slip_target, self.kp, self.ki * ts
        for g in info.groups:
            k = group_driver(xi, g, info.selection) if len(g) > 1 else g[0]
            e = target - xi[k]
            # incremental (velocity) form: no separate integrator to wind up
            d = kp * (e - prev_e[g[0]]) + ki_ts * e
            prev_e[g[0]] = e
            for i in g:
                x = own[i] + d
                own[i] = x = x if x > 0.0 else 0.0  # max(0.0, x)
                cmd[i] = x
        for i in self._uncontrolled:
            cmd[i] = self.torque[i]
        return self._finish(m, cmd)
