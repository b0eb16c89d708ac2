"""``peak-seeking``: perturb-and-observe on the creep force, stepping the torque.

Perturb-and-observe (P&O) is the hill climb of photovoltaic maximum-power-point tracking
(N. Femia, G. Petrone, G. Spagnuolo, M. Vitelli, "Optimization of perturb and observe
maximum power point tracking method", IEEE Trans. Power Electron. 20(4), 963-973, 2005):
step the operating point, wait for the plant to settle, observe the objective, keep the
direction while it pays and reverse when it does not. Here the operating point is each
motor's torque and the objective the creep force, observed with the creepage it costs:

- **The step is on the torque**, not on a slip target behind a PI loop (this controller's
  first version perturbed a PI's target at 2 Hz; the PI, whose closed-loop time constant in
  the linear region is (r dF/dxi) / ki ~ 1 s, could not follow, and the search walked the
  target down). Below the adhesion peak a wheel at a held torque settles by itself in
  tau = J V / (r^2 dF/dxi): 15-30 ms at eta = 0.1 and V = 100-200 m/s, so a period of
  ``period`` = 0.15 s, measuring over the last ``period - settle_time`` = 0.1 s, sees the
  settled response (Femia et al.'s first rule: the period outlasts the plant's settling).
- **The observation** per window: the mean creep force by the disturbance observer
  integrated over the window, F = (mean T_delivered - J (omega_end - omega_start) / window)
  / r [N] (the encoder's speed error divided by 0.1 s, not by one sample), and the mean
  measured creepage xi.
- **The decision** stops where the last step's force gain per creepage spent falls to
  ``min_elasticity``: the local elasticity eta = d ln F / d ln xi (1 on the linear branch,
  0 at the peak; a law without a falling branch, SHE, has no peak to stop at). Step up if
  ``min_elasticity`` |d ln xi| < |d ln F|, else down (the product form, not the ratio,
  keeps a step whose creepage hardly moved from dividing noise by noise).
- **The step size** follows the slope (the variable-step P&O of Femia et al.'s sec. V): up
  by ``min_step`` + (``max_step`` - ``min_step``) (eta - eta_min) / (1 - eta_min) of the
  torque (1 % near eta_min, 20 % on the linear branch), down by ``min_step``; at least
  ``min_torque_step`` [N m] (Femia et al.'s second rule: a step moves the objective by more
  than its noise: 1 % of T against a window-mean force noise of ~0.3 %).

The protection (:class:`~slipmj.control.observer.Protection`) cuts a slip that accelerates:
the search restarts from the cut torque with the smallest step. Mechanisms: each axle runs
its own search; a group's command is its driving axle's torque (least-slip: the axle whose
search carries the most), every axle getting at most its own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from slipmj.control.adaptive import _driver, free_axles
from slipmj.control.signals import Measurements, RigInfo
from slipmj.control.traction import _SlipLoop, gain, no_extra_gains, split_gains
from slipmj.errors import InputError


class PeakSeekingController(_SlipLoop):
    """``peak-seeking`` (see the module docstring). Gains: period [s], settle_time [s],
    min_elasticity [1], min_step, max_step [1] (relative torque steps), min_torque_step
    [N m], min_slip_target [1] (a creepage floor; alias ``slip_target``); and the observer's
    and protection's keys. Telemetry ``slip_target`` is the
    creepage the search sits at (the last window's mean)."""

    def __init__(self, **gains) -> None:
        g = dict(gains)
        obs, prot = split_gains(g)
        self.period = gain(g, "period", 0.15, low=1e-6)
        self.settle_time = gain(g, "settle_time", 0.05)
        self.min_elasticity = gain(g, "min_elasticity", 0.1)
        self.min_step = gain(g, "min_step", 0.01, low=1e-6)
        self.max_step = gain(g, "max_step", 0.2, low=1e-6)
        self.min_torque_step = gain(g, "min_torque_step", 0.02)
        # a creepage floor: below it the search climbs whatever it observes (where the
        # encoders cannot resolve the creepage, e.g. braking at low speed; slipmj.control.
        # braking sets it); ``slip_target`` is the same key's name in other controllers
        floor = gain(g, "min_slip_target", 0.0)
        self.min_slip_target = max(floor, gain(g, "slip_target", 0.0))
        no_extra_gains(g, "peak-seeking")
        if self.settle_time >= self.period:
            raise InputError("[control]", "settle_time", self.settle_time, "< period")
        if self.min_step > self.max_step:
            raise InputError("[control]", "min_step", self.min_step, "<= max_step")
        super().__init__(obs, prot)

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        super().reset(info, torque)
        self.elasticity = [math.nan] * 4  # the last step's d ln F / d ln xi
        self._reg = 0.01**2  # [1] a 1 % creepage change: the regularisation of eta
        self._prev: list[tuple[float, float] | None] = [None] * 4  # (F [N], xi [1])
        self._t0 = [0.0] * 4
        self._n = [0] * 4
        self._sum_t = [0.0] * 4
        self._sum_x = [0.0] * 4
        self._om0 = [0.0] * 4
        self.target = [0.0] * 4

    def _restart(self, i: int, t: float) -> None:
        self._t0[i], self._n[i], self._sum_t[i], self._sum_x[i] = t, 0, 0.0, 0.0

    def _search(self, m: Measurements) -> None:
        """One sample of each axle's P&O on its own torque ``group_torque[i]``."""
        # Per-sample cost (issue 14): the window's accumulation (most samples' only work)
        # inlined with its lists and constants in locals; a window's end goes to _step()
        prot = self.protection
        cut_now, cap, inf = prot.cut_now, prot.cap, math.inf
        t, ts = m.t, m.sample_period
        settle = self.settle_time - 1e-12
        end = self.period - 0.5 * ts
        t0, count, sum_t, sum_x, om0 = self._t0, self._n, self._sum_t, self._sum_x, self._om0
        obs = self.obs
        w_lp, creep, delivered = obs.omega_filtered, obs.creepage, m.torque_delivered
        for i in range(4):
            if cut_now[i] or cap[i] < inf:
                # a cut holds the torque down: restart from there, smallest step, climbing
                own = self.group_torque
                own[i] = min(own[i], prot.limited[i])
                self._prev[i] = None
                self._restart(i, t)
                continue
            # accumulate axle i's window; at the period's end, (mean F [N], mean xi [1])
            age = t - t0[i]
            if age < settle:
                continue
            if count[i] == 0:
                om0[i] = w_lp[i]
            sum_t[i] += delivered[i]
            sum_x[i] += creep[i]
            count[i] += 1
            if age < end:
                continue
            n = count[i]
            span = n * ts
            j, r = self.info.wheel_inertia[i], self.info.wheel_radius[i]
            force = (sum_t[i] / n - j * (w_lp[i] - om0[i]) / span) / r
            self._step(i, m, force, sum_x[i] / n)

    def _step(self, i: int, m: Measurements, force: float, xi: float) -> None:
        """Axle i's P&O step at its window's end: mean creep force [N] and creepage [1]."""
        own = self.group_torque
        self.target[i] = xi
        prev = self._prev[i]
        if prev is None or min(prev[0], prev[1], force, xi) <= 0.0:
            up, step = True, self.min_step  # nothing to compare yet (or not driving)
        else:
            d_f = math.log(force / prev[0])
            d_x = math.log(xi / prev[1])
            # eta = d ln F / d ln xi, regularised so that a step whose creepage hardly
            # moved (the encoder's noise) does not divide noise by noise
            eta = d_f * d_x / (d_x * d_x + self._reg)
            self.elasticity[i] = eta
            up = eta > self.min_elasticity or xi < self.min_slip_target
            # the step shrinks as the slope flattens (a variable-step P&O, Femia et al.
            # sec. V): full steps on the linear branch, the smallest near eta_min
            frac = (eta - self.min_elasticity) / (1.0 - self.min_elasticity) if up else 0.0
            step = self.min_step + (self.max_step - self.min_step) * min(1.0, frac)
        self._prev[i] = (force, xi)
        delta = max(step * own[i], self.min_torque_step)
        if xi < 0.5 * self.min_slip_target:
            # far below the creepage the encoders resolve (braking from rest): climb by 5 %
            # of the torque limit a period, not by a fraction of a torque that starts at 0
            delta = max(delta, 0.05 * self.info.torque_max)
        own[i] = max(0.0, own[i] + (delta if up else -delta))
        self._restart(i, m.t)

    def update(self, m: Measurements) -> Sequence[float]:
        self.obs.update(m)
        self._search(m)
        own = self.group_torque
        cmd = list(self.torque)
        xi = self.obs.creepage
        cap = self.protection.cap
        for group in self.info.groups:
            if len(group) == 1:  # its own driver, cut or not (what _driver returns)
                k = group[0]
            else:
                k = _driver(own, xi, free_axles(group, cap), self.info.selection)
            top = own[k]
            for i in group:
                x = own[i]
                cmd[i] = top if top < x else x  # min(own[i], own[k]), as the builtin compares
        return self._finish(m, cmd)
