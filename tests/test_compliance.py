"""The compliant rig (issue 12): rotors on torsional couplings, modes, drive-torsion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from slipmj.analysis.compliant_report import drive_torsion_params
from slipmj.drivetrain import ROTEX_19_92SHA, catalogue_overrides, induction_motor
from slipmj.engine import make_rig_plant
from slipmj.engine.compliant import make_compliant_plant
from slipmj.mjcf.compliance import compile_compliant_rig, spin_inertias
from slipmj.params.load import parameter_set_path, parse_parameter_set, read_toml


def _params(overrides=None):
    path = parameter_set_path("molatefi2020")
    return parse_parameter_set(
        read_toml(path), where=str(path), overrides=overrides or {}, path=path
    )


def test_rotor_split_keeps_the_rigid_inertia():
    """Rotor + disc side = the rigid rig's J_w (same meshes, the rotor set to the set's value)."""
    p = _params()
    rot, disc, rail = spin_inertias(compile_compliant_rig(p))
    j_w = make_rig_plant(p).inertias.wheel
    assert np.allclose(rot, p.wheel.rotor_inertia, rtol=1e-12)
    assert np.allclose(rot + disc, j_w, rtol=1e-12)  # exact split: both from the same parts


def test_rigid_coupling_is_the_rigid_rig():
    """All couplings rigid: the compliant plant equals RigPlant (same step, eliminated
    constraint) to rounding; 2 s of sec. 5's start (1 N*m on disc 1), through adhesion.
    (The set's default is now the catalogue coupling, issue 12: "rigid" is asked for.)"""
    p = _params({"coupling.stiffness": "rigid"})
    a, b = make_rig_plant(p), make_compliant_plant(p)
    for pl in (a, b):
        pl.reset([0.0] * 4, 1.0)
        pl.advance([1.0, 0.0, 0.0, 0.0], 2000)
    sa = np.array(a.snapshot())
    sb = np.array(b.snapshot()[: len(sa)])
    assert np.allclose(sa, sb, rtol=1e-10, atol=1e-9)  # measured ~1e-14
    assert b.motor_work == pytest.approx(a.motor_work, rel=1e-10)


def test_shipped_default_is_the_catalogue_coupling_and_paper_scenarios_are_rigid():
    """The set's [coupling] is the ROTEX 19's (k, psi); its damping is psi's viscous
    equivalent at the coupling mode, c = psi k / (2 pi sqrt(k / J_r)) (closed form). Per-axle
    overrides win over it; the paper's four scenarios keep the paper's rigid drive train."""
    from slipmj.api import configure
    from slipmj.drivetrain import coupling_settings

    p = _params()
    k, psi, j_r = ROTEX_19_92SHA.stiffness, ROTEX_19_92SHA.relative_damping, 0.0025
    cs = coupling_settings(p)
    assert cs.stiffness == (k,) * 4
    assert cs.damping[0] == pytest.approx(psi * k / (2 * math.pi * math.sqrt(k / j_r)), rel=1e-12)
    over = coupling_settings(
        _params({"axles.2.coupling_stiffness": "rigid", "axles.3.coupling_damping": 0.5})
    )
    assert over.stiffness[1] is None and over.damping[2] == 0.5 and over.stiffness[2] == k
    for name in ("paper-no-control", "paper-case1", "paper-case2", "paper-case3"):
        assert not coupling_settings(configure(name, t_end=0.01).params).compliant, name


def test_coupling_mode_against_closed_form():
    """In adhesion each disc is locked to the rail by creep (r^2 dF/dw ~ 800 N m s/rad), so
    the coupling modes are the rotors on their springs against the disc side: with the four
    rotors in phase the rail turns too (load inertia J_d + (r/R)^2 J_eq / 4 per axle), in the
    other three the rail stands still and the discs are held by it through the creep damper
    (load ~ infinite). Closed forms w = sqrt(k (1/J_r + 1/J_load)); zeta = c / (2 sqrt(k J_red)).
    Symplectic Euler's own frequency error at dt = 1e-4 is 0.02 %; the finite creep damping
    leaves ~0.1 %: tolerance 0.5 % on frequency, 5 % on damping."""
    k, c = ROTEX_19_92SHA.stiffness, 0.02
    p = _params({"coupling.stiffness": k, "coupling.damping": c})
    pl = make_compliant_plant(p, dt=1e-4)
    pl.reset([20.0] * 4, 4.0)
    pl.advance([0.5] * 4, 50)
    modes = pl.modes()
    j_r, (_jr, j_d, j_eq) = p.wheel.rotor_inertia, spin_inertias(pl.crig)
    a = p.axles[0]
    j_sym = j_d[0] + (a.wheel_radius / a.rail_radius) ** 2 * j_eq / 4.0
    sym = [m for m in modes if m.shape["rail"] > 1e-3]
    anti = [m for m in modes if m.shape["rail"] <= 1e-3]
    assert len(sym) == 1 and len(anti) == 3
    for m, load in ((sym[0], j_sym), (anti[0], math.inf)):  # held disc: infinite load
        red = 1.0 / (1.0 / j_r + 1.0 / load)
        f = math.sqrt(k / red) / (2 * math.pi)
        assert m.natural_frequency_hz == pytest.approx(f, rel=5e-3), load
        assert "rotor_1" in m.moving()
    # held disc: the coupling's damper, plus the creep damper c_d = r^2 dF/dw that the disc
    # still moves against with amplitude k / (c_d w) of the rotor's: c + k^2 / (c_d w^2)
    _f, slips, speeds = pl._law_state
    c_d = (
        a.wheel_radius**2
        * pl.law(slips[0], speeds[0], a.normal_load, a.friction, pl.contacts[0])[1]
    )
    w = math.sqrt(k / j_r)
    zeta = (c + k * k / (c_d * w * w)) / (2 * math.sqrt(k * j_r))
    assert anti[0].damping_ratio == pytest.approx(zeta, rel=0.05)


def test_rotex_default_damps_the_falling_branch():
    """The catalogue jaw coupling's damping (psi = 0.8 at the mode's frequency) keeps the
    drive-torsion operating point's coupling mode stable; the light coupling does not."""
    c_rotex = catalogue_overrides(_params())["coupling.damping"]
    # psi = 2 pi c w / k at w = sqrt(k / J_rotor): the catalogue's 0.8 back
    k = ROTEX_19_92SHA.stiffness
    w = math.sqrt(k / _params().wheel.rotor_inertia)
    assert 2 * math.pi * c_rotex * w / k == pytest.approx(ROTEX_19_92SHA.relative_damping)
    for c, stable in ((c_rotex, True), (0.005, False)):
        pl = make_compliant_plant(
            drive_torsion_params(c), creep_law="polach", motor="induction", dt=2e-4
        )
        pl.reset([180.0] * 4, 34.333333333)
        pl.advance([0.0] * 4, 1)
        assert (pl.modes()[0].damping_ratio > 0) == stable


def _settled(c: float | None, t_run: float = 1.0):
    """drive-torsion from its operating point with the twist at equilibrium (T/k) plus a
    1e-4 rad kick on axle 1; (plant, t [s], coupling torque of axle 1 [N m], first modes)."""
    p = drive_torsion_params(c)
    pl = make_compliant_plant(p, creep_law="polach", motor="induction", dt=2e-4)
    pl.reset([180.0] * 4, 34.333333333)
    if c is not None:
        k = p.raw["coupling"]["stiffness"]["value"]
        for i in range(4):
            adr = pl.crig.rotor_qpos[i]
            pl.data.qpos[adr] = pl.motor_state[i] / k + (1e-4 if i == 0 else 0.0)
    pl.advance([0.0] * 4, 1)
    modes = pl.modes()
    ts, ss = [], []
    for _ in range(int(t_run / 4e-4)):
        pl.advance([0.0] * 4, 2)
        ts.append(pl.time)
        ss.append(pl.coupling_torque[0])
    return pl, np.array(ts), np.array(ss), modes


def _amplitude(t, s, a, b):
    m = (t >= a) & (t < b)
    x = s[m] - s[m].mean()
    return math.sqrt(2.0) * x.std()


def _frequency(t, s, a, b):
    m = (t >= a) & (t < b)
    x = s[m] - s[m].mean()
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = t[m][up] - x[up] * (t[m][up + 1] - t[m][up]) / (x[up + 1] - x[up])
    return (len(tc) - 1) / (tc[-1] - tc[0])


def test_drive_torsion_grows_at_the_predicted_frequency_and_rate():
    """Light coupling: the kick grows at the least-damped mode's rate and frequency.
    Frequency within 5 % (issue 12); growth rate within 15 % (amplitude from 0.1 s windows,
    the law's slope changes a little along the growth)."""
    _pl, t, s, modes = _settled(0.005, 0.6)
    mode = modes[0]
    assert mode.damping_ratio < 0
    assert _frequency(t, s, 0.3, 0.5) == pytest.approx(mode.frequency_hz, rel=0.05)
    rate = math.log(_amplitude(t, s, 0.45, 0.55) / _amplitude(t, s, 0.05, 0.15)) / 0.4
    assert rate == pytest.approx(mode.growth_rate, rel=0.15)


def test_damping_sweep_onset_matches_the_prediction():
    """Predicted boundary c* (zeta = 0, interpolated over c); simulated: growth at 0.9 c*,
    decay at 1.1 c* (onset within 10 % of the prediction, issue 12)."""
    cs = [0.010, 0.020]
    z = []
    for c in cs:
        pl = make_compliant_plant(
            drive_torsion_params(c), creep_law="polach", motor="induction", dt=2e-4
        )
        pl.reset([180.0] * 4, 34.333333333)
        pl.advance([0.0] * 4, 1)
        z.append(pl.modes()[0].damping_ratio)
    c_star = cs[0] - z[0] * (cs[1] - cs[0]) / (z[1] - z[0])
    for factor, grows in ((0.9, True), (1.1, False)):
        _pl, t, s, _m = _settled(factor * c_star, 0.6)
        ratio = _amplitude(t, s, 0.45, 0.55) / _amplitude(t, s, 0.05, 0.15)
        assert (ratio > 1.0) == grows, (factor, c_star, ratio)


def test_rigid_coupling_no_oscillation_at_the_operating_point():
    """Rigid couplings at the same operating point: no torsional mode exists, every
    oscillatory mode is damped, and the speeds stay at the operating point (no growth)."""
    pl, t, _s, modes = _settled(None, 0.5)
    assert all(m.damping_ratio > 0 for m in modes)
    om, _o5 = pl.measured_speeds()
    assert max(abs(x - 180.0) for x in om) < 1.0


def test_induction_motor_rated_point():
    """Kloss curve through the set's rated point: T(P/T) = T_rated; breakdown torque at s_b."""
    p = _params()
    mot = induction_motor(p)
    assert mot.steady_torque(p.motor.base_speed) == pytest.approx(p.motor.rated_torque, rel=1e-12)
    w_b = mot.synchronous_speed * (1 - mot.breakdown_slip)
    assert mot.steady_torque(w_b) == pytest.approx(mot.breakdown_torque, rel=1e-12)


def test_energy_audit_from_mujoco_energy_closes():
    """Independent audit: MuJoCo's own kinetic + potential energy (mjENBL_ENERGY) plus the
    couplings' spring energy 1/2 k phi^2 (phi from qpos) against the work of the
    non-conservative forces MuJoCo applied: qfrc_applied + qfrc_actuator + joint damping less
    the springs' own torque k phi (from qpos at each step's start), each step with the mean of
    its start and end velocities; drive-torsion's first 0.2 s (growing oscillation, sliding,
    motor lag). Closes to 0.1 % of the gross work (issue 12). What remains is the
    integrator's own energy error (symplectic Euler on the spring): 3e-5 at dt = 1e-4 (used),
    4.8e-4 at 2e-4 -- it converges with dt; margin 30x."""
    import mujoco

    p = drive_torsion_params(0.005)
    k = p.raw["coupling"]["stiffness"]["value"]
    pl = make_compliant_plant(p, creep_law="polach", motor="induction", dt=1e-4)
    pl.reset([180.0] * 4, 34.333333333)
    m, d = pl.model, pl.data
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    mujoco.mj_forward(m, d)
    ru, rw = list(pl.crig.rotor_dofs), list(pl.rig.wheel_dofs)
    qu, qw = list(pl.crig.rotor_qpos), list(pl.rig.wheel_qpos)

    def spring_energy():
        return 0.5 * k * float(np.sum((d.qpos[qu] - d.qpos[qw]) ** 2))

    e0 = float(d.energy[0] + d.energy[1]) + spring_energy()
    work = gross = 0.0
    for _ in range(2000):
        v0 = d.qvel.copy()
        spring = k * (d.qpos[qu] - d.qpos[qw])  # on the disc; -spring on the rotor
        pl.advance([0.0] * 4, 1)
        # Euler's joint damping is implicit: the force it applied is -B v_end
        force = d.qfrc_applied + d.qfrc_actuator - m.dof_damping * d.qvel
        force[rw] -= spring
        force[ru] += spring
        dw = pl.dt * float(force @ (0.5 * (v0 + d.qvel)))
        work += dw
        gross += abs(dw)
    mujoco.mj_forward(m, d)
    e1 = float(d.energy[0] + d.energy[1]) + spring_energy()
    assert abs((e1 - e0) - work) <= 1e-3 * gross, (e1 - e0, work, gross)
