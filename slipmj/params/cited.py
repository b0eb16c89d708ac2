"""Cited values ``{value = ..., unit = "...", source = "..."}``: the one validator of the form
(parameter sets and design_calcs' design inputs both use it), and the listing of a set.

Every problem raises :class:`slipmj.errors.InputError` naming the file, the key, the value and
what is allowed.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from slipmj.errors import InputError
from slipmj.params.model import Provenance, RigParameters

PARTS = ("value", "unit", "source")
"""The three keys of a cited value, and no other."""
SOURCE_HINT = "a non-empty text: the paper's table/section/equation, or 'inferred: how'"


def cited_entry(entry: Any, unit: str, where: str, key: str) -> tuple[Any, Provenance]:
    """Check the form of one cited value and its unit; returns (the raw value, provenance).
    The value itself (a number, a list, a choice) is checked by the caller's schema."""
    if not isinstance(entry, dict):
        raise InputError(
            where, key, entry, "an inline table {value = ..., unit = ..., source = ...}"
        )
    for part in entry:
        if part not in PARTS:
            raise InputError(where, f"{key}.{part}", entry[part], "only value, unit and source")
    for part in PARTS:
        if part not in entry:
            raise InputError(
                where, f"{key}.{part}", None, "every value needs value, unit and source"
            )
    if entry["unit"] != unit:
        raise InputError(where, f"{key}.unit", entry["unit"], f'"{unit}"')
    source = entry["source"]
    if not isinstance(source, str) or not source.strip():
        raise InputError(where, f"{key}.source", source, SOURCE_HINT)
    return entry["value"], Provenance(unit=unit, source=source)


def _text(value: Any) -> str:
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def parameter_values(p: RigParameters) -> Iterator[tuple[str, str, Provenance]]:
    """(key, value as text in the file's unit, provenance) for every value of a set, the
    derived ones (per-axle inertias, J_eq) included, in the set's order."""
    for key, prov in p.provenance.items():
        parts = key.split(".")
        if key == "rail_inertia":
            value: Any = p.rail_inertia
        elif parts[0] == "axles":
            value = getattr(p.axles[int(parts[1]) - 1], parts[2])
            if parts[2].endswith("_phase"):  # held in rad, listed in the file's degrees
                value = math.degrees(value)
            elif parts[2] == "coupling_stiffness" and value is None:
                value = "rigid"
        else:
            value = p.raw[parts[0]][parts[1]]["value"]  # as written: the file's unit
        yield key, _text(value), prov
