"""The recording's time-series plots: which entity shows which series, in what style.

Every plotted series is one :class:`PlotSeries`: its entity path, legend name, colour, width
and how its values come from the run's series. The same list logs the static styles once and
the values as columns, for a finished run or for each chunk of a run still computing (the
live stream), so the two cannot differ. Entities (times on ``sim_time``)::

    plots/speed/rail                   omega_5 [rad/s]
    plots/speed/axle_<i>/wheel         omega_i of small disc i [rad/s]
    plots/speed/axle_<i>/rail_at_wheel omega_5 R_i / r_i: the no-creep wheel speed [rad/s]
    plots/creepage/axle_<i>            creepage [1]
    plots/creep_force/axle_<i>/force   creep force F_i [N]
    plots/creep_force/axle_<i>/mu_n    adhesion limit mu_i N_i [N] (mu as the law has it; sign of F)
    plots/normal_load/axle_<i>         N_i [N]
    plots/torque/axle_<i>              delivered motor torque [N m]
    plots/coupling_torque/axle_<i>     coupling torque S_i on disc i [N m] (compliant rig)
    plots/control/<name>/axle_<i>      controller telemetry (``control_<name>_<i>`` series)

Axles keep apart by width as well as colour (:mod:`slipmj.viz.style`): coinciding curves
show as nested stripes.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass

import numpy as np

from slipmj.contact import effective_friction
from slipmj.scenarios.timeline import condition_steps, friction_timeline, law_timeline
from slipmj.viz.rrutil import part, scalar_style, send_scalars
from slipmj.viz.style import AXLE_RGBA, RAIL_RGBA, RERUN_WIDTHS

PLOT_GROUPS = (
    ("speed", "speeds: ω_i and ω5·R/r [rad/s]"),
    ("creepage", "creepage [1]"),
    ("creep_force", "creep force F and μN [N]"),
    ("normal_load", "normal load N [N]"),
    ("torque", "motor torque [N·m]"),
)
"""(entity group under plots/, view title) of the default layout's plot grid."""
COUPLING_GROUP = ("coupling_torque", "coupling torque S [N·m]")
"""The grid's extra view when the run has the compliant rig's ``coupling_torque``."""


@dataclass(frozen=True)
class PlotSeries:
    path: str
    name: str
    color: tuple[int, int, int, int]
    width: float
    values: Callable[[Mapping[str, np.ndarray]], np.ndarray]


def lighter(color: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
    r, g, b, a = color
    return (r + (255 - r) // 2, g + (255 - g) // 2, b + (255 - b) // 2, a)


def friction_series(config, t: np.ndarray) -> np.ndarray:
    """mu_i(t) (n, 4) as the creep law uses it: the scenario's friction timeline (the one the
    metrics use), through the law's own mu0 where it has one (Polach's presets)."""
    mu = friction_timeline([a.friction for a in config.params.axles], config.scenario.events, t)
    conditions = getattr(config.scenario, "conditions", ())
    steps = condition_steps(config.creep_law, conditions) if conditions else []
    index, laws = law_timeline(config.creep_law, steps, t)  # the law in force (conditions)
    out = np.empty_like(mu)
    for li in np.unique(index):
        rows = index == li
        values, where = np.unique(mu[rows], return_inverse=True)
        used = np.asarray([effective_friction(laws[li], float(m)) for m in values])
        out[rows] = used[where.ravel()]
    return out


def plot_series(config, series_keys: Iterable[str]) -> list[PlotSeries]:
    """Every plotted series of a run whose series has ``series_keys``."""
    out = [PlotSeries("plots/speed/rail", "ω5 (rail)", RAIL_RGBA, 2.0, lambda s: s["omega_rail"])]
    for i, axle in enumerate(config.params.axles):
        c, w, n = AXLE_RGBA[i], RERUN_WIDTHS[i], i + 1
        ratio = axle.rail_radius / axle.wheel_radius
        out += [
            PlotSeries(
                f"plots/speed/axle_{n}/wheel", f"ω{n}", c, w, lambda s, i=i: s["omega_wheel"][:, i]
            ),
            PlotSeries(
                f"plots/speed/axle_{n}/rail_at_wheel",
                f"ω5·R/r axle {n}",
                lighter(c),
                1.0,
                lambda s, r=ratio: s["omega_rail"] * r,
            ),
            PlotSeries(
                f"plots/creepage/axle_{n}", f"ξ{n}", c, w, lambda s, i=i: s["creepage"][:, i]
            ),
            PlotSeries(
                f"plots/creep_force/axle_{n}/force",
                f"F{n}",
                c,
                w,
                lambda s, i=i: s["creep_force"][:, i],
            ),
            PlotSeries(
                f"plots/creep_force/axle_{n}/mu_n",
                f"μN axle {n}",
                lighter(c),
                1.0,
                # signed as F, so a braking wheel's limit is drawn beside its (negative) force
                lambda s, i=i: (
                    np.where(s["creep_force"][:, i] < 0.0, -1.0, 1.0)
                    * friction_series(config, s["t"])[:, i]
                    * s["normal_load"][:, i]
                ),
            ),
            PlotSeries(
                f"plots/normal_load/axle_{n}", f"N{n}", c, w, lambda s, i=i: s["normal_load"][:, i]
            ),
            PlotSeries(f"plots/torque/axle_{n}", f"T{n}", c, w, lambda s, i=i: s["torque"][:, i]),
        ]
    series_keys = list(series_keys)
    if "coupling_torque" in series_keys:  # the compliant rig (issue 12)
        for i in range(len(config.params.axles)):
            out.append(
                PlotSeries(
                    f"plots/coupling_torque/axle_{i + 1}",
                    f"S{i + 1}",
                    AXLE_RGBA[i],
                    RERUN_WIDTHS[i],
                    lambda s, i=i: s["coupling_torque"][:, i],
                )
            )
    for key, name, axle in controller_series(series_keys):
        color = AXLE_RGBA[(axle - 1) % 4] if axle else RAIL_RGBA
        width = RERUN_WIDTHS[(axle - 1) % 4] if axle else 1.5
        path = f"plots/control/{part(name)}" + (f"/axle_{axle}" if axle else "")
        label = f"{name} {axle}" if axle else name
        out.append(PlotSeries(path, label, color, width, lambda s, k=key: s[k]))
    return out


def log_plot_styles(rec, specs: list[PlotSeries]) -> None:
    """The static look of every plotted series (once per recording)."""
    for spec in specs:
        scalar_style(rec, spec.path, spec.name, spec.color, spec.width)


def log_plot_values(rec, specs: list[PlotSeries], series: Mapping[str, np.ndarray]) -> None:
    """The values of every plotted series over ``series["t"]`` (a run or a chunk of one)."""
    for spec in specs:
        send_scalars(rec, spec.path, series["t"], spec.values(series))


def controller_series(keys: Iterable[str]) -> Iterator[tuple[str, str, int | None]]:
    """(series key, quantity name, axle or None) of the controller telemetry."""
    for key in keys:
        if not key.startswith("control_"):
            continue
        match = re.fullmatch(r"control_(.+)_(\d+)", key)
        if match:
            yield key, match.group(1), int(match.group(2))
        else:
            yield key, key.removeprefix("control_"), None


def controller_quantities(keys: Iterable[str]) -> list[str]:
    """The telemetry quantities in order of first appearance."""
    out: list[str] = []
    for _key, name, _axle in controller_series(keys):
        if part(name) not in out:
            out.append(part(name))
    return out
