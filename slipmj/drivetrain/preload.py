"""Position-set screw preload, the Hertz contact's approach, disc runout (no MuJoCo import).

``screw.mode = "force"`` (the paper's, the shipped set): the screw pushes the carriage with
the constant preload N0, so an out-of-round disc moves the carriage and the load stays N0
(less the carriage's inertia force m e w^2).

``screw.mode = "position"``: the hand wheel fixes the screw's travel. The normal load then
follows from the series chain of the screw, nut, carriage and frame (``screw.stiffness`` k_s
[N/m], linear) and the Hertz contact's own nonlinear approach delta(N) (:func:`hertz_approach`,
line or elliptical contact as the set's discs are flat or crowned):

    N = k_s (s - x_c),   x_c = u - delta(N)   (quasi-static carriage),

s the set travel (N = N0 at round discs), u the runout. Linearised at N0 the load changes by
k u with k = 1 / (1/k_s + d delta/dN): :func:`chain_stiffness`. On the rig the carriage is a
MuJoCo body pressed by the screw's spring F = N0 + k_s (x_home - x); the contact is MuJoCo's
normal constraint, whose own (numerical) compliance N/k_c is swapped for Hertz's by moving the
constraint's rest length by delta(N) - N/k_c each step (slipmj.engine.compliant).
Absent mode: "position" if a stiffness is given (the previous key), else "force".

Runout: an eccentricity e of a disc moves its rim point at the contact by e cos(theta + phase)
along the contact normal (first order in e / radius); the contact's centre distance is
R + r + u, u = e_w cos(theta_w + phi_w) + e_R cos(theta_5 + phi_R). Per axle:
``axles.N.wheel_runout``, ``axles.N.rail_runout`` [m] and their ``*_phase`` [deg] (the old
``[runout]`` lists are still read, with a FutureWarning).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from slipmj.contact.coefficients import axle_hertz
from slipmj.contact.hertz import contact_modulus
from slipmj.errors import InputError
from slipmj.params import RigParameters


@dataclass(frozen=True)
class PreloadSettings:
    """screw_stiffness [N/m] (None: force-set); per axle runout of the small and the large
    disc [m] and their phases [rad]."""

    screw_stiffness: float | None
    wheel_runout: tuple[float, ...]
    wheel_phase: tuple[float, ...]
    rail_runout: tuple[float, ...]
    rail_phase: tuple[float, ...]

    @property
    def active(self) -> bool:
        return self.screw_stiffness is not None or any(self.wheel_runout) or any(self.rail_runout)

    def runout(self, i: int, theta_wheel: float, theta_rail: float) -> float:
        """u_i [m]: the extra centre distance axle i's discs need at these angles [rad]."""
        return self.wheel_runout[i] * math.cos(
            theta_wheel + self.wheel_phase[i]
        ) + self.rail_runout[i] * math.cos(theta_rail + self.rail_phase[i])


def _value(params: RigParameters, section: str, name: str):
    entry = (params.raw.get(section, {}) or {}).get(name)
    if entry is None:
        return None
    return entry["value"] if isinstance(entry, dict) else entry


def screw_mode(params: RigParameters) -> str:
    """'force' or 'position' (module docstring); InputError when position has no stiffness."""
    mode = _value(params, "screw", "mode")
    k = _value(params, "screw", "stiffness")
    if mode is None:
        return "force" if k is None else "position"
    if mode == "position" and k is None:
        where = str(params.source_file or "parameters")
        raise InputError(
            where, "screw.stiffness", None, 'a stiffness [N/m] for screw.mode = "position"'
        )
    return str(mode)


def preload_settings(params: RigParameters) -> PreloadSettings:
    """The set's ``screw`` keys and every axle's runout (schema-validated)."""
    k = _value(params, "screw", "stiffness")
    ax = params.axles
    return PreloadSettings(
        screw_stiffness=float(k) if screw_mode(params) == "position" else None,
        wheel_runout=tuple(a.wheel_runout for a in ax),
        wheel_phase=tuple(a.wheel_runout_phase for a in ax),
        rail_runout=tuple(a.rail_runout for a in ax),
        rail_phase=tuple(a.rail_runout_phase for a in ax),
    )


def hertz_approach(params: RigParameters, axle_index: int, load: float) -> float:
    """delta(N) [m]: how far the two disc axes approach under ``load`` [N] (axle 0-based).

    Line contact (flat discs; K.L. Johnson, Contact Mechanics (1985), ch. 5, the compression
    of a cylinder between its axis and a line contact): per body
    delta_k = P' (1 - nu^2) / (pi E) (2 ln(4 R_k / a) - 1), P' = N / l, a the Hertz half-width.
    Elliptical contact (crowned wheel; Johnson eq 3.58-3.61): delta = 3 N K(e) / (2 pi E* c),
    c the longer semi-axis, e its eccentricity (K = pi/2 gives the circular a^2/R).
    """
    axle = params.axles[axle_index]
    m = params.material
    patch = axle_hertz(params, axle, load)
    if patch.kind == "line":
        comp = (1.0 - m.poisson_ratio**2) / m.young_modulus
        p_line = load / (2.0 * patch.b)
        logs = sum(
            2.0 * math.log(4.0 * r / patch.a) - 1.0 for r in (axle.wheel_radius, axle.rail_radius)
        )
        return p_line * comp / math.pi * logs
    from scipy.special import ellipk  # elliptical only (start-up cost, issue 14)

    c_long, c_short = max(patch.a, patch.b), min(patch.a, patch.b)
    e_star = contact_modulus(m.young_modulus, m.poisson_ratio)
    k = float(ellipk(1.0 - (c_short / c_long) ** 2))
    return 3.0 * load * k / (2.0 * math.pi * e_star * c_long)


def approach_function(params: RigParameters, axle_index: int):
    """delta(N) [m] of :func:`hertz_approach` as a fast closed form for the step loop, exact
    for both kinds: line contact delta = N (alpha - beta ln N) (a grows as N^(1/2)), with
    beta = 2 (1 - nu^2) / (pi E l); elliptical delta = delta0 (N / N0)^(2/3) (the patch's
    shape does not change with load). 0 for N <= 0 (lifted off)."""
    n0 = params.axles[axle_index].normal_load
    d0 = hertz_approach(params, axle_index, n0)
    patch = axle_hertz(params, params.axles[axle_index], n0)
    if patch.kind == "line":
        m = params.material
        beta = 2.0 * (1.0 - m.poisson_ratio**2) / (math.pi * m.young_modulus * 2.0 * patch.b)
        alpha = d0 / n0 + beta * math.log(n0)
        log = math.log

        def line(n: float) -> float:
            return n * (alpha - beta * log(n)) if n > 0.0 else 0.0

        return line
    scale = d0 / n0 ** (2.0 / 3.0)

    def elliptical(n: float) -> float:
        return scale * n ** (2.0 / 3.0) if n > 0.0 else 0.0

    return elliptical


def hertz_compliance(params: RigParameters, axle_index: int, load: float) -> float:
    """d delta / dN [m/N] at ``load`` [N] (central difference of :func:`hertz_approach`,
    relative step 1e-4: the closed form's curvature makes its error ~1e-9)."""
    e = 1e-4 * load
    return (
        hertz_approach(params, axle_index, load + e) - hertz_approach(params, axle_index, load - e)
    ) / (2.0 * e)


def chain_stiffness(params: RigParameters, axle_index: int, load: float | None = None) -> float:
    """Linearised series stiffness 1 / (1/k_s + d delta/dN) [N/m] of the position-set chain
    at ``load`` [N] (default: the axle's preload)."""
    k_s = _value(params, "screw", "stiffness")
    if k_s is None:
        raise ValueError("the set has no screw.stiffness")
    n0 = params.axles[axle_index].normal_load if load is None else load
    return 1.0 / (1.0 / float(k_s) + hertz_compliance(params, axle_index, n0))


def screw_axial_stiffness(params: RigParameters) -> float:
    """E A_core / L of the set's power screw [N/m]: the screw alone in tension-compression,
    an upper bound of the series chain (nut threads, carriage guides and frame are softer)."""
    s = params.power_screw
    area = math.pi * s.minor_diameter**2 / 4.0
    return params.material.young_modulus * area / s.length
