"""``fuzzy``: the paper's rule base, made to work without the oracle.

The paper's controller (``paper-fuzzy``, :mod:`slipmj.control.mechanisms`) is given the true
radii and a slip target computed from the creep law at the true friction. This one sees only
:class:`~slipmj.control.signals.Measurements`:

- the slip error e = (xi - xi*) / xi* and its filtered rate enter the same compiled fuzzy
  surface (RULES.md), whose output u in [-1, 1] is a torque rate: T += Ts G u;
- the slip target xi* follows the adhesion peak: the observer's slope of F_hat against
  creepage, as an elasticity eta = (dF/dxi) xi / F (1 on the linear branch, 0 at the peak),
  moves ln xi* by ``adapt_rate`` (eta - ``target_elasticity``) per second; a small sinusoidal
  perturbation of the torque command (``dither``, relative, at ``dither_frequency``) keeps
  the slope observable at steady state; a slip cut (the wheel ran past the peak) divides xi* by
  ``cut_target_factor`` and starts the slope memory afresh;
- the loop gain G is scheduled on the measured slope, so that one sample moves the slip by a
  fixed fraction of the target whatever the friction and the sample rate:
  G = ``loop_gain`` xi* r (dF/dxi) / Ts, clamped to [``torque_gain_min``, ``torque_gain_max``];
- :class:`~slipmj.control.observer.Protection` after it: the fast cut on slip acceleration or
  large slip, overspeed, anti-windup to the envelope the drive reports.

Mechanisms: the paper's shared command per axle group, from the group's driving axle (the
selection rule, among the axles no cut holds down); each axle also runs the loop on its own
signal and gets the smaller of the two, then its own protection: a group command cannot let
one wheel of the group run away, and "largest-slip" still gives every axle the weakest one's
torque.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from slipmj.control.signals import Measurements, RigInfo
from slipmj.control.surface import CompiledSurface, load_surface
from slipmj.control.traction import _SlipLoop, gain, group_driver, no_extra_gains, split_gains

_AXLES = ((0,), (1,), (2,), (3,))  # the "axle" mechanism's groups

_TELE = (
    "creepage",
    "force_estimate",
    "slip_target",
    "command",
    "elasticity",
    "torque_gain",
    "cap",
    "cuts",
    "slip_acceleration",
)


def _driver(own: list[float], xi: Sequence[float], axles: Sequence[int], selection: str) -> int:
    """The group's driving axle: "least-slip" the axle whose own loop carries the most
    torque (the most adhesion), "largest-slip" the least; equal torques (within 1 %, as at
    the start) fall back to the creepage rule of the paper (ties: lower axle number)."""
    if len(axles) == 1:  # what both rules below return for one axle, whatever its torque
        return axles[0]
    # max() and min() of own over the axles, written out (the same comparisons)
    hi = lo = own[axles[0]]
    for i in axles[1:]:
        x = own[i]
        if x > hi:
            hi = x
        if x < lo:
            lo = x
    a = abs(hi)
    if hi - lo <= 0.01 * (1e-9 if 1e-9 > a else a):
        return group_driver(xi, axles, selection)
    # (max if least-slip else min)(axles, key=lambda i: (own[i], -i)), written out: the
    # builtin keeps the first best and compares key tuples, whose first items count as equal
    # when they are one object or ==, then -i > -best (max) or -i < -best (min)
    least = selection == "least-slip"
    best = axles[0]
    top = own[best]
    for i in axles[1:]:
        x = own[i]
        if x is top or x == top:
            if (i < best) if least else (i > best):
                best, top = i, x
        elif (x > top) if least else (x < top):
            best, top = i, x
    return best


def free_axles(group: Sequence[int], cap: Sequence[float]) -> Sequence[int]:
    """The axles of ``group`` no cut holds down (cap inf), or the whole group if none is:
    ``[i for i in group if cap[i] == inf] or list(group)``, without a list when all are."""
    inf = math.inf
    for i in group:
        if not cap[i] == inf:
            return [i for i in group if cap[i] == inf] or list(group)
    return group


class FuzzyController(_SlipLoop):
    """The default controller (see the module docstring). Gains (keyword, all optional):
    initial_slip_target [1], min_slip_target, max_slip_target [1], target_elasticity [1],
    adapt_rate [1/s], dither [1], dither_frequency [Hz], cut_target_factor [1],
    loop_gain [1], torque_gain_min, torque_gain_max [N m/s], rate_scale [1/s],
    rate_filter_time [s]; and the observer's and protection's keys
    (:data:`~slipmj.control.traction.OBSERVER_GAINS`, ``PROTECTION_GAINS``)."""

    uses_slope = True  # the slip target follows the observer's slope
    telemetry_names = tuple(f"{q}_{i}" for q in _TELE for i in range(1, 5))
    telemetry_units = {
        **_SlipLoop.telemetry_units,
        "elasticity": "1",
        "torque_gain": "N·m/s",
        "cap": "N·m",  # -1: no cap
        "cuts": "1",  # a count
        "slip_acceleration": "m/s²",
    }

    def __init__(self, surface: CompiledSurface | None = None, **gains) -> None:
        g = dict(gains)
        obs, prot = split_gains(g)
        self.initial_slip_target = gain(g, "initial_slip_target", 1.0e-3, low=1e-9)
        self.min_slip_target = gain(g, "min_slip_target", 2.0e-4, low=1e-12)
        self.max_slip_target = gain(g, "max_slip_target", 0.2, low=1e-9)
        self.target_elasticity = gain(g, "target_elasticity", 0.1)
        self.adapt_rate = gain(g, "adapt_rate", 3.0)
        self.dither = gain(g, "dither", 0.02)
        obs.setdefault("dither_frequency", gain(g, "dither_frequency", 3.0, low=1e-6))
        self.cut_target_factor = gain(g, "cut_target_factor", 2.0, low=1.0)
        self.rescale_floor = gain(g, "rescale_floor", 0.25)
        self.loop_gain = gain(g, "loop_gain", 0.05)
        self.torque_gain_min = gain(g, "torque_gain_min", 20.0)
        self.torque_gain_max = gain(g, "torque_gain_max", 60.0)
        self.rate_scale = gain(g, "rate_scale", 300.0, low=1e-9)
        self.rate_filter_time = gain(g, "rate_filter_time", 0.01)
        no_extra_gains(g, "fuzzy")
        super().__init__(obs, prot)
        self.surface = surface

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        super().reset(info, torque)
        if self.surface is None:
            self.surface = load_surface()
        self._bind_surface()
        ts = info.sample_period
        self._alpha = 1.0 if self.rate_filter_time <= 0 else ts / (self.rate_filter_time + ts)
        self._ln = [math.log(self.initial_slip_target)] * 4
        # exp(_ln) as the last update left it (that update's target), so that the next one
        # need not take the exp again
        self._exp_ln = [math.exp(x) for x in self._ln]
        self.target = [self.initial_slip_target] * 4
        self._err = [0.0] * 4
        self._rate = [0.0] * 4
        self._primed = False
        self.torque_gain = [self.torque_gain_min] * 4
        # F_hat through 0.1 s, frozen under a cut: the force before a friction change
        self._a_slow = 1.0 - math.exp(-ts / 0.1)
        self._f_slow = [0.0] * 4
        self._rescale: list[tuple[float, float] | None] = [None] * 4
        # per-sample constants, computed as update() used to compute them each sample
        self._ln_bounds = (math.log(self.min_slip_target), math.log(self.max_slip_target))
        self._ln_cut = math.log(self.cut_target_factor)
        self._inv_cut = 1.0 / self.cut_target_factor
        self._inv_rs = 1.0 / self.rate_scale

    def _bind_surface(self) -> None:
        # one look-up function per axle (a CompiledSurface's interpolator keeps its cell)
        surface = self._look_surface = self.surface
        if type(surface) is CompiledSurface:
            self._look = [surface.interpolator() for _ in range(4)]
        else:
            self._look = [surface] * 4

    def update(self, m: Measurements) -> Sequence[float]:
        # Per-sample cost (issue 14): constants and lists in locals; two-argument max/min
        # written as the comparisons the builtins make (max(a, b): b if b > a else a;
        # min(a, b): b if b < a else a), so every value is the one they return.
        obs = self.obs
        obs.update(m)
        ts = m.sample_period
        wobble = self.dither * math.sin(obs.phase)  # the next sample's phase
        lo, hi = self._ln_bounds
        info = self.info
        prot = self.protection
        cut_now, cap, hold = prot.cut_now, prot.cap, prot.hold_until
        creep, force = obs.creepage, obs.force
        ln, exp_ln, rescale, f_slow = self._ln, self._exp_ln, self._rescale, self._f_slow
        torque_gain, target = self.torque_gain, self.target
        exp, log, inf = math.exp, math.log, math.inf
        g_min, g_max = self.torque_gain_min, self.torque_gain_max
        t = m.t
        ln_cut, inv_cut, floor = self._ln_cut, self._inv_cut, self.rescale_floor
        eta_target, adapt, loop_gain = self.target_elasticity, ts * self.adapt_rate, self.loop_gain
        radius, a_slow = info.wheel_radius, self._a_slow
        # obs.slope_elasticity(i, xi_now, 0.002) inlined below (a method call per axle)
        fresh, lock, elasticity = obs._fresh, obs._lock, obs.elasticity
        err, rate, alpha, primed = self._err, self._rate, self._alpha, self._primed
        cmd = list(self.torque)
        inv_rs = self._inv_rs
        if self.surface is not self._look_surface:  # a surface set since the reset
            self._bind_surface()
        look = self._look
        own = self.group_torque  # each axle's own loop state [N m]
        singles = info.groups == _AXLES
        for i in range(4):
            ln_i = ln[i]
            xs = exp_ln[i]  # exp(ln_i)
            f_now = force[i]
            if cut_now[i]:
                # last sample cut this axle: it ran past the peak, so the peak lies below
                c = creep[i]
                x = log(xs if xs > c else c)
                if x < ln_i:
                    ln_i = x
                if rescale[i] is None:  # the episode's first cut: remember the force
                    rescale[i] = (ln_i, f_slow[i])
                ln_i -= ln_cut
                obs.forget_slope(i)
                # the slope is unknown until the lock-in has settled again: the cautious gain
                torque_gain[i] = g_min
            elif rescale[i] is not None and t >= hold[i]:
                # the cut's hold is over and F_hat has settled at the new adhesion: the peak
                # creepage scales with the friction (Kalker-SHE exactly, Polach roughly), so
                # take the target before the cut times the force ratio if that is lower
                ln0, f0 = rescale[i]
                rescale[i] = None
                ratio = f_now / f0 if f0 > 0.0 else 1.0
                if 0.0 < ratio < inv_cut:
                    # at most to a quarter: a deeper drop (a leaf film) is short, and the
                    # target must climb back when it ends
                    if floor > ratio:
                        ratio = floor
                    x = ln0 + log(ratio)
                    if x < ln_i:
                        ln_i = x
            else:
                c = creep[i]
                x = 0.1 * xs
                xi_now = x if x > c else c
                if fresh[i]:
                    eta = None  # forgotten since less than slope_memory
                else:
                    fs, fc, xs_, xc = lock[i]
                    mag2 = xs_ * xs_ + xc * xc
                    if mag2 <= (0.002 * xi_now) ** 2:
                        eta = None  # the creepage has moved too little to tell
                    else:
                        f = f_now  # F_hat floored at 2 N, max(f, 2.0)
                        eta = (fs * xs_ + fc * xc) / mag2 * xi_now / (2.0 if 2.0 > f else f)
                        eta = eta if eta < 2.0 else 2.0  # max(-2.0, min(2.0, eta))
                        eta = eta if eta > -2.0 else -2.0
                        elasticity[i] = eta
                if eta is not None:
                    x = eta - eta_target
                    x = x if x < 1.0 else 1.0
                    step = x if x > -1.0 else -1.0
                    if step > 0 and c < 0.7 * xs:
                        step = 0.0  # the wheel has not reached the target yet: wait for it
                    ln_i += adapt * step
                    slope = (0.0 if 0.0 > eta else eta) * f_now / xi_now  # dF/dxi [N]
                    gk = loop_gain * xs * radius[i] * slope / ts
                    x = gk if gk > g_min else g_min
                    torque_gain[i] = x if x < g_max else g_max
            if lo > ln_i:
                ln_i = lo
            if hi < ln_i:
                ln_i = hi
            ln[i] = ln_i
            tg = target[i] = exp_ln[i] = exp(ln_i)
            if not cut_now[i] and cap[i] == inf:
                f_slow[i] += a_slow * (f_now - f_slow[i])
            # the slip error and its filtered rate (axle i's part of what was a loop of its own)
            e = (creep[i] - tg) / tg
            if primed:
                rate[i] += alpha * ((e - err[i]) / ts - rate[i])
            err[i] = e
            if singles:  # one axle per group (its own driver): the group loop's part for i
                x = own[i] + ts * torque_gain[i] * look[i](e, rate[i] * inv_rs)
                cmd[i] = own[i] = x if x > 0.0 else 0.0
        self._primed = True
        if singles:
            return self._finish(m, cmd, wobble)
        xi = creep
        for group in info.groups:
            if len(group) == 1:  # its own driver: the general branch below, written short
                i = group[0]
                x = own[i] + ts * torque_gain[i] * look[i](err[i], rate[i] * inv_rs)
                cmd[i] = own[i] = x if x > 0.0 else 0.0
                continue
            for i in group:
                u = look[i](err[i], rate[i] * inv_rs)
                x = own[i] + ts * torque_gain[i] * u
                own[i] = x if x > 0.0 else 0.0
            # the group's command follows its driving axle, chosen among the axles no cut is
            # holding down (a protected axle must not drag the group, nor be dragged up)
            shared = own[_driver(own, xi, free_axles(group, cap), info.selection)]
            for i in group:
                x = own[i]
                if shared < x:
                    own[i] = x = shared  # anti-windup under the shared command
                cmd[i] = x
        return self._finish(m, cmd, wobble)

    def telemetry(self) -> Sequence[float]:
        p = self.protection
        cap = [c if c < 1e9 else -1.0 for c in p.cap]
        return (
            *super().telemetry(),
            *self.obs.elasticity,
            *self.torque_gain,
            *cap,
            *p.cuts,
            *self.obs.accel,
        )
