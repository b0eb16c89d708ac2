"""``slipmj simulate``: check the outputs, run the scenario, write the run folder, report.

The run itself (slipmj.run), the recording (slipmj.viz) and the live stream are imported when
the command runs, not with the command line: ``slipmj --help`` stays quick (issue 14).
"""

from __future__ import annotations

import contextlib
import shlex
import sys
from pathlib import Path

from slipmj.cli.paths import check_writable, nonempty_path
from slipmj.cli.progress import ProgressBar
from slipmj.errors import InputError

MAX_SAMPLES = 5_000_000
"""Most recorded samples a run may ask for (t_end / record_dt): ~2 GB of series in memory."""


def _preflight(args, cfg, out: Path) -> str | None:
    """Check every output before spending time on the run; returns the --connect URL."""
    if out.exists():
        raise InputError("--out", "out", str(out), "a folder that does not exist yet")
    check_writable("--out", out)
    rrd = nonempty_path("--rrd", args.rrd)
    if rrd is not None:
        if rrd.is_dir():
            raise InputError("--rrd", "rrd", args.rrd, "a file path, not a folder")
        r, o = rrd.resolve(), out.resolve()
        if r == o or o in r.parents:
            raise InputError(
                "--rrd", "rrd", args.rrd, f"a file outside the --out folder {out} (or no --rrd)"
            )
        if rrd.exists() or rrd.is_symlink():
            raise InputError("--rrd", "rrd", args.rrd, "a file that does not exist yet")
        check_writable("--rrd", rrd)
    samples = cfg.n_steps // cfg.record_every + 1
    if samples > MAX_SAMPLES:
        raise InputError(
            "--t-end",
            "samples",
            samples,
            f"at most {MAX_SAMPLES} recorded samples (t_end / record_dt): shorten --t-end "
            "or raise --record-dt",
        )
    if args.connect is None:
        return None
    from slipmj.viz.live import DEFAULT_CONNECT_URL, viewer_reachable

    url = DEFAULT_CONNECT_URL if args.connect == "default" else args.connect
    if not viewer_reachable(url):
        raise InputError(
            "--connect",
            "url",
            url,
            "a running Rerun viewer (start one with 'rerun', or use --serve)",
        )
    return url


def _recording_extras(args):
    """(extras for write_run_folder, the run folder's .rrd name or None, --rrd path or None);
    a --rrd file is written (atomically, see slipmj.viz.recording) after the folder."""
    if args.no_rrd:
        return [], None, None
    from slipmj.viz.recording import RECORDING_NAME, recording_extra

    if not args.rrd:
        return [recording_extra()], RECORDING_NAME, None
    return [], Path(args.rrd), Path(args.rrd)


def cmd_simulate(args) -> int:
    from slipmj.run import (
        default_run_dir,
        parse_set_overrides,
        resolve_run,
        simulate,
        write_run_folder,
    )

    cfg = resolve_run(
        args.scenario,
        model=args.model,
        control=args.control,
        selection=args.selection,
        t_end=args.t_end,
        dt=args.dt,
        record_dt=args.record_dt,
        sample_rate=args.sample_rate,
        params=args.params,
        set_overrides=parse_set_overrides(args.set),
        motor=args.motor,
        creep_law=args.creep_law,
        inertias=args.inertias,
        controller=args.controller,
        gains=parse_set_overrides(args.gain, "--gain"),
        solver=args.solver,
    )
    given = nonempty_path("--out", args.out)
    out = given if given is not None else default_run_dir(cfg.scenario.name)
    url = _preflight(args, cfg, out)

    bar = ProgressBar(not args.quiet and sys.stderr.isatty())
    with _recording_imports(args, url):
        live = _live_stream(args, cfg, url)
        try:
            result = simulate(cfg, progress=bar, live=live, visual=not args.no_rrd)
            bar.note("writing the run folder ...")
            extras, rrd, rrd_file = _recording_extras(args)
            path = write_run_folder(
                result,
                out,
                figures=args.figures,
                csv=args.csv,
                extras=extras,
                unique=given is None,
            )
            if rrd_file is not None:
                from slipmj.viz.recording import write_recording

                try:
                    write_recording(result, rrd_file)
                except OSError as exc:
                    print(
                        f"slipmj simulate: --rrd {rrd_file}: {exc.strerror or exc} "
                        f"(the run folder {path} is complete)",
                        file=sys.stderr,
                    )
                    return 1
        except OSError as exc:
            bar.close()
            print(f"slipmj simulate: cannot write {out}: {exc.strerror or exc}", file=sys.stderr)
            return 1
        finally:
            bar.close()
        code = _report(result, path, rrd)
        if live is not None:
            code = max(code, _finish_live(live, result, url))
    return code


def _recording_imports(args, url: str | None):
    """Where the command records (the .rrd, --serve, --connect), pyarrow is kept from
    importing pandas, which this process never uses (slipmj.viz.rrutil.pandas_probe_skipped:
    ~0.3 s of a short run)."""
    if args.no_rrd and not (args.serve or url):
        return contextlib.nullcontext()
    from slipmj.viz.rrutil import pandas_probe_skipped

    return pandas_probe_skipped()


def _report(result, path: Path, rrd) -> int:
    """Print the run's one-line summary (stdout) or its failure (stderr); the exit code."""
    rrd_path = (path / rrd) if isinstance(rrd, str) else rrd
    open_cmd = f"; open: rerun {shlex.quote(str(rrd_path))}" if rrd_path else ""

    s = result.summary
    if s["status"] != "ok":
        print(
            f"slipmj simulate: run FAILED ({s['status']}): {s['message']}; kept "
            f"{len(result.series['t'])} samples to t = {s['t_end']:.6g} s in {path}{open_cmd}",
            file=sys.stderr,
        )
        code = 1
    else:
        sliding = ",".join(str(i) for i in s["sliding_axles"]) or "none"
        effort = f"{s['steps']} steps" if "steps" in s else f"{s['rhs_evaluations']} evaluations"
        print(
            f"{path}: ok; omega_rail = {s['omega_rail_end']:.2f} rad/s "
            f"(eq 56: {s['omega_rail_eq56']:.1f}), sliding axles: {sliding}, "
            # the honest metric (issue 11): creep force over the law's peak at each moment's
            # friction, load and speed, time-averaged; not the final sum F / sum mu N
            f"use of available adhesion {s['adhesion']['utilisation_mean']:.3f} (run mean), "
            f"motor rating {'EXCEEDED' if s['motor_rating_exceeded'] else 'ok'}; "
            f"{effort} ({s['solver']}) in {s['wall_time_s']:.1f} s{open_cmd}"
        )
        b = s.get("braking")
        if b is not None:  # a brake demand (issue 11): the stop against the best achievable
            stop = "not stopped" if b["stopping_time"] is None else f"{b['stopping_time']:.3f} s"
            best = b["best_stopping_time"]
            print(
                f"{path}: braking: stopping time {stop} (best achievable "
                f"{'-' if best is None else f'{best:.3f} s'}), longest lock-up "
                f"{max(b['longest_lockup']):.3f} s"
            )
        code = 0
    return code


def _live_stream(args, cfg, url: str | None):
    """The live viewer stream (--connect URL / --serve) fed while the run computes, or None."""
    if not (args.serve or url):
        return None
    from slipmj.viz.live import LiveStream

    return LiveStream(cfg, "connect" if url else "serve", url)


def _finish_live(live, result, url: str | None) -> int:
    try:
        live.finish(result)
        if url:
            live.close()
            print(f"sent the recording to the viewer at {url}", file=sys.stderr)
            return 0
    except (ConnectionError, RuntimeError, OSError) as exc:
        where = f"--connect {url}" if url else "--serve"
        print(f"slipmj simulate: {where}: {exc} (the run folder is complete)", file=sys.stderr)
        return 1
    print(
        f"serving the recording at {live.url}; web viewer at {live.web_url} (Ctrl-C to stop)",
        file=sys.stderr,
    )
    live.wait()
    live.close()
    return 0
