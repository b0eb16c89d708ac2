"""The recording's default layout: the 3D rig (when there is one) and the run's notes beside
a grid of plots; controller telemetry in tabs of its own.

Panels that a first look does not need (blueprint tree, selection) start collapsed, the time
panel shows only the time bar. The 3D view starts at a camera that sees the contact arrows (see
:mod:`slipmj.viz.rig3d`); a plot of a quantity that stays constant (the normal load: its
1e-10 N float jitter would otherwise fill the plot) gets a fixed range.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from slipmj.plant import VisualRecord
from slipmj.viz.plots import COUPLING_GROUP, PLOT_GROUPS, controller_quantities
from slipmj.viz.rig3d import camera
from slipmj.viz.style import coincidence_note, steady_range

STEADY_GROUPS = {"normal_load": "normal_load", "torque": "torque"}
"""Plot group -> the series checked for a constant value (fixed range when constant)."""
GROUP_SERIES = {
    "speed": "omega_wheel",
    "creepage": "creepage",
    "creep_force": "creep_force",
    "normal_load": "normal_load",
    "torque": "torque",
}
"""Plot group -> the per-axle series whose coinciding curves the view's title names."""


def view_title(group: str, title: str, series, ranges) -> str:
    """A plot's title, saying which axles' curves coincide (Rerun's plots have no dash
    styles: a curve drawn over an identical one hides it) and when the range is fixed."""
    notes = []
    if series is not None and GROUP_SERIES.get(group) in series:
        note = coincidence_note(series[GROUP_SERIES[group]])
        if note:
            notes.append("axles " + note)
    if group in ranges:
        notes.append("fixed range")
    return title + (f" — {'; '.join(notes)}" if notes else "")


def plot_ranges(config, series: Mapping[str, np.ndarray] | None) -> dict[str, tuple]:
    """Fixed y ranges of plot groups whose quantity is constant over the run. Without a
    series (a live stream, before the run), the normal load from the parameter set."""
    if series is None:
        loads = np.asarray([a.normal_load for a in config.params.axles])
        rng = steady_range(np.array([loads.min(), loads.max()]))
        return {"normal_load": rng} if rng else {}
    out = {}
    for group, key in STEADY_GROUPS.items():
        if key in series:
            rng = steady_range(series[key])
            if rng is not None:
                out[group] = rng
    return out


def default_blueprint(
    config,
    *,
    visual: VisualRecord | None,
    series: Mapping[str, np.ndarray] | None,
    series_keys: Iterable[str] = (),
):
    """The layout of a run's recording (``series`` None: not known yet, a live stream)."""
    import rerun.blueprint as rrb

    ranges = plot_ranges(config, series)
    series_keys = list(series_keys)
    groups = PLOT_GROUPS + ((COUPLING_GROUP,) if "coupling_torque" in series_keys else ())
    plots = rrb.Grid(
        *[
            rrb.TimeSeriesView(
                origin=f"plots/{group}",
                name=view_title(group, title, series, ranges),
                axis_y=rrb.ScalarAxis(range=ranges[group]) if group in ranges else None,
            )
            for group, title in groups
        ],
        name="plots",
    )
    notes = rrb.Tabs(
        rrb.TextDocumentView(origin="description", name="run"),
        rrb.TextLogView(origin="events", name="events"),
        name="notes",
    )
    if visual is not None:
        eye, target = camera(visual)
        view = rrb.Spatial3DView(
            origin="rig",
            name="rig",
            eye_controls=rrb.EyeControls3D(
                position=eye.tolist(), look_target=target.tolist(), eye_up=[0.0, 0.0, 1.0]
            ),
        )
        left = rrb.Vertical(view, notes, row_shares=[3, 1], name="rig")
        columns, shares = [left, plots], [2, 3]
    else:
        columns, shares = [notes, plots], [1, 3]
    quantities = controller_quantities(series_keys)
    if quantities:
        columns.append(
            rrb.Tabs(
                *[
                    rrb.TimeSeriesView(origin=f"plots/control/{q}", name=f"controller: {q}")
                    for q in quantities
                ],
                name="controller",
            )
        )
        shares.append(1.5)
    return rrb.Blueprint(
        rrb.Horizontal(*columns, column_shares=shares),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed"),
    )
