"""Per-axle estimates from measured signals only, and the per-axle protection.

:class:`AxleObserver` turns :class:`~slipmj.control.signals.Measurements` into, per axle:

- slip velocity w = r_nom omega - R omega_5 [m/s] and creepage xi = w / max(|R omega_5|,
  v_min), low-passed (``slip_filter_time``) against the encoders' quantisation;
- the transmitted creep force by a disturbance observer,
  F_hat = (T_delivered - J_nom d omega/dt) / r_nom, written without an explicit derivative as
  F_hat = (LP[T] - J (omega - LP[omega]) / tau) / r (LP: first-order low-pass of
  ``force_filter_time`` tau; s/(tau s + 1) omega = (omega - LP[omega]) / tau), then
  low-passed once more (the disturbance-observer anti-slip method of K. Ohishi et al.,
  e.g. "Anti-slip control of electric motor coach based on disturbance observer", IEEE
  AMC 1998);
- a creepage offset learnt while the wheel carries almost no torque (|T| < ``coast_torque``,
  slip not accelerating; time constant ``calibration_time``): at zero torque the true
  creepage is ~0, so what is measured then is the nominal radius's error (r_nom / r - 1,
  7 % for a wheel 4 mm smaller on 60 mm), subtracted from then on (a locomotive's
  wheel-diameter calibration while coasting);
- the slip acceleration dw/dt [m/s^2] (difference of the filtered slip, low-passed);
- the local slope of F_hat against creepage at the frequency of a small torque perturbation
  the controller adds (``dither_frequency``): both signals high-passed, demodulated by sin and
  cos of the perturbation's phase and low-passed over ``slope_memory`` (a lock-in), the slope
  is Re(F / xi) of the two phasors; given as the elasticity eta = (dF/dxi) xi / F [1]: 1 on
  the linear branch, 0 at the adhesion peak, < 0 past it. A lock-in rejects the encoder's and
  the observer's noise that a regression on raw increments would take for slope.

:class:`Protection` is what every shipped controller puts after its own law: a fast cut when
an axle's slip accelerates (``cut_slip_acceleration``) or its slip exceeds ``cut_slip``
(relative to the controller's slip target), at once by ``cut_ratio`` of the command and
then, while the slip still grows, down to ``(1 - cut_depth) r F_hat`` (the force the
contact is carrying now, less a margin: the estimate lags by its filters), holding it
``cut_hold`` then releasing at ``cut_release`` N m/s; the overspeed limit; anti-windup to
the drive's available torque.
Each axle is protected on its own, so a group command cannot let one wheel run away.
"""

from __future__ import annotations

import math

from slipmj.control.signals import Measurements, RigInfo


def _lowpass(ts: float, tau: float) -> float:
    """Coefficient a of y += a (x - y) for a first-order low-pass of time constant tau."""
    return 1.0 if tau <= 0 else 1.0 - math.exp(-ts / tau)


class AxleObserver:
    """Filtered slip, creepage, creep force and slope of four axles (see the module doc)."""

    def __init__(
        self,
        info: RigInfo,
        *,
        slip_filter_time: float = 0.01,
        force_filter_time: float = 0.005,
        accel_filter_time: float = 0.005,
        fast_accel_filter_time: float = 0.003,
        rail_filter_time: float = 0.02,
        slope_memory: float = 0.3,
        min_rail_speed: float = 0.05,
        dither_frequency: float = 3.0,
        coast_torque: float = 0.3,
        calibration_time: float = 0.3,
        track_slope: bool = True,
    ) -> None:
        ts = info.sample_period
        # the lock-in (a quarter of the per-sample work) only for a controller that asks
        # for the slope; without it slope_elasticity() can never tell (None)
        self.track_slope = bool(track_slope)
        self.info = info
        self.ts = ts
        self._a_slip = _lowpass(ts, slip_filter_time)
        self._tau_f = max(force_filter_time, ts)
        self._a_f = _lowpass(ts, self._tau_f)
        self._a_acc = _lowpass(ts, accel_filter_time)
        self._a_fast = _lowpass(ts, fast_accel_filter_time)
        # rail speed: a fading-memory alpha-beta tracker (discounted least squares of a
        # constant-acceleration model, Brookner, Tracking and Kalman Filtering Made Easy,
        # Wiley 1998, ch. 1.2.6: alpha = 1 - lam^2, beta = (1 - lam)^2): the rail's large
        # inertia keeps its acceleration slow, so this removes the rail encoder's noise
        # from every axle's slip without lagging a ramp
        lam = math.exp(-ts / rail_filter_time) if rail_filter_time > 0 else 0.0
        self._rail_ab = (1.0 - lam * lam, (1.0 - lam) ** 2)
        self._a_lock = _lowpass(ts, slope_memory)
        self._settle = int(round(slope_memory / ts))  # samples a fresh lock-in needs
        # at most an eighth of the sample rate, so a period has 8 samples
        self.dither_frequency = min(dither_frequency, 0.125 / ts)
        self._a_hp = 1.0 / (1.0 + 2.0 * math.pi * self.dither_frequency / 4.0 * ts)
        self.vmin = min_rail_speed
        self.coast_torque = coast_torque
        self._a_cal = _lowpass(ts, calibration_time)
        self.reset()

    def reset(self) -> None:
        self.primed = False
        self.slip = [0.0] * 4  # filtered slip velocity [m/s]
        self.creepage = [0.0] * 4  # filtered creepage [1]
        self.rolling_speed = [0.0] * 4  # |R omega_5| [m/s], floored
        self.force = [0.0] * 4  # F_hat [N]
        self.accel = [0.0] * 4  # slip acceleration [m/s^2]
        self.accel_fast = [0.0] * 4  # the same through short filters [m/s^2]
        self._fast = [0.0] * 4  # slip through the short filter [m/s]
        self._rail = [0.0, 0.0]  # tracked rail speed [rad/s] and acceleration [rad/s^2]
        self.elasticity = [1.0] * 4
        self.bias = [0.0] * 4  # learnt creepage offset [1]
        self._t_lp = [0.0] * 4
        self._w_lp = [0.0] * 4
        self._f_raw = [0.0] * 4
        self._lock = [[0.0, 0.0, 0.0, 0.0] for _ in range(4)]  # F sin, F cos, xi sin, xi cos
        self._fresh = [0] * 4  # samples until a forgotten slope is trusted again
        self._hp_f = [0.0] * 4
        self._hp_x = [0.0] * 4
        self._prev_xi = [0.0] * 4
        self._prev_f = [0.0] * 4
        self.phase = 0.0

    def update(self, m: Measurements) -> None:
        """Take one sample; ``phase`` is then that of the torque perturbation [rad]."""
        # Per-sample cost (issue 14): the lists and constants in locals, each filter written
        # as the ``y += a (x - y)`` it was, one read and one write of each list item.
        info = self.info
        ts = self.ts
        a_s, a_f, a_acc = self._a_slip, self._a_f, self._a_acc
        a_l, a_hp = self._a_lock, self._a_hp
        track = self.track_slope
        # the perturbation's phase, for the lock-in only
        sn, cs = (math.sin(self.phase), math.cos(self.phase)) if track else (0.0, 0.0)
        rail = self._rail
        primed = self.primed
        if not primed:
            rail[0], rail[1] = m.omega_rail, 0.0
        else:
            al, be = self._rail_ab
            pred = rail[0] + ts * rail[1]
            res = m.omega_rail - pred
            rail[0] = pred + al * res
            rail[1] += be * res / ts
        om5 = rail[0]
        a_fast = self._a_fast
        radius, rail_radius, inertia = info.wheel_radius, info.rail_radius, info.wheel_inertia
        omega, delivered = m.omega_wheel, m.torque_delivered
        slip, fast, accel, accel_fast = self.slip, self._fast, self.accel, self.accel_fast
        creep, force, bias = self.creepage, self.force, self.bias
        t_lp, w_lp, f_raw = self._t_lp, self._w_lp, self._f_raw
        hp_f, hp_x, prev_xi, prev_f = self._hp_f, self._hp_x, self._prev_xi, self._prev_f
        rolling, fresh, lock = self.rolling_speed, self._fresh, self._lock
        vmin, coast, a_cal, tau_f = self.vmin, self.coast_torque, self._a_cal, self._tau_f
        for i in range(4):
            r = radius[i]
            rolling_v = rail_radius[i] * om5  # R omega_5, once (the same product twice before)
            om = omega[i]
            # abs() written as a comparison (a builtin call less): v is only compared or
            # taken when positive, where both agree, NaN and signed zeros included
            v = rolling_v if rolling_v > 0.0 else -rolling_v
            vf = v if v > vmin else vmin
            w = r * om - rolling_v
            tq = delivered[i]
            if not primed:
                slip[i] = w
                fast[i] = w
                accel[i] = 0.0
                accel_fast[i] = 0.0
                t_lp[i] = tq
                w_lp[i] = om
                f_raw[i] = tq / r
                force[i] = tq / r
                creep[i] = w / vf
                prev_xi[i] = w / vf
                prev_f[i] = tq / r
            prev_slip = slip[i]
            s = prev_slip + a_s * (w - prev_slip)
            slip[i] = s
            a0 = accel[i]
            acc = a0 + a_acc * ((s - prev_slip) / ts - a0)
            accel[i] = acc
            prev_fast = fast[i]
            x = prev_fast + a_fast * (w - prev_fast)
            fast[i] = x
            a0 = accel_fast[i]
            accel_fast[i] = a0 + a_fast * ((x - prev_fast) / ts - a0)
            rolling[i] = vf
            raw_xi = s / vf
            b = bias[i]
            if -coast < tq < coast and -1.0 < acc < 1.0 and v > 1.0:  # abs(tq) < coast ...
                b = bias[i] = b + a_cal * (raw_xi - b)
            xi = creep[i] = raw_xi - b
            tl = t_lp[i]
            tl = t_lp[i] = tl + a_f * (tq - tl)
            wl = w_lp[i]
            wl = w_lp[i] = wl + a_f * (om - wl)
            raw = (tl - inertia[i] * (om - wl) / tau_f) / r
            f = f_raw[i]
            f = f_raw[i] = f + a_f * (raw - f)
            force[i] = f
            if not track:
                continue
            hf = hp_f[i] = a_hp * (hp_f[i] + f - prev_f[i])
            hx = hp_x[i] = a_hp * (hp_x[i] + xi - prev_xi[i])
            prev_xi[i] = xi
            prev_f[i] = f
            if fresh[i]:
                fresh[i] -= 1
            lk = lock[i]
            l0, l1, l2, l3 = lk  # each item read once (y += a (x - y) as before)
            lk[0] = l0 + a_l * (hf * sn - l0)
            lk[1] = l1 + a_l * (hf * cs - l1)
            lk[2] = l2 + a_l * (hx * sn - l2)
            lk[3] = l3 + a_l * (hx * cs - l3)
        self.primed = True
        self.phase += 2.0 * math.pi * self.dither_frequency * ts

    @property
    def omega_filtered(self) -> list[float]:
        """The wheel speeds through the force filter's low-pass [rad/s] (4)."""
        return self._w_lp

    def slope_elasticity(self, i: int, xi_ref: float, min_excitation: float) -> float | None:
        """eta = (dF/dxi) xi_ref / F_hat on axle i, or None while the creepage has moved too
        little (RMS increment sum below ``min_excitation`` x xi_ref) to tell."""
        if self._fresh[i] or not self.track_slope:
            return None  # forgotten since less than slope_memory: still the transient's
        fs, fc, xs, xc = self._lock[i]
        mag2 = xs * xs + xc * xc
        if mag2 <= (min_excitation * xi_ref) ** 2:
            return None
        # F_hat floored at 2 N: at zero torque the ratio is meaningless, the slope is not
        f = self.force[i]
        eta = (fs * xs + fc * xc) / mag2 * xi_ref / (2.0 if 2.0 > f else f)  # max(f, 2.0)
        eta = eta if eta < 2.0 else 2.0  # max(-2.0, min(2.0, eta)), as the builtins compare
        eta = eta if eta > -2.0 else -2.0
        self.elasticity[i] = eta
        return eta

    def forget_slope(self, i: int) -> None:
        self._lock[i] = [0.0, 0.0, 0.0, 0.0]
        self._fresh[i] = self._settle


class Protection:
    """Fast cut, overspeed limit and anti-windup per axle (see the module docstring)."""

    def __init__(
        self,
        info: RigInfo,
        *,
        cut_slip_acceleration: float = 3.0,
        cut_fast_acceleration: float = 12.0,
        cut_slip: float = 4.0,
        cut_depth: float = 0.3,
        cut_ratio: float = 0.75,
        cut_hold: float = 0.05,
        cut_release: float = 10.0,
        cut_kick: float = 1.0,
        windup_margin: float = 0.2,
    ) -> None:
        self.info = info
        self.cut_slip_acceleration = cut_slip_acceleration  # [m/s^2]
        self.cut_fast_acceleration = cut_fast_acceleration  # [m/s^2]
        self.cut_slip = cut_slip  # [1] creepage as a multiple of the slip target
        self.cut_depth = cut_depth  # [1]
        self.cut_ratio = cut_ratio  # [1]
        self.cut_hold = cut_hold  # [s]
        self.cut_release = cut_release  # [N m/s]
        # the kick makes up for the drive's lag within a sample: the deadbeat factor of a
        # first-order rise, (1 - a) / a with a = 1 - exp(-Ts ln 9 / rise), at most cut_kick
        # (1 kHz, 5 ms: a = 0.36, factor 1.8 -> 1); a drive that settles within one sample
        # (50 Hz: a = 1.0) needs none: a kick there would be a whole sample without torque
        rise = info.actuator_rise_time
        a = 1.0 - math.exp(-info.sample_period * math.log(9.0) / rise) if rise > 0 else 1.0
        self.cut_kick = min(cut_kick, (1.0 - a) / a) if a > 0 else cut_kick  # [1]
        self.windup_margin = windup_margin  # [N m]
        self.reset()

    def reset(self) -> None:
        self.cap = [math.inf] * 4
        self.hold_until = [-math.inf] * 4
        self.cuts = [0] * 4
        self.cut_now = [False] * 4
        self.limited = [0.0] * 4  # the commands after the limits, before the kick [N m]

    def sliding(self, obs: AxleObserver, i: int, xi_target: float) -> bool:
        """Whether axle i's slip runs away: accelerating, or far past the target and not
        yet coming back."""
        acc = obs.accel[i]
        # large slip alone is not enough: a wrong nominal radius offsets the measured
        # creepage by a constant (7 % for 4 mm on 60 mm) that grows as slip velocity with
        # speed; a runaway past the peak also accelerates
        fast = self.cut_fast_acceleration
        if fast > 0.0 and obs.accel_fast[i] > fast:
            return True
        return acc > self.cut_slip_acceleration or (
            acc > 0.5 * self.cut_slip_acceleration and obs.creepage[i] > self.cut_slip * xi_target
        )

    def limit(
        self,
        m: Measurements,
        obs: AxleObserver,
        command: list[float],
        xi_target: list[float],
    ) -> list[float]:
        """The four commands after cuts, overspeed and envelope (anti-windup) limits."""
        # Per-sample cost (issue 14): lists and constants in locals; the clamps written as
        # the comparisons max/min make (max(a, b): b if b > a else a; min(a, b): b if b < a
        # else a), so NaN and signed zeros come out as from the builtins.
        info = self.info
        out = list(command)
        t = m.t
        cut_now, hold, cap, cuts, limited = (
            self.cut_now,
            self.hold_until,
            self.cap,
            self.cuts,
            self.limited,
        )
        accel, force = obs.accel, obs.force
        # sliding()'s test inlined (a method call per axle and sample), its constants here
        accel_fast, creep = obs.accel_fast, obs.creepage
        fast = self.cut_fast_acceleration
        check_fast = fast > 0.0
        cut_acc = self.cut_slip_acceleration
        half_acc = 0.5 * cut_acc
        cut_slip = self.cut_slip
        keep = 1.0 - self.cut_ratio
        cut_hold = self.cut_hold
        release = self.cut_release * m.sample_period
        radius = info.wheel_radius
        depth = self.cut_depth
        w_max = info.max_wheel_speed
        taper = 0.98 * w_max
        omega, available, delivered = m.omega_wheel, m.torque_available, m.torque_delivered
        margin, t_max, kick = self.windup_margin, info.torque_max, self.cut_kick
        inf = math.inf
        for i in range(4):
            cut_now[i] = False
            if t < hold[i]:
                # one cut per episode, given cut_hold to act; while the slip still grows the
                # cap follows the force estimate down (it lags the contact by its filters)
                if accel[i] > 0.0:
                    f = force[i]
                    level = (1.0 - depth) * radius[i] * (0 if 0 > f else f)
                    if level < cap[i]:
                        cap[i] = level
            elif (
                (check_fast and accel_fast[i] > fast)
                or accel[i] > cut_acc
                or (accel[i] > half_acc and creep[i] > cut_slip * xi_target[i])
            ):  # sliding(obs, i, xi_target[i])
                cuts[i] += 1
                f = force[i]
                level = (1.0 - depth) * radius[i] * (0.0 if 0.0 > f else f)
                # the estimate lags the contact: at once also cut by cut_ratio of the command
                c = cap[i]
                if level < c:
                    c = level
                x = out[i] * keep
                cap[i] = x if x < c else c
                hold[i] = t + cut_hold
                cut_now[i] = True
            elif cap[i] < inf:
                cap[i] += release
                if cap[i] >= out[i]:
                    cap[i] = inf
            x = out[i]
            c = cap[i]
            if c < x:
                x = c
            om = omega[i]
            om = om if om > 0.0 else -om  # abs(): used only where it is > taper >= 0
            if om > taper:  # taper to zero between 98 % and 100 % of the limit
                q = (w_max - om) / (0.02 * w_max)
                x *= q if q > 0.0 else 0.0
            avail = available[i] + margin
            x = x if x < avail else avail  # max(-avail, min(avail, x))
            x = x if x > -avail else -avail
            x = x if x < t_max else t_max
            x = x if x > -t_max else -t_max
            limited[i] = x
            if kick > 0.0 and c < inf:
                # the drive lags the cap (its torque rise): command below the cap by
                # cut_kick x the delivered torque's excess, so the torque is down in a few
                # samples instead of a few rise times (never below 0, never above the cap;
                # the loops' anti-windup sees ``limited``, not this)
                excess = delivered[i] - c
                if excess > 0.0:
                    q = c - kick * excess
                    if q < x:
                        x = q
                    x = x if x > 0.0 else 0.0
            out[i] = x
        return out
