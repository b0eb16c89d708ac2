"""The paper's fuzzy slip controller (:class:`slipmj.control.SlipController`) over B simulations.

Knows nothing of MuJoCo: arrays of speeds in, arrays of torque commands out. Built from the
B scalar controllers the single runs would use (:func:`slipmj.run.simulate.make_run_controller`)
through their public :meth:`~slipmj.control.SlipController.sample_constants`, so every gain,
radius and slip target is the one the single run has. Every mechanism and selection rule in
one batch: each axle's driving axle is found as the first extreme creepage among its group's
axles (the scalar loop's strict comparisons in axle order pick the first one too), then one
surface evaluation over all B x 4 axles (axles of one group get the same inputs, so the same
output). The operations are the scalar ones in the same order, so each simulation's commands
equal its single run's (tests/test_batch.py). A slip-target schedule (a law whose peak moves
with speed) is looked up for all scheduled simulations at once (:class:`VectorSchedule`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from slipmj.control.mechanisms import SlipController


class VectorSurface:
    """:class:`slipmj.control.CompiledSurface` evaluated over arrays (the same bilinear
    steps as its scalar call, from its public grids and values)."""

    def __init__(self, surface) -> None:
        eg, rg = surface.error_grid, surface.rate_grid
        self.ne, self.nr = int(eg.size), int(rg.size)
        self.e0, self.e1 = float(eg[0]), float(eg[-1])
        self.r0, self.r1 = float(rg[0]), float(rg[-1])
        self.ie = (self.ne - 1) / (self.e1 - self.e0)
        self.ir = (self.nr - 1) / (self.r1 - self.r0)
        z = np.asarray(surface.values, dtype=float).ravel()
        self.z = z
        # the four corners of each cell k = i nr + j: (z[k], z[k + nr], z[k + 1], z[k + nr + 1])
        nr = self.nr
        cells = np.arange(z.size - nr - 1)
        self.corners = np.stack([z[cells], z[cells + nr], z[cells + 1], z[cells + nr + 1]], axis=1)

    def __call__(self, error: np.ndarray, rate: np.ndarray) -> np.ndarray:
        fe = (error - self.e0) * self.ie
        fe[error <= self.e0] = 0.0
        fe[error >= self.e1] = self.ne - 1.0
        fr = (rate - self.r0) * self.ir
        fr[rate <= self.r0] = 0.0
        fr[rate >= self.r1] = self.nr - 1.0
        i = fe.astype(np.int64)
        np.minimum(i, self.ne - 2, out=i)
        j = fr.astype(np.int64)
        np.minimum(j, self.nr - 2, out=j)
        ae = fe - i
        ar = fr - j
        c = self.corners[i * self.nr + j]  # one gather: (..., 4)
        z00, z10, z01, z11 = c[..., 0], c[..., 1], c[..., 2], c[..., 3]
        lo = z00 + (z10 - z00) * ae
        hi = z01 + (z11 - z01) * ae
        return lo + (hi - lo) * ar


class VectorSchedule:
    """The slip-target schedules of the simulations that have one, evaluated together:
    :func:`slipmj.control.controller_settings.interp_clamped` over arrays (the bisection's
    interval is the last speed <= v; the same interpolation arithmetic)."""

    def __init__(self, schedules: Sequence) -> None:
        self.sims = np.array([b for b, s in enumerate(schedules) if s is not None])
        rows = [schedules[b][i] for b in self.sims for i in range(4)]
        width = max(len(v) for v, _x in rows)
        self.speeds = np.full((len(rows), width), np.inf)  # padded: never <= a speed
        self.values = np.zeros((len(rows), width))
        for k, (v, x) in enumerate(rows):
            self.speeds[k, : len(v)] = v
            self.values[k, : len(x)] = x
        self.last = np.array([len(v) - 1 for v, _x in rows])
        self.rows = np.arange(len(rows))

    def __call__(self, speed: np.ndarray) -> np.ndarray:
        """Targets (n, 4) at rail surface speeds ``speed`` (n, 4) [m/s] of the scheduled sims."""
        v = speed.reshape(-1)
        s, x, rows, last = self.speeds, self.values, self.rows, self.last
        lo = (s <= v[:, None]).sum(axis=1) - 1
        np.clip(lo, 0, last - 1, out=lo)
        s0, s1 = s[rows, lo], s[rows, lo + 1]
        x0, x1 = x[rows, lo], x[rows, lo + 1]
        out = x0 + (v - s0) / (s1 - s0) * (x1 - x0)
        out = np.where(v >= s[rows, last], x[rows, last], out)
        out = np.where(v <= s[:, 0], x[:, 0], out)
        return out.reshape(speed.shape)


class VectorSlipController:
    """B :class:`SlipController` s (any modes and selections, one compiled surface),
    stepped together.

    ``update(omega_wheel (B, 4), omega_rail (B,))`` returns the (B, 4) torque commands [N m];
    ``telemetry()`` the (B, 24) values in :data:`slipmj.control.TELEMETRY_NAMES` order.
    """

    def __init__(self, controllers: Sequence[SlipController]) -> None:
        first = controllers[0]
        for c in controllers:
            if c.surface is not first.surface and c.groups:
                raise ValueError("batch controllers must share one compiled surface")
        self.telemetry_names = first.telemetry_names
        self.telemetry_units = getattr(first, "telemetry_units", {})
        with_surface = next((c for c in controllers if c.groups), None)
        self.surface = VectorSurface(with_surface.surface) if with_surface else None
        consts = [c.sample_constants() for c in controllers]
        n = len(controllers)

        def col(values) -> np.ndarray:
            return np.array(values, dtype=float)[:, None]

        self.ts = col([k["sample_period"] for k in consts])
        self.alpha = col([k["rate_alpha"] for k in consts])
        self.step = col([k["torque_step"] for k in consts])
        self.inv_rs = col([k["inv_rate_scale"] for k in consts])
        self.lo = col([c.torque_min for c in controllers])
        self.hi = col([c.torque_max for c in controllers])
        self.vmin = col([c.min_rail_speed for c in controllers])
        self.r = np.array([c.wheel_radii for c in controllers], dtype=float)
        self.rr = np.array([c.rail_radii for c in controllers], dtype=float)
        self.xs = np.array([c.slip_target for c in controllers], dtype=float)
        self.ixs = np.array([k["inv_slip_target"] for k in consts], dtype=float)
        self.schedules = [k["slip_target_schedule"] for k in consts]
        self.any_schedule = any(s is not None for s in self.schedules)
        if self.any_schedule:
            self.schedule = VectorSchedule(self.schedules)
        # members[b, i, j]: axle j is in axle i's group (sim b); sign: +1 least-slip (argmin
        # of xi), -1 largest-slip (argmin of -xi: the same comparisons, negated exactly)
        self.members = np.zeros((n, 4, 4), dtype=bool)
        for b, c in enumerate(controllers):
            for group in c.groups:
                for i in group:
                    self.members[b, i, list(group)] = True
        self.controlled = self.members.any(axis=2)
        self.any_control = bool(self.controlled.any())
        self.row4 = 4 * np.arange(n)[:, None]
        self.sign = col([1.0 if k["least_slip"] else -1.0 for k in consts])[:, :, None]
        self.torque = np.array([c.torque for c in controllers], dtype=float)
        self.creepage = np.zeros((n, 4))
        self.slip_error = np.zeros((n, 4))
        self.slip_rate = np.zeros((n, 4))
        self.torque_rate = np.zeros((n, 4))
        self.driver = np.zeros((n, 4))
        self.primed = False

    def _targets(self, omega_rail: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        xs, ixs = self.xs.copy(), self.ixs.copy()
        sims = self.schedule.sims
        x = self.schedule(np.abs(self.rr[sims] * omega_rail[sims, None]))
        xs[sims] = x
        ixs[sims] = 1.0 / x
        self.ixs = ixs
        return xs, ixs

    def update(self, omega_wheel: np.ndarray, omega_rail: np.ndarray) -> np.ndarray:
        w5 = omega_rail[:, None]
        xs, ixs = self._targets(omega_rail) if self.any_schedule else (self.xs, self.ixs)
        rw = self.rr * w5
        v = np.abs(rw)
        np.maximum(v, self.vmin, out=v)  # as 'if v < vmin: v = vmin' (v >= 0, no NaN here)
        xi = (self.r * omega_wheel - rw) / v
        e = (xi - xs) * ixs
        if self.primed:
            self.slip_rate = self.slip_rate + self.alpha * (
                (e - self.slip_error) / self.ts - self.slip_rate
            )
        self.creepage, self.slip_error = xi, e
        self.primed = True
        if not self.any_control:
            return self.torque
        # each axle's driver: the first extreme creepage of its group
        key = np.where(self.members, (self.sign * xi[:, None, :]), np.inf)
        k = key.argmin(axis=2)
        k4 = k + self.row4  # flat index of each axle's driver
        ek = e.reshape(-1)[k4]
        rk = self.slip_rate.reshape(-1)[k4]
        u = self.surface(ek, rk * self.inv_rs)  # type: ignore[misc]
        x = self.torque + self.step * u
        x = np.where(x < self.lo, self.lo, np.where(x > self.hi, self.hi, x))
        ctl = self.controlled
        self.torque = np.where(ctl, x, self.torque)
        self.torque_rate = np.where(ctl, u, self.torque_rate)
        self.driver = np.where(ctl, k + 1.0, self.driver)
        return self.torque

    def native(self, kern, sims: np.ndarray, omega_rail: np.ndarray):
        """This controller as the C kernel's ``Controller`` (slipmj/csrc/rigbatch.c: the
        same steps as :meth:`update`), from its present state on: the kernel reads the
        speeds of simulations ``sims`` of the batch and updates the state arrays here in place
        (``telemetry()`` reads them), so :meth:`update` must not be called afterwards.
        ``omega_rail``: the batch's (B,) rail speeds the kernel reads (the schedules')."""
        f = np.ascontiguousarray
        for name in ("torque", "creepage", "slip_error", "slip_rate", "torque_rate", "driver"):
            setattr(self, name, np.array(getattr(self, name), dtype=float))
        xs, ixs = np.array(self.xs, dtype=float), np.array(self.ixs, dtype=float)
        targets = None
        if self.any_schedule:
            sched, rr = self.schedule, self.rr

            def targets() -> None:  # as _targets, into the kernel's arrays
                ss = sched.sims
                x = sched(np.abs(rr[ss] * omega_rail[sims[ss], None]))
                xs[ss] = x
                ixs[ss] = 1.0 / x

        s = self.surface
        grid = (s.ne, s.nr, s.e0, s.e1, s.r0, s.r1, s.ie, s.ir) if s else (2, 2, 0, 1, 0, 1, 1, 1)
        arrays = {
            "ts": f(self.ts[:, 0]),
            "alpha": f(self.alpha[:, 0]),
            "step": f(self.step[:, 0]),
            "inv_rs": f(self.inv_rs[:, 0]),
            "lo": f(self.lo[:, 0]),
            "hi": f(self.hi[:, 0]),
            "vmin": f(self.vmin[:, 0]),
            "sign": f(self.sign.reshape(-1)),
            "r": f(self.r, dtype=float),
            "rr": f(self.rr, dtype=float),
            "xs": xs,
            "ixs": ixs,
            "controlled": self.controlled.astype(float),
            "members": self.members.reshape(len(sims), 16).astype(float),
            "torque": self.torque,
            "creepage": self.creepage,
            "slip_error": self.slip_error,
            "slip_rate": self.slip_rate,
            "torque_rate": self.torque_rate,
            "driver": self.driver,
            "corners": f(s.corners if s else np.zeros((1, 4)), dtype=float),
        }
        self._native_arrays = arrays  # the kernel holds their buffers; keep them alive
        idx = [int(b) for b in sims]
        return kern.Controller(idx, targets, grid, self.any_control, self.primed, arrays)

    def telemetry(self) -> np.ndarray:
        return np.concatenate(
            [
                self.creepage,
                self.slip_error,
                self.slip_rate,
                self.torque,
                self.torque_rate,
                self.driver,
            ],
            axis=1,
        )
