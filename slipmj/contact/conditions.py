"""Rail conditions as creep-law shapes: contamination changes the law's shape, not only mu.

Polach's law (:class:`~slipmj.contact.laws.PolachLaw`) describes a contact's condition by
its reduction factors k_A, k_S (the initial slope of the creep curve, lowered by an
interfacial layer), the falling branch's A and B and the friction mu0. A condition names one
of the presets (:data:`CONDITIONS`):

- ``dry``: Polach (2005), Wear 258, 992-1000, Table 2 'dry' (k_A 1.00, k_S 0.40, A 0.40,
  B 0.60 s/m, mu0 0.55);
- ``wet``: the same table's 'wet' (k_A 0.30, k_S 0.10, A 0.40, B 0.20 s/m, mu0 0.30);
- ``leaf``: INFERRED (no published fit of Polach's law to leaf films was found): the wet
  A, B with k_A, k_S halved again (0.15, 0.05), mu0 0.05 (the 'exceptionally low' band of
  RSSB T354, Fulford 2004); see ``POLACH_LEAF`` in :mod:`slipmj.contact.laws`.

:func:`condition_law` applies a condition to a run's law: the shape parameters become the
preset's; the friction stays the axle's (``polach``, mu0 None: a scenario's friction events
still set mu) unless the run's law carries its own mu0 (``polach-dry``, ``polach-wet``),
which then becomes the preset's. A law without a shape (SHE, a user's law) has no
conditions. :func:`blend` makes the intermediate laws of a ramp (parameters linear in the
ramp's fraction). :class:`AxleLaws` lets a plant use a different law on each axle (its
``set_law(axle, law)`` hook) without touching its step loop: the plants call the law with
each axle's own contact object, by which it dispatches.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from slipmj.contact.laws import POLACH_DRY, POLACH_LEAF, POLACH_WET, PolachLaw

CONDITIONS: dict[str, PolachLaw] = {"dry": POLACH_DRY, "wet": POLACH_WET, "leaf": POLACH_LEAF}
"""Condition name -> the Polach preset whose shape (and, for a preset law, mu0) it gives."""
CONDITION_NAMES = tuple(CONDITIONS)


def has_conditions(law: Callable) -> bool:
    """Whether a condition can change this law's shape (Polach's law and its presets)."""
    return isinstance(law, PolachLaw)


def condition_law(base: PolachLaw, condition: str) -> PolachLaw:
    """``base`` with the shape of ``condition``'s preset; mu0 as described in the module
    docstring. Named ``<base name>:<condition>``."""
    p = CONDITIONS[condition]
    return replace(
        base,
        k_a=p.k_a,
        k_s=p.k_s,
        a_ratio=p.a_ratio,
        b_decay=p.b_decay,
        mu0=None if base.mu0 is None else p.mu0,
        name=f"{base.name.split(':')[0]}:{condition}",
    )


def blend(a: PolachLaw, b: PolachLaw, fraction: float) -> PolachLaw:
    """The law ``fraction`` [0, 1] of the way from ``a`` to ``b`` (each parameter linear; a
    ramp's intermediate step). mu0 blends when both carry one, else stays ``b``'s."""
    f = float(fraction)
    if f >= 1.0:
        return b

    def mix(x: float, y: float) -> float:
        return x + (y - x) * f

    mu0 = b.mu0 if a.mu0 is None or b.mu0 is None else mix(a.mu0, b.mu0)
    return replace(
        b,
        k_a=mix(a.k_a, b.k_a),
        k_s=mix(a.k_s, b.k_s),
        a_ratio=mix(a.a_ratio, b.a_ratio),
        b_decay=mix(a.b_decay, b.b_decay),
        mu0=mu0,
        name=f"{b.name} ({f:.0%})",
    )


class AxleLaws:
    """One creep law per axle behind the one-law seam: called with axle i's contact object
    (the plant's ``contacts[i]``), it evaluates axle i's law. A law call through it costs
    1.2x a plain Polach call (measured under load: 4.1 -> 5.0 us), so a plant switches to it
    only when a condition event asks (:func:`with_axle_law`), and back to a plain law when
    every axle's law is equal again.
    """

    name = "per-axle"
    mu0 = None

    def __init__(self, laws: Sequence[Callable], contacts: Sequence[object]) -> None:
        self.laws = tuple(laws)
        self.contacts = tuple(contacts)
        self._by_contact = {id(c): law for c, law in zip(contacts, laws, strict=True)}

    def __call__(self, slip_velocity, rolling_speed, normal_load, friction, contact):
        return self._by_contact[id(contact)](
            slip_velocity, rolling_speed, normal_load, friction, contact
        )


def with_axle_law(current: Callable, contacts: Sequence[object], axle: int, law: Callable):
    """The law a plant uses after axle ``axle`` (1-based) switches to ``law``: the plain law
    when every axle then has the same one, else an :class:`AxleLaws` over ``contacts`` (the
    plant's per-axle contact objects, which must be distinct objects)."""
    if len({id(c) for c in contacts}) != len(contacts):
        raise ValueError("per-axle laws need one distinct contact object per axle")
    laws = list(current.laws) if isinstance(current, AxleLaws) else [current] * len(contacts)
    laws[axle - 1] = law
    if all(x is laws[0] or x == laws[0] for x in laws):
        return laws[0]
    return AxleLaws(laws, contacts)
