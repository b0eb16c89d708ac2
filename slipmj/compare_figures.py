"""The overlay figures of ``slipmj compare-controllers`` (one PNG per scenario)."""

from __future__ import annotations

from pathlib import Path


def write_figures(
    figs: dict[str, list[tuple[str, dict]]], out: Path, model: str = "reference"
) -> list[Path]:
    """One PNG per scenario: rail speed, slip velocity and torque of the first disturbed
    axle, every controller overlaid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    (out / "figures").mkdir(exist_ok=True)
    paths = []
    for scenario, items in sorted(figs.items()):
        fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
        axle = items[0][1]["axles"][0]
        for name, d in items:
            ax[0].plot(d["t"], d["omega_rail"], label=name, lw=1)
            ax[1].plot(d["t"], d["slip"][:, axle - 1], label=name, lw=1)
            ax[2].plot(d["t"], d["torque"][:, axle - 1], label=name, lw=1)
        ax[0].set_ylabel("rail speed ω5 [rad/s]")
        ax[1].set_ylabel(f"slip velocity, axle {axle} [m/s]")
        # clipped so that a runaway (1000 m/s) does not flatten the others; mirrored for a
        # brake (its torque, and so its slip, negative), where a locking wheel slides back
        braking = sum(float(d["torque"][:, axle - 1].sum()) for _, d in items) < 0.0
        ax[1].set_ylim(*((-2.0, 0.5) if braking else (-0.5, 2.0)))
        ax[2].set_ylabel(f"torque, axle {axle} [N·m]")
        ax[2].set_xlabel("t [s]")
        ax[0].legend(loc="lower right", fontsize=8)
        ax[0].set_title(f"{scenario}: controllers per axle ({model} model)")
        for a in ax:
            a.grid(alpha=0.3)
        fig.tight_layout()
        path = out / "figures" / f"{scenario}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)
    return paths
