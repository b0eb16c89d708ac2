"""Creep-force laws behind one interface: the seam the 3D rig and the reference model call.

A creep law is any callable

    law(slip_velocity, rolling_speed, normal_load, friction, contact) -> (force, dforce_dslip)

with slip_velocity w = r*omega_wheel - R*omega_rail [m/s] (wheel surface minus rail surface),
rolling_speed V [m/s] (the paper's eq 45 divides by the rail surface speed R*omega_rail),
normal_load N [N], friction mu [1], contact a :class:`ContactCoefficients`. It returns the
longitudinal force F [N] that the wheel transmits to the rail (same sign as w: the wheel gets
-F at its radius, the rail +F) and dF/dw at fixed V [N s/m], which the rig needs to integrate
the stiff law implicitly (engine-notes.md). Creepage is xi = w / V.

Shipped laws: :class:`SheLaw` (the paper's: Kalker linear creep scaled by (N/N0)^(2/3) with
Shen-Hedrick-Elkins saturation, eqs 47-50, made odd in creepage) and :class:`PolachLaw`
(Polach 2005, with the falling branch from slip-velocity-dependent friction). A user's own law
is any plain callable with the signature above (see :func:`resolve_creep_law`).
"""

from __future__ import annotations

import importlib
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from slipmj.errors import InputError

MIN_ROLLING_SPEED = 0.01
"""Floor on |V| [m/s] so that creepage stays finite at standstill (the rig starts at 0.3 m/s)."""


def creepage(slip_velocity: float, rolling_speed: float) -> float:
    """xi = w / V [1], with |V| floored at :data:`MIN_ROLLING_SPEED` (eq 45)."""
    v = abs(rolling_speed)
    return slip_velocity / (v if v > MIN_ROLLING_SPEED else MIN_ROLLING_SPEED)


@dataclass(frozen=True, slots=True)
class ContactCoefficients:
    """What a creep law needs to know about one contact.

    creep_coefficient: K = a*b*G*C11 at the reference load [N] (eq 48);
    reference_load: N0 [N]; load_exponent: f11 = K*(N/N0)^exponent (2/3 in eq 47) [1];
    semi_axis_a, semi_axis_b: Hertz semi-axes at N0 [m]; c11: Kalker's coefficient [1];
    shear_modulus: G [Pa].
    """

    creep_coefficient: float
    reference_load: float
    load_exponent: float = 2.0 / 3.0
    semi_axis_a: float = math.nan
    semi_axis_b: float = math.nan
    c11: float = math.nan
    shear_modulus: float = math.nan

    def creep_coefficient_at(self, normal_load: float) -> float:
        """f11 = K (N/N0)^exponent [N] (eq 47)."""
        return self.creep_coefficient * (normal_load / self.reference_load) ** self.load_exponent


class CreepLaw(Protocol):
    """The creep-law seam (see the module docstring)."""

    def __call__(
        self,
        slip_velocity: float,
        rolling_speed: float,
        normal_load: float,
        friction: float,
        contact: ContactCoefficients,
    ) -> tuple[float, float]: ...


@dataclass(frozen=True)
class SheLaw:
    """The paper's law: linear Kalker creep with Shen-Hedrick-Elkins saturation (eqs 47-50).

    F_lin = K (N/N0)^(2/3) xi, u = |F_lin| / (mu N);
    F = sign(xi) mu N (u - u^2/3 + u^3/27) for u <= 3, sign(xi) mu N beyond.
    dF/dw = K (N/N0)^(2/3) (1 - u/3)^2 / V for u < 3, 0 beyond.
    The paper's eq 49 has no sign handling; this law is odd in creepage. No falling branch:
    a sliding wheel still transmits mu N.

    min_rolling_speed [m/s]: |V| is floored here so that creepage stays finite at standstill.
    """

    min_rolling_speed: float = MIN_ROLLING_SPEED
    name: str = "she"

    def __call__(
        self,
        slip_velocity: float,
        rolling_speed: float,
        normal_load: float,
        friction: float,
        contact: ContactCoefficients,
    ) -> tuple[float, float]:
        v = abs(rolling_speed)
        if v < self.min_rolling_speed:
            v = self.min_rolling_speed
        # = contact.creep_coefficient_at(N), inlined: a method call here costs ~5 % of a rig step
        k = contact.creep_coefficient * (normal_load / contact.reference_load) ** (
            contact.load_exponent
        )
        limit = friction * normal_load
        if limit <= 0.0:
            return 0.0, 0.0
        xi = slip_velocity / v
        u = k * abs(xi) / limit
        if u >= 3.0:
            return math.copysign(limit, xi), 0.0
        force = limit * u * (1.0 - u / 3.0 + u * u / 27.0)
        g = 1.0 - u / 3.0
        return math.copysign(force, xi), k * g * g / v

    def vectorized(self, slip_velocity, rolling_speed, normal_load, friction, contact):
        """The same law over numpy arrays (broadcast together): ``contact`` holds arrays
        ``creep_coefficient``, ``reference_load``, ``load_exponent`` (see
        :func:`contact_arrays`). Returns (F, dF/dw) arrays; the same operations in the same
        order as the scalar call, so the values agree with it to round-off (tests)."""
        # Written for a batch's per-step calls (~25 us at B x 4 = 400): broadcast and mask only
        # where needed; 1 - u/3 + u^2/27 is g + u^2/27 (the same additions, left to right).
        w = np.asarray(slip_velocity, float)
        v = np.abs(rolling_speed)
        if w.shape != v.shape:
            w, v = np.broadcast_arrays(w, v)
        v = np.where(v < self.min_rolling_speed, self.min_rolling_speed, v)
        n = np.asarray(normal_load, float)
        k = contact.creep_coefficient * _libm(
            pow, n / contact.reference_load, contact.load_exponent
        )
        limit = friction * n
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = w / v
            u = k * np.abs(xi) / limit
            g = 1.0 - u / 3.0
            force = limit * u * (g + u * u / 27.0)
            slope = k * g * g / v
        saturated = u >= 3.0
        if saturated.any():
            force = np.where(saturated, limit, force)
            slope = np.where(saturated, 0.0, slope)
        force = np.copysign(force, xi)
        live = limit > 0.0
        if np.ndim(force) and np.shape(live) == np.shape(force) and live.all():
            return force, slope  # (0-d inputs: the arrays np.where gives, as before)
        return np.where(live, force, 0.0), np.where(live, slope, 0.0)


@dataclass(frozen=True)
class PolachLaw:
    """Polach (2005) adhesion law with slip-velocity-dependent friction (a falling branch).

    F = (2 Q mu / pi) [k_A eps / (1 + (k_A eps)^2) + arctan(k_S eps)],
    eps = pi K s / (4 Q mu) (K = G a b c11 = the contact's creep coefficient at Q),
    mu = mu0 [(1 - A) exp(-B |w|) + A], w the slip velocity [m/s], s = w / V.
    Q is the normal load [N]. mu0 is the preset's value, or the contact's friction when None.
    Slope at zero creepage: K (k_A + k_S) / 2.

    Reference: O. Polach, Creep forces in simulations of traction vehicles running on adhesion
    limit, Wear 258 (2005) 992-1000 (eqs 14-17 and Table 2's parameter sets).
    """

    k_a: float = 1.0
    k_s: float = 0.4
    a_ratio: float = 0.4
    b_decay: float = 0.6  # [s/m]
    mu0: float | None = None
    min_rolling_speed: float = MIN_ROLLING_SPEED
    name: str = "polach"

    def friction_at(self, slip_speed: float, friction: float) -> tuple[float, float]:
        """mu(w) and d mu / d|w| [s/m] at slip speed |w| [m/s]."""
        mu0 = friction if self.mu0 is None else self.mu0
        e = math.exp(-self.b_decay * abs(slip_speed))
        return mu0 * ((1.0 - self.a_ratio) * e + self.a_ratio), -mu0 * (
            1.0 - self.a_ratio
        ) * self.b_decay * e

    def __call__(
        self,
        slip_velocity: float,
        rolling_speed: float,
        normal_load: float,
        friction: float,
        contact: ContactCoefficients,
    ) -> tuple[float, float]:
        v = abs(rolling_speed)
        if v < self.min_rolling_speed:
            v = self.min_rolling_speed
        q = normal_load
        # = contact.creep_coefficient_at(N), inlined: a method call here costs ~5 % of a rig step
        k = contact.creep_coefficient * (q / contact.reference_load) ** contact.load_exponent
        mu, dmu_dabs = self.friction_at(slip_velocity, friction)
        if mu <= 0.0 or q <= 0.0:
            return 0.0, 0.0
        # d mu/dw = d mu/d|w| * sign(w); mu has a kink at w = 0 (one-sided slopes, mean 0).
        dmu = dmu_dabs if slip_velocity > 0.0 else (-dmu_dabs if slip_velocity < 0.0 else 0.0)
        eps = math.pi * k * slip_velocity / (4.0 * q * mu * v)
        ka, ks = self.k_a, self.k_s
        kae = ka * eps
        f = kae / (1.0 + kae * kae) + math.atan(ks * eps)
        df = ka * (1.0 - kae * kae) / (1.0 + kae * kae) ** 2 + ks / (1.0 + (ks * eps) ** 2)
        scale = 2.0 * q / math.pi
        force = scale * mu * f
        deps = math.pi * k / (4.0 * q * mu * v) - eps * dmu / mu
        return force, scale * (dmu * f + mu * df * deps)

    def vectorized(self, slip_velocity, rolling_speed, normal_load, friction, contact):
        """The same law over numpy arrays; see :meth:`SheLaw.vectorized`."""
        w, v = np.broadcast_arrays(np.asarray(slip_velocity, float), np.abs(rolling_speed))
        v = np.where(v < self.min_rolling_speed, self.min_rolling_speed, v)
        q = np.asarray(normal_load, float)
        k = contact.creep_coefficient * _libm(
            pow, q / contact.reference_load, contact.load_exponent
        )
        mu0 = friction if self.mu0 is None else self.mu0
        e = _libm(math.exp, -self.b_decay * np.abs(w))
        mu = mu0 * ((1.0 - self.a_ratio) * e + self.a_ratio)
        dmu_dabs = -mu0 * (1.0 - self.a_ratio) * self.b_decay * e
        dmu = np.where(w > 0.0, dmu_dabs, np.where(w < 0.0, -dmu_dabs, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            eps = math.pi * k * w / (4.0 * q * mu * v)
            ka, ks = self.k_a, self.k_s
            kae = ka * eps
            f = kae / (1.0 + kae * kae) + _libm(math.atan, ks * eps)
            # x ** 2 as the scalar law computes it: libm's pow, not numpy's x * x
            df = ka * (1.0 - kae * kae) / _libm(pow, 1.0 + kae * kae, 2.0) + ks / (
                1.0 + _libm(pow, ks * eps, 2.0)
            )
            scale = 2.0 * q / math.pi
            force = scale * mu * f
            deps = math.pi * k / (4.0 * q * mu * v) - eps * dmu / mu
            slope = scale * (dmu * f + mu * df * deps)
        live = (mu > 0.0) & (q > 0.0)
        return np.where(live, force, 0.0), np.where(live, slope, 0.0)


def _libm(fn, x, *more) -> np.ndarray:
    """fn element-wise through the C library, as the scalar laws call it: numpy's SIMD
    pow/exp/arctan differ from libm by an ulp in ~5 % of values (which would make a batch
    differ from its single runs); ~50 ns an element."""
    x = np.asarray(x, float)
    if x.size > 1 and all(np.ndim(a) == 0 for a in more):
        # one value everywhere (a reference batch's loads): one call; x0 != 0 so that equal
        # values have equal bits (no signed zeros)
        x0 = float(x.flat[0])
        if x0 != 0.0 and bool((x == x0).all()):
            return np.full(x.shape, fn(x0, *(float(a) for a in more)))
    args = [
        itertools.repeat(float(a))
        if np.ndim(a) == 0
        else np.broadcast_to(np.asarray(a, float), x.shape).ravel().tolist()
        for a in more
    ]
    out = np.fromiter(map(fn, x.ravel().tolist(), *args), float, count=x.size)
    return out.reshape(x.shape)


@dataclass(frozen=True)
class ContactArrays:
    """:class:`ContactCoefficients`' fields a vectorised law reads, as arrays [N], [N], [1]."""

    creep_coefficient: np.ndarray
    reference_load: np.ndarray
    load_exponent: np.ndarray


def contact_arrays(contacts) -> ContactArrays:
    """Stack contacts (any nesting, e.g. B x 4) into :class:`ContactArrays` of that shape; a
    field equal at every contact is kept as one float (cheaper to broadcast)."""
    if isinstance(contacts, ContactCoefficients):
        contacts = [contacts]
    flat = np.asarray(contacts, dtype=object)
    items = flat.ravel().tolist()

    def field(name: str) -> np.ndarray | float:
        values = [float(getattr(c, name)) for c in items]
        if all(v == values[0] for v in values):
            return values[0]
        return np.array(values).reshape(flat.shape)

    return ContactArrays(
        field("creep_coefficient"), field("reference_load"), field("load_exponent")
    )


# Polach (2005) Table 2, 'dry' and 'wet' columns (docs/model-notes.md: wet k_S is 0.10, not
# the 0.075 slipmj shipped before)
POLACH_DRY = PolachLaw(k_a=1.00, k_s=0.40, a_ratio=0.40, b_decay=0.60, mu0=0.55, name="polach-dry")
POLACH_WET = PolachLaw(k_a=0.30, k_s=0.10, a_ratio=0.40, b_decay=0.20, mu0=0.30, name="polach-wet")
# Low adhesion / leaf film: INFERRED, not a published fit (none was found for Polach's law on
# leaf-contaminated rail). mu0 0.05: the top of the 'exceptionally low' band (< 0.05) that
# leaf films give (D. Fulford, Review of low adhesion research, RSSB T354, 2004, as the
# leaf-patch scenario cites it). Shape: the wet column's
# A and B, with k_A and k_S halved again from wet (dry -> wet reduces them by 3.3x and 4x: a
# thicker, softer interfacial layer lowers the initial slope further), so the law's initial
# slope K (k_A + k_S) / 2 is 0.10 K, against 0.70 K dry and 0.20 K wet.
POLACH_LEAF = PolachLaw(
    k_a=0.15, k_s=0.05, a_ratio=0.40, b_decay=0.20, mu0=0.05, name="polach-leaf"
)

CREEP_LAWS: dict[str, CreepLaw] = {
    "she": SheLaw(),
    "polach": PolachLaw(),
    "polach-dry": POLACH_DRY,
    "polach-wet": POLACH_WET,
    "polach-leaf": POLACH_LEAF,
}
"""Shipped laws by name. 'polach' takes mu0 from each axle's friction with the dry shape
parameters; 'polach-dry' and 'polach-wet' carry Polach's mu0 (0.55 and 0.30), which then
replaces the axle's friction; 'polach-leaf' (inferred, see above) carries 0.05."""


def resolve_creep_law(spec: str | Callable, where: str = "--creep-law") -> CreepLaw:
    """A shipped law by name, ``module:attribute`` naming a user's callable, or a callable."""
    if callable(spec):
        return spec  # type: ignore[return-value]
    text = str(spec)
    if text in CREEP_LAWS:
        return CREEP_LAWS[text]
    if ":" in text:
        module_name, _, attr = text.partition(":")
        try:
            obj = getattr(importlib.import_module(module_name), attr)
        except (ImportError, AttributeError) as exc:
            raise InputError(
                where, "creep_law", text, f"an importable module:callable ({exc})"
            ) from None
        if not callable(obj):
            raise InputError(where, "creep_law", text, "a callable")
        _probe(obj, where, text)
        return obj
    raise InputError(
        where, "creep_law", text, "one of " + ", ".join(CREEP_LAWS) + " or module:callable"
    )


def _probe(law: Callable, where: str, text: str) -> None:
    """Call a user's law once on a typical contact; it must return two finite numbers."""
    contact = ContactCoefficients(creep_coefficient=2.9e5, reference_load=416.7)
    allowed = "a creep law: law(w, V, N, mu, contact) -> (force [N], dforce/dw [N s/m])"
    try:
        out = law(1e-3, 3.6, 416.7, 0.3, contact)
        f, d = out
        ok = math.isfinite(float(f)) and math.isfinite(float(d))
    except Exception as exc:  # a user's code: any failure is an input error
        raise InputError(
            where, "creep_law", text, f"{allowed}; calling it raised {exc!r}"
        ) from None
    if not ok:
        raise InputError(where, "creep_law", text, f"{allowed} returning finite numbers")


def effective_friction(law: Callable, friction: float) -> float:
    """The friction coefficient a law really uses at a contact whose set value is
    ``friction``: a law with a ``mu0`` attribute that is not None (Polach's dry and wet
    presets) replaces it; a user's law may define ``mu0`` the same way [1]."""
    mu0 = getattr(law, "mu0", None)
    return friction if mu0 is None else float(mu0)


def law_name(law: Callable) -> str:
    """A printable name for a law (shipped name, else module:qualname)."""
    name = getattr(law, "name", None)
    if isinstance(name, str):
        return name
    mod = getattr(law, "__module__", "?")
    return f"{mod}:{getattr(law, '__qualname__', type(law).__qualname__)}"
