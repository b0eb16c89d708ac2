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


def _driver(own: list[float], xi: Sequence[float], axles: list[int], selection: str) -> int:
    """The group's driving axle: "least-slip" the axle whose own loop carries the most
    torque (the most adhesion), "largest-slip" the least; equal torques (within 1 %, as at
    the start) fall back to the creepage rule of the paper (ties: lower axle number)."""
    hi = max(own[i] for i in axles)
    lo = min(own[i] for i in axles)
    if hi - lo <= 0.01 * max(abs(hi), 1e-9):
        return group_driver(xi, axles, selection)
    pick = max if selection == "least-slip" else min
    return pick(axles, key=lambda i: (own[i], -i))


class FuzzyController(_SlipLoop):
    """The default controller (see the module docstring). Gains (keyword, all optional):
    initial_slip_target [1], min_slip_target, max_slip_target [1], target_elasticity [1],
    adapt_rate [1/s], dither [1], dither_frequency [Hz], cut_target_factor [1],
    loop_gain [1], torque_gain_min, torque_gain_max [N m/s], rate_scale [1/s],
    rate_filter_time [s]; and the observer's and protection's keys
    (:data:`~slipmj.control.traction.OBSERVER_GAINS`, ``PROTECTION_GAINS``)."""

    telemetry_names = tuple(f"{q}_{i}" for q in _TELE for i in range(1, 5))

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
        ts = info.sample_period
        self._alpha = 1.0 if self.rate_filter_time <= 0 else ts / (self.rate_filter_time + ts)
        self._ln = [math.log(self.initial_slip_target)] * 4
        self.target = [self.initial_slip_target] * 4
        self._err = [0.0] * 4
        self._rate = [0.0] * 4
        self._primed = False
        self.torque_gain = [self.torque_gain_min] * 4
        # F_hat through 0.1 s, frozen under a cut: the force before a friction change
        self._a_slow = 1.0 - math.exp(-ts / 0.1)
        self._f_slow = [0.0] * 4
        self._rescale: list[tuple[float, float] | None] = [None] * 4

    def update(self, m: Measurements) -> Sequence[float]:
        obs = self.obs
        obs.update(m)
        ts = m.sample_period
        wobble = self.dither * math.sin(obs.phase)  # the next sample's phase
        lo, hi = math.log(self.min_slip_target), math.log(self.max_slip_target)
        info = self.info
        for i in range(4):
            xs = math.exp(self._ln[i])
            f_now = obs.force[i]
            if self.protection.cut_now[i]:
                # last sample cut this axle: it ran past the peak, so the peak lies below
                self._ln[i] = min(self._ln[i], math.log(max(obs.creepage[i], xs)))
                if self._rescale[i] is None:  # the episode's first cut: remember the force
                    self._rescale[i] = (self._ln[i], self._f_slow[i])
                self._ln[i] -= math.log(self.cut_target_factor)
                obs.forget_slope(i)
                # the slope is unknown until the lock-in has settled again: the cautious gain
                self.torque_gain[i] = self.torque_gain_min
            elif self._rescale[i] is not None and m.t >= self.protection.hold_until[i]:
                # the cut's hold is over and F_hat has settled at the new adhesion: the peak
                # creepage scales with the friction (Kalker-SHE exactly, Polach roughly), so
                # take the target before the cut times the force ratio if that is lower
                ln0, f0 = self._rescale[i]
                self._rescale[i] = None
                ratio = f_now / f0 if f0 > 0.0 else 1.0
                if 0.0 < ratio < 1.0 / self.cut_target_factor:
                    # at most to a quarter: a deeper drop (a leaf film) is short, and the
                    # target must climb back when it ends
                    ratio = max(ratio, self.rescale_floor)
                    self._ln[i] = min(self._ln[i], ln0 + math.log(ratio))
            else:
                xi_now = max(obs.creepage[i], 0.1 * xs)
                eta = obs.slope_elasticity(i, xi_now, 0.002)
                if eta is not None:
                    step = max(-1.0, min(1.0, eta - self.target_elasticity))
                    if step > 0 and obs.creepage[i] < 0.7 * xs:
                        step = 0.0  # the wheel has not reached the target yet: wait for it
                    self._ln[i] += ts * self.adapt_rate * step
                    slope = max(eta, 0.0) * obs.force[i] / xi_now  # dF/dxi [N]
                    gk = self.loop_gain * xs * info.wheel_radius[i] * slope / ts
                    self.torque_gain[i] = min(self.torque_gain_max, max(self.torque_gain_min, gk))
            self._ln[i] = min(max(self._ln[i], lo), hi)
            self.target[i] = math.exp(self._ln[i])
            if not self.protection.cut_now[i] and self.protection.cap[i] == math.inf:
                self._f_slow[i] += self._a_slow * (f_now - self._f_slow[i])
        xi = obs.creepage
        primed = self._primed
        for i in range(4):
            e = (xi[i] - self.target[i]) / self.target[i]
            if primed:
                self._rate[i] += self._alpha * ((e - self._err[i]) / ts - self._rate[i])
            self._err[i] = e
        self._primed = True
        cmd = list(self.torque)
        inv_rs = 1.0 / self.rate_scale
        surface = self.surface
        own = self.group_torque  # each axle's own loop state [N m]
        for group in info.groups:
            for i in group:
                u = surface(self._err[i], self._rate[i] * inv_rs)
                own[i] = max(0.0, own[i] + ts * self.torque_gain[i] * u)
            # the group's command follows its driving axle, chosen among the axles no cut is
            # holding down (a protected axle must not drag the group, nor be dragged up)
            free = [i for i in group if self.protection.cap[i] == math.inf] or list(group)
            k = _driver(own, xi, free, info.selection)
            shared = own[k]
            for i in group:
                own[i] = min(own[i], shared)  # anti-windup under the shared command
                cmd[i] = own[i]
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
