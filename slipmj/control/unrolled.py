"""The paper controller's sample, written out as straight-line code for its axle groups.

:class:`slipmj.control.mechanisms.SlipController` is sampled at every controller period of a
run (1 kHz for 200 s in the paper's cases). Written as loops over four axles with list items,
one attribute per constant and one method call per surface look-up, a sample cost ~5 us of
CPython (issue 14): as much as the creep law and MuJoCo's own step together. The same
operations as straight-line code on closure variables, with the surface's bilinear
interpolation written in and the last surface cell and schedule piece kept per look-up, cost
less than half (benchmarks/bench_controller.py). This module writes that code from
templates, once per *shape* -- the groups, the selection rule, whether the rail radii are all
equal, whether a slip-target schedule is on, whether the surface is a :class:`CompiledSurface`
-- compiles it (cached per shape) and binds it to one controller's constants.

Every float operation is the one the loop made, with the same operands in the same order, so
the outputs are bit-identical (tests/test_controllers_bitwise.py, against main's loop):

- creepage xi = (r w - V) / max(|V|, v_min) with V = R w5 (computed once when the four rail
  radii are equal: the same product); e = (xi - xi*) * (1 / xi*), as the loop had it;
  the rate filter d += a ((e - e_prev) / Ts - d);
- the look-up is CompiledSurface.__call__'s: the cell's two differences z[k + nr] - z[k] and
  z[k + nr + 1] - z[k + 1] come from :meth:`CompiledSurface.cell_table` (the same doubles,
  subtracted once instead of per call); each look-up site keeps the cell it used last and
  its range in grid units, where int() and the edge clamp give that cell, so that int() runs
  only when the point leaves it (as :meth:`CompiledSurface.interpolator`);
- with a schedule, each axle keeps the piece of its table it used last
  (:func:`schedule_piece`: interp_clamped's operations on that piece);
- T <- T + Ts G u, clipped; a group's driver by the same comparisons in the same order (ties
  to the lower axle), groups in their order (an axle in two groups is updated twice, as in the
  loop).

The generated source of a shape is :func:`sample_source` (readable; print it).
"""

from __future__ import annotations

import math
from functools import lru_cache

from slipmj.control.controller_settings import interp_clamped
from slipmj.control.surface import CompiledSurface

_AXLES = (1, 2, 3, 4)

# per-sample state, as closure variables: creepage x, slip error E, filtered slip rate D,
# torque T, fuzzy output U, driver K (per axle), the inverse targets I (a schedule updates
# them), primed (a previous sample exists), time
_STATE = [f"{q}{i}" for q in "xEDTUKI" for i in _AXLES] + ["primed", "time"]

_MEASURE = """\
        V = Q{i} * w5
        v = abs(V)
        if v < vmin:
            v = vmin
        x{i} = (R{i} * o{i} - V) / v
"""
_MEASURE_SHARED = """\
        x{i} = (R{i} * o{i} - V) / v
"""
_ERROR = """\
        e{i} = (x{i} - X{i}) * I{i}
"""
_RATE = """\
            D{i} += alpha * ((e{i} - E{i}) / ts - D{i})
"""
# CompiledSurface.__call__ on (e, r), the cell's differences from its cell table
_LOOK = """\
        r = {rate} * irs
        if {e} <= e_lo:
            fe = 0.0
        elif {e} >= e_hi:
            fe = fe_max
        else:
            fe = ({e} - e_lo) * e_scale
        if r <= r_lo:
            fr = 0.0
        elif r >= r_hi:
            fr = fr_max
        else:
            fr = (r - r_lo) * r_scale
        if not (fa{n} <= fe < fa_end{n} and fb{n} <= fr < fb_end{n}):
            a = int(fe)
            if a > a_max:
                a = a_max
            b = int(fr)
            if b > b_max:
                b = b_max
            z0_{n}, d0_{n}, z1_{n}, d1_{n} = cells[a][b]
            fa{n} = float(a)
            fa_end{n} = a + 1.0 if a < a_max else inf
            fb{n} = float(b)
            fb_end{n} = b + 1.0 if b < b_max else inf
        ae = fe - fa{n}
        lo = z0_{n} + d0_{n} * ae
        u = lo + (z1_{n} + d1_{n} * ae - lo) * (fr - fb{n})
"""
# interp_clamped on the piece of the table the last sample used, [sv, sv_end), where it is
# p0 + (v - s0) / span * dp (the same operations); elsewhere interp_clamped itself
_SCHEDULE = """\
        v = abs(Q{i} * w5)
        if sv{i} <= v < sv_end{i}:
            X{i} = p0_{i} + (v - s0_{i}) / span{i} * dp{i}
        else:
            X{i} = interp(v, S{i}, P{i})
            sv{i}, sv_end{i}, s0_{i}, span{i}, p0_{i}, dp{i} = segment(v, S{i}, P{i})
"""
_PIECE = ("sv{n}", "sv_end{n}", "s0_{n}", "span{n}", "p0_{n}", "dp{n}")

# the cell a look-up site used last: [fa, fa_end) x [fb, fb_end) in grid units, where int()
# and the edge clamp give that cell (the last row and column reach to inf), and its numbers
_SITE = ("fa{n}", "fa_end{n}", "fb{n}", "fb_end{n}", "z0_{n}", "d0_{n}", "z1_{n}", "d1_{n}")
_CALL = """\
        u = surface({e}, {rate} * irs)
"""
_TORQUE = """\
        t_new = T{i} + step * u
        T{i} = t_min if t_new < t_min else (t_max if t_new > t_max else t_new)
        U{i} = u
        K{i} = {driver}
"""

_TEMPLATE = """\
def bind(R1, R2, R3, R4, Q1, Q2, Q3, Q4, X1, X2, X3, X4, I1, I2, I3, I4, vmin, ts, alpha,
         irs, step, t_min, t_max, surface, cells, e_lo, e_hi, e_scale, fe_max, a_max, r_lo,
         r_hi, r_scale, fr_max, b_max, schedule, interp, segment, nan, inf):
{sites_init}
    x1 = x2 = x3 = x4 = E1 = E2 = E3 = E4 = D1 = D2 = D3 = D4 = 0.0
    T1 = T2 = T3 = T4 = U1 = U2 = U3 = U4 = K1 = K2 = K3 = K4 = 0.0
    primed = False
    time = nan
    if schedule is not None:
        (S1, P1), (S2, P2), (S3, P3), (S4, P4) = schedule

    def reset(torque):
        nonlocal {state}
        T1, T2, T3, T4 = torque
        x1 = x2 = x3 = x4 = E1 = E2 = E3 = E4 = D1 = D2 = D3 = D4 = 0.0
        U1 = U2 = U3 = U4 = K1 = K2 = K3 = K4 = 0.0
        primed = False
        time = nan

    def update(t, omega_wheel, omega_rail):
        nonlocal {state}{sites}
        w5 = float(omega_rail)
        o1 = float(omega_wheel[0])
        o2 = float(omega_wheel[1])
        o3 = float(omega_wheel[2])
        o4 = float(omega_wheel[3])
{body}
    def sample(t, state):
        nonlocal {state}{sites}
        o1, o2, o3, o4 = state[0]
        w5 = state[1]
{body}
    def telemetry():
        return (x1, x2, x3, x4, E1, E2, E3, E4, D1, D2, D3, D4,
                T1, T2, T3, T4, U1, U2, U3, U4, K1, K2, K3, K4)

    def inverse_targets():
        return (I1, I2, I3, I4)

    def last_time():
        return time

    def save():
        return ({state},)

    def restore(values):
        nonlocal {state}
        ({state},) = values

    return update, sample, reset, telemetry, inverse_targets, last_time, save, restore
"""


def _body(
    groups: tuple[tuple[int, ...], ...],
    least_slip: bool,
    shared_rail: bool,
    scheduled: bool,
    inline: bool,
) -> str:
    out = []
    if scheduled:  # the targets follow the rail surface speed (a law whose peak moves)
        out += [_SCHEDULE.format(i=i) for i in _AXLES]
        out += [f"        I{i} = 1.0 / X{i}\n" for i in _AXLES]
    if shared_rail:
        out.append(_MEASURE.format(i=1))
        out += [_MEASURE_SHARED.format(i=i) for i in _AXLES[1:]]
    else:
        out += [_MEASURE.format(i=i) for i in _AXLES]
    out += [_ERROR.format(i=i) for i in _AXLES]
    out.append("        if primed:\n")
    out += [_RATE.format(i=i) for i in _AXLES]
    out.append("        E1, E2, E3, E4 = e1, e2, e3, e4\n")
    out.append("        primed = True\n        time = t\n")
    look = _LOOK if inline else _CALL
    site = 0
    better = "<" if least_slip else ">"
    for group in groups:
        k = group[0] + 1
        if len(group) == 1:
            out.append(look.format(e=f"e{k}", rate=f"D{k}", n=site))
            driver = f"{float(k)!r}"
        else:  # the group's first extreme creepage drives it (the loop's comparisons)
            out.append(f"        xk = x{k}\n        ek = e{k}\n        dk = D{k}\n")
            out.append(f"        kk = {float(k)!r}\n")
            for j in group[1:]:
                j += 1
                out.append(f"        if x{j} {better} xk:\n")
                out.append(f"            xk = x{j}\n            ek = e{j}\n")
                out.append(f"            dk = D{j}\n            kk = {float(j)!r}\n")
            out.append(look.format(e="ek", rate="dk", n=site))
            driver = "kk"
        out += [_TORQUE.format(i=i + 1, driver=driver) for i in group]
        site += 1
    out.append("        return (T1, T2, T3, T4)\n")
    return "".join(out)


def sample_source(
    groups: tuple[tuple[int, ...], ...],
    least_slip: bool,
    shared_rail: bool,
    scheduled: bool,
    inline: bool,
) -> str:
    """The Python source of one shape's ``bind(...)`` factory (see the module docstring)."""
    for group in groups:
        if not group or any(not (0 <= i <= 3) for i in group):
            raise ValueError(f"controller groups: axles 0-3 in each group, got {groups}")
    state = ", ".join(_STATE)
    body = _body(groups, least_slip, shared_rail, scheduled, inline)
    names = [v.format(n=n) for n in range(len(groups) if inline else 0) for v in _SITE]
    names += [v.format(n=n) for n in (_AXLES if scheduled else ()) for v in _PIECE]
    sites = "".join(", " + v for v in names)
    # no cell yet: fa = inf fails every range test
    sites_init = "".join(f"    {v} = inf\n" for v in names) or "    pass\n"
    return _TEMPLATE.format(state=state, body=body, sites=sites, sites_init=sites_init)


def schedule_piece(
    v: float, speeds: tuple[float, ...], values: tuple[float, ...]
) -> tuple[float, float, float, float, float, float]:
    """The piece of a slip-target schedule around speed ``v``: (sv, sv_end, s0, span, p0,
    dp) such that ``interp_clamped(x, speeds, values) == p0 + (x - s0) / span * dp`` for
    every finite x in [sv, sv_end): between two speeds the bisection's segment (its
    differences, as interp_clamped takes them), below the first or from the last speed on
    the end value (dp = 0). A NaN speed gets an empty piece."""
    inf = math.inf
    if v <= speeds[0]:
        return (-inf, speeds[0], 0.0, 1.0, values[0], 0.0)
    if v >= speeds[-1]:
        return (speeds[-1], inf, 0.0, 1.0, values[-1], 0.0)
    if v != v:
        return (inf, inf, 0.0, 1.0, 0.0, 0.0)
    lo, hi = 0, len(speeds) - 1
    while hi - lo > 1:  # interp_clamped's bisection
        mid = (lo + hi) // 2
        if speeds[mid] <= v:
            lo = mid
        else:
            hi = mid
    s0, p0 = speeds[lo], values[lo]
    return (s0, speeds[hi], s0, speeds[hi] - s0, p0, values[hi] - p0)


@lru_cache(maxsize=64)
def _factory(groups, least_slip, shared_rail, scheduled, inline):
    source = sample_source(groups, least_slip, shared_rail, scheduled, inline)
    space: dict = {}
    exec(compile(source, f"<slipmj.control.unrolled {groups} {least_slip}>", "exec"), space)
    return space["bind"]


def bind_sample(controller, schedule) -> tuple:
    """The closures (update, sample, reset, telemetry, inverse_targets, last_time, save,
    restore) of one :class:`~slipmj.control.mechanisms.SlipController`, from its checked
    constants; save() and restore(values) get and set the whole per-sample state."""
    c = controller
    groups = c.groups
    surface = c.surface
    inline = type(surface) is CompiledSurface
    rr = c.rail_radii
    shared_rail = rr[0] == rr[1] == rr[2] == rr[3]
    bind = _factory(groups, c.selection == "least-slip", shared_rail, schedule is not None, inline)
    if inline:
        s = surface
        cells = s.cell_table()
        grid = (s._e0, s._e1, s._ie, s._ne - 1.0, s._ne - 2, s._r0, s._r1, s._ir, s._nr - 1.0)
        grid += (s._nr - 2,)
    else:
        cells, grid = None, (0.0,) * 10
    e_lo, e_hi, e_scale, fe_max, a_max, r_lo, r_hi, r_scale, fr_max, b_max = grid
    return bind(
        *c.wheel_radii,
        *rr,
        *c.slip_target,
        *(1.0 / x for x in c.slip_target),
        c.min_rail_speed,
        c.sample_period,
        c.sample_period / (c.rate_filter_time + c.sample_period),
        1.0 / c.rate_scale,
        c.sample_period * c.torque_gain,
        c.torque_min,
        c.torque_max,
        surface,
        cells,
        e_lo,
        e_hi,
        e_scale,
        fe_max,
        a_max,
        r_lo,
        r_hi,
        r_scale,
        fr_max,
        b_max,
        schedule,
        interp_clamped,
        schedule_piece,
        math.nan,
        math.inf,
    )
