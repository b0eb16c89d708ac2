"""The ``slipmj sweep`` subcommand: its arguments and its body (the CLI only wires it in)."""

from __future__ import annotations

import argparse

EPILOG = """\
SPEC.toml:
  [sweep]
  scenario = "paper-case1"          # shipped name or .toml; optional: model, t_end
  [grid]                            # every combination is a run
  "params.contact.friction" = [0.1, 0.2, 0.3]
  "control.mode" = ["none", "vehicle", "bogie", "axle"]
  [[case]]                          # optional explicit runs, each combined with the grid
  "initial.torque" = [6.0, 6.0, 6.0, 6.0]
Override paths: params.<key>, control.<key>, initial.<key>, creep_law.

DIR gets results.csv, results.parquet (one row per run), runs/<id>/summary.json and
figures/<key>.png. Run the same command again to resume: finished runs are skipped.
Exit status: 0 every run ok, 1 some run failed or diverged (see its row), 2 bad input.

examples:
  slipmj sweep mu.toml --out sweeps/mu
  slipmj sweep mu.toml --out sweeps/mu --workers 2 --keep-series --batch-size 25
  slipmj sweep mu.toml --out sweeps/mu --scheduler tcp://10.0.0.5:8786
"""


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: a whole number >= 1")
    return n


def add_sweep_parser(sub) -> None:
    """Add ``sweep`` to the CLI's subparsers."""
    p = sub.add_parser(
        "sweep",
        help="run a parameter sweep from a TOML spec (results table, figures)",
        description="Run every combination of a spec's overrides of one scenario; batches of "
        "runs step together (rig: mujoco.batch; reference model: numpy) on local worker "
        "processes or a Dask cluster.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("spec", metavar="SPEC.toml", help="the sweep spec")
    p.add_argument("--out", metavar="DIR", required=True, help="results folder (resumed)")
    p.add_argument(
        "--workers", type=_positive_int, metavar="N", help="local processes (default: CPUs)"
    )
    p.add_argument(
        "--scheduler", metavar="ADDRESS", help="a Dask scheduler, tcp://HOST:PORT (see README)"
    )
    p.add_argument("--keep-series", action="store_true", help="also write runs/<id>/series.npz")
    p.add_argument(
        "--batch-size",
        type=_positive_int,
        default=None,
        metavar="N",
        help="most runs stepped together in one batch (rig: mujoco.batch; reference: numpy); "
        "default: one batch per worker, rig batches of at most 24 (docs/performance.md)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def cmd_sweep(args) -> int:
    """The command's body; InputErrors propagate to the CLI (exit 2)."""
    from slipmj.sweep.run import run_sweep

    info = run_sweep(
        args.spec,
        args.out,
        workers=args.workers,
        scheduler=args.scheduler,
        keep_series=args.keep_series,
        progress=not args.quiet,
        batch_size=args.batch_size,
    )
    counts = ", ".join(f"{n} {status}" for status, n in sorted(info["counts"].items()))
    print(
        f"{args.out}: {info['runs']} runs ({info['ran']} run now, the rest resumed): "
        f"{counts}; {info['csv']}, {info['parquet']}"
    )
    return 0 if set(info["counts"]) == {"ok"} else 1
