"""Matplotlib figures of a run, like the paper's Figs 3-4 (speeds, creepage) and 6-11.

Headless (Agg). Each function takes a :class:`slipmj.run.RunResult` and writes PNG files.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from slipmj.errors import InputError  # noqa: E402
from slipmj.viz.style import axle_style, coincidence_note, steady_range  # noqa: E402


def _axle_legend(ax, values) -> None:
    """Legend with a note when axle curves coincide (each axle keeps its own style)."""
    note = coincidence_note(values)
    ax.legend(loc="best", fontsize=8, title=note and f"axles {note}", title_fontsize=8)


def _steady(ax, values) -> None:
    """Fix the y range of a quantity that is constant (no magnified float jitter)."""
    rng = steady_range(values)
    if rng is not None:
        ax.set_ylim(*rng)


FUZZY_CONTROLLERS = ("paper-fuzzy", "fuzzy")
"""Controllers built on the paper's rule base: their runs get the control-surface figure."""


def controller_name(result) -> str | None:
    """The run's controller as its scenario names it (a shipped name or ``module:Class``)."""
    config = getattr(result, "config", None)
    scenario = getattr(config, "scenario", None)
    if scenario is None:
        return None
    return scenario.to_dict().get("control", {}).get("controller")


def _title(result) -> str:
    s = result.summary
    ctl = s["control"] + (f", {s['selection']}" if s.get("selection") else "")
    name = controller_name(result)
    if name and s["control"] != "none":
        ctl = f"{name} per {ctl}"
    return f"{s['scenario']} — {s['model']} model, control: {ctl}, motor: {s['motor']}"


def speeds_plot(result) -> Figure:
    """omega of the four small discs and of the rail (paper Fig. 3 / 6-11)."""
    t = result.series["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for i in range(4):
        ax1.plot(
            t, result.series["omega_wheel"][:, i], **axle_style(i, len(t)), label=f"wheel {i + 1}"
        )
    ax1.set_ylabel("small discs ω [rad/s]")
    _axle_legend(ax1, result.series["omega_wheel"])
    ax1.grid(alpha=0.3)
    ax2.plot(t, result.series["omega_rail"], color="k", label="rail (large discs) ω5")
    eq56 = result.summary.get("omega_rail_eq56")
    # Eq 56 is the full-adhesion asymptote: only meaningful where the run approaches it.
    if eq56 and result.series["omega_rail"].max() > 0.3 * eq56:
        ax2.axhline(eq56, color="gray", ls="--", lw=1, label=f"eq 56: {eq56:.1f} rad/s")
    ax2.set_ylabel("large disc ω5 [rad/s]")
    ax2.set_xlabel("t [s]")
    ax2.legend(loc="best", fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle(_title(result), fontsize=9)
    fig.tight_layout()
    return fig


def creepage_plot(result) -> Figure:
    """Creepage of the four contacts (paper Fig. 4), with the sliding thresholds."""
    t = result.series["t"]
    xi = result.series["creepage"]
    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(4):
        ax.plot(t, xi[:, i], **axle_style(i, len(t)), label=f"axle {i + 1}")
    thr = result.summary.get("sliding_threshold_creepage")
    if thr:
        ax.axhline(max(thr), color="gray", ls=":", lw=1, label="sliding threshold")
    finite = xi[np.isfinite(xi)]
    if finite.size and np.nanmax(np.abs(finite)) > 0:
        ax.set_yscale("symlog", linthresh=max(1e-6, 0.1 * min(thr) if thr else 1e-6))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("creepage ξ [1]")
    ax.grid(alpha=0.3)
    _axle_legend(ax, xi)
    ax.set_title(_title(result), fontsize=9)
    fig.tight_layout()
    return fig


def torque_plot(result) -> Figure:
    """Motor torques and powers against the motor's rating, and the creep forces.

    Says when the run first exceeds the rating and by how much (issue: the real rig's 0.75 kW
    / 4.1 N m motors cannot follow the paper's ideal torque sources)."""
    s = result.series
    t = s["t"]
    rating = result.summary["motor_rating"]
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for i in range(4):
        ax1.plot(t, s["torque"][:, i], **axle_style(i, len(t)), label=f"motor {i + 1}")
        ax2.plot(t, s["torque"][:, i] * s["omega_wheel"][:, i] / 1000.0, **axle_style(i, len(t)))
        ax3.plot(t, s["creep_force"][:, i], **axle_style(i, len(t)), label=f"F{i + 1}")
    ax1.axhline(
        rating["rated_torque"],
        color="gray",
        ls="--",
        lw=1,
        label=f"rated {rating['rated_torque']} N·m",
    )
    ax2.axhline(
        rating["rated_power"] / 1000.0,
        color="gray",
        ls="--",
        lw=1,
        label=f"rated {rating['rated_power'] / 1000:.2f} kW",
    )
    first = rating.get("first_exceeded_t")
    if result.summary.get("motor_rating_exceeded") and first is not None:
        for ax in (ax1, ax2):
            ax.axvline(first, color="tab:red", ls=":", lw=1)
        ax1.set_title(
            f"rating exceeded from t = {first:.2f} s: max |T|/T_rated = "
            f"{rating['torque_ratio_max']:.2f}, max P/P_rated = {rating['power_ratio_max']:.1f}, "
            f"max ω/ω_sync = {rating['speed_ratio_max']:.2f}",
            fontsize=8,
            color="tab:red",
        )
    else:
        ax1.set_title("within the motor rating", fontsize=8)
    ax1.set_ylabel("motor torque [N·m]")
    ax2.set_ylabel("motor power [kW]")
    ax3.set_ylabel("creep force [N]")
    ax3.set_xlabel("t [s]")
    for ax, values in ((ax1, s["torque"]), (ax2, None), (ax3, s["creep_force"])):
        ax.grid(alpha=0.3)
        if values is None:
            ax.legend(loc="best", fontsize=8)
        else:
            _axle_legend(ax, values)
            _steady(ax, values)
    fig.suptitle(_title(result), fontsize=9)
    fig.tight_layout()
    return fig


def _axle_series(s, name: str) -> np.ndarray | None:
    """The controller's per-axle telemetry ``control_<name>_1..4`` as (n, 4), or None."""
    keys = [f"control_{name}_{i + 1}" for i in range(4)]
    if not all(k in s for k in keys):
        return None
    return np.column_stack([s[k] for k in keys])


def control_plot(result) -> Figure:
    """What the controller saw and did, per axle: for the paper's controller its slip error
    and torque command (the paper's Figs 6-11); for any other controller (shipped or a
    user's, behind the measured-signal seam) the true creepage with the controller's slip
    target where it reports one, and the torque command against the delivered torque."""
    s = result.series
    t = s["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    slip_error = _axle_series(s, "slip_error")
    if slip_error is not None:  # paper-fuzzy's own telemetry
        top, top_label, command = slip_error, "slip error (ξ − ξ*)/ξ* [1]", "torque"
        ax1.set_yscale("symlog", linthresh=0.1)
    else:
        top, top_label, command = s["creepage"], "creepage ξ [1], --: target", "torque_command"
        # symlog: the start's 50 % creepage and the 1e-3 operating creepage on one axis
        ax1.set_yscale("symlog", linthresh=1e-3)
        target = _axle_series(s, "slip_target")
        if target is not None and result.summary.get("braking"):
            # a brake's controller sees the mirrored (traction) problem: its target's sign
            # flips back to the braking creepage's
            target = -target
        if target is not None:
            for i in range(4):
                ax1.plot(t, target[:, i], color=f"C{i}", lw=0.8, ls="--", alpha=0.7)
    commands = _axle_series(s, command)
    for i in range(4):
        ax1.plot(t, top[:, i], **axle_style(i, len(t)), label=f"axle {i + 1}")
        if commands is not None:
            ax2.plot(t, commands[:, i], **axle_style(i, len(t)))
        if slip_error is None:  # the drive's delivered torque beside the command
            ax2.plot(t, s["torque"][:, i], color=f"C{i}", lw=0.8, ls=":", alpha=0.8)
    ax1.set_ylabel(top_label)
    _axle_legend(ax1, top)
    ax2.set_ylabel("torque command [N·m]" + ("" if slip_error is not None else ", ··: delivered"))
    ax2.set_xlabel("t [s]")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    fig.suptitle(_title(result), fontsize=9)
    fig.tight_layout()
    return fig


def surface_plot(_result) -> Figure:
    """The fuzzy controller's control surface (the paper's Fig. 5)."""
    from slipmj.control.surface import surface_figure

    return surface_figure()


PLOTS = {
    "speeds": speeds_plot,
    "creepage": creepage_plot,
    "torque": torque_plot,
    "control": control_plot,
    "surface": surface_plot,
}
"""Figure builders by kind: each takes a result and returns a matplotlib Figure."""
FILE_NAMES = {
    "speeds": "speeds.png",
    "creepage": "creepage.png",
    "torque": "torque_force.png",
    "control": "control.png",
    "surface": "control_surface.png",
}


def make_figure(result, kind: str) -> Figure:
    """The run's figure ``kind`` (one of :data:`PLOTS`), not saved."""
    if kind not in PLOTS:
        raise InputError("plot()", "kind", kind, "one of " + ", ".join(PLOTS))
    if kind in ("control", "surface") and result.summary.get("control") in (None, "none"):
        raise InputError("plot()", "kind", kind, "a controlled run (this one is open loop)")
    if kind == "surface" and controller_name(result) not in (None, *FUZZY_CONTROLLERS):
        raise InputError(
            "plot()",
            "kind",
            kind,
            "a run of a fuzzy controller (" + ", ".join(FUZZY_CONTROLLERS) + ")",
        )
    return PLOTS[kind](result)


def write_run_figures(result, folder: Path) -> list[Path]:
    """All figures of a run into ``folder``; returns the paths written."""
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    kinds = ["speeds", "creepage", "torque"]
    if result.summary.get("control") not in (None, "none"):
        kinds.append("control")
        if controller_name(result) in (None, *FUZZY_CONTROLLERS):
            kinds.append("surface")
    for kind in kinds:
        path = folder / FILE_NAMES[kind]
        fig = PLOTS[kind](result)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        out.append(path)
    return out
