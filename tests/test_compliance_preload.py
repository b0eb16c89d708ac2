"""Position-set screw preload and runout on the compliant rig (issue 12, items 2-3).

Position mode's chain is the screw chain k_s in series with the Hertz contact's own approach
delta(N) (slipmj.drivetrain.preload): the MuJoCo normal constraint's numerical compliance is
swapped for Hertz's each step."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slipmj.drivetrain.preload import (
    approach_function,
    chain_stiffness,
    hertz_approach,
    hertz_compliance,
    screw_axial_stiffness,
)
from slipmj.engine.compliant import make_compliant_plant
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml

K_SCREW = 2e6
"""[N/m] a series chain far softer than the screw alone (1.6e8 N/m): with the screw's own
stiffness 0.05 mm of runout would be worth ~8 kN and lift the disc off every turn."""
E_RUNOUT = 5e-5  # [m] 0.05 mm (issue 12)
OMEGA = 5.0  # [rad/s] disc speed: 0.8 Hz, far below the carriage's and constraint's own


POSITION = {"screw.mode": "position", "screw.stiffness": K_SCREW}


def _loads(overrides, n_steps=2600):
    path = parameter_set_path("molatefi2020")
    p = parse_parameter_set(read_toml(path), where=str(path), overrides=overrides, path=path)
    pl = make_compliant_plant(p)
    pl.reset([OMEGA] * 4, 1.0)
    out = []
    for _ in range(n_steps):
        pl.advance([0.0] * 4, 1)
        out.append(pl.normal_loads()[0])
    return pl, np.array(out[100:])  # 2 turns of the small disc after 0.1 s


def test_screw_alone_stiffness_from_geometry():
    path = parameter_set_path("molatefi2020")
    p = parse_parameter_set(read_toml(path), where=str(path), path=path)
    s = p.power_screw
    assert screw_axial_stiffness(p) == pytest.approx(
        2.1e11 * math.pi * 0.0155**2 / 4 / 0.246, rel=1e-12
    )  # E A_core / L from sec. 2.1.3's Tr 20x4 (d3 = 15.5 mm) and the set's L
    assert s.minor_diameter == 0.0155


def test_position_preload_without_runout_is_constant():
    """Runout 0: the load stays at the preload to 1e-6 (issue 12); measured 2e-10."""
    _pl, n = _loads(POSITION)
    assert n.std() / n.mean() < 1e-6
    assert n.mean() == pytest.approx(416.6666667, rel=1e-6)


def test_hertz_approach_closed_forms():
    """Line contact: d delta/dN = delta/N - 2 (1 - nu^2)/(pi E l) (the derivative of
    N (alpha - beta ln N), by hand) against the central difference, to 1e-6 (its error
    ~1e-9); the fast form equals the full one. Crowned to a circular patch (lateral curvature
    = rolling curvature): delta = a^2 / R' (Johnson eq 3.42, an independent formula), to
    1e-9."""
    path = parameter_set_path("molatefi2020")
    p = parse_parameter_set(read_toml(path), where=str(path), path=path)
    n0 = 416.6666667
    d0 = hertz_approach(p, 0, n0)
    slope = d0 / n0 - 2 * (1 - 0.3**2) / (math.pi * 2.1e11 * 0.018)
    assert hertz_compliance(p, 0, n0) == pytest.approx(slope, rel=1e-6)
    assert approach_function(p, 0)(300.0) == pytest.approx(hertz_approach(p, 0, 300.0), rel=1e-12)
    crown = 1.0 / (1.0 / 0.06 + 1.0 / 0.3)  # lateral curvature 1/crown = 1/r + 1/R
    pc = parse_parameter_set(
        read_toml(path), where=str(path), overrides={"wheel.crown_radius": crown}, path=path
    )
    r_eff = 1.0 / (1.0 / 0.06 + 1.0 / 0.3)  # A = B = 1/(2 R'), 1/R' = 1/r + 1/R
    e_star = 2.1e11 / (2 * (1 - 0.3**2))
    a = (3 * 200.0 * r_eff / (4 * e_star)) ** (1 / 3)
    assert hertz_approach(pc, 0, 200.0) == pytest.approx(a * a / r_eff, rel=1e-9)
    assert approach_function(pc, 0)(300.0) == pytest.approx(hertz_approach(pc, 0, 300.0), rel=1e-9)


def test_runout_with_position_preload_matches_the_stiffness_prediction():
    """0.05 mm small-disc runout, position preload: load amplitude k e with the linearised
    chain k = 1/(1/k_s + d delta/dN) at the preload (slipmj.drivetrain.chain_stiffness; the
    Hertz line contact is 4.4e8 N/m here). Within 5 % (issue 12). The constraint's own
    stiffness (1.2e7 N/m) would predict 14 % less: the test tells the two apart."""
    pl, n = _loads({**POSITION, "axles.1.wheel_runout": E_RUNOUT})
    k = chain_stiffness(pl.params, 0)
    assert (n.max() - n.min()) / 2.0 == pytest.approx(k * E_RUNOUT, rel=0.05)


def test_large_disc_runout_and_the_old_runout_section():
    """Large-disc runout on axle 3 with a phase: same amplitude rule, at the large disc's
    slower turn. The old [runout] lists still load (FutureWarning) and give the same run."""
    over = {**POSITION, "axles.3.rail_runout": E_RUNOUT, "axles.3.rail_runout_phase": 90.0}
    path = parameter_set_path("molatefi2020")
    p = parse_parameter_set(read_toml(path), where=str(path), overrides=over, path=path)
    pl = make_compliant_plant(p)
    pl.reset([5.0] * 4, 5.0 * 0.06 / 0.3)
    loads = []
    for _ in range(6400):  # 1.02 turns of the large disc (1 rad/s)
        pl.advance([0.0] * 4, 1)
        loads.append(pl.normal_loads()[2])
    n = np.array(loads[100:])
    assert (n.max() - n.min()) / 2.0 == pytest.approx(chain_stiffness(p, 2) * E_RUNOUT, rel=0.05)
    with pytest.warns(FutureWarning, match="runout"):
        old = parse_parameter_set(
            read_toml(path),
            where=str(path),
            overrides={
                **POSITION,
                "runout.rail": [0, 0, E_RUNOUT, 0],
                "runout.rail_phase": [0, 0, 90, 0],
            },
            path=path,
        )
    assert old.axles[2].rail_runout == E_RUNOUT
    assert old.axles[2].rail_runout_phase == pytest.approx(math.pi / 2)


def test_runout_with_force_preload_moves_the_carriage():
    """Force preload: the carriage follows the runout and the load changes only by the
    sliding mass's inertia force m e w^2 (m = 20.9 kg from the model's mass matrix: carriage,
    disc, rotor). Measured 0.0249 N against 0.0261 N (-4.8 %: the constraint's own softness
    shares the force); tolerance 15 %. 3400x smaller than with position preload."""
    pl, n = _loads({"axles.1.wheel_runout": E_RUNOUT})
    full = np.zeros((pl.model.nv, pl.model.nv))
    mujoco.mj_fullM(pl.model, pl.data, full)
    dof = pl.rig.carriage_dofs[0]
    inertia = full[dof, dof] * E_RUNOUT * OMEGA**2
    assert (n.max() - n.min()) / 2.0 == pytest.approx(inertia, rel=0.15)
