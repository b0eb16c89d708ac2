"""Per-axle parameter keys beyond the common ones' overrides: the couplings' (optional common
keys) and the discs' runout (per axle only), and the old ``[runout]`` section they replace."""

from __future__ import annotations

import warnings

from slipmj.params.schema import (
    AXLE_COMMON_OPTIONAL,
    AXLE_KEYS,
    AXLE_ONLY,
    N_AXLES,
    SECTIONS,
    Field,
)

PER_AXLE_ALL = sorted([*AXLE_KEYS, *AXLE_COMMON_OPTIONAL, *AXLE_ONLY])
"""Every key an ``[axles.N]`` table may hold."""


def axle_field(name: str) -> Field:
    """The schema field of a per-axle key (its common key's, or its own)."""
    if name in AXLE_ONLY:
        return AXLE_ONLY[name]
    sec, common = {**AXLE_KEYS, **AXLE_COMMON_OPTIONAL}[name]
    return SECTIONS[sec][common]


_LEGACY_RUNOUT = {
    "wheel_runout": "wheel",
    "wheel_runout_phase": "wheel_phase",
    "rail_runout": "rail",
    "rail_runout_phase": "rail_phase",
}
"""The per-axle runout keys and the old [runout] section's list each replaces."""


def legacy_runout(section: dict, provenance: dict, path) -> dict[str, list]:
    """Per runout key, four (value in the file's unit, provenance or None) from the old
    ``[runout]`` section (0 where absent); a FutureWarning names the keys that replace it."""
    out: dict[str, list] = {}
    used = [k for k, val in section.items() if val is not None]
    if used:
        warnings.warn(
            f"{path or 'parameters'}: [runout] is read for one more release; use"
            " axles.N.wheel_runout, axles.N.rail_runout [m] and their *_phase [deg] instead",
            FutureWarning,
            stacklevel=4,
        )
    for name, old in _LEGACY_RUNOUT.items():
        vals = section.get(old)
        prov = provenance.get(f"runout.{old}")
        out[name] = [(0.0, None)] * N_AXLES if vals is None else [(float(x), prov) for x in vals]
    return out
