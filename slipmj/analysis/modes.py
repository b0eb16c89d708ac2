"""Modes of a sampled system from the Jacobian of its one-step map (no MuJoCo import).

A simulator that advances a state x [SI units of each coordinate] by one fixed step h [s],
x_{k+1} = Phi(x_k), linearises about x0 as dx_{k+1} = A dx_k, A = dPhi/dx at x0 (central
differences here, so that everything in the step — the creep law's slope and its implicit
solve included — is in A). Each eigenvalue lambda of A maps to a continuous-time eigenvalue
s = ln(lambda) / h (exact for a linear system stepped exactly; for Euler-type steps it is the
discrete system's own behaviour, which is what a simulation shows). From s:

    natural frequency  w_n = |s|          [rad/s]
    damping ratio      zeta = -Re(s)/|s|  [1]   (< 0: the mode grows)
    frequency          f = |Im(s)|/(2 pi) [Hz]  (the damped oscillation a run shows)

A mode's shape is its eigenvector, reported per named coordinate as the magnitude relative
to the largest (the velocity part of the state is used when ``shape_slice`` says so).
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

StepMap = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Mode:
    """One mode of the linearised system."""

    frequency_hz: float
    """Damped frequency |Im s| / 2 pi [Hz]; 0 for a real (non-oscillating) mode."""
    damping_ratio: float
    """-Re(s) / |s| [1]; negative when the mode grows."""
    natural_frequency_hz: float
    """|s| / 2 pi [Hz]."""
    eigenvalue: complex
    """s [1/s], continuous time."""
    shape: dict[str, float] = field(default_factory=dict)
    """Relative amplitude (0-1) of each named coordinate in the mode."""

    @property
    def growth_rate(self) -> float:
        """Re(s) [1/s]: > 0 grows, < 0 decays."""
        return self.eigenvalue.real

    def moving(self, threshold: float = 0.1) -> list[str]:
        """The coordinates whose relative amplitude is at least ``threshold``."""
        return [k for k, v in self.shape.items() if v >= threshold]

    def to_dict(self) -> dict:
        """For summary.json: frequency_hz, damping_ratio, shape (the coordinates that move)."""
        return {
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "natural_frequency_hz": self.natural_frequency_hz,
            "growth_rate": self.growth_rate,
            "shape": self.moving(),
            "amplitudes": {k: round(v, 4) for k, v in self.shape.items()},
        }


def jacobian_fd(step: StepMap, x0: np.ndarray, scale: np.ndarray | float = 1.0) -> np.ndarray:
    """dPhi/dx at ``x0`` by central differences; perturbation 1e-6 * max(|x0_j|, scale_j).

    The relative perturbation keeps truncation and round-off balanced for O(1)-O(1e3)
    coordinates; ``scale`` [units of x] floors it for coordinates near 0."""
    x0 = np.asarray(x0, dtype=float)
    scale = np.broadcast_to(np.asarray(scale, dtype=float), x0.shape)
    n = x0.size
    a = np.empty((n, n))
    for j in range(n):
        eps = 1e-6 * max(abs(x0[j]), scale[j])
        xp = x0.copy()
        xm = x0.copy()
        xp[j] += eps
        xm[j] -= eps
        a[:, j] = (np.asarray(step(xp)) - np.asarray(step(xm))) / (2.0 * eps)
    return a


def modes_of_step_map(
    a: np.ndarray,
    dt: float,
    names: Sequence[str],
    *,
    shape_slice: slice | None = None,
    oscillatory_only: bool = True,
    min_frequency_hz: float = 1e-3,
    max_fraction_of_nyquist: float = 0.8,
) -> list[Mode]:
    """Modes of the discrete map ``a`` stepped every ``dt`` [s], least damped first.

    ``names`` label the coordinates the shape reports (len = the slice's length);
    ``shape_slice`` picks them from the eigenvector (e.g. the velocities); with
    ``oscillatory_only`` only complex pairs with a frequency above ``min_frequency_hz`` are
    returned, one per pair, below ``max_fraction_of_nyquist`` of 1/(2 dt): an eigenvalue near
    the negative real axis is the step's own artefact (e.g. a stiff state the implicit solve
    nearly forgets), not a vibration the sampled system can show."""
    lam, vec = np.linalg.eig(np.asarray(a, dtype=float))
    sl = shape_slice if shape_slice is not None else slice(0, len(names))
    out: list[Mode] = []
    for k, lk in enumerate(lam):
        if abs(lk) < 1e-300:
            continue  # a state the step forgets entirely: no continuous mode
        s = cmath.log(complex(lk)) / dt
        f = abs(s.imag) / (2.0 * math.pi)
        if oscillatory_only and (s.imag <= 0.0 or f < min_frequency_hz):
            continue  # one of each conjugate pair; real modes left out
        if f > max_fraction_of_nyquist * 0.5 / dt:
            continue  # at the step's Nyquist frequency: an artefact of the step
        wn = abs(s)
        zeta = -s.real / wn if wn > 0 else 0.0
        part = np.abs(vec[sl, k])
        peak = part.max() if part.size else 0.0
        shape = {n: float(v / peak) if peak > 0 else 0.0 for n, v in zip(names, part, strict=True)}
        out.append(Mode(f, zeta, wn / (2.0 * math.pi), complex(s), shape))
    out.sort(key=lambda m: m.damping_ratio)
    return out
