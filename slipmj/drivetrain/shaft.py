"""Torsion of the large discs' shaft (no MuJoCo import): segment stiffness and its modes.

Between neighbouring large discs the shaft body is a solid steel cylinder of the set's
diameter d: k_j = G J_p / L_j, J_p = pi d^4 / 32, G = E / (2 (1 + nu)), L_j the spacing of the
set's disc positions. With each disc's polar inertia (the set's: 1/2 (W/g) R^2, plus a quarter
of the shaft's) the free-free chain's natural frequencies follow from K v = w^2 M v.

``shaft.torsion = "elastic"`` makes the compliant rig model it (slipmj.engine.compliant):
each segment a spring k_j with the viscous damper c_j = eta k_j / w_1 equivalent to the
material loss factor ``shaft.loss_factor`` eta at the chain's lowest mode w_1 (hysteretic
damping dissipates pi eta k x^2 per cycle, a damper pi c w x^2). The lowest mode is ~1.2 kHz
and the twist under the motors' torque ~1e-7 rad: "rigid" (the default) is the paper's one
body, and what every shipped result uses (docs/compliant-rig.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slipmj.params import RigParameters

MATERIAL_LOSS_FACTOR = 1e-3
"""eta [1] when the set gives no ``shaft.loss_factor`` (the shipped set states its own)."""


@dataclass(frozen=True)
class ShaftSettings:
    """Elastic shaft: segment stiffnesses [N m/rad] and dampers [N m s/rad] between nodes
    j and j+1, and the lowest free-free mode they were matched at [Hz]."""

    stiffness: tuple[float, ...]
    damping: tuple[float, ...]
    lowest_mode_hz: float


def shaft_torsion(params: RigParameters) -> str:
    """'rigid' (absent key) or 'elastic'."""
    return params.shaft.torsion or "rigid"


def shaft_settings(params: RigParameters, inertias) -> ShaftSettings:
    """The elastic shaft's springs and dampers for node ``inertias`` [kg m^2] (the compiled
    rig's, slipmj.mjcf.compliance.node_inertias)."""
    k = segment_stiffnesses(params)
    eta = params.shaft.loss_factor
    eta = MATERIAL_LOSS_FACTOR if eta is None else eta
    f1 = float(chain_frequencies(inertias, k)[1])
    w1 = 2.0 * math.pi * f1
    return ShaftSettings(tuple(k), tuple(eta * kj / w1 for kj in k), f1)


def segment_stiffnesses(params: RigParameters) -> list[float]:
    """G J_p / L [N m/rad] of the three shaft segments between the four discs."""
    mat, sh = params.material, params.shaft
    g = mat.young_modulus / (2.0 * (1.0 + mat.poisson_ratio))
    jp = math.pi * sh.diameter**4 / 32.0
    pos = sorted(sh.disc_positions)
    return [g * jp / (b - a) for a, b in zip(pos[:-1], pos[1:], strict=True)]


def disc_inertias(params: RigParameters) -> list[float]:
    """Each large disc's polar inertia with a quarter of the shaft body's [kg m^2]."""
    g = params.material.gravity
    shaft = 0.5 * (params.shaft.weight / g) * (params.shaft.diameter / 2.0) ** 2 / 4.0
    return [0.5 * (params.rail.weight / g) * a.rail_radius**2 + shaft for a in params.axles]


def chain_frequencies(inertias, stiffnesses) -> np.ndarray:
    """Natural frequencies [Hz] of a free-free torsional chain (the rigid-body 0 included),
    ascending: K v = w^2 M v, K tridiagonal from the springs between neighbours."""
    n = len(inertias)
    k = np.zeros((n, n))
    for j, s in enumerate(stiffnesses):
        k[j, j] += s
        k[j + 1, j + 1] += s
        k[j, j + 1] -= s
        k[j + 1, j] -= s
    m_inv_sqrt = np.diag(1.0 / np.sqrt(np.asarray(inertias, dtype=float)))
    w2 = np.linalg.eigvalsh(m_inv_sqrt @ k @ m_inv_sqrt)
    return np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * math.pi)
