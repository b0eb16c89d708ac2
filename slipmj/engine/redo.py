"""The rare paths of :class:`slipmj.engine.plant.RigPlant`: step 4's redo, the backward-Euler
creep forces of a step that crossed the adhesion peak (:func:`backward_euler`, its
``_backward_euler``; per contact, :func:`solve_contact`, for the compliant rig too), the law's
state at a reset or event (:func:`law_state`) and the divergence report (:func:`diverged`).
"""

from __future__ import annotations

from slipmj.errors import SimulationDiverged
from slipmj.params import N_AXLES


def law_state(plant):
    """The law at ``plant``'s (a RigPlant) current state, as at a reset or an event:
    (F (4) [N], w (4) [m/s], V (4) [m/s])."""
    v = plant.data.qvel
    o5 = float(v[plant.rig.rail_dof])
    loads = plant.normal_loads()
    forces, slips, speeds = [], [], []
    for i in range(N_AXLES):
        big_v = plant.big_r[i] * o5
        w = plant.r[i] * float(v[plant.rig.wheel_dofs[i]]) - big_v
        f, _ = plant.law(w, big_v, loads[i], plant.friction[i], plant.contacts[i])
        forces.append(f)
        slips.append(w)
        speeds.append(big_v)
    return forces, slips, speeds


def diverged(plant, n_steps: int, quantity: str = "wheel and rail speeds") -> None:
    """Raise :class:`SimulationDiverged` for ``plant`` (a RigPlant) ``n_steps`` into its
    current advance() call, naming ``quantity`` and the speeds now."""
    w_list, o5 = plant.measured_speeds()
    raise SimulationDiverged(
        plant.time + n_steps * plant.dt,
        plant.steps + n_steps,
        {"omega_wheel": [round(x, 6) for x in w_list], "omega_rail": o5},
        quantity=quantity,
    )


def backward_euler(plant, omega, guess, torque, loads):
    """Step 4's redo (rare path): the backward-Euler creep forces F1 = F(w1(F1), V1(F1)).

    Used where the law at the predicted slip disagrees with the linearised force by more
    than the tolerance: past the adhesion peak the tangent is 0 (or, from adhesion, it
    overshoots the saturation), so a linearised step would land a wheel in the opposite
    saturation or give it the wrong impulse. Per contact the equation is one-dimensional
    and, for a law increasing in w, monotone: g(F) = F - F_law(a - h alpha F) with the
    root between 0 and F_law(a); it is solved by Newton steps with the law's derivative,
    kept inside that bracket by bisection. The contacts couple only through the large
    discs' speed (h R_i R_j / J_eq, ~2 % of the diagonal here), iterated to a fixed point.
    Returns the forces, the predicted speeds (4 + rail), slips, and the law's F and dF/dw
    there.
    """
    h, law = plant.dt, plant.law
    r, q = plant.r, plant.big_r
    mw, bw = plant.wheel_mass, plant.wheel_damping
    mr, br = plant.rail_mass, plant.rail_damping
    n = N_AXLES
    g = [(torque[i] - bw[i] * omega[i]) / mw[i] for i in range(n)]
    g5 = -br * omega[4] / mr
    ha = [h * r[i] * r[i] / mw[i] for i in range(n)]
    tol = [1e-10 * plant.friction[i] * loads[i] + 1e-12 for i in range(n)]
    f1 = list(guess)
    for _ in range(50):
        p5 = omega[4] + h * (g5 + sum(q[i] * f1[i] for i in range(n)) / mr)
        new = []
        for i in range(n):
            speed = q[i] * p5
            a = r[i] * (omega[i] + h * g[i]) - speed
            new.append(
                solve_contact(
                    law,
                    plant.friction[i],
                    plant.contacts[i],
                    a,
                    ha[i],
                    speed,
                    loads[i],
                    f1[i],
                    tol[i],
                )
            )
        change = max(abs(new[i] - f1[i]) - tol[i] for i in range(n))
        f1 = new
        if change <= 0.0:
            break
    p5 = omega[4] + h * (g5 + sum(q[i] * f1[i] for i in range(n)) / mr)
    p = [omega[i] + h * (g[i] - r[i] * f1[i] / mw[i]) for i in range(n)]
    speeds = [q[i] * p5 for i in range(n)]
    x = [r[i] * p[i] - speeds[i] for i in range(n)]
    ev = [law(x[i], speeds[i], loads[i], plant.friction[i], plant.contacts[i]) for i in range(n)]
    plant.iterations += 1
    return (f1, [*p, p5], x, [e[0] for e in ev], [e[1] for e in ev])


def solve_contact(law, mu, coeffs, a, ha, speed, load, guess, tol) -> float:
    """Root of F - F_law(a - ha F) [N] for one contact (safeguarded Newton): law, its friction
    coefficient mu and contact coefficients; a the slip [m/s] at zero force, ha its compliance
    [m/(N s)], speed the rolling speed [m/s], load N [N], guess [N], tol [N]."""

    def g(force):
        f, d = law(a - ha * force, speed, load, mu, coeffs)
        return force - f, 1.0 + ha * d

    f_a = law(a, speed, load, mu, coeffs)[0]
    if f_a == 0.0:
        return 0.0
    lo, hi = (0.0, f_a) if f_a > 0.0 else (f_a, 0.0)
    for _ in range(20):  # g(0) = -F_law(a); widen the far end until g changes sign
        if f_a > 0.0 and g(hi)[0] < 0.0:
            hi *= 2.0
        elif f_a < 0.0 and g(lo)[0] > 0.0:
            lo *= 2.0
        else:
            break
    force = min(max(guess, lo), hi)
    for _ in range(100):
        val, der = g(force)
        if abs(val) <= tol:
            return force
        if val > 0.0:
            hi = force
        else:
            lo = force
        step = force - val / der if der > 0.0 else 0.5 * (lo + hi)
        force = step if lo < step < hi else 0.5 * (lo + hi)
        if hi - lo <= tol:
            break
    return force
