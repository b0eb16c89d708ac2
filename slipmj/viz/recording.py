"""Rerun recordings of a run: ``recording.rrd`` in the run folder, or a file of the user's.

This module logs a finished :class:`slipmj.run.RunResult` and writes the file; sending to a
live viewer (and streaming while a run computes) is :mod:`slipmj.viz.live`, the plots
:mod:`slipmj.viz.plots`, the 3D rig :mod:`slipmj.viz.rig3d`, the layout
:mod:`slipmj.viz.blueprint`. Everything is logged as columns (``send_columns``), never one
``log`` call per step. Besides their entities::

    description                        static markdown: scenario, model, headline numbers
    events                             TextLog: a wheel starts / stops sliding, divergence

A recording file is written like the run folder: under a temporary name beside the target,
renamed when complete, mode 0644; an existing target is refused; a failed write (a full disk:
rerun raises RuntimeError) leaves nothing behind and raises :class:`RecordingWriteError`.

The API used is that of rerun-sdk 0.41; rerun is imported lazily (``import slipmj`` stays
cheap).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from slipmj.viz.blueprint import default_blueprint
from slipmj.viz.plots import log_plot_styles, log_plot_values, plot_series
from slipmj.viz.rig3d import (
    arrow_length,
    arrow_scales,
    log_poses,
    log_rig_frames,
    log_rig_static,
    pose_interval,
)
from slipmj.viz.rrutil import APP_ID, failure_of, fmt, summary_dict, time_column

RECORDING_NAME = "recording.rrd"
FILE_MODE = 0o644
"""A recording is an ordinary file, like the run folder's others (mkstemp makes it 0600)."""


FLUSH_TIMEOUT_S = 300.0
"""[s] At most this long to wait for the file to be written: rerun raises when it is reached,
and a writer whose disk filled up can otherwise leave the wait hanging (rerun-sdk 0.41). A
200 s rig run's recording (~50 MB) takes about a second."""


class RecordingWriteError(OSError):
    """The recording could not be written (a full disk, a vanished folder): one line."""


# -- entry points --------------------------------------------------------------------------


def write_recording(result, path: Path | str) -> Path:
    """Write the run's recording to ``path`` (an .rrd file that must not exist yet) and
    close it; returns the path. Atomic: complete or absent."""
    path = Path(path)
    if path.exists() or path.is_symlink():
        raise FileExistsError(f"{path}: exists; a recording is never overwritten")
    parent = path.parent if str(path.parent) else Path(".")
    parent.mkdir(parents=True, exist_ok=True)  # as the run folder's parents are
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        with _signals_interrupt():
            _write_stream(result, tmp)
        os.chmod(tmp, FILE_MODE)
        if path.exists():  # appeared while writing: still never overwrite
            raise FileExistsError(f"{path}: exists; a recording is never overwritten")
        os.replace(tmp, path)
    except RuntimeError as exc:  # rerun reports I/O failures (ENOSPC, ...) as RuntimeError
        tmp.unlink(missing_ok=True)
        free = shutil.disk_usage(parent).free
        raise RecordingWriteError(
            f"{path}: cannot write the recording ({_first_line(exc)}; "
            f"{free / 1e6:.3g} MB free there)"
        ) from None
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


@contextlib.contextmanager
def _signals_interrupt():
    """While writing: SIGTERM and SIGHUP (batch systems, ``timeout``, a closed terminal) act
    like Ctrl-C, so the partial file is removed; only where nothing else handles them (the
    default disposition, main thread), and the previous handlers come back after."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    for sig in (signal.SIGTERM, getattr(signal, "SIGHUP", None)):
        if sig is not None and signal.getsignal(sig) == signal.SIG_DFL:
            previous[sig] = signal.signal(sig, _interrupt)
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _interrupt(signum, _frame):
    raise KeyboardInterrupt(signal.Signals(signum).name)


def _write_stream(result, path: Path) -> None:
    import rerun as rr

    rec = rr.RecordingStream(APP_ID)
    rec.save(path, default_blueprint=blueprint_of(result))
    try:
        log_run(rec, result)
        rec.flush(timeout_sec=FLUSH_TIMEOUT_S)
    finally:
        rec.disconnect()


def recording_extra(name: str = RECORDING_NAME) -> Callable[[Any, Path], None]:
    """An ``extras`` callable for :func:`slipmj.run.write_run_folder` that writes the
    recording as ``name`` inside the run folder while it is still being built."""

    def extra(result, folder: Path) -> None:
        write_recording(result, Path(folder) / name)

    return extra


def blueprint_of(result):
    """The default layout for a finished run."""
    return default_blueprint(
        result.config, visual=result.visual, series=result.series, series_keys=result.series
    )


# -- what is logged ------------------------------------------------------------------------


def log_run(rec, result) -> None:
    """Everything about ``result`` into the recording stream ``rec``."""
    log_start(rec, result.config, result.visual, result.series)
    log_chunk(rec, result.config, result.series, result.visual)
    log_outcome(rec, result)


def log_start(rec, config, visual, series_keys) -> None:
    """What is known before the run's data: static styles, meshes, markers."""
    log_plot_styles(rec, plot_series(config, series_keys))
    if visual is not None:
        log_rig_static(rec, config, visual)
        log_poses(rec, visual, static=True)


def log_chunk(rec, config, series, visual) -> None:
    """Series values (and 3D frames) of a run or of a chunk of one."""
    log_plot_values(rec, plot_series(config, series), series)
    if visual is not None and len(visual.t):
        log_rig_frames(rec, config, visual, series)


def log_outcome(rec, result) -> None:
    """What only the finished run knows: its description and its events."""
    log_description(rec, result)
    log_events(rec, result)


def log_description(rec, result) -> None:
    """A static markdown document: what the run was and its headline numbers."""
    import rerun as rr

    rec.log(
        "description", rr.TextDocument(describe(result), media_type="text/markdown"), static=True
    )


def describe(result) -> str:
    """Markdown text of :func:`log_description`."""
    s = summary_dict(result)
    ctl = s.get("control", "none")
    if s.get("selection"):
        ctl += f" ({s['selection']})"
    sliding = ", ".join(str(i) for i in s.get("sliding_axles", [])) or "none"
    failure = failure_of(result)
    status = f"- status: **{result.status}**"
    if failure is not None:
        status += f" at t = {failure[0]:.6g} s: {failure[1]}"
    lines = [
        f"# {s.get('scenario', '?')}",
        "",
        str(s.get("description", "")),
        "",
        f"- model: {s.get('model')}, control: {ctl}, motor: {s.get('motor')}, "
        f"creep law: {s.get('creep_law')}, parameter set: {s.get('params')}",
        status,
        f"- simulated {fmt(s.get('t_end'))} s of {fmt(s.get('t_end_requested'))} s, "
        f"dt = {fmt(s.get('dt'))} s",
        f"- ω5 at the end: {fmt(s.get('omega_rail_end'))} rad/s "
        f"(eq 56: {fmt(s.get('omega_rail_eq56'))} rad/s)",
        # the honest metric the CLI prints too (issue 11), not the end sample's sum F / sum mu N
        f"- sliding axles at the end: {sliding}; use of available adhesion "
        f"{fmt((s.get('adhesion') or {}).get('utilisation_mean'))} (run mean)",
        "- plots: axles 1-4 in blue, orange, green, red; a plot's title says which axles' "
        "curves coincide (the last drawn hides the others)",
    ]
    if result.visual is not None:
        n_scale, f_scale = arrow_scales(result.config)
        length = arrow_length(result.config)
        lines.append(
            "- arrows (beside the discs' faces, axle colours): light normal load "
            f"{1.0 / n_scale:.4g} N per m, "
            f"dark creep force {1.0 / f_scale:.4g} N per m (full length {length:.3g} m "
            "= the largest μN)"
        )
        dt = pose_interval(result.visual)
        if dt:
            lines.append(
                f"- 3D poses every {dt * 1000:.0f} ms ({1 / dt:.0f} Hz): a disc faster than "
                f"{np.pi / dt:.1f} rad/s (half a turn per frame) looks slower or backwards; "
                "each wheel's spoke is at its true angle and its label gives the true speed"
            )
    return "\n".join(lines) + "\n"


def log_events(rec, result) -> None:
    """Run events as text log entries: sliding starts (WARN), re-adhesion (INFO), and the
    divergence of a failed run (ERROR)."""
    import rerun as rr

    times, texts, levels = [], [], []
    for ev in result.events:
        times.append(float(ev["t"]))
        texts.append(f"axle {ev['axle']} {ev['event']}")
        levels.append("INFO" if ev["event"] == "re-adheres" else "WARN")
    failure = failure_of(result)
    if failure is not None:
        times.append(failure[0])
        texts.append(f"run {result.status}: {failure[1]}")
        levels.append("ERROR")
    if not times:
        return
    order = np.argsort(np.asarray(times), kind="stable")
    rec.send_columns(
        "events",
        indexes=[time_column([times[i] for i in order])],
        columns=rr.TextLog.columns(
            text=[texts[i] for i in order], level=[levels[i] for i in order]
        ),
    )


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__
