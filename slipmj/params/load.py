"""Load, override and validate a parameter-set TOML file into :class:`RigParameters`.

A parameter file has a ``[set]`` table (name, title, version, references) and one table per
section of :data:`slipmj.params.schema.SECTIONS`. Every value is an inline table
``{value = ..., unit = "...", source = "..."}``; the unit must be the schema's unit and the
source says where the number comes from (a table or equation of the paper, or ``inferred: how``).
Per-axle overrides go in ``[axles.N]`` tables (N = 1..4) with the keys of
:data:`slipmj.params.schema.AXLE_KEYS`.

Every problem raises :class:`slipmj.errors.InputError` naming the file, the key, the value and
what is allowed.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from slipmj.errors import InputError
from slipmj.params.axle_keys import PER_AXLE_ALL, axle_field, legacy_runout
from slipmj.params.cited import cited_entry
from slipmj.params.derive import check_geometry, rail_inertia_from_weights, wheel_disc_inertia
from slipmj.params.model import (
    Axle,
    Contact,
    Layout,
    Material,
    Motor,
    PowerScrew,
    Provenance,
    Rail,
    RigParameters,
    Shaft,
    Wheel,
)
from slipmj.params.schema import (
    AXLE_COMMON_OPTIONAL,
    AXLE_KEYS,
    AXLE_ONLY,
    META_KEYS,
    N_AXLES,
    RIGID,
    SECTIONS,
    Field,
)
from slipmj.params.tomlfile import read_toml

_SETS_PACKAGE = "slipmj.params.sets"


def shipped_names(package: str) -> list[str]:
    """Names (file stems) of the TOML files shipped in ``package``."""
    folder = resources.files(package)
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def shipped_or_path(name_or_path: str | Path, package: str, option: str, what: str) -> Path:
    """A shipped name in ``package`` or a path to a TOML file; errors name ``option`` and list
    the shipped names. ``what`` says what the file holds (for the message)."""
    text = str(name_or_path)
    if text.endswith(".toml") or "/" in text or "\\" in text:
        path = Path(text)
        if not path.is_file():
            raise InputError(option, "file", text, f"an existing {what} TOML file")
        return path
    names = shipped_names(package)
    if text not in names:
        raise InputError(option, "name", text, "one of " + ", ".join(names) + " or a .toml path")
    return Path(str(resources.files(package).joinpath(text + ".toml")))


def list_parameter_sets() -> list[str]:
    """Names of the parameter sets shipped with slipmj."""
    return shipped_names(_SETS_PACKAGE)


def parameter_set_path(name_or_path: str | Path) -> Path:
    """Resolve a shipped set name or a path to a TOML file; error lists the shipped names."""
    return shipped_or_path(name_or_path, _SETS_PACKAGE, "--params", "parameter")


def load_parameter_set(
    name_or_path: str | Path = "molatefi2020",
    overrides: Mapping[str, Any] | None = None,
    *,
    override_source: str = "override",
) -> RigParameters:
    """Load a shipped set by name, or a TOML file by path, applying dotted-key overrides.

    Parameters
    ----------
    name_or_path
        A shipped set name (see :func:`list_parameter_sets`) or a path to a ``.toml`` file.
    overrides
        ``{"contact.friction": 0.25, "axles.4.friction": 0.2, ...}``: values in the file's units
        (SI, degrees for angles). Applied before validation, so they are checked the same way.
    override_source
        Recorded as the source of overridden values (e.g. the scenario file's name).
    """
    path = parameter_set_path(name_or_path)
    data = read_toml(path)
    return parse_parameter_set(
        data, where=str(path), overrides=overrides, override_source=override_source, path=path
    )


def apply_overrides(
    data: dict[str, Any], overrides: Mapping[str, Any], where: str, source: str
) -> dict[str, Any]:
    """Return a copy of raw parameter data with dotted-key overrides applied (not validated)."""
    out = copy.deepcopy(data)
    for key, value in overrides.items():
        parts = key.split(".")
        if len(parts) == 2 and parts[0] in SECTIONS:
            section, name = parts
            spec = SECTIONS[section].get(name)
            if spec is None:
                raise InputError(where, key, value, _allowed_keys_text(section))
            entry = out.setdefault(section, {}).get(name)
            unit = entry.get("unit", spec.unit) if isinstance(entry, dict) else spec.unit
            out[section][name] = {"value": value, "unit": unit, "source": source}
        elif len(parts) == 3 and parts[0] == "axles":
            try:
                _axle_number(parts[1], where, key)
            except InputError:
                raise InputError(where, key, value, f"axles.<1-{N_AXLES}>.<key>") from None
            if parts[2] not in PER_AXLE_ALL:
                raise InputError(where, key, value, "a per-axle key: " + ", ".join(PER_AXLE_ALL))
            table = out.setdefault("axles", {}).setdefault(parts[1], {})
            unit = axle_field(parts[2]).unit
            table[parts[2]] = {"value": value, "unit": unit, "source": source}
        else:
            allowed = ", ".join(f"{s}.<key>" for s in SECTIONS) + ", axles.<1-4>.<key>"
            raise InputError(where, key, value, f"a parameter key of the form {allowed}")
    return out


def _allowed_keys_text(section: str) -> str:
    return f"a key of [{section}]: " + ", ".join(sorted(SECTIONS[section]))


def _axle_number(text: str, where: str, key: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= N_AXLES:
        raise InputError(where, key, text, f"an axle number 1..{N_AXLES}")
    return n


def _number(x: Any, where: str, key: str, spec: Field) -> float:
    # bool is an int in Python: reject it explicitly, it is never a physical value.
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        kind = "an integer" if spec.integer else "a number"
        words = "".join(f' or "{w}"' for w in spec.words)
        raise InputError(where, key, x, f"{kind} ({spec.check.text}) [{spec.unit}]{words}")
    if spec.integer and (not float(x).is_integer()):
        raise InputError(where, key, x, f"an integer ({spec.check.text})")
    v = float(x)
    if not spec.check.ok(v):
        words = "".join(f' or "{w}"' for w in spec.words)
        raise InputError(where, key, x, f"{spec.check.text} [{spec.unit}]{words}")
    return v


def _entry(
    table: Mapping[str, Any], name: str, spec: Field, where: str, key: str
) -> tuple[Any, Provenance]:
    raw, prov = cited_entry(table[name], spec.unit, where, key)
    if spec.words and isinstance(raw, str):
        if raw not in spec.words:
            words = " or ".join(f'"{w}"' for w in spec.words)
            raise InputError(
                where, f"{key}.value", raw, f"{spec.check.text} [{spec.unit}] or {words}"
            )
        return raw, prov
    if spec.choices is not None:
        if raw not in spec.choices:
            raise InputError(where, f"{key}.value", raw, "one of " + ", ".join(spec.choices))
        return raw, prov
    if spec.length is None:
        value: Any = _number(raw, where, f"{key}.value", spec)
    else:
        if not isinstance(raw, list) or len(raw) != spec.length:
            raise InputError(
                where,
                f"{key}.value",
                raw,
                f"a list of {spec.length} numbers ({spec.check.text}) [{spec.unit}]",
            )
        value = tuple(_number(x, where, f"{key}.value[{i}]", spec) for i, x in enumerate(raw))
    return value, prov


def parse_parameter_set(
    data: Mapping[str, Any],
    *,
    where: str,
    overrides: Mapping[str, Any] | None = None,
    override_source: str = "override",
    path: Path | None = None,
) -> RigParameters:
    """Validate raw TOML data (a dict) and build :class:`RigParameters`."""
    if overrides:
        data = apply_overrides(dict(data), overrides, override_source, override_source)
        try:
            return _parse(data, where=where, path=path)
        except InputError as exc:
            # Name the override, not the file, when the bad value came from an override.
            base = exc.key.removesuffix(".value").split(".value[")[0]
            if base in overrides:
                raise InputError(override_source, exc.key, exc.value, exc.allowed) from None
            raise
    return _parse(data, where=where, path=path)


def _parse(data: Mapping[str, Any], *, where: str, path: Path | None) -> RigParameters:
    allowed_top = {"set", "axles", *SECTIONS}
    for top in data:
        if top not in allowed_top:
            raise InputError(
                where, top, "[table]", "a table among " + ", ".join(sorted(allowed_top))
            )

    meta = data.get("set")
    if not isinstance(meta, dict):
        raise InputError(where, "set", meta, "a [set] table with name, title, version, references")
    for key, typ in META_KEYS.items():
        if key not in meta:
            raise InputError(where, f"set.{key}", None, f"required ({typ.__name__})")
        if not isinstance(meta[key], typ) or isinstance(meta[key], bool):
            raise InputError(where, f"set.{key}", meta[key], f"a {typ.__name__}")
    for key in meta:
        if key not in META_KEYS:
            raise InputError(where, f"set.{key}", meta[key], "one of " + ", ".join(META_KEYS))

    values: dict[str, dict[str, Any]] = {}
    provenance: dict[str, Provenance] = {}
    for section, fields in SECTIONS.items():
        table = data.get(section)
        if table is None and not any(f.required for f in fields.values()):
            table = {}  # an all-optional section may be left out
        if not isinstance(table, dict):
            raise InputError(where, section, table, f"a [{section}] table")
        for name in table:
            if name not in fields:
                raise InputError(
                    where, f"{section}.{name}", table[name], _allowed_keys_text(section)
                )
        values[section] = {}
        for name, spec in fields.items():
            key = f"{section}.{name}"
            if name not in table:
                if spec.required:
                    raise InputError(where, key, None, f"required: {spec.doc} [{spec.unit}]")
                values[section][name] = None
                continue
            values[section][name], provenance[key] = _entry(table, name, spec, where, key)

    axle_tables = data.get("axles", {})
    if not isinstance(axle_tables, dict):
        raise InputError(where, "axles", axle_tables, "tables [axles.1] .. [axles.4]")
    per_axle: dict[int, dict[str, float]] = {}
    for label, table in axle_tables.items():
        n = _axle_number(str(label), where, f"axles.{label}")
        if not isinstance(table, dict):
            raise InputError(where, f"axles.{label}", table, "a table of per-axle values")
        per_axle[n] = {}
        for name in table:
            if name not in PER_AXLE_ALL:
                raise InputError(
                    where,
                    f"axles.{label}.{name}",
                    table[name],
                    "a per-axle key: " + ", ".join(PER_AXLE_ALL),
                )
            key = f"axles.{n}.{name}"
            per_axle[n][name], provenance[key] = _entry(table, name, axle_field(name), where, key)

    return _build(meta, values, per_axle, provenance, data, path)


def _build(meta, v, per_axle, provenance, data, path) -> RigParameters:
    material = Material(**v["material"])
    wheel = Wheel(**v["wheel"])
    rail = Rail(**v["rail"])
    shaft = Shaft(**v["shaft"])
    line_creep = v["contact"]["line_contact_creep"] or "elliptical-limit"  # absent: the paper's
    contact = Contact(**{**v["contact"], "line_contact_creep": line_creep})
    motor = Motor(**{**v["motor"], "poles": int(v["motor"]["poles"])})
    screw = PowerScrew(**v["power_screw"])
    layout = Layout(wheel_azimuth=tuple(math.radians(a) for a in v["layout"]["wheel_azimuth"]))

    legacy = legacy_runout(v["runout"], provenance, path)
    coupling = v["coupling"]
    axles = []
    for i in range(1, N_AXLES + 1):
        over = per_axle.get(i, {})
        r = over.get("wheel_radius", wheel.radius)
        for name, (sec, common) in {**AXLE_KEYS, **AXLE_COMMON_OPTIONAL}.items():
            if name not in over and f"{sec}.{common}" in provenance:
                provenance[f"axles.{i}.{name}"] = provenance[f"{sec}.{common}"]
        runout = {}
        for name in AXLE_ONLY:
            if name in over:
                runout[name] = over[name]
            else:
                runout[name], prov = legacy[name][i - 1]
                if prov is not None:
                    provenance[f"axles.{i}.{name}"] = prov
            if name.endswith("_phase"):
                runout[name] = math.radians(runout[name])
        k_c = over.get("coupling_stiffness", coupling["stiffness"])
        if wheel.inertia is not None:
            j_w = wheel.inertia
            provenance[f"axles.{i}.wheel_inertia"] = provenance["wheel.inertia"]
        else:
            j_w = wheel_disc_inertia(material.density, r, wheel.width, wheel.bore)
            j_w += wheel.rotor_inertia
            provenance[f"axles.{i}.wheel_inertia"] = Provenance(
                "kg*m^2",
                "derived: steel annulus 1/2*rho*pi*w*(r^4 - (bore/2)^4) + wheel.rotor_inertia",
            )
        axles.append(
            Axle(
                index=i,
                wheel_radius=r,
                rail_radius=over.get("rail_radius", rail.radius),
                friction=over.get("friction", contact.friction),
                normal_load=over.get("normal_load", contact.normal_load),
                wheel_inertia=j_w,
                shaft_position=shaft.disc_positions[i - 1],
                wheel_azimuth=layout.wheel_azimuth[i - 1],
                coupling_stiffness=None if k_c in (None, RIGID) else float(k_c),
                coupling_damping=over.get("coupling_damping", coupling["damping"]),
                **runout,
            )
        )

    if shaft.inertia is not None:
        j_eq = shaft.inertia
        provenance["rail_inertia"] = provenance["shaft.inertia"]
    else:
        j_eq = rail_inertia_from_weights(
            rail.weight,
            [a.rail_radius for a in axles],
            shaft.weight,
            shaft.diameter,
            material.gravity,
        )
        provenance["rail_inertia"] = Provenance(
            "kg*m^2",
            "derived (paper-notes sec. 2): sum 1/2*(W_disc/g)*R_i^2 + 1/2*(W_shaft/g)*(d/2)^2, "
            "discs taken as solid of their stated weight",
        )

    check_geometry(shaft, rail, wheel, axles, path)
    return RigParameters(
        name=meta["name"],
        title=meta["title"],
        version=meta["version"],
        references=tuple(str(x) for x in meta["references"]),
        source_file=path,
        material=material,
        wheel=wheel,
        rail=rail,
        shaft=shaft,
        contact=contact,
        motor=motor,
        power_screw=screw,
        layout=layout,
        axles=tuple(axles),
        rail_inertia=j_eq,
        provenance=provenance,
        raw=copy.deepcopy(dict(data)),
    )
