"""Contamination as a change of the creep law's shape (issue 11): condition events.

An event's ``condition`` (dry, wet, leaf) switches an axle's Polach parameters mid-run, in
both plants (their ``set_law`` hook), with ramps like friction events; the metrics' available
force and the recording's mu read the same law timeline. The expected forces here are the
law's formula evaluated on the run's own recorded state with Polach (2005) Table 2's
parameters typed from the paper, not the plant's or the presets' code.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from slipmj.cli import main
from slipmj.contact import PolachLaw, contact_coefficients
from slipmj.errors import InputError
from slipmj.run import resolve_run, simulate
from slipmj.run.conditions import run_law_timeline
from slipmj.run.metrics import available_force

# Polach, Wear 258 (2005) 992-1000, Table 2 (k_A, k_S, A, B [s/m], mu0)
TABLE2_DRY = (1.00, 0.40, 0.40, 0.60, 0.55)
TABLE2_WET = (0.30, 0.10, 0.40, 0.20, 0.30)


def _shape(row, mu0=None) -> PolachLaw:
    ka, ks, a, b, _ = row
    return PolachLaw(k_a=ka, k_s=ks, a_ratio=a, b_decay=b, mu0=mu0)


SCENARIO = """
[experiment]
t_end = {t_end}
omega_wheel = [60.0, 60.0, 60.0, 60.0]
omega_rail = 12.0
torque = [1.5, 1.5, 1.5, 1.5]
events = [{events}]
[model]
type = "{model}"
creep_law = "{law}"
[control]
mode = "none"
[solver]
dt = 0.001
[output]
record_dt = 0.002
"""


def _file(tmp_path: Path, name="sc.toml", *, events, law="polach", model="reference", t_end=0.6):
    path = tmp_path / name
    path.write_text(SCENARIO.format(events=events, law=law, model=model, t_end=t_end))
    return path


def _law_force_error(result, law, axle, rows) -> float:
    """Largest |F_series - law(state)| / (mu N) over ``rows`` on ``axle`` (0-based): the law
    evaluated on the recorded speeds and load."""
    s = result.series
    p = result.config.params
    a = p.axles[axle]
    c = contact_coefficients(p)[axle]
    worst = 0.0
    for k in np.flatnonzero(rows):
        v = a.rail_radius * s["omega_rail"][k]
        w = a.wheel_radius * s["omega_wheel"][k, axle] - v
        n = s["normal_load"][k, axle]
        f = law(w, v, n, a.friction, c)[0]
        worst = max(worst, abs(s["creep_force"][k, axle] - f) / (a.friction * n))
    return worst


@pytest.mark.parametrize("model", ["reference", "rig", "compliant"])
def test_condition_event_switches_the_law_in_the_plant(tmp_path, model):
    """Axle 2 turns wet at 0.3 s: from then on its recorded force is the wet-shape law of the
    recorded state, before it the dry one; the other axles stay dry. Tolerance 1e-6 of mu N:
    the reference plant records the law at its state exactly (measured ~1e-16); the rigs'
    normal load is a constraint force, read one step apart from the force (measured
    < 1e-9)."""
    kind = "rig" if model == "compliant" else model
    path = _file(tmp_path, events='{ t = 0.3, axle = 2, condition = "wet" }', model=kind)
    # the compliant rig: rotors on couplings (KTR ROTEX 19's 1280 N m/rad, as its tests use)
    over = {"coupling.stiffness": 1280.0} if model == "compliant" else None
    r = simulate(resolve_run(str(path), set_overrides=over), visual=False)
    if model == "compliant":
        assert "coupling_torque" in r.series  # it ran on the compliant plant
    t = r.series["t"]
    after, before = t >= 0.3 + 1e-9, t < 0.3 - 1e-9
    dry, wet = _shape(TABLE2_DRY), _shape(TABLE2_WET)
    assert _law_force_error(r, wet, 1, after) < 1e-6
    assert _law_force_error(r, dry, 1, before) < 1e-6
    for i in (0, 2, 3):
        assert _law_force_error(r, dry, i, np.ones_like(after)) < 1e-6
    # the shape changed the force: the wet law is not the dry law here (> 5 % of mu N)
    assert _law_force_error(r, dry, 1, after) > 0.05


def test_condition_ramp_blends_the_parameters(tmp_path):
    """A ramp of 0.1 s goes in 5 steps 20 ms apart (as friction ramps): at 0.36 s, three
    fifths of the way, k_A = 1.0 + 0.6 (0.3 - 1.0) = 0.58 and B = 0.6 + 0.6 (0.2 - 0.6) =
    0.36; from 0.4 s the wet column."""
    path = _file(tmp_path, events='{ t = 0.3, axle = 3, condition = "wet", ramp = 0.1 }')
    cfg = resolve_run(str(path))
    index, laws = run_law_timeline(cfg, np.array([0.29, 0.361, 0.41]))
    mid, end = laws[index[1, 2]], laws[index[2, 2]]
    assert laws[index[0, 2]] is cfg.creep_law
    assert (mid.k_a, mid.b_decay) == pytest.approx((0.58, 0.36), rel=1e-12)
    assert (end.k_a, end.k_s, end.a_ratio, end.b_decay) == pytest.approx(TABLE2_WET[:4])
    assert end.mu0 is None  # 'polach' keeps the axle's friction as mu0
    assert all(laws[index[k, 0]] is cfg.creep_law for k in range(3))  # axle 1 untouched


def test_preset_law_condition_becomes_the_preset(tmp_path):
    """With 'polach-dry' (Polach's own mu0 0.55) a wet condition gives Table 2's wet column
    with its mu0 0.30."""
    path = _file(tmp_path, events='{ t = 0.3, axle = 1, condition = "wet" }', law="polach-dry")
    cfg = resolve_run(str(path))
    index, laws = run_law_timeline(cfg, np.array([0.5]))
    wet = laws[index[0, 0]]
    assert (wet.k_a, wet.k_s, wet.a_ratio, wet.b_decay, wet.mu0) == pytest.approx(TABLE2_WET)


def test_available_force_uses_the_law_after_the_switch(tmp_path):
    """The metrics' available force (the law's peak) follows the condition: after the switch
    it is the wet law's maximum over creepage, found here independently by scipy's bounded
    minimisation (the metric scans 701 creepages and interpolates in log speed between 12
    speeds: 1e-3 relative covers both, measured ~2e-5)."""
    from scipy.optimize import minimize_scalar

    path = _file(tmp_path, events='{ t = 0.3, axle = 2, condition = "wet" }')
    cfg = resolve_run(str(path))
    t = np.array([0.1, 0.5])
    om5 = np.array([12.0, 12.0])
    load = np.full((2, 4), 416.6666667)
    avail = available_force(cfg, t, om5, load)
    c = contact_coefficients(cfg.params)[1]
    v = 0.3 * 12.0

    def peak(law):
        res = minimize_scalar(
            lambda s: -law(math.exp(s) * v, v, 416.6666667, 0.3, c)[0],
            bounds=(math.log(1e-6), 0.0),
            method="bounded",
            options={"xatol": 1e-10},
        )
        return -res.fun

    assert avail[1, 1] == pytest.approx(peak(_shape(TABLE2_WET)), rel=1e-3)
    assert avail[0, 1] == pytest.approx(peak(_shape(TABLE2_DRY)), rel=1e-3)
    assert avail[1, 0] == pytest.approx(peak(_shape(TABLE2_DRY)), rel=1e-3)
    # at the same mu the wet shape's peak is 1.1 % lower (its falling branch starts later,
    # its initial slope is lower): ten times the tolerance above, so the switch is seen
    assert avail[1, 1] < 0.99 * avail[0, 1]


def test_inputs_toml_round_trip(tmp_path):
    """A run folder's inputs.toml reruns the run: events with conditions and the brake demand
    come back as they were."""
    import tomli_w

    from slipmj.scenarios import load_scenario
    from slipmj.scenarios.model import parse_scenario

    for name in ("ramp-wet", "leaf-contamination", "braking-wsp"):
        sc = load_scenario(name)
        again = parse_scenario(__import__("tomllib").loads(tomli_w.dumps(sc.to_dict())), where="x")
        assert again.conditions == sc.conditions and again.events == sc.events
        assert again.demand == sc.demand


def test_shipped_scenarios_use_the_shape_change():
    from slipmj.scenarios import list_scenarios, load_scenario

    assert {"ramp-wet", "leaf-contamination"} <= set(list_scenarios())
    wet = load_scenario("ramp-wet")
    assert {c.condition for c in wet.conditions} == {"wet", "dry"}
    assert all(c.ramp == 5.0 for c in wet.conditions)
    leaf = load_scenario("leaf-contamination")
    assert {c.condition for c in leaf.conditions} == {"leaf", "dry"}


# -- bad input: one line naming the file, key, value and what is allowed; exit 2 -----------

BAD = [
    (
        "unknown-condition",
        dict(events='{ t = 0.3, axle = 2, condition = "snow" }'),
        ["experiment.events[0].condition", "'snow'", "dry, wet, leaf"],
    ),
    (
        "she-has-no-conditions",
        dict(events='{ t = 0.3, axle = 2, condition = "wet" }', law="she"),
        ["experiment.events.condition", "'wet'", "Polach", "she"],
    ),
    (
        "no-change",
        dict(events="{ t = 0.3, axle = 2 }"),
        ["experiment.events[0].friction", "friction and/or condition"],
    ),
]


@pytest.mark.parametrize(("name", "kw", "needles"), BAD, ids=[b[0] for b in BAD])
def test_bad_condition_input(name, kw, needles, tmp_path, capsys):
    path = _file(tmp_path, **kw)
    out = tmp_path / "out"
    assert main(["simulate", str(path), "--out", str(out), "--no-rrd"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    lines = [x for x in err.strip().splitlines() if not x.startswith("slipmj: note:")]
    assert len(lines) == 1, lines
    for needle in [str(path), *needles]:
        assert needle in lines[0], (needle, lines[0])
    assert not out.exists()


def test_creep_law_option_without_conditions(capsys, tmp_path):
    """ramp-wet's conditions need Polach: --creep-law she is refused before any work."""
    out = tmp_path / "out"
    code = main(
        [
            "simulate",
            "ramp-wet",
            "--model",
            "reference",
            "--creep-law",
            "she",
            "--out",
            str(out),
            "--no-rrd",
        ]
    )
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "ramp-wet.toml" in err[0] and "condition" in err[0]
    assert not out.exists()
    with pytest.raises(InputError, match="Polach"):
        resolve_run("ramp-wet", creep_law="she")


BAD_DEMAND = [
    (
        "positive",
        "t = [0.0, 0.5]\ntorque = [0.0, 2.0]",
        ["experiment.demand.torque", "2.0", "<= 0"],
    ),
    ("backwards", "t = [0.5, 0.1]\ntorque = [0.0, -2.0]", ["experiment.demand.t", "increasing"]),
    ("lengths", "t = [0.0, 0.5]\ntorque = [-2.0]", ["experiment.demand.torque", "one per t"]),
    (
        "stop-speed",
        "t = [0.0]\ntorque = [-2.0]\nstop_speed = -1.0",
        ["experiment.demand.stop_speed", "-1.0", "> 0"],
    ),
]


@pytest.mark.parametrize(("name", "table", "needles"), BAD_DEMAND, ids=[b[0] for b in BAD_DEMAND])
def test_bad_demand_input(name, table, needles, tmp_path, capsys):
    text = SCENARIO.format(events="", law="she", model="reference", t_end=0.5)
    text = text.replace("[model]", f"[experiment.demand]\n{table}\n[model]")
    path = tmp_path / "demand.toml"
    path.write_text(text)
    assert main(["simulate", str(path), "--out", str(tmp_path / "out"), "--no-rrd"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1, lines
    for needle in [str(path), *needles]:
        assert needle in lines[0], (needle, lines[0])


def test_paper_fuzzy_is_traction_only(capsys, tmp_path):
    code = main(
        [
            "simulate",
            "braking-wsp",
            "--model",
            "reference",
            "--controller",
            "paper-fuzzy",
            "--out",
            str(tmp_path / "out"),
            "--no-rrd",
        ]
    )
    assert code == 2
    line = capsys.readouterr().err.strip().splitlines()
    # the controller came from --controller: the error names the option, not the file's key
    assert len(line) == 1 and "--controller: controller = 'paper-fuzzy'" in line[0]
    assert "traction-only" in line[0]


def test_braking_scenario_file_with_paper_fuzzy_names_its_key(tmp_path, capsys):
    from slipmj.cli import main
    from slipmj.scenarios.model import scenario_path

    text = scenario_path("braking-wsp").read_text()
    bad = tmp_path / "brake.toml"
    bad.write_text(text.replace('controller = "fuzzy"', 'controller = "paper-fuzzy"'))
    code = main(["simulate", str(bad), "--model", "reference", "--out", str(tmp_path / "o")])
    assert code == 2
    line = capsys.readouterr().err.strip().splitlines()
    assert len(line) == 1 and str(bad) in line[0] and "control.controller" in line[0]
    assert not (tmp_path / "o").exists()  # nothing half-written


def test_leaf_preset_is_softer_than_wet():
    """The inferred leaf preset (slipmj/contact/laws.py): its slope at zero creepage is
    K (k_A + k_S) / 2 (Polach 2005, eq. for small creepage) = 0.10 K, half the wet column's
    0.20 K; checked on the law by a finite difference at creepage 1e-9 (linear there: 1e-6)."""
    from slipmj.contact import CREEP_LAWS
    from slipmj.params import load_parameter_set

    p = load_parameter_set("molatefi2020")
    c = contact_coefficients(p)[0]
    n, v, h = c.reference_load, 3.6, 1e-9 * 3.6
    slopes = {}
    for name in ("polach-wet", "polach-leaf"):
        slopes[name] = CREEP_LAWS[name](h, v, n, 0.3, c)[0] / (h / v)
    assert slopes["polach-leaf"] == pytest.approx(0.10 * c.creep_coefficient, rel=1e-6)
    assert slopes["polach-wet"] == pytest.approx(0.20 * c.creep_coefficient, rel=1e-6)
    assert CREEP_LAWS["polach-leaf"].mu0 == 0.05


@pytest.mark.slow
def test_leaf_contamination_under_fuzzy_no_runaway():
    """leaf-contamination on the reference model: no runaway on the leaf film (measured peak
    slip 0.64 m/s, of which the start transient 1.8 m/s is outside the event windows; 1 m/s
    is the margin), and 2 s after the film the available force is used to >= 0.95 (measured
    0.968)."""
    r = simulate(resolve_run("leaf-contamination", model="reference"), visual=False)
    ev = r.summary["adhesion"]["events"]
    assert r.summary["status"] == "ok"
    assert max(e["peak_slip_velocity"] for e in ev) < 1.0
    after = [e["utilisation_after_2s"] for e in ev if e.get("utilisation_after_2s") is not None]
    assert after and min(after) >= 0.95
