"""Running a sweep: batches of runs on local worker processes or a Dask cluster.

Runs that can share a batch -- rig runs on :func:`slipmj.engine.batch.simulate_batch`
(mujoco.batch), fixed-step reference runs on
:func:`slipmj.reference.batch.simulate_reference_batch` (numpy): a shipped law, the same
steps, motor, and the paper's controller or none -- go to one worker as a batch, by default
one batch per worker, rig batches split further to at most :data:`RIG_BATCH` runs
(:func:`plan_tasks`); the others run one by one
(:func:`slipmj.run.simulate`). Every result equals its single run. Each finished run is
written at once to ``DIR/runs/<id>/summary.json`` (atomically), so an interrupted sweep
resumes where it stopped; the tables and figures are rebuilt from those files at the end
(:mod:`slipmj.sweep.results`).
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from collections import defaultdict
from concurrent.futures import FIRST_COMPLETED, Executor, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any

import numpy as np

from slipmj.errors import InputError
from slipmj.sweep.spec import RunSpec, load_spec, resolve, run_specs

MAX_BATCH_BYTES = 0.4e9
"""Most memory one batch's recorded series may take [bytes] (a 200 s rig run with the
controller's telemetry: 7.5 MB, so 53 runs; without telemetry -- a sweep without
``--keep-series`` records none -- 3.7 MB, 108 runs). Two workers stay under 1.5 GB."""

MAX_BATCH = 1000
"""Most runs in one batch, whatever their length."""

MIN_BATCH = 4
"""Fewest runs worth a batch when the size is chosen automatically. With the rig batch's C
kernel (slipmj/csrc/rigbatch.c) a batch of 2-8 costs about what a single run with its own
kernel does per simulation-step (both ~12 us of CPU at load 7; the batch's controller is in
C, its law called per contact); the numpy loop (no C compiler) needs more: B = 4 about
break-even with a single run's loop, B = 8 1.9x, B = 16 2.8x (docs/performance.md)."""

RIG_BATCH = 24
"""Most rig runs in one batch when the size is chosen automatically (then several batches per
worker, a whole multiple of the workers). Each simulation of a MuJoCo batch has its own
MjData; past ~20 they outgrow the core's cache and MuJoCo's step gets dearer per simulation
faster than the law's one vectorised call gets cheaper. Measured (rig loop with the kernel,
CPU per simulation-step, one process, mu x mechanism mix): B = 16 / 48: 9.5 / 10.3 us at
load 1.4; B = 16 / 48 / 100: 10.3 / 11.0 / 10.7 at load 3; B = 16 / 24 / 48: 11.5 / 12.5 /
13.5 at load 7.5. Reference batches (numpy over (B, 4)) keep one batch per worker."""


def batch_key(config) -> tuple | None:
    """What configs must share to run in one batch (rig or reference), or None."""
    from slipmj.engine.batch import batch_key as rig_key
    from slipmj.reference.batch import reference_batch_key

    if config.model == "reference":
        return reference_batch_key(config)
    return rig_key(config)


def max_batch(config, keep_series: bool) -> int:
    """Most runs of ``config``'s length in one batch (:data:`MAX_BATCH_BYTES`)."""
    from slipmj.plant import SNAPSHOT_WIDTH

    width = SNAPSHOT_WIDTH + (24 if keep_series else 0)
    per_run = (config.n_steps // config.record_every + 2) * width * 8
    return int(max(1, min(MAX_BATCH, MAX_BATCH_BYTES // per_run)))


def run_task(runs: list[RunSpec], keep_series: bool = False) -> list[dict[str, Any]]:
    """A worker's job: the runs as one batch where they can share one, else one by one.
    Returns per run {id, status, message, summary, series (arrays, or None)}; a run that
    raises is a 'failed' row with the exception's text, not the end of the task."""
    from slipmj.run import simulate

    configs, out = [], {}
    for r in runs:
        try:
            configs.append((r, resolve(r)))
        except Exception as exc:  # validated before; a worker with other files may differ
            out[r.id] = _failed(r, exc)
    results = {}
    keys = {batch_key(c) for _r, c in configs}
    if len(configs) > 1 and len(keys) == 1 and None not in keys:
        try:
            batch = _simulate_batch([c for _r, c in configs], keep_series)
            results = {r.id: res for (r, _c), res in zip(configs, batch, strict=True)}
            del batch  # each result is freed once written out below
        except Exception:  # find the run that fails: one by one below
            results = {}
    for r, c in configs:
        if r.id not in results:
            try:
                results[r.id] = simulate(c, visual=False)
            except Exception as exc:
                out[r.id] = _failed(r, exc)
                continue
        res = results.pop(r.id)
        out[r.id] = {
            "id": r.id,
            "status": res.status,
            "message": res.message,
            "summary": _jsonable(res.summary.to_dict()),
            "series": res.series.to_dict() if keep_series else None,
        }
    return [out[r.id] for r in runs]


def _simulate_batch(configs: list, keep_series: bool) -> list:
    """The batch of the configs' model (telemetry recorded only when the series are kept)."""
    if configs[0].model == "reference":
        from slipmj.reference.batch import simulate_reference_batch

        return simulate_reference_batch(configs, telemetry=keep_series)
    from slipmj.engine.batch import simulate_batch

    return simulate_batch(configs, nthread=1, telemetry=keep_series)


def _failed(r: RunSpec, exc: Exception) -> dict[str, Any]:
    return {
        "id": r.id,
        "status": "failed",
        "message": f"{type(exc).__name__}: {exc}",
        "summary": {},
        "series": None,
    }


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return x


def _write_run(folder: Path, run: RunSpec, row: dict[str, Any]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    doc = {
        "id": run.id,
        "index": run.index,
        "overrides": run.overrides,
        "status": row["status"],
        "message": row["message"],
        "summary": row["summary"],
    }
    if row.get("series") is not None:
        tmp = folder / ".series.tmp.npz"
        np.savez_compressed(tmp, **row["series"])
        os.replace(tmp, folder / "series.npz")
    tmp = folder / ".summary.json.tmp"
    tmp.write_text(json.dumps(doc, indent=2, default=str) + "\n")
    os.replace(tmp, folder / "summary.json")  # last: its presence marks the run finished


def plan_tasks(
    pending: list[tuple[RunSpec, Any]],
    workers: int,
    batch_size: int | None = None,
    keep_series: bool = False,
) -> list[list[RunSpec]]:
    """Group runs that can share a batch; runs that cannot are tasks of one run.

    batch_size None (the default): one batch per worker -- a group of n runs is split in
    ceil(n / workers)-run batches (at most :func:`max_batch`; rig batches at most
    :data:`RIG_BATCH`, in a whole multiple of the workers), or runs one per task when that
    is under :data:`MIN_BATCH`. A number: batches of up to that many runs. Runs stay
    in spec order within a batch."""
    groups: dict[Any, list[tuple[RunSpec, Any]]] = defaultdict(list)
    tasks: list[list[RunSpec]] = []
    for run, config in pending:
        key = batch_key(config)
        if key is None:
            tasks.append([run])
        else:
            groups[key].append((run, config))
    workers = max(1, workers)
    for members in groups.values():
        runs = [r for r, _c in members]
        cap = max_batch(members[0][1], keep_series)
        if batch_size is None:
            size = math.ceil(len(runs) / workers)
            if members[0][1].model == "rig" and size > RIG_BATCH:
                # several batches per worker, the same number for each
                n_tasks = math.ceil(math.ceil(len(runs) / RIG_BATCH) / workers) * workers
                size = math.ceil(len(runs) / n_tasks)
            size = 1 if size < MIN_BATCH else min(size, cap)
        else:
            size = max(1, min(batch_size, cap))
        n_tasks = math.ceil(len(runs) / size)
        # equal shares (the last batch not much smaller than the others)
        size = math.ceil(len(runs) / n_tasks)
        tasks += [runs[i : i + size] for i in range(0, len(runs), size)]
    return sorted(tasks, key=len, reverse=True)


class _Progress:
    """'sweep: 12/100 runs [#####.....] 1m02s, ETA 4m10s' on stderr."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.total, self.done, self.enabled = total, 0, enabled
        self.t0 = time.perf_counter()
        self.tty = sys.stderr.isatty()

    def add(self, n: int) -> None:
        self.done += n
        if not self.enabled:
            return
        el = time.perf_counter() - self.t0
        eta = el / self.done * (self.total - self.done) if self.done else float("nan")
        width = 30
        fill = int(width * self.done / max(1, self.total))
        line = (
            f"sweep: {self.done}/{self.total} runs [{'#' * fill}{'.' * (width - fill)}] "
            f"{_hms(el)}, ETA {_hms(eta)}"
        )
        print(("\r" + line) if self.tty else line, end="" if self.tty else "\n", file=sys.stderr)
        if self.tty and self.done >= self.total:
            print(file=sys.stderr)


def _hms(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    m, sec = divmod(int(round(s)), 60)
    return f"{m}m{sec:02d}s" if m else f"{sec}s"


def run_sweep(
    spec_path: str | Path,
    out: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    keep_series: bool = False,
    progress: bool = True,
    batch_size: int | None = None,
) -> dict[str, Any]:
    """Run (or resume) the sweep of ``spec_path`` into ``out``; returns counts and paths.

    workers: local processes (default: the CPU count; 1 runs in this process); with a
    scheduler, the workers to plan batches for (default: the cluster's worker threads);
    scheduler: a Dask scheduler address (tcp://HOST:PORT) instead of local processes;
    batch_size: most runs per batch (None: one batch per worker, rig batches split further,
    see :func:`plan_tasks`).
    """
    from slipmj.sweep.results import write_results

    spec = load_spec(spec_path)
    runs = run_specs(spec)
    if not runs:
        raise InputError(str(spec_path), "grid", {}, "at least one run ([grid] or [[case]])")
    resolved = [(r, resolve(r)) for r in runs]  # every run validated before any runs
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError("--out", "out", str(out), "a folder (new, or a sweep's to resume)")
    (out / "runs").mkdir(parents=True, exist_ok=True)
    pending = [(r, c) for r, c in resolved if not (out / "runs" / r.id / "summary.json").exists()]
    client = None
    if scheduler is not None:
        from dask.distributed import Client  # lazy: only a cluster sweep needs it

        try:
            client = Client(scheduler, timeout="10s")
        except OSError as exc:
            allowed = f"a reachable Dask scheduler, tcp://HOST:PORT ({exc})"
            raise InputError("--scheduler", "scheduler", scheduler, allowed) from None
    # one batch per worker: local processes, or the cluster's worker threads
    n_workers = workers or os.cpu_count() or 1
    if client is not None and workers is None:
        n_workers = max(1, sum(client.nthreads().values()))
    tasks = plan_tasks(pending, n_workers, batch_size, keep_series)
    bar = _Progress(len(pending), progress)
    by_id = {r.id: r for r, _c in resolved}

    def finished(rows: list[dict[str, Any]]) -> None:
        for row in rows:
            _write_run(out / "runs" / row["id"], by_id[row["id"]], row)
        bar.add(len(rows))

    if client is not None:
        executor: Executor | None = client.get_executor()
    elif n_workers > 1 and len(tasks) > 1:
        import multiprocessing

        executor = ProcessPoolExecutor(
            max_workers=min(n_workers, len(tasks)), mp_context=multiprocessing.get_context("spawn")
        )
    else:
        executor = None
    try:
        if executor is None:
            for task in tasks:
                finished(run_task(task, keep_series))
        else:
            futures = {executor.submit(run_task, task, keep_series) for task in tasks}
            while futures:
                done, futures = wait(futures, return_when=FIRST_COMPLETED)
                for f in done:
                    finished(f.result())
    finally:
        if isinstance(executor, ProcessPoolExecutor):
            executor.shutdown(wait=True, cancel_futures=True)
        if client is not None:
            client.close()
    paths = write_results(spec, runs, out)
    rows = [json.loads((out / "runs" / r.id / "summary.json").read_text()) for r in runs]
    counts: dict[str, int] = defaultdict(int)
    for row in rows:
        counts[row["status"]] += 1
    return {"runs": len(runs), "ran": len(pending), "counts": dict(counts), **paths}
