"""One ROS2 step of :class:`slipmj.reference.ReferencePlant` over B runs in numpy.

:func:`ros2_step` is ``ReferencePlant._ros2`` with every per-contact float an array (B, 4)
and every per-run float an array (B,): the same operations in the same order (sums of the
four contacts left to right, as the scalar code writes them), the creep law through its
``vectorized`` form (equal to its scalar call, tests/test_batch_laws.py), so each run's
numbers equal its single run's. Knows nothing of MuJoCo.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from slipmj.contact import MIN_ROLLING_SPEED
from slipmj.reference.plant import GAMMA


def _sum4(a: np.ndarray) -> np.ndarray:
    """a[:, 0] + a[:, 1] + a[:, 2] + a[:, 3], in that order (the scalar code's sums)."""
    return a[:, 0] + a[:, 1] + a[:, 2] + a[:, 3]


@dataclass
class Ros2Arrays:
    """The B runs' constants: radii r, R (B, 4) [m], wheel inertias j (B, 4) and J_eq (B,)
    [kg m^2], damping c (B,) [N m s], loads (B, 4) [N], friction mu (B, 4) (changed by
    events), the law's contact arrays, the acceptance tolerance [1] and the step h [s]."""

    r: np.ndarray
    q: np.ndarray
    j: np.ndarray
    jeq: np.ndarray
    c: np.ndarray
    loads: np.ndarray
    mu: np.ndarray
    contacts: object
    law: object
    tol: float
    h: float

    def __post_init__(self) -> None:
        h = self.h
        gh = GAMMA * h
        self.gh = gh
        self.g = gh * self.r * self.r / self.j  # h gamma r_i^2 / J_i
        self.ghr = gh * self.r
        self.hj = gh / self.jeq
        self.neg_hj = (-self.hj)[:, None]
        self.hh = 0.5 * h

    def limit_scale(self) -> np.ndarray:
        """tol x mu x N per contact, as the scalar test writes it ((tol mu) N)."""
        return self.tol * self.mu * self.loads


def ros2_step(k: Ros2Arrays, t, o, o5, fs):
    """One ROS2 step of h from (o (B, 4), o5 (B,)) with torques t (B, 4) and the law's
    state fs = (F, dF/dw, w, V) at the start (each (B, 4)). Returns (new o, new o5, fs at
    the end, linear (B,) bool: the law was linear enough over the step, see
    :data:`slipmj.reference.plant.CREEP_TOLERANCE`)."""
    f, d, w, v = fs
    r, q, j, h = k.r, k.q, k.j, k.h
    jeq, c = k.jeq, k.c
    law, loads, mus, cs = k.law.vectorized, k.loads, k.mu, k.contacts  # type: ignore[attr-defined]
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.where(np.abs(v) > MIN_ROLLING_SPEED, -w / v, 0.0)
    g = k.g
    x = np.where(d * g > -0.5, d, -0.5 / g)
    dd = 1.0 + g * x
    p = q * x * (e - 1.0)
    cc = k.ghr * p / j
    b = k.neg_hj * q * r * x
    qp = q * p
    corner = 1.0 + k.hj * (c - qp[:, 0] - qp[:, 1] - qp[:, 2] - qp[:, 3])
    uu = b / dd
    ucc = uu * cc
    den = corner - ucc[:, 0] - ucc[:, 1] - ucc[:, 2] - ucc[:, 3]
    # stage 1
    a = (t - r * f) / j
    a5 = (_sum4(q * f) - c * o5) / jeq
    ua = uu * a
    k5 = (a5 - ua[:, 0] - ua[:, 1] - ua[:, 2] - ua[:, 3]) / den
    k1 = (a - cc * k5[:, None]) / dd
    # stage 2 at y + h k1
    s5 = o5 + h * k5
    s = o + h * k1
    V = q * s5[:, None]
    W = r * s - V
    F = law(W, V, loads, mus, cs)[0]
    scale = k.limit_scale()
    lin = (np.abs(F - f - d * (W - w + e * (V - v))) <= scale).all(axis=1)
    a = (t - r * F) / j - 2.0 * k1
    a5 = (_sum4(q * F) - c * s5) / jeq - 2.0 * k5
    ua = uu * a
    l5 = (a5 - ua[:, 0] - ua[:, 1] - ua[:, 2] - ua[:, 3]) / den
    hh = k.hh
    n5 = o5 + hh * (3.0 * k5 + l5)
    n = o + hh * (3.0 * k1 + (a - cc * l5[:, None]) / dd)
    # the law at the end (the next step's start)
    V = q * n5[:, None]
    W = r * n - V
    F, D = law(W, V, loads, mus, cs)
    lin &= (np.abs(F - f - d * (W - w + e * (V - v))) <= scale).all(axis=1)
    return n, n5, (F, D, W, V), lin


def contact_row(contacts, b: int):
    """Run b's contact arrays (fields that are one float stay one float)."""
    from slipmj.contact.laws import ContactArrays

    def pick(x):
        return x[b] if isinstance(x, np.ndarray) else x

    c = contacts
    return ContactArrays(pick(c.creep_coefficient), pick(c.reference_load), pick(c.load_exponent))
