"""Fault injection for every writer (run folder, recording, design report, model files) and
the one atomic writer under them (slipmj.atomic): a full disk (an injected ENOSPC OSError),
SIGTERM / SIGHUP mid-write (a subprocess), an existing target. Nothing half-written stays,
nothing computed is lost, and "cannot write" exits 1 in every command (README).
"""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from slipmj.atomic import atomic_file, atomic_folder
from slipmj.cli import main
from slipmj.run import resolve_run, simulate, write_run_folder

ROOT = Path(__file__).resolve().parents[1]
FAST = ["simulate", "paper-case1", "--model", "reference", "--t-end", "0.2", "--no-figures"]


def _disk_full(*_a, **_k):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def _no_hidden(folder: Path) -> None:
    left = [p.name for p in folder.rglob(".*")]
    assert left == [], left


@pytest.fixture(scope="module")
def result():
    return simulate(resolve_run("paper-no-control", model="reference", t_end=0.2))


# -- run folder ------------------------------------------------------------------------------


def test_run_folder_disk_full_leaves_nothing(tmp_path, monkeypatch, result):
    monkeypatch.setattr(np, "savez_compressed", _disk_full)
    with pytest.raises(OSError, match="No space"):
        write_run_folder(result, tmp_path / "run", figures=False)
    assert list(tmp_path.iterdir()) == []


def test_simulate_disk_full_exits_1_with_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(np, "savez_compressed", _disk_full)
    assert main([*FAST, "--out", str(tmp_path / "run"), "--no-rrd"]) == 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "cannot write" in err and "No space" in err
    assert list(tmp_path.iterdir()) == []


def test_default_names_differ_and_a_collision_never_loses_the_run(tmp_path, result):
    from slipmj.run import default_run_dir

    assert default_run_dir("x", tmp_path) != default_run_dir("x", tmp_path)
    target = tmp_path / "run"

    def other_run_finishes_first(_result, _folder):
        target.mkdir()  # the same name taken while this run was being written
        (target / "summary.json").write_text("{}")

    path = write_run_folder(
        result, target, figures=False, extras=[other_run_finishes_first], unique=True
    )
    assert path == tmp_path / "run-2" and (path / "summary.json").is_file()
    assert json.loads((target / "summary.json").read_text()) == {}  # the other run intact
    _no_hidden(tmp_path)


def test_explicit_out_collision_keeps_the_result(tmp_path, result):
    target = tmp_path / "run"
    with pytest.raises(FileExistsError, match="kept in"):
        write_run_folder(result, target, figures=False, extras=[lambda r, f: target.mkdir()])
    kept = [p for p in tmp_path.iterdir() if ".unsaved-" in p.name]
    assert len(kept) == 1 and (kept[0] / "series.npz").is_file()


# -- recording (--rrd) -------------------------------------------------------------------------


def test_rrd_write_failure_leaves_nothing(tmp_path, monkeypatch, capsys):
    import slipmj.viz.recording as rec

    monkeypatch.setattr(rec, "write_recording", _disk_full)
    argv = [*FAST, "--out", str(tmp_path / "run"), "--rrd", str(tmp_path / "r" / "a.rrd")]
    assert main(argv) == 1  # the README's rule: a write that fails once work began is 1
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "--rrd" in err and "No space" in err
    assert not (tmp_path / "r" / "a.rrd").exists()
    _no_hidden(tmp_path)


def test_atomic_file_existing_target_and_mode(tmp_path):
    target = tmp_path / "f.bin"
    with atomic_file(target) as tmp:
        tmp.write_bytes(b"new")
    assert target.read_bytes() == b"new" and target.stat().st_mode & 0o777 == 0o644
    with pytest.raises(FileExistsError), atomic_file(target) as tmp:
        tmp.write_bytes(b"other")
    assert target.read_bytes() == b"new"
    _no_hidden(tmp_path)


# -- design report ------------------------------------------------------------------------------


def test_design_report_disk_full_exits_1_and_keeps_the_old_report(tmp_path, monkeypatch, capsys):
    import design_calcs.report as report

    out = tmp_path / "d"
    out.mkdir()
    (out / "report.md").write_text("previous")
    monkeypatch.setattr(report, "_build", lambda _r, folder: _disk_full())
    assert main(["design-report", "--out", str(out)]) == 1
    assert "cannot write" in capsys.readouterr().err
    assert (out / "report.md").read_text() == "previous"
    _no_hidden(tmp_path)


# -- model files (build-model) ------------------------------------------------------------------


def test_build_model_failure_keeps_the_old_model(tmp_path, monkeypatch, capsys):
    import slipmj.mjcf.files as build

    old = tmp_path / "rig_mjcf"
    old.mkdir()
    (old / "rig.xml").write_text("<old/>")

    def half_then_full(files, root):
        (root / "rig_mjcf").mkdir()
        (root / "rig_mjcf" / "rig.xml").write_text("<half")
        _disk_full()

    monkeypatch.setattr(build, "_write_files", half_then_full)
    assert main(["build-model", "--out", str(tmp_path)]) == 1
    assert "cannot write" in capsys.readouterr().err
    assert (old / "rig.xml").read_text() == "<old/>"
    _no_hidden(tmp_path)


# -- signals mid-write -------------------------------------------------------------------------

SLOW_WRITER = """
import sys, time
from pathlib import Path
from slipmj.atomic import atomic_folder
target = Path(sys.argv[1])
with atomic_folder(target) as h:
    (h.tmp / "half.txt").write_text("x")
    Path(sys.argv[2]).write_text("ready")
    time.sleep(60)
"""


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def _wait_for(path: Path, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    t0 = time.monotonic()
    while not path.exists():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout
        time.sleep(0.05)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_signal_mid_write_leaves_nothing(tmp_path, sig):
    target, ready = tmp_path / "out" / "run", tmp_path / "ready"
    proc = subprocess.Popen(
        [sys.executable, "-c", SLOW_WRITER, str(target), str(ready)],
        env=_env(),
        stderr=subprocess.PIPE,
    )
    _wait_for(ready, proc)
    proc.send_signal(sig)
    proc.wait(timeout=30)
    assert proc.returncode != 0
    assert list((tmp_path / "out").iterdir()) == []  # no hidden .partial, no target


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_simulate_terminated_mid_run_exits_like_ctrl_c(tmp_path, sig, code):
    out = tmp_path / "runs" / "r"
    (tmp_path / "runs").mkdir()
    argv = [sys.executable, "-m", "slipmj", "simulate", "paper-case1", "--model", "reference"]
    # 2000 s of simulated time: ~15 s with the C kernels (a 200 s run now ends within the
    # wait below), longer with the Python loops
    argv += ["--t-end", "2000", "--out", str(out), "--quiet"]
    proc = subprocess.Popen(argv, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(4.0)  # start-up and some of the run
    assert proc.poll() is None
    proc.send_signal(sig)
    _out, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert b"Traceback" not in err and err.decode().strip().count("\n") == 0
    assert list((tmp_path / "runs").iterdir()) == []


def test_atomic_folder_replaces_only_when_allowed(tmp_path):
    target = tmp_path / "t"
    target.mkdir()
    (target / "a").write_text("old")
    with atomic_folder(target, replace_existing=lambda p: True) as h:
        (h.tmp / "a").write_text("new")
    assert (target / "a").read_text() == "new" and target.stat().st_mode & 0o777 == 0o755
    with pytest.raises(FileExistsError), atomic_folder(target) as h:
        (h.tmp / "a").write_text("newer")
    assert (target / "a").read_text() == "new"
