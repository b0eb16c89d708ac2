"""The run contract through the reference model: the folder, its files, rerun, errors."""

import json
import tomllib

import numpy as np
import pytest

from slipmj.cli import main
from slipmj.errors import InputError
from slipmj.run import resolve_run, simulate, write_run_folder
from slipmj.scenarios import list_scenarios, load_scenario

SERIES = {
    "t": 1,
    "omega_wheel": 4,
    "omega_rail": 1,
    "creepage": 4,
    "creep_force": 4,
    "normal_load": 4,
    "torque": 4,
}
SUMMARY_KEYS = {
    "scenario",
    "model",
    "control",
    "t_end",
    "solver",
    "wall_time_s",
    "omega_rail_end",
    "omega_wheel_end",
    "omega_rail_eq56",
    "sliding_axles",
    "adhesion_utilization",
    "motor_rating_exceeded",
}


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "sec5"
    assert (
        main(
            ["simulate", "paper-no-control", "--model", "reference", "--out", str(out), "--quiet"]
            + ["--figures", "--csv"]
        )
        == 0
    )
    return out


def test_folder_layout(run_folder):
    names = {p.name for p in run_folder.iterdir()}
    assert {"inputs.toml", "series.npz", "series.csv", "summary.json", "figures"} <= names
    figs = {p.name for p in (run_folder / "figures").iterdir()}
    assert {"speeds.png", "creepage.png"} <= figs
    assert not list(run_folder.parent.glob(".*partial"))


def test_series_shapes_and_csv(run_folder):
    data = np.load(run_folder / "series.npz")
    n = data["t"].shape[0]
    assert n == 20001  # 200 s at the scenario's 10 ms record interval, both ends included
    for key, width in SERIES.items():
        assert data[key].shape == ((n,) if width == 1 else (n, width)), key
    header = (run_folder / "series.csv").read_text().splitlines()[0].split(",")
    assert header[:3] == ["t", "omega_wheel_1", "omega_wheel_2"]
    assert "torque_4" in header


def test_summary_reproduces_section5(run_folder):
    s = json.loads((run_folder / "summary.json").read_text())
    assert SUMMARY_KEYS <= set(s)
    assert s["scenario"] == "paper-no-control" and s["model"] == "reference"
    # Radau takes variable steps: no 'steps' count, its effort as right-hand-side evaluations
    assert s["solver"] == "radau" and "steps" not in s and s["rhs_evaluations"] > 100
    # Sec. 5 (issue tolerances): rail 24 +- 0.5, small discs 120 +- 3 rad/s.
    assert s["omega_rail_end"] == pytest.approx(24.0, abs=0.5)
    assert all(abs(w - 120.0) < 3.0 for w in s["omega_wheel_end"])
    assert s["omega_rail_eq56"] == pytest.approx(720.0, rel=1e-6)
    assert s["sliding_axles"] == [] and s["motor_rating_exceeded"] is False
    # Only disc 1 drives: sum F / sum mu N = (R/r * 1 N m / R ... ) = (1/0.06)/ (4*125) = 0.0333.
    assert s["adhesion_utilization"] == pytest.approx(
        (1.0 / 0.06) / (4 * 0.3 * 416.6667), rel=0.005
    )
    assert abs(s["energy"]["residual_relative"]) < 1e-6


def test_inputs_toml_reruns_the_run(run_folder, tmp_path):
    doc = tomllib.loads((run_folder / "inputs.toml").read_text())
    assert doc["model"]["parameter_set"]["set"]["name"] == "molatefi2020"
    cfg = resolve_run(run_folder / "inputs.toml")
    assert cfg.model == "reference"
    again = simulate(cfg)
    first = json.loads((run_folder / "summary.json").read_text())
    assert again.summary["omega_rail_end"] == pytest.approx(first["omega_rail_end"], rel=1e-9)


def test_overrides_reach_the_run_and_are_recorded(tmp_path):
    out = tmp_path / "mu"
    assert (
        main(
            [
                "simulate",
                "paper-no-control",
                "--model",
                "reference",
                "--t-end",
                "5",
                "--set",
                "axles.4.friction=0.2",
                "--out",
                str(out),
                "--quiet",
                "--no-figures",
            ]
        )
        == 0
    )
    s = json.loads((out / "summary.json").read_text())
    assert s["omega_rail_eq56"] == pytest.approx(660.0, rel=1e-6)
    doc = tomllib.loads((out / "inputs.toml").read_text())
    assert doc["model"]["parameter_set"]["axles"]["4"]["friction"]["value"] == 0.2


def test_fixed_step_reference_path_matches(tmp_path):
    # A scenario event forces the fixed-step ROS2 plant; compare with the stiff solve.
    cfg = resolve_run("paper-no-control", model="reference", t_end=10.0)
    stiff = simulate(cfg)
    sc = tmp_path / "ev.toml"
    sc.write_text(
        '[scenario]\nt_end = 10.0\nmodel = "reference"\n'
        "[initial]\nomega_wheel = [0.0, 0.0, 0.0, 0.0]\nomega_rail = 1.0\n"
        "torque = [1.0, 0.0, 0.0, 0.0]\n"
        "[[events]]\nt = 9.99\naxle = 2\nfriction = 0.3\n"
    )
    stepped = simulate(resolve_run(sc))
    assert stepped.summary["solver"] == "ros2-fixed-step"
    assert stepped.summary["omega_rail_end"] == pytest.approx(
        stiff.summary["omega_rail_end"], rel=1e-5
    )


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["simulate", "no-such-scenario"], "paper-no-control"),
        (["simulate", "paper-no-control", "--t-end", "0"], "--t-end"),
        (["simulate", "paper-no-control", "--t-end", "nan"], "--t-end"),
        (["simulate", "paper-no-control", "--dt", "-0.001"], "--dt"),
        (["simulate", "paper-no-control", "--dt", "inf"], "--dt"),
        (["simulate", "paper-no-control", "--model", "nope"], "reference"),
        (["simulate", "paper-no-control", "--set", "wheel.radius=-1"], "wheel.radius"),
        (["simulate", "paper-no-control", "--set", "contact.friction=2"], "(0, 1.5]"),
        (["simulate", "paper-no-control", "--set", "nokey"], "key=value"),
        (["simulate", "paper-no-control", "--params", "nope"], "molatefi2020"),
        (["simulate", "paper-no-control", "--record-dt", "0.0015"], "multiple"),
    ],
)
def test_usage_errors_exit_2_with_one_line(argv, needle, capsys, tmp_path):
    out = tmp_path / "never"
    code = main([*argv, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert needle in err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert not out.exists() and not list(tmp_path.glob(".*"))


def test_existing_out_folder_is_refused(tmp_path, capsys):
    (tmp_path / "taken").mkdir()
    assert (
        main(
            [
                "simulate",
                "paper-no-control",
                "--model",
                "reference",
                "--out",
                str(tmp_path / "taken"),
            ]
        )
        == 2
    )
    assert "does not exist yet" in capsys.readouterr().err


def test_failed_write_leaves_nothing(tmp_path, monkeypatch):
    cfg = resolve_run("paper-no-control", model="reference", t_end=1.0)
    result = simulate(cfg)

    def boom(_result, _folder):
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        write_run_folder(result, tmp_path / "x", figures=False, extras=[boom])
    assert list(tmp_path.iterdir()) == []


def test_shipped_scenarios_validate():
    for name in list_scenarios():
        sc = load_scenario(name)
        assert sc.description


@pytest.mark.parametrize(
    ("body", "key"),
    [
        (
            "[scenario]\nt_end = -1\n[initial]\nomega_wheel=[0,0,0,0]\nomega_rail=1\n",
            "scenario.t_end",
        ),
        ("[initial]\nomega_wheel=[0,0,0]\nomega_rail=1\n", "initial.omega_wheel"),
        (
            "[initial]\nomega_wheel=[0,0,0,0]\nomega_rail=1\n[control]\nmode='fuzzy'\n",
            "control.mode",
        ),
        (
            "[initial]\nomega_wheel=[0,0,0,0]\nomega_rail=1\n[[events]]\nt=1\naxle=7\nfriction=0.2\n",
            "events[0].axle",
        ),
        ("[initial]\nomega_wheel=[0,0,0,0]\nomega_rail=1\nspeed=3\n", "initial.speed"),
        ("[initial]\nomega_wheel=[0,0,0,0]\n", "initial.omega_rail"),
    ],
)
def test_bad_scenario_names_file_and_key(tmp_path, body, key):
    path = tmp_path / "s.toml"
    path.write_text(body)
    with pytest.raises(InputError) as info:
        load_scenario(path)
    assert str(path) in str(info.value) and key in str(info.value)


def test_sliding_follows_a_friction_drop(tmp_path):
    # mu4 falls from 0.3 to 0.1 at 2 s while the paper's per-axle target stays the one set for 0.3
    # (about 0.83 of the 0.3-peak, i.e. ~2.5x the new peak 3 mu N / K): axle 4 now runs past
    # twice its peak and must count as sliding (README's definition).
    sc = tmp_path / "drop.toml"
    sc.write_text(
        '[scenario]\nmodel = "reference"\nt_end = 6.0\n'
        "[initial]\nomega_wheel = [90.0, 90.0, 90.0, 90.0]\nomega_rail = 12.0\n"
        'torque = [3.0, 3.0, 3.0, 3.0]\n[control]\nmode = "axle"\ncontroller = "paper-fuzzy"\n'
        "[[events]]\nt = 2.0\naxle = 4\nfriction = 0.1\n"
    )
    s = simulate(resolve_run(sc)).summary
    assert s["sliding_axles"] == [4]
    # eq 56 with the final friction: (3 x 0.3 + 0.1) N R / c = 600 rad/s
    assert s["omega_rail_eq56"] == pytest.approx(600.0, rel=1e-6)


def test_polach_preset_friction_is_the_one_reported():
    # polach-dry carries mu0 = 0.55 (Polach 2005): eq 56 = 0.55 * 4 N R / c = 1320 rad/s, and
    # the adhesion utilisation is relative to that mu, so it cannot exceed 1.
    s = simulate(
        resolve_run("paper-case1", model="reference", creep_law="polach-dry", t_end=3.0)
    ).summary
    assert s["omega_rail_eq56"] == pytest.approx(1320.0, rel=1e-6)
    assert 0.0 < s["adhesion_utilization"] <= 1.0


def test_open_loop_always_records_t_end():
    s = simulate(
        resolve_run("paper-no-control", model="reference", t_end=0.5, record_dt=0.3)
    ).summary
    assert s["t_end"] == pytest.approx(0.5)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"creep_law": "math:sqrt"}, "creep law"),
        ({"dt": 1e-300}, "steps a run"),
        ({"set_overrides": {"shaft.inertia": 7.0}}, "only with --model reference"),
    ],
)
def test_more_bad_inputs_are_input_errors(kwargs, needle):
    with pytest.raises(InputError, match=needle):
        resolve_run("paper-no-control", model="rig", **kwargs)


def test_run_folder_is_world_readable(run_folder):
    assert run_folder.stat().st_mode & 0o755 == 0o755


# -- issue 9: one regression test per item (reliability's part) ------------------------------

NEW_SCENARIO = """
[experiment]
t_end = {t_end}
omega_wheel = [0.0, 0.0, 0.0, 0.0]
omega_rail = 1.0
torque = [1.0, 0.0, 0.0, 0.0]
{events}
[model]
type = "reference"
[control]
mode = "none"
[solver]
method = {{ reference = "ros2-fixed-step" }}
"""


def _one_line_err(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [x for x in err.strip().splitlines() if x]
    assert len(lines) == 1, lines
    return lines[0]


def test_item1_python_m_imports_nothing_from_the_current_folder(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    # tomllib is imported lazily by the params command: a file of that name in the current
    # folder would shadow the standard library's under plain `python -m`
    (tmp_path / "tomllib.py").write_text("open('IMPORTED', 'w').close()\nraise SystemExit(9)\n")
    proc = subprocess.run(
        [sys.executable, "-m", "slipmj", "params", "molatefi2020"],
        cwd=tmp_path,
        env={"PYTHONPATH": str(root), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert not (tmp_path / "IMPORTED").exists()


def test_item1_rerun_of_a_user_law_says_which_option_to_add(tmp_path, monkeypatch, capsys):
    (tmp_path / "my_law.py").write_text(
        "from slipmj.contact import resolve_creep_law\nlaw = resolve_creep_law('she')\n"
        "def grippy(w, v, n, mu, c):\n    return law(w, v, n, mu, c)\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    out = tmp_path / "run"
    argv = ["simulate", "paper-no-control", "--model", "reference", "--t-end", "0.5"]
    assert main([*argv, "--creep-law", "my_law:grippy", "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    doc = tomllib.loads((out / "inputs.toml").read_text())
    assert doc["model"]["creep_law"] == "my_law:grippy"
    again = ["simulate", str(out / "inputs.toml"), "--no-figures", "--no-rrd"]
    assert main([*again, "--out", str(tmp_path / "a")]) == 2
    assert "add --creep-law my_law:grippy" in _one_line_err(capsys)
    assert not (tmp_path / "a").exists()
    args = [*again, "--creep-law", "my_law:grippy", "--out", str(tmp_path / "b")]
    assert main(args) == 0


def test_item2_any_mujoco_warning_is_a_divergence_and_no_log_file(tmp_path, monkeypatch):
    from slipmj.engine import make_rig_plant
    from slipmj.errors import SimulationDiverged
    from slipmj.params import load_parameter_set

    monkeypatch.chdir(tmp_path)
    plant = make_rig_plant(load_parameter_set("molatefi2020"))
    plant.reset([1e12, 0.0, 0.0, 0.0], 0.0)  # past the range check: MuJoCo resets the state
    with pytest.raises(SimulationDiverged) as info:
        plant.advance([1.0, 0.0, 0.0, 0.0], 5)
    assert info.value.quantity == "mjWARN_BADQVEL" and info.value.time > 0
    assert list(tmp_path.iterdir()) == []  # no MUJOCO_LOG.TXT in the user's folder


def test_item2_energy_residual_over_tolerance_fails_the_run(tmp_path, monkeypatch, capsys):
    import sys

    from slipmj.run.checks import ENERGY_TOLERANCE

    sim = sys.modules["slipmj.run.simulate"]  # the module (slipmj.run.simulate is the function)

    real = sim.summarize

    def leaky(config, series, energy, names, **kwargs):
        energy = {**energy, "motor_work": energy["motor_work"] * (1 + 10 * ENERGY_TOLERANCE)}
        return real(config, series, energy, names, **kwargs)

    monkeypatch.setattr(sim, "summarize", leaky)
    out = tmp_path / "run"
    argv = ["simulate", "paper-no-control", "--model", "reference", "--t-end", "20"]
    assert main([*argv, "--out", str(out), "--quiet", "--no-figures", "--no-rrd"]) == 1
    assert "energy residual" in _one_line_err(capsys)
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "energy-audit-failed" and s["failure"]["quantity"] == "energy residual"


def test_item8_strict_json_and_no_warnings(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["simulate", "paper-no-control", "--model", "reference", "--t-end", "1"]
    assert main([*argv, "--set", "shaft.damping=0", "--out", str(out), "--quiet"]) == 0
    assert capsys.readouterr().err == ""  # no numpy RuntimeWarning

    def strict(name):
        raise ValueError(f"not strict JSON: {name}")

    s = json.loads((out / "summary.json").read_text(), parse_constant=strict)
    assert s["omega_rail_eq56"] is None and "shaft.damping" in s["null_reasons"]["omega_rail_eq56"]
    assert s["t_95"] is None and "damping" in s["t_95_reason"]


def test_item9_outputs_checked_before_the_run(tmp_path, monkeypatch, capsys):
    import slipmj.run

    def no_run(*_a, **_k):
        raise AssertionError("the run started before the outputs were checked")

    monkeypatch.setattr(slipmj.run, "simulate", no_run)
    x = str(tmp_path / "x")
    for extra in (["--out", x, "--rrd", x], ["--out", x, "--rrd", f"{x}/r.rrd"], ["--out", ""]):
        assert main(["simulate", "paper-no-control", "--model", "reference", *extra]) == 2
        assert "--" in _one_line_err(capsys)
    assert list(tmp_path.iterdir()) == []


def test_item10_params_shows_values(capsys):
    assert main(["params", "molatefi2020"]) == 0
    lines = capsys.readouterr().out.splitlines()
    row = next(x for x in lines if x.startswith("contact.friction "))
    assert row.split()[1] == "0.3" and "[1]" in row  # the set's value (paper sec. 5: 0.3)
    assert any(x.startswith("rail_inertia ") and "6.50" in x for x in lines)


def test_item11_a_shorter_t_end_skips_later_events_with_a_note(tmp_path, capsys):
    sc = tmp_path / "ev.toml"
    sc.write_text(
        NEW_SCENARIO.format(
            t_end=5.0, events="[[experiment.events]]\nt = 3.0\naxle = 2\nfriction = 0.2\n"
        )
    )
    out = tmp_path / "run"
    args = ["simulate", str(sc), "--t-end", "1", "--out", str(out), "--quiet", "--no-rrd"]
    assert main([*args, "--no-figures"]) == 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("slipmj: note: --t-end 1: skipping 1 event(s)") and "t = 3 s" in err
    assert err.count("\n") == 0
    assert "events" not in tomllib.loads((out / "inputs.toml").read_text())["experiment"]


def test_item12_blame_the_file_key_not_the_option(tmp_path, capsys):
    sc = tmp_path / "s.toml"
    sc.write_text(
        NEW_SCENARIO.format(t_end=1.0, events="").replace("[control]", 'creep_law = "x"\n[control]')
    )
    assert main(["simulate", str(sc)]) == 2
    line = _one_line_err(capsys)
    assert line.startswith(f"slipmj simulate: {sc}: model.creep_law") and "--creep-law:" not in line


def test_item13_t95_is_the_same_whatever_t_end_and_steps_mean_steps():
    # Analytic (all contacts adhering, the creep compliance neglected): the rail and the four
    # wheels turn as one inertia J = J_eq + sum J_w (R/r)^2 under T R/r - c w5, so
    # w5(t) = 24 - 23 exp(-t c / J) and t_95 = (J / c) ln 20 = 102.85 s for molatefi2020.
    # Measured 102.99 s (the creep lag and the 10 ms record grid); tolerance 0.3 s, 2x that.
    from slipmj.params import load_parameter_set

    p = load_parameter_set("molatefi2020")
    j = p.rail_inertia + sum(
        a.wheel_inertia * (a.rail_radius / a.wheel_radius) ** 2 for a in p.axles
    )
    t95_analytic = j / p.shaft.damping * np.log(20.0)
    long = simulate(resolve_run("paper-no-control", model="reference", t_end=200.0)).summary
    shorter = simulate(resolve_run("paper-no-control", model="reference", t_end=150.0)).summary
    assert long["t_95"] == pytest.approx(t95_analytic, abs=0.3)
    assert shorter["t_95"] == long["t_95"]
    assert long["omega_rail_steady"] == pytest.approx(24.0, rel=1e-9)  # T R / (r c)
    short = simulate(resolve_run("paper-no-control", model="reference", t_end=5.0)).summary
    assert short["t_95"] is None and "not reached" in short["t_95_reason"]
    ctl = simulate(resolve_run("paper-case1", model="reference", t_end=0.5)).summary
    assert ctl["t_95"] is None and "control" in ctl["t_95_reason"]
    assert ctl["steps"] == 500  # fixed-step: t_end / dt physics steps
    assert "steps" not in long and long["rhs_evaluations"] > 0


# -- issue 10 item 2: the scenario split --------------------------------------------------------

OLD_CASE3 = """
[scenario]
description = "Sec. 7.3"
params = "molatefi2020"
t_end = 200.0
dt = 0.001
record_dt = 0.01

[initial]
omega_wheel = [90.0, 90.0, 90.0, 90.0]
omega_rail = 12.0
torque = [3.0, 3.0, 3.0, 3.0]

[control]
mode = "axle"
selection = "least-slip"
sample_rate = 1000.0
slip_target_fraction = 0.995

[params]
"axles.4.friction" = 0.2
"""


def test_old_layout_converts_to_the_shipped_new_one(tmp_path):
    from dataclasses import replace

    from slipmj.scenarios import convert_old_layout
    from slipmj.scenarios.model import parse_scenario

    new = convert_old_layout(tomllib.loads(OLD_CASE3))
    assert set(new) >= {"experiment", "model", "control", "solver", "output"}
    assert new["solver"]["method"]["reference"] == "ros2-fixed-step"  # explicit now
    shipped = load_scenario("paper-case3")
    converted = parse_scenario(new, where="x")
    # issue 12: the shipped paper files now also state the paper's rigid drive train (the set's
    # default became the catalogue coupling); the old layout predates that key
    over = dict(shipped.param_overrides)
    assert over.pop("coupling.stiffness") == "rigid"
    shipped = replace(shipped, param_overrides=over)
    assert replace(converted, name=shipped.name, description=shipped.description) == replace(
        shipped, source_file=None
    )
    path = tmp_path / "old.toml"
    path.write_text(OLD_CASE3)
    with pytest.warns(FutureWarning, match="old scenario layout"):
        old = load_scenario(path)
    assert old.param_overrides == {"axles.4.friction": 0.2} and old.method == shipped.method


def test_old_layout_note_is_one_line(tmp_path, capsys):
    path = tmp_path / "old.toml"
    path.write_text(OLD_CASE3.replace("t_end = 200.0", "t_end = 0.1"))
    out = tmp_path / "r"
    argv = ["simulate", str(path), "--model", "reference", "--out", str(out), "--quiet"]
    assert main([*argv, "--no-figures", "--no-rrd"]) == 0
    assert _one_line_err(capsys).startswith("slipmj: note:")
    doc = tomllib.loads((out / "inputs.toml").read_text())  # written in the new layout
    assert set(doc) >= {"experiment", "model", "control", "solver", "output", "resolved"}


def test_solver_is_explicit_in_every_shipped_scenario():
    from slipmj.params import read_toml
    from slipmj.scenarios.model import scenario_path

    for name in list_scenarios():
        data = read_toml(scenario_path(name))
        assert set(data["solver"]["method"]) == {"rig", "reference"}, name
        assert "dt" in data["solver"] and "record_dt" in data["output"], name
    assert load_scenario("paper-no-control").solver_method["reference"] == "radau"


def test_lists_the_code_restates_agree():
    from slipmj.contact import CREEP_LAWS
    from slipmj.geometry.constants import SCREW_MAX_FORCE
    from slipmj.run.ranges import SCREW_MAX_FORCE as RESTATED
    from slipmj.scenarios.model import SHIPPED_LAWS

    assert set(SHIPPED_LAWS) == set(CREEP_LAWS)
    assert RESTATED == SCREW_MAX_FORCE
