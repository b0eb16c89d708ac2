"""Torsionally flexible couplings between each motor rotor and its small disc.

A coupling is a linear torsional spring k [N m/rad] with a viscous damper c [N m s/rad]
between two coaxial bodies: torque on the disc S = k (theta_rotor - theta_disc) + c (omega_rotor
- omega_disc), the opposite on the rotor.

Catalogues give an elastomer coupling's dynamic torsional stiffness C_Tdyn and its relative
damping psi = (energy dissipated per cycle) / (elastic energy at peak twist). For a viscous
damper at circular frequency w, psi = 2 pi c w / k, so c = psi k / (2 pi w): the equivalent
damping depends on the frequency where it is matched (:func:`damping_from_relative_damping`
uses the coupling mode's own frequency).

The parameter set's ``[coupling]`` section holds ``stiffness`` (or "rigid"), ``damping`` and
``relative_damping`` psi, ``axles.N.coupling_stiffness`` / ``coupling_damping`` override them
per axle. The shipped set's default is the catalogue coupling (KTR ROTEX 19); the paper's four
scenarios set "rigid" (their drive train); an absent section is rigid too.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from importlib import resources

from slipmj.params import RigParameters


@dataclass(frozen=True)
class CatalogueCoupling:
    """One catalogue coupling: stiffness [N m/rad], relative damping psi [1], and where the
    numbers come from."""

    name: str
    stiffness: float
    relative_damping: float
    source: str


def _shipped_coupling() -> CatalogueCoupling:
    """The shipped parameter set's ``[coupling]`` (its single source: molatefi2020.toml)."""
    path = resources.files("slipmj.params.sets").joinpath("molatefi2020.toml")
    table = tomllib.loads(path.read_text(encoding="utf-8"))["coupling"]
    return CatalogueCoupling(
        name="KTR ROTEX size 19, 92 Sh-A T-PUR spider",
        stiffness=float(table["stiffness"]["value"]),
        relative_damping=float(table["relative_damping"]["value"]),
        source=table["stiffness"]["source"],
    )


ROTEX_19_92SHA = _shipped_coupling()
"""The default flexible coupling of the rig (a 0.75 kW IEC 80-frame motor), as the shipped
set states it: stiffness [N m/rad], psi [1] and their source (marked approximate there)."""


def damping_from_relative_damping(stiffness: float, psi: float, omega: float) -> float:
    """Viscous c [N m s/rad] dissipating psi of the elastic energy per cycle at ``omega``
    [rad/s]: c = psi k / (2 pi omega)."""
    return psi * stiffness / (2.0 * math.pi * omega)


@dataclass(frozen=True)
class CouplingSettings:
    """Per axle (0-based index) the coupling's stiffness [N m/rad] and damping [N m s/rad];
    None stiffness = rigid."""

    stiffness: tuple[float | None, ...]
    damping: tuple[float, ...]

    @property
    def compliant(self) -> bool:
        return any(k is not None for k in self.stiffness)


def coupling_settings(params: RigParameters) -> CouplingSettings:
    """Every axle's coupling (``axles.N.coupling_stiffness`` / ``coupling_damping`` over the
    ``[coupling]`` section's; validated by the parameter schema).

    Stiffness absent or "rigid": rigid (today's model). Damping absent: from the section's
    ``relative_damping`` psi at the coupling mode's own frequency sqrt(k / J_rotor)
    (:func:`damping_from_relative_damping`), else 0."""
    psi_entry = (params.raw.get("coupling", {}) or {}).get("relative_damping")
    psi = None if psi_entry is None else float(psi_entry["value"])
    j_rotor = params.wheel.rotor_inertia
    ks, cs = [], []
    for a in params.axles:
        k, c = a.coupling_stiffness, a.coupling_damping
        if c is None:
            c = (
                0.0
                if (k is None or psi is None)
                else (damping_from_relative_damping(k, psi, math.sqrt(k / j_rotor)))
            )
        ks.append(k)
        cs.append(float(c))
    return CouplingSettings(stiffness=tuple(ks), damping=tuple(cs))


def catalogue_overrides(
    params: RigParameters, coupling: CatalogueCoupling = ROTEX_19_92SHA
) -> dict[str, float]:
    """Parameter overrides that fit ``coupling`` to the rig: its stiffness, and the viscous
    damping equivalent to its psi at the coupling mode the rig shows in adhesion (the rotor on
    the spring against a disc held by the rail's creep: w = sqrt(k / J_rotor))."""
    k = coupling.stiffness
    w = math.sqrt(k / params.wheel.rotor_inertia)
    return {
        "coupling.stiffness": k,
        "coupling.damping": damping_from_relative_damping(k, coupling.relative_damping, w),
    }
