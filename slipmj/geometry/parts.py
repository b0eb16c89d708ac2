"""Part generators: one function per kind of part, plain SI floats in, a closed mesh out.

Each part is built in its own canonical frame: round parts turn about the local **y** axis and
are centred on it (so that the shaft and the small discs, whose axes are along y, need no
rotation), "up" is +z. The layout (:mod:`slipmj.geometry.layout`) places them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from slipmj.geometry import constants as C
from slipmj.geometry.primitives import (
    Z_TO_X,
    Z_TO_Y,
    box,
    concatenate,
    frame_matrix,
    helical_ridge,
    revolve,
    rot_y,
    rot_z,
    sphere,
    transformed,
    tube,
)
from slipmj.lazy import lazy_module

trimesh = lazy_module("trimesh")  # loaded on first use: a cached model never needs it

_TO_Y = frame_matrix(Z_TO_Y)
_TO_X = frame_matrix(Z_TO_X)


def about_y(mesh_about_z: trimesh.Trimesh) -> trimesh.Trimesh:
    """Turn a mesh built about local z so that its axis is local y (z -> y, y -> -z)."""
    return transformed(mesh_about_z, _TO_Y)


def disc(radius: float, bore: float, width: float, sections: int = C.ROUND_SECTIONS):
    """A flat disc of ``radius`` [m] with a ``bore`` diameter [m], ``width`` [m], about y."""
    return about_y(tube(bore / 2.0, radius, -width / 2.0, width / 2.0, sections))


def rod(radius: float, y0: float, y1: float, sections: int = C.ROUND_SECTIONS):
    """A solid round bar of ``radius`` [m] along y from y0 to y1 [m]."""
    return about_y(tube(0.0, radius, y0, y1, sections))


def stepped_shaft(
    body_diameter: float,
    body_length: float,
    journal_diameter: float,
    journal_length: float,
    sections: int = C.ROUND_SECTIONS,
) -> trimesh.Trimesh:
    """The large discs' shaft: a body of ``body_diameter`` x ``body_length`` [m] centred on
    the origin with a journal of ``journal_diameter`` x ``journal_length`` [m] at each end."""
    rb, rj = body_diameter / 2.0, journal_diameter / 2.0
    hb, he = body_length / 2.0, body_length / 2.0 + journal_length
    profile = [(0.0, -he), (rj, -he), (rj, -hb), (rb, -hb), (rb, hb), (rj, hb), (rj, he), (0.0, he)]
    return about_y(revolve(profile, sections))


@dataclass(frozen=True)
class BearingGeometry:
    """One rolling bearing's sizes [m] and its three meshes (about y, centred on the origin).

    designation: e.g. '6016'; kind: 'ball', 'angular' or 'roller'; bore d, outside diameter
    D, width B; pitch_diameter; element_diameter; elements: how many.
    """

    designation: str
    kind: str
    bore: float
    outside_diameter: float
    width: float
    pitch_diameter: float
    element_diameter: float
    elements: int
    inner: trimesh.Trimesh
    outer: trimesh.Trimesh
    rolling: trimesh.Trimesh


def bearing_designation(prefix: str, bore: float) -> str:
    """ISO designation of a bore >= 20 mm: prefix + bore/5 (6016 for a 60-series 80 mm)."""
    mm = round(bore * 1000.0)
    if mm % 5 or mm < 20:
        raise ValueError(f"no ISO bore code for a {bore * 1000.0:g} mm bore")
    return f"{prefix}{mm // 5:02d}"


def bearing(prefix: str, kind: str, table: dict, bore: float) -> BearingGeometry:
    """A bearing of the ISO dimension ``table`` (d [mm] -> (D, B) [mm]) for ``bore`` [m]."""
    mm = round(bore * 1000.0)
    if mm not in table or abs(bore * 1000.0 - mm) > 1e-6:
        sizes = ", ".join(f"{d} mm" for d in sorted(table))
        raise ValueError(
            f"bearing {prefix}xx: journal diameter {bore * 1000.0:g} mm is not in the "
            f"catalogue table (bores {sizes}); see slipmj/geometry/constants.py"
        )
    big_d, width = (x / 1000.0 for x in table[mm])
    d = bore
    section = (big_d - d) / 2.0
    dw = C.ELEMENT_FRACTION[kind] * section
    dm = (big_d + d) / 2.0
    rp = dm / 2.0
    count = int(math.floor(math.pi * dm * C.ELEMENT_FILL[kind] / dw))
    half = width / 2.0
    n = C.SMALL_SECTIONS
    if kind == "roller":
        rib_w = C.ROLLER_RIB_FRACTION * width
        length = width - 2.0 * rib_w
        inner = tube(d / 2.0, rp - dw / 2.0, -half, half, n)
        r_race, r_rib = rp + dw / 2.0, rp + C.ROLLER_RIB_HEIGHT_FRACTION * dw
        g = C.ROLLER_END_CLEARANCE
        outer = revolve(
            [
                (r_rib, -half),
                (big_d / 2.0, -half),
                (big_d / 2.0, half),
                (r_rib, half),
                (r_rib, length / 2.0 + g),
                (r_race, length / 2.0 + g),
                (r_race, -length / 2.0 - g),
                (r_rib, -length / 2.0 - g),
            ],
            n,
        )
        elements = [
            transformed(
                tube(0.0, dw / 2.0, -length / 2.0, length / 2.0, C.ROLLER_SECTIONS),
                frame_matrix(pos=(rp * math.cos(a), rp * math.sin(a), 0.0)),
            )
            for a in (2.0 * math.pi * k / count for k in range(count))
        ]
    else:
        rho = C.GROOVE_CONFORMITY * dw  # groove radius
        r_si, r_so = rp - C.SHOULDER_FRACTION * dw, rp + C.SHOULDER_FRACTION * dw
        phi0 = math.acos((rp - r_si) / rho)
        n_arc = C.GROOVE_SEGMENTS
        arc = [-phi0 + 2.0 * phi0 * k / n_arc for k in range(n_arc + 1)]
        inner = revolve(
            [(d / 2.0, -half), (r_si, -half)]
            + [(rp - rho * math.cos(p), rho * math.sin(p)) for p in arc]
            + [(r_si, half), (d / 2.0, half)],
            n,
        )
        outer = revolve(
            [(big_d / 2.0, -half), (big_d / 2.0, half), (r_so, half)]
            + [(rp + rho * math.cos(p), -rho * math.sin(p)) for p in arc]
            + [(r_so, -half)],
            n,
        )
        elements = [
            sphere(dw / 2.0, (rp * math.cos(a), rp * math.sin(a), 0.0), C.BALL_SUBDIVISIONS)
            for a in (2.0 * math.pi * k / count for k in range(count))
        ]
    return BearingGeometry(
        designation=bearing_designation(prefix, bore),
        kind=kind,
        bore=d,
        outside_diameter=big_d,
        width=width,
        pitch_diameter=dm,
        element_diameter=dw,
        elements=count,
        inner=about_y(inner),
        outer=about_y(outer),
        rolling=about_y(concatenate(elements)),
    )


def bearing_housing(
    seats: list[tuple[float, float, float]],
    journal_diameter: float,
    centre_to_base: float,
) -> trimesh.Trimesh:
    """A pedestal bearing housing about y holding bearings in ``seats``.

    seats: (y0, y1, outside diameter) [m] of each bearing, in increasing y; journal_diameter
    [m] (the bore of the end walls is 8 mm larger); centre_to_base [m]: from the axis down to
    the base frame's top, which the pedestal reaches.
    """
    y_lo = seats[0][0] - C.HOUSING_SHOULDER
    y_hi = seats[-1][1] + C.HOUSING_SHOULDER
    r_seal = journal_diameter / 2.0 + C.HOUSING_SEAL_CLEARANCE
    r_out = max(s[2] for s in seats) / 2.0 + C.HOUSING_WALL
    inner = [(r_seal, y_lo), (r_seal, seats[0][0])]
    for k, (y0, y1, od) in enumerate(seats):
        inner += [(od / 2.0, y0), (od / 2.0, y1)]
        if k + 1 < len(seats):
            nxt = seats[k + 1]
            step = min(od, nxt[2]) / 2.0 - C.HOUSING_STEP_DEPTH
            inner += [(step, y1), (step, nxt[0])]
    inner += [(r_seal, seats[-1][1]), (r_seal, y_hi)]
    profile = inner + [(r_out, y_hi), (r_out, y_lo)]
    boss = about_y(revolve(profile, C.SMALL_SECTIONS))
    length = y_hi - y_lo
    yc = 0.5 * (y_lo + y_hi)
    web_top = -C.HOUSING_WEB_TOP_FRACTION * r_out
    web = box(
        (C.HOUSING_WEB_WIDTH_FRACTION * r_out, length, centre_to_base + web_top),
        (0.0, yc, 0.5 * (web_top - centre_to_base)),
    )
    foot = box(
        (C.HOUSING_BASE_WIDTH, length + C.HOUSING_FOOT_OVERHANG, C.HOUSING_BASE_THICKNESS),
        (0.0, yc, -centre_to_base + C.HOUSING_BASE_THICKNESS / 2.0),
    )
    return concatenate([boss, web, foot])


FLANK_HALF_ANGLE_DEG = 15.0
"""DIN 103: the trapezoidal thread's flanks are at 15 deg to the radial plane (30 deg thread)."""


def crest_width(
    nominal_diameter: float, minor_diameter: float, pitch: float, root_flat: float
) -> float:
    """Width of the external thread's crest flat [m]: P - root flat - 2 h tan 15 deg, with
    h = (d - d3)/2 the thread depth. Tr 20x4 (d 20, d3 15.5, P 4, root flat 1.33 mm) gives
    1.464 mm = 0.366 P, DIN 103's crest."""
    h = (nominal_diameter - minor_diameter) / 2.0
    crest = pitch - root_flat - 2.0 * h * math.tan(math.radians(FLANK_HALF_ANGLE_DEG))
    if crest <= 0.0:
        raise ValueError(f"thread crest width {crest:.3g} m <= 0: root flat or depth too large")
    return crest


def power_screw(
    nominal_diameter: float,
    minor_diameter: float,
    pitch: float,
    root_flat: float,
    length: float,
    plain_end: float = C.SCREW_PLAIN_END,
) -> trimesh.Trimesh:
    """A Tr (DIN 103) trapezoidal screw along local **x** from x = 0 to ``length`` [m].

    The thread: core of ``minor_diameter`` [m], ridges to ``nominal_diameter`` [m], ``pitch``
    [m], a ``root_flat`` [m] wide gap at the root and flanks at DIN 103's 15 deg to the
    radial plane, so the crest flat is pitch - root_flat - 2 h tan 15 deg with
    h = (d - d3)/2 (for Tr 20x4: 1.46 mm = 0.366 P, as DIN 103 gives). Plain ends of
    ``plain_end`` [m] at the minor diameter.
    """
    r3, r = minor_diameter / 2.0, nominal_diameter / 2.0
    tan15 = math.tan(math.radians(FLANK_HALF_ANGLE_DEG))
    base = pitch - root_flat
    crest = crest_width(nominal_diameter, minor_diameter, pitch, root_flat)
    embed = C.THREAD_EMBED
    section = [
        (-base / 2.0 - embed * tan15, r3 - embed),
        (base / 2.0 + embed * tan15, r3 - embed),
        (crest / 2.0, r),
        (-crest / 2.0, r),
    ]
    threaded = length - 2.0 * plain_end
    turns = (threaded - base) / pitch
    core = tube(0.0, r3, 0.0, length, C.SMALL_SECTIONS)
    ridge = helical_ridge(section, pitch, plain_end + base / 2.0, turns, C.THREAD_SECTIONS_PER_TURN)
    return transformed(concatenate([core, ridge]), _TO_X)


def screw_nut(bore: float, length: float) -> trimesh.Trimesh:
    """Flanged nut along local x from x = 0 to ``length`` [m], bore = the screw's d [m]."""
    rb = bore / 2.0
    ro, rf = C.NUT_OUTER_DIAMETER / 2.0, C.NUT_FLANGE_DIAMETER / 2.0
    flange = C.NUT_FLANGE_FRACTION * length
    profile = [(rb, 0.0), (rf, 0.0), (rf, flange), (ro, flange), (ro, length), (rb, length)]
    return transformed(revolve(profile, C.SMALL_SECTIONS), _TO_X)


def hand_wheel(diameter: float, hub_bore: float) -> trimesh.Trimesh:
    """Hand wheel in the local yz plane, its hub along x from 0 to 0.03 m."""
    ro = diameter / 2.0
    depth, thick = C.HAND_WHEEL_RIM_DEPTH, C.HAND_WHEEL_RIM_THICKNESS
    spoke = C.HAND_WHEEL_SPOKE_SECTION
    rim = revolve(
        [(ro - depth, 0.0), (ro, 0.0), (ro, thick), (ro - depth, thick)], C.SMALL_SECTIONS
    )
    hub = tube(hub_bore / 2.0, hub_bore, 0.0, C.HAND_WHEEL_HUB_LENGTH, C.SMALL_SECTIONS)
    spokes = [
        transformed(
            box((ro - hub_bore, spoke, spoke), ((ro + hub_bore) / 2.0, 0.0, thick / 2.0)),
            frame_matrix(rot_z(2.0 * math.pi * k / C.HAND_WHEEL_SPOKES)),
        )
        for k in range(C.HAND_WHEEL_SPOKES)
    ]
    handle = tube(
        0.0, C.HAND_WHEEL_HANDLE_RADIUS, thick, C.HAND_WHEEL_HANDLE_END, C.HANDLE_SECTIONS
    )
    handle = transformed(handle, frame_matrix(pos=(ro - C.HAND_WHEEL_HANDLE_INSET, 0.0, 0.0)))
    return transformed(concatenate([rim, hub, *spokes, handle]), _TO_X)


def motor_housing(shaft_height: float) -> trimesh.Trimesh:
    """An IEC frame-80-like induction motor without its rotor, along local **+y**.

    The drive-end face is at y = 0, the fan cowl ends at y = overall length; the shaft axis
    is the y axis; the feet stand at z = -``shaft_height`` [m]. Sizes: constants.MOTOR_*.
    """
    rb = C.MOTOR_BODY_DIAMETER / 2.0
    r_core = C.MOTOR_CORE_FRACTION * rb
    y0 = C.MOTOR_SHIELD_LENGTH
    y1 = y0 + C.MOTOR_FRAME_LENGTH
    y2 = y1 + C.MOTOR_SHIELD_LENGTH
    y3 = y2 + C.MOTOR_COWL_LENGTH
    n = C.SMALL_SECTIONS
    opening, boss, boss_len = C.MOTOR_OPENING_RADIUS, C.MOTOR_BOSS_RADIUS, C.MOTOR_BOSS_LENGTH
    shield, cowl = C.MOTOR_SHIELD_FRACTION * rb, C.MOTOR_COWL_FRACTION * rb
    shell = revolve(
        [
            (opening, 0.0),
            (boss, 0.0),
            (boss, boss_len),
            (shield, boss_len),
            (shield, C.MOTOR_SHIELD_FLAT),
            (r_core, y0),
            (r_core, y1),
            (shield, y2),
            (cowl, y2),
            (cowl, y3 - C.MOTOR_COWL_CHAMFER),
            (C.MOTOR_COWL_END_FRACTION * rb, y3),
            (opening, y3),
        ],
        n,
    )
    parts = [about_y(shell)]
    for k in range(C.MOTOR_FINS):
        a = 2.0 * math.pi * (k + 0.5) / C.MOTOR_FINS
        fin = box(
            (rb - r_core + C.MOTOR_FIN_ROOT, C.MOTOR_FRAME_LENGTH, C.MOTOR_FIN_THICKNESS),
            ((rb + r_core - C.MOTOR_FIN_ROOT) / 2.0, (y0 + y1) / 2.0, 0.0),
        )
        parts.append(transformed(fin, frame_matrix(rot_y(a))))
    foot_h = shaft_height - C.MOTOR_FOOT_ROOT_FRACTION * r_core
    foot = C.MOTOR_FOOT_SIZE
    rail_w, rail_over, rail_t = C.MOTOR_FOOT_RAIL
    for sx in (-1.0, 1.0):
        for yy in (y0 + C.MOTOR_FOOT_INSET, y1 - C.MOTOR_FOOT_INSET):
            parts.append(
                box(
                    (foot, foot, foot_h),
                    (sx * C.MOTOR_FOOT_A / 2.0, yy, -shaft_height + foot_h / 2.0),
                )
            )
        parts.append(
            box(
                (rail_w, C.MOTOR_FOOT_B + rail_over, rail_t),
                (sx * C.MOTOR_FOOT_A / 2.0, (y0 + y1) / 2.0, -shaft_height + rail_t / 2.0),
            )
        )
    tb = C.MOTOR_TERMINAL_BOX
    z_tb = r_core + tb[2] / 2.0 - C.MOTOR_TERMINAL_BOX_SINK
    parts.append(box(tb, (0.0, (y0 + y1) / 2.0, z_tb)))
    gland = (0.0, (y0 + y1) / 2.0 + C.MOTOR_GLAND_OFFSET, r_core + C.MOTOR_GLAND_HEIGHT)
    parts.append(box(C.MOTOR_GLAND, gland))
    return concatenate(parts)


def rotor_radius(inertia: float, length: float, bore: float, density: float) -> float:
    """Outer radius [m] of a steel annulus of ``length`` [m] and ``bore`` [m] whose polar
    inertia is ``inertia`` [kg m^2]: r^4 = 2 J / (rho pi L) + (bore/2)^4."""
    return (2.0 * inertia / (density * math.pi * length) + (bore / 2.0) ** 4) ** 0.25
