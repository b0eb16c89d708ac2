"""``slipmj compare-controllers``: controllers x mechanisms over the scenario library.

    slipmj compare-controllers [SCENARIO ...] [--controllers fuzzy,pi,...]
        [--mechanisms axle,bogie:least-slip,...] [--controller module:Class]
        [--model reference|rig] [--creep-law LAW] [--t-end S] [--jobs N] [--out DIR]

Each run is one process of a pool (``--jobs``, default the CPU count); a progress bar counts
finished runs. Writes ``comparison.md`` and ``comparison.csv`` (one row per run, the metrics
of :func:`slipmj.run.metrics.adhesion_metrics`, read from the run's own series) and
``figures/<scenario>.png``: rail speed, slip velocity and torque of the most disturbed axle,
every controller overlaid (per-axle mechanism).
"""

from __future__ import annotations

import argparse
import csv
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from slipmj.compare_figures import write_figures
from slipmj.errors import InputError

SHIPPED = ("fuzzy", "pi", "peak-seeking", "paper-fuzzy")
MECHANISMS = (("axle", "least-slip"), ("bogie", "least-slip"), ("vehicle", "least-slip"))
COLUMNS = (
    "model",
    "scenario",
    "controller",
    "mechanism",
    "selection",
    "status",
    "omega_rail_end",
    "utilisation_mean",
    "event_utilisation_min",
    "after_2s_utilisation_min",
    "time_sliding_max",
    "slide_starts_max",
    "peak_slip_event_max",
    "torque_cut_max",
    "slip_energy",
    "torque_tv_mean",
    "wall_s",
    "stopping_time",
    "stopping_time_over_best",
    "longest_lockup_max",
)
FIG_DT = 0.01  # [s] the overlay figures' sampling (the series are thinned to it)


def run_one(job: tuple) -> tuple[dict, dict]:
    """One run -> (table row, thinned series for the figure). Runs in a worker process."""
    from slipmj.run import resolve_run, simulate

    scenario, controller, mode, selection, model, law, t_end = job
    cfg = resolve_run(
        scenario,
        model=model,
        control=mode,
        selection=selection,
        controller=controller,
        creep_law=law,
        t_end=t_end,
    )
    r = simulate(cfg)
    a = r.summary["adhesion"]
    ev = a["events"]
    n_ax = [max(len(e["axles"]), 1) for e in ev]

    def worst(key, fn=max, per_axle=False):
        vals = [
            e[key] / (n if per_axle else 1)
            for e, n in zip(ev, n_ax, strict=True)
            if e.get(key) is not None
        ]
        return float(fn(vals)) if vals else None

    row = {
        "model": model,
        "t_end": float(r.series["t"][-1]),
        "scenario": cfg.scenario.name,
        "controller": controller if isinstance(controller, str) else str(controller),
        "mechanism": mode,
        "selection": selection if mode in ("bogie", "vehicle") else "",
        "status": r.status,
        "omega_rail_end": float(r.series["omega_rail"][-1]),
        "utilisation_mean": a["utilisation_mean"],
        "event_utilisation_min": worst("utilisation_worst_axle", min),
        "after_2s_utilisation_min": worst("utilisation_after_2s", min),
        "time_sliding_max": worst("time_sliding", per_axle=True),
        "slide_starts_max": worst("slide_starts", per_axle=True),
        "peak_slip_event_max": worst("peak_slip_velocity"),
        "torque_cut_max": worst("torque_within_limit_after"),
        "slip_energy": a["slip_energy"],
        "torque_tv_mean": float(np.mean(a["torque_total_variation_per_s"])),
        "wall_s": r.summary["wall_time_s"],
        **_braking_row(r.summary.get("braking")),
    }
    s = r.series
    every = max(1, int(round(FIG_DT / cfg.scenario.record_dt)))
    p = cfg.params
    radii = np.array([x.wheel_radius for x in p.axles])
    rails = np.array([x.rail_radius for x in p.axles])
    slip = s["omega_wheel"] * radii - s["omega_rail"][:, None] * rails
    fig = {
        "t": s["t"][::every],
        "omega_rail": s["omega_rail"][::every],
        "slip": slip[::every],
        "torque": s["torque"][::every],
        "axles": sorted({x for e in ev for x in e["axles"]}) or [1],
    }
    return row, fig


def _braking_row(b: dict | None) -> dict:
    """A braking run's stopping time [s], its ratio to the best achievable and the longest
    lock-up [s] (slipmj.run.braking); empty for a traction run."""
    if b is None:
        return {}
    return {
        "stopping_time": b["stopping_time"],
        "stopping_time_over_best": b["stopping_time_over_best"],
        "longest_lockup_max": max(b["longest_lockup"]),
    }


def _braking_table(rows: list[dict]) -> list[str]:
    """The braking runs' own table (stopping time, best achievable, lock-ups)."""
    rows = [r for r in rows if "longest_lockup_max" in r]
    if not rows:
        return []
    lines = [
        "",
        "Braking (wheel-slide protection): stopping time from the demand's start, its ratio to "
        "the best achievable with the available adhesion (computed), longest lock-up.",
        "",
        "| scenario | controller | mechanism | stopping time [s] | / best | longest lock-up [s] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        mech = r["mechanism"] + (f" ({r['selection']})" if r["selection"] else "")
        vals = (r["stopping_time"], r["stopping_time_over_best"], r["longest_lockup_max"])
        lines.append(
            f"| {r['scenario']} | {r['controller']} | {mech} | "
            + " | ".join(_fmt(v) for v in vals)
            + " |"
        )
    return lines


def _fmt(x) -> str:
    if x is None:
        return "—"
    if isinstance(x, float):
        return f"{x:.3f}" if abs(x) < 100 else f"{x:.1f}"
    return str(x)


def write_table(rows: list[dict], out: Path) -> None:
    """comparison.csv and comparison.md (rows sorted by scenario, mechanism, controller)."""
    rows = sorted(
        rows, key=lambda r: (r["scenario"], r["mechanism"], r["selection"], r["controller"])
    )
    with open(out / "comparison.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in COLUMNS})
    head = (
        "| scenario | controller | mechanism | ω5 end [rad/s] | use (run) | use (events, worst "
        "axle) | use (+2 s) | sliding [s/axle] | slide starts [/axle] | peak slip [m/s] | "
        "cut [s] | slip energy [J] | torque TV [N·m/s] |"
    )
    lines = [head, "|" + "---|" * 13]
    for r in rows:
        mech = r["mechanism"] + (f" ({r['selection']})" if r["selection"] else "")
        vals = [
            r["omega_rail_end"],
            r["utilisation_mean"],
            r["event_utilisation_min"],
            r["after_2s_utilisation_min"],
            r["time_sliding_max"],
            r["slide_starts_max"],
            r["peak_slip_event_max"],
            r["torque_cut_max"],
            r["slip_energy"],
            r["torque_tv_mean"],
        ]
        status = "" if r["status"] == "ok" else f" **{r['status']}**"
        lines.append(
            f"| {r['scenario']} | {r['controller']}{status} | {mech} | "
            + " | ".join(_fmt(v) for v in vals)
            + " |"
        )
    lines += _braking_table(rows)
    (out / "comparison.md").write_text("\n".join(lines) + "\n")


def _mechanisms(text: str) -> list[tuple[str, str]]:
    out = []
    for item in text.split(","):
        mode, _, sel = item.strip().partition(":")
        if mode not in ("axle", "bogie", "vehicle"):
            raise InputError("--mechanisms", "mechanism", item, "axle, bogie[:SEL], vehicle[:SEL]")
        sel = sel or "least-slip"
        if sel not in ("least-slip", "largest-slip"):
            raise InputError("--mechanisms", "selection", sel, "least-slip or largest-slip")
        out.append((mode, sel))
    return out


def compare(
    scenarios: list[str],
    controllers: list,
    mechanisms: list[tuple[str, str]],
    out: Path,
    *,
    model: str = "reference",
    creep_law: str | None = None,
    t_end: float | None = None,
    jobs: int | None = None,
    progress: bool = True,
) -> list[dict]:
    """Run every (scenario, controller, mechanism) and write the table and figures."""
    out.mkdir(parents=True, exist_ok=True)
    todo = [
        (sc, c, m, sel, model, creep_law, t_end)
        for sc in scenarios
        for c in controllers
        for m, sel in mechanisms
        if not (c == "paper-fuzzy" and is_braking(sc))  # paper-fuzzy is traction-only
    ]
    results = run_many(todo, jobs=jobs, progress=progress)
    rows = [row for row, _ in results]
    figs: dict[str, list[tuple[str, dict]]] = {}
    for row, fig in results:
        if fig is not None and row["mechanism"] == mechanisms[0][0]:
            figs.setdefault(row["scenario"], []).append((row["controller"], fig))
    for items in figs.values():
        items.sort(key=lambda x: x[0])
    write_table(rows, out)
    write_figures(figs, out, model)
    return rows


def is_braking(scenario) -> bool:
    """Whether a scenario has a braking torque demand (``[experiment.demand]``)."""
    from slipmj.scenarios import load_scenario

    return getattr(load_scenario(scenario), "demand", None) is not None


def _failed_row(job: tuple, exc: Exception) -> dict:
    scenario, controller, mode, selection, model, _law, t_end = job
    row = {k: None for k in COLUMNS}
    row.update(
        model=model,
        scenario=Path(str(scenario)).stem,
        controller=controller if isinstance(controller, str) else str(controller),
        mechanism=mode,
        selection=selection if mode in ("bogie", "vehicle") else "",
        status=f"error: {type(exc).__name__}: {exc}"[:120],
        t_end=t_end,
    )
    return row


def run_many(
    todo: list[tuple],
    *,
    jobs: int | None = None,
    progress: bool = True,
    cache: Path | None = None,
) -> list:
    """Every job of ``todo`` (the tuples :func:`run_one` takes) in one process pool, with a
    progress bar; returns the (row, figure data) pairs in the order of ``todo``. With
    ``cache`` (a folder), each finished run is kept there (pickled, named by its job) and a
    later call with the same folder takes it from there instead of running it again."""
    import hashlib
    import pickle

    results: list = [None] * len(todo)

    def cached(job) -> Path | None:
        if cache is None:
            return None
        return cache / (hashlib.sha256(repr(job).encode()).hexdigest()[:20] + ".pkl")

    left = []
    for k, job in enumerate(todo):
        path = cached(job)
        if path is not None and path.is_file():
            results[k] = pickle.loads(path.read_bytes())
        else:
            left.append(k)
    if cache is not None:
        cache.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=jobs or os.cpu_count() or 1) as pool:
        futures = {pool.submit(run_one, todo[k]): k for k in left}
        for n, fut in enumerate(as_completed(futures), 1):
            job = todo[futures[fut]]
            try:
                results[futures[fut]] = fut.result()
                path = cached(job)
                if path is not None:
                    path.write_bytes(pickle.dumps(results[futures[fut]]))
            except Exception as exc:  # one failed run is a row of the table, not the end
                results[futures[fut]] = (_failed_row(job, exc), None)
            if progress:
                k = int(30 * n / len(left))
                sys.stderr.write(
                    f"\r[{'#' * k}{'.' * (30 - k)}] {n}/{len(left)} runs, "
                    f"{time.perf_counter() - t0:5.0f} s"
                )
                sys.stderr.flush()
    if progress:
        sys.stderr.write("\n")
    return results


def main(argv: list[str] | None = None) -> int:
    """The command line (see the module docstring); returns the exit status."""
    from slipmj.scenarios import list_scenarios

    ap = argparse.ArgumentParser(
        prog="slipmj compare-controllers",
        description="Every controller x mechanism over the scenario library (or the scenarios "
        "named), in parallel; writes comparison.md, comparison.csv and figures/.",
    )
    ap.add_argument("scenarios", nargs="*", help="scenario names (default: the whole library)")
    ap.add_argument("--controllers", default=",".join(SHIPPED), help="comma-separated names")
    ap.add_argument(
        "--controller", action="append", default=[], help="a user's module:Class (repeatable)"
    )
    ap.add_argument(
        "--mechanisms",
        default="axle,bogie,vehicle",
        help="comma-separated: axle, bogie[:least-slip|largest-slip], vehicle[:...]",
    )
    ap.add_argument("--model", default="reference", choices=("reference", "rig"))
    ap.add_argument("--creep-law", default=None, help="she | polach | ... (default: scenario's)")
    ap.add_argument("--t-end", type=float, default=None)
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--out", default="runs/compare", help="output folder")
    ap.add_argument("--quiet", action="store_true")
    try:
        args = ap.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        known = list_scenarios()
        scenarios = args.scenarios or [s for s in known if s != "paper-no-control"]
        for s in scenarios:
            if s not in known and not Path(s).is_file():
                raise InputError("SCENARIO", "scenario", s, "one of " + ", ".join(known))
        from slipmj.control.sampler import CONTROLLER_NAMES, load_user_controller

        ctls: list = [c.strip() for c in args.controllers.split(",") if c.strip()]
        for c in ctls:
            if c not in CONTROLLER_NAMES:
                raise InputError("--controllers", "controller", c, ", ".join(CONTROLLER_NAMES))
        for spec in args.controller:
            load_user_controller(spec)
            ctls.append(spec)
        compare(
            scenarios,
            ctls,
            _mechanisms(args.mechanisms),
            Path(args.out),
            model=args.model,
            creep_law=args.creep_law,
            t_end=args.t_end,
            jobs=args.jobs,
            progress=not args.quiet,
        )
    except InputError as exc:
        print(f"slipmj compare-controllers: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {Path(args.out) / 'comparison.md'}")
    return 0
