"""slipmj sweep: spec, tables, resume, failed runs, bad specs, batches = single runs."""

import csv
import json
import textwrap

import pyarrow.parquet as pq
import pytest

from slipmj.cli import main
from slipmj.run import simulate
from slipmj.sweep import load_spec, run_specs
from slipmj.sweep.spec import resolve

SPEC = """\
[sweep]
scenario = "paper-case3"
model = "reference"
t_end = 0.5
[grid]
"params.contact.friction" = [0.2, 0.3]
"control.mode" = ["none", "axle"]
[[case]]
"initial.omega_rail" = 12.0
[[case]]
"initial.torque" = [5.0, 5.0, 5.0, 5.0]
"""


def _spec(tmp_path, text=SPEC, name="spec.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def _rows(folder):
    with open(folder / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def test_sweep_writes_one_row_per_run_equal_to_its_single_run(tmp_path):
    spec = _spec(tmp_path)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    runs = run_specs(load_spec(spec))
    assert len(runs) == 8  # 2 x 2 grid x 2 cases
    rows = _rows(out)
    assert [r["id"] for r in rows] == [r.id for r in runs]
    table = pq.read_table(out / "results.parquet").to_pylist()
    assert [r["id"] for r in table] == [r.id for r in runs]
    for run, row, prow in zip(runs, rows, table, strict=True):
        assert row["status"] == prow["status"] == "ok"
        assert float(row["params.contact.friction"]) == run.overrides["params.contact.friction"]
        single = simulate(resolve(run), visual=False).summary
        assert float(row["omega_rail_end"]) == pytest.approx(single["omega_rail_end"], rel=1e-15)
        assert prow["adhesion_utilization"] == single["adhesion_utilization"]
        doc = json.loads((out / "runs" / run.id / "summary.json").read_text())
        assert doc["overrides"] == run.overrides
        assert not (out / "runs" / run.id / "series.npz").exists()  # only with --keep-series
    figures = {p.name for p in (out / "figures").iterdir()}
    assert figures == {
        "params.contact.friction.png",
        "control.mode.png",
        "initial.omega_rail.png",
        "initial.torque.png",
    }


def test_resume_runs_only_what_is_missing(tmp_path, capsys):
    spec = _spec(tmp_path)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    first = _rows(out)
    victim = first[3]["id"]
    (out / "runs" / victim / "summary.json").unlink()
    capsys.readouterr()
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    assert "(1 run now" in capsys.readouterr().out
    again = _rows(out)
    drop = {"wall_time_s"}
    assert [{k: v for k, v in r.items() if k not in drop} for r in again] == [
        {k: v for k, v in r.items() if k not in drop} for r in first
    ]


@pytest.mark.slow  # two spawned workers compile the rig: ~30 s of CPU
def test_rig_runs_batched_on_worker_processes_equal_single_runs(tmp_path):
    spec = _spec(
        tmp_path,
        """\
        [sweep]
        scenario = "paper-case1"
        t_end = 0.3
        [grid]
        "params.contact.friction" = [0.2, 0.25, 0.3]
        "control.mode" = ["bogie", "axle"]
        """,
    )
    out = tmp_path / "out"
    assert (
        main(
            [
                "sweep",
                str(spec),
                "--out",
                str(out),
                "--workers",
                "2",
                "--quiet",
                "--keep-series",
                "--batch-size",
                "3",
            ]
        )
        == 0
    )
    for run, row in zip(run_specs(load_spec(spec)), _rows(out), strict=True):
        single = simulate(resolve(run), visual=False)
        assert row["status"] == "ok"
        assert float(row["omega_rail_end"]) == single.summary["omega_rail_end"]
        assert float(row["energy.motor_work"]) == single.summary["energy"]["motor_work"]
        assert (out / "runs" / run.id / "series.npz").exists()


def test_a_failing_run_is_a_row_with_its_status(tmp_path, monkeypatch):
    (tmp_path / "fragile_law.py").write_text(
        "def law(w, v, n, mu, c):\n"
        "    if abs(w) > 0.5:\n"
        "        raise ValueError('slip out of my range')\n"
        "    return 1e4 * w, 1e4\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    spec = _spec(
        tmp_path,
        """\
        [sweep]
        scenario = "paper-case1"
        model = "reference"
        t_end = 0.05
        [grid]
        creep_law = ["she", "fragile_law:law"]
        """,
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 1
    rows = _rows(out)
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert "slip out of my range" in rows[1]["message"]


@pytest.mark.parametrize(
    ("text", "named"),
    [
        (
            '[sweep]\nscenario = "paper-case1"\n[grid]\n"params.contact.friction" = 0.3\n',
            "params.contact.friction",
        ),
        ('[sweep]\nscenario = "paper-case1"\n[grid]\n"control.gain" = [1]\n', "control.gain"),
        ('[sweep]\nscenario = "paper-case1"\n[grid]\n"speed" = [1]\n', "speed"),
        (
            '[sweep]\nscenario = "paper-case1"\n[grid]\n"params.contact.friction" = [-1.0]\n',
            "contact.friction",
        ),
        ('[sweep]\nscenario = "paper-case1"\n[grid]\n"control.mode" = ["turbo"]\n', "mode"),
        ('[sweep]\nscenario = "paper-case1"\nt_end = "long"\n', "sweep.t_end"),
        ("[grid]\n", "sweep.scenario"),
    ],
)
def test_bad_spec_exits_2_naming_the_key(tmp_path, capsys, text, named):
    spec = _spec(tmp_path, text)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert named in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert not (out / "results.csv").exists()


def _pending(n, **kwargs):
    from slipmj.run import resolve_run
    from slipmj.sweep import RunSpec

    config = resolve_run("paper-case1", t_end=1.0, **kwargs)
    return [(RunSpec(f"r{i}", i, "paper-case1", None, 1.0, {}, "spec"), config) for i in range(n)]


def test_batches_are_one_per_worker_by_default(monkeypatch):
    from slipmj.sweep import run as sweep_run

    # rig batches: at most RIG_BATCH runs, the same number of batches per worker
    sizes = [len(t) for t in sweep_run.plan_tasks(_pending(100), workers=2)]
    assert sizes == [17] * 5 + [15] and sweep_run.RIG_BATCH == 24
    assert [len(t) for t in sweep_run.plan_tasks(_pending(40), workers=2)] == [20, 20]
    assert [len(t) for t in sweep_run.plan_tasks(_pending(100), workers=4)] == [13] * 7 + [9]
    # reference batches: one per worker
    reference = _pending(100, model="reference")
    assert [len(t) for t in sweep_run.plan_tasks(reference, workers=2)] == [50, 50]
    # too few runs per worker for a batch to pay: one run per task
    assert [len(t) for t in sweep_run.plan_tasks(_pending(6), workers=2)] == [1] * 6
    # an explicit size; equal shares
    assert [len(t) for t in sweep_run.plan_tasks(_pending(100), 2, batch_size=30)] == [25] * 4
    # the memory cap: a 1 s run records 102 rows of 23 values (+ 24 telemetry with series)
    monkeypatch.setattr(sweep_run, "MAX_BATCH_BYTES", 102 * 47 * 8 * 10)
    assert [len(t) for t in sweep_run.plan_tasks(_pending(100), 2, keep_series=True)] == [10] * 10
    # runs without a vectorised form (the fuzzy controller) run one per task
    assert [len(t) for t in sweep_run.plan_tasks(_pending(5, controller="fuzzy"), 2)] == [1] * 5


def test_rig_runs_batched_in_this_process_equal_single_runs(tmp_path):
    spec = _spec(
        tmp_path,
        """\
        [sweep]
        scenario = "paper-case1"
        t_end = 0.2
        [grid]
        "params.contact.friction" = [0.2, 0.3]
        "control.mode" = ["none", "bogie", "axle"]
        """,
    )
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    for run, row in zip(run_specs(load_spec(spec)), _rows(out), strict=True):
        single = simulate(resolve(run), visual=False)
        assert row["status"] == "ok"
        assert float(row["omega_rail_end"]) == single.summary["omega_rail_end"]
        assert float(row["energy.motor_work"]) == single.summary["energy"]["motor_work"]
