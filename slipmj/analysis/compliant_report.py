"""docs/compliant-rig.md's numbers and figures: rigid vs compliant rig (issue 12).

    python -m slipmj.analysis.compliant_report            # drive-torsion figures + sweep
    python -m slipmj.analysis.compliant_report --paper    # + the paper's cases at 200 s (slow)
    python -m slipmj.analysis.compliant_report --library  # + the adhesion drops (slow)

Writes docs/figures/compliant-*.png and prints the markdown tables the page quotes.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from slipmj.api import configure  # noqa: E402
from slipmj.drivetrain import ROTEX_19_92SHA, catalogue_overrides  # noqa: E402
from slipmj.engine.compliant import make_compliant_plant  # noqa: E402
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml  # noqa: E402
from slipmj.run.simulate import simulate  # noqa: E402
from slipmj.scenarios import load_scenario  # noqa: E402

OPERATING = ([180.0] * 4, 34.333333333)
"""drive-torsion's operating point: disc speeds, rail speed [rad/s]."""


def _params(overrides):
    path = parameter_set_path("molatefi2020")
    return parse_parameter_set(read_toml(path), where=str(path), overrides=overrides, path=path)


def drive_torsion_params(damping: float | None):
    """drive-torsion's parameters with the coupling damping replaced; None = rigid."""
    over = dict(load_scenario("drive-torsion").param_overrides)
    if damping is None:
        over.pop("coupling.damping")
        over["coupling.stiffness"] = "rigid"
    else:
        over["coupling.damping"] = damping
    return _params(over)


def kicked_run(damping: float | None, t_run: float, kick: float = 1e-4):
    """From the operating point, twists at equilibrium plus ``kick`` [rad] on axle 1:
    (t [s], coupling torque of axle 1 [N m], the least-damped mode at the start)."""
    p = drive_torsion_params(damping)
    pl = make_compliant_plant(p, creep_law="polach", motor="induction", dt=2e-4)
    pl.reset(*OPERATING)
    if damping is not None:
        k = p.raw["coupling"]["stiffness"]["value"]
        for i in range(4):
            pl.data.qpos[pl.crig.rotor_qpos[i]] = pl.motor_state[i] / k + (kick if i == 0 else 0)
    pl.advance([0.0] * 4, 1)
    modes = pl.modes()
    ts, ss = [], []
    for _ in range(int(t_run / 4e-4)):
        pl.advance([0.0] * 4, 2)
        ts.append(pl.time)
        ss.append(pl.coupling_torque[0])
    return np.array(ts), np.array(ss), (modes[0] if modes else None)


def figure_drive_torsion(out: Path) -> list[str]:
    c_rotex = catalogue_overrides(_params({}))["coupling.damping"]
    cases = [
        (0.005, "light coupling c = 0.005 (scenario)"),
        (c_rotex, f"ROTEX 19 c = {c_rotex:.3f} (psi 0.8)"),
        (None, "rigid coupling"),
    ]
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    rows = []
    for k, (c, label) in enumerate(cases):
        t, s, mode = kicked_run(c, 0.6)
        ax[k].plot(t, s, lw=0.6)
        ax[k].set_ylabel("S_1 [N m]")
        txt = (
            "no torsional mode"
            if c is None
            else (f"least damped: {mode.frequency_hz:.1f} Hz, zeta = {mode.damping_ratio:+.4f}")
        )
        ax[k].set_title(f"{label}: {txt}", fontsize=9)
        if c is not None:
            rows.append(f"| {label} | {mode.frequency_hz:.2f} | {mode.damping_ratio:+.5f} |")
    ax[-1].set_xlabel("t [s]")
    fig.suptitle("drive-torsion: coupling torque of axle 1 after a 1e-4 rad kick")
    fig.tight_layout()
    fig.savefig(out / "compliant-drive-torsion.png", dpi=110)
    plt.close(fig)
    return rows


def _amp(t, s, a, b) -> float:
    m = (t >= a) & (t < b)
    return float(s[m].std())


def figure_sweep(out: Path) -> list[str]:
    cs = np.linspace(0.0, 0.04, 9)
    zeta, growth = [], []
    for c in cs:
        pl = make_compliant_plant(
            drive_torsion_params(float(c)), creep_law="polach", motor="induction", dt=2e-4
        )
        pl.reset(*OPERATING)
        pl.advance([0.0] * 4, 1)
        mode = pl.modes()[0]
        zeta.append(mode.damping_ratio)
        growth.append(mode.growth_rate)
    zeta = np.array(zeta)
    j = int(np.nonzero(np.diff(np.sign(zeta)))[0][0])
    c_star = cs[j] - zeta[j] * (cs[j + 1] - cs[j]) / (zeta[j + 1] - zeta[j])
    sim = []
    for f in (0.5, 0.9, 1.1, 2.0):
        t, s, _m = kicked_run(f * c_star, 0.6)
        sim.append((f * c_star, math.log(_amp(t, s, 0.45, 0.55) / _amp(t, s, 0.05, 0.15)) / 0.4))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(cs, growth, "o-", label="predicted growth rate Re(s) (modes)")
    ax.plot(
        [c for c, _ in sim],
        [g for _, g in sim],
        "s",
        color="C2",
        ms=8,
        label="simulated: ln(amplitude ratio) / 0.4 s",
    )
    ax.axhline(0.0, color="k", lw=0.5)
    ax.axvline(c_star, color="r", ls="--", lw=0.8, label=f"predicted onset c* = {c_star:.4f}")
    ax.set_xlabel("coupling damping c [N m s/rad]")
    ax.set_ylabel("growth rate of the coupling mode [1/s]")
    ax.legend(fontsize=8)
    ax.set_title("drive-torsion: coupling mode across the damping boundary")
    fig.tight_layout()
    fig.savefig(out / "compliant-sweep.png", dpi=110)
    plt.close(fig)
    return [f"c* = {c_star:.5f}"] + [f"| {c:.5f} | {g:+.3f} |" for c, g in sim]


PAPER = ("paper-no-control", "paper-case1", "paper-case2", "paper-case3")
DROPS = ("drop-axle2", "drop-all", "leaf-patch")
"""The scenarios the page compares: the paper's (shipped rigid; compliant = the set's
catalogue coupling) and the adhesion drops (shipped compliant; rigid = "rigid")."""


def rigid_and_compliant(name: str, t_end: float | None = None) -> dict:
    """Both runs of ``name``: {"rigid": RunResult, "compliant": RunResult}."""
    kw = {} if t_end is None else {"t_end": t_end}
    stiff = {"coupling.stiffness": ROTEX_19_92SHA.stiffness}  # the set's own (no damping key)
    if name in PAPER:
        over = {"rigid": {}, "compliant": stiff}
    else:
        over = {"rigid": {"coupling.stiffness": "rigid"}, "compliant": {}}
    out = {}
    for label, o in over.items():
        cfg = configure(
            name, **kw, overrides={**configure(name, **kw).scenario.param_overrides, **o}
        )
        out[label] = simulate(cfg, visual=False)
    return out


def compare(name: str, runs: dict) -> dict:
    """Differences of the compliant run from the rigid one (the page's table columns)."""
    a, b = runs["rigid"].series, runs["compliant"].series
    wa, wb = np.asarray(a["omega_wheel"]), np.asarray(b["omega_wheel"])
    n = min(len(wa), len(wb))
    dw = np.abs(wb[:n] - wa[:n])
    ua = runs["rigid"].summary.get("adhesion_utilization")
    ub = runs["compliant"].summary.get("adhesion_utilization")
    cpl = np.asarray(b.get("coupling_torque", np.zeros_like(wb)))
    return {
        "scenario": name,
        "omega_rail_rigid": float(a["omega_rail"][-1]),
        "omega_rail_compliant": float(b["omega_rail"][-1]),
        "rel_omega_rail_end": float(abs(b["omega_rail"][-1] / a["omega_rail"][-1] - 1.0)),
        "rel_omega_wheel_end": float(np.max(np.abs(wb[-1] / wa[-1] - 1.0))),
        "max_abs_omega_wheel_diff": float(dw.max()),
        "t_of_max_diff": float(np.asarray(a["t"])[int(np.argmax(dw.max(axis=1)))]),
        "utilization_rigid": ua,
        "utilization_compliant": ub,
        "coupling_minus_motor_max": float(np.max(np.abs(cpl - np.asarray(b["torque"])))),
        "wall_s": [runs["rigid"].summary["wall_time_s"], runs["compliant"].summary["wall_time_s"]],
    }


def figure_library(out: Path, runs: dict) -> None:
    """Per adhesion-drop scenario: the worst axle's wheel speed on both rigs around the
    event, their difference, and the compliant rig's coupling minus motor torque."""
    fig, axes = plt.subplots(3, len(DROPS), figsize=(13, 8), squeeze=False)
    for k, name in enumerate(DROPS):
        a, b = runs[name]["rigid"].series, runs[name]["compliant"].series
        t = np.asarray(a["t"])
        wa, wb = np.asarray(a["omega_wheel"]), np.asarray(b["omega_wheel"])[: len(t)]
        i = int(np.argmax(np.abs(wb - wa).max(axis=0)))
        win = (t >= 29.5) & (t <= 32.0 if name == "leaf-patch" else t <= 36.0)
        axes[0, k].plot(t[win], wa[win, i], label="rigid (10-state dynamics)", lw=1.2)
        axes[0, k].plot(t[win], wb[win, i], "--", label="compliant rig (ROTEX 19)", lw=1.0)
        axes[0, k].set_title(f"{name}: wheel {i + 1}", fontsize=9)
        axes[0, k].set_ylabel("omega_wheel [rad/s]")
        axes[1, k].plot(t[win], wb[win, i] - wa[win, i], color="C3", lw=0.8)
        axes[1, k].set_ylabel("compliant - rigid [rad/s]")
        cpl = np.asarray(b["coupling_torque"])[: len(t)] - np.asarray(b["torque"])[: len(t)]
        axes[2, k].plot(t[win], cpl[win, i], color="C2", lw=0.6)
        axes[2, k].set_ylabel("coupling - motor torque [N m]")
        axes[2, k].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Adhesion drops: rigid drive train vs the compliant rig's catalogue coupling")
    fig.tight_layout()
    fig.savefig(out / "compliant-library.png", dpi=100)
    plt.close(fig)


def table(rows: list[dict]) -> list[str]:
    head = (
        "| scenario | omega5 rigid [rad/s] | omega5 compliant | rel. diff omega5(end) | "
        "max rel. diff omega_i(end) | max abs diff omega_i(t) [rad/s] (at t [s]) | "
        "utilisation rigid / compliant |"
    )
    lines = [head, "|" + "---|" * 7]
    for r in rows:
        ua, ub = r["utilization_rigid"], r["utilization_compliant"]
        util = "-" if ua is None or ub is None else f"{ua:.4f} / {ub:.4f}"
        lines.append(
            f"| {r['scenario']} | {r['omega_rail_rigid']:.6f} | {r['omega_rail_compliant']:.6f} "
            f"| {r['rel_omega_rail_end']:.1e} | {r['rel_omega_wheel_end']:.1e} | "
            f"{r['max_abs_omega_wheel_diff']:.3g} ({r['t_of_max_diff']:.2f}) | {util} |"
        )
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paper", action="store_true", help="also the paper's cases (slow)")
    ap.add_argument("--library", action="store_true", help="also the adhesion drops (slow)")
    ap.add_argument("--no-torsion", action="store_true", help="skip the drive-torsion figures")
    ap.add_argument("--out", default="docs/figures")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    report = {}
    if not args.no_torsion:
        report = {"drive_torsion": figure_drive_torsion(out), "sweep": figure_sweep(out)}
    names = (PAPER if args.paper else ()) + (DROPS if args.library else ())
    runs = {n: rigid_and_compliant(n) for n in names}
    rows = [compare(n, runs[n]) for n in names]
    if args.library:
        figure_library(out, runs)
    if rows:
        report["comparison"] = rows
        report["table"] = table(rows)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
