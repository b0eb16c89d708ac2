"""A user's traction controller: the smallest useful one, to copy.

Run it on the reference model with

    slipmj simulate drop-axle2 --model reference \
        --controller examples.user_controller:SlipVelocityLimiter

(from the repository root, so that ``examples`` is importable), or through the Python API:

    import slipmj
    from examples.user_controller import SlipVelocityLimiter
    result = slipmj.simulate("drop-axle2", model="reference", controller=SlipVelocityLimiter)

The protocol (slipmj.control.traction.TractionController): ``telemetry_names`` (and,
optionally, ``telemetry_units``), ``reset(info, torque)``, ``update(measurements) -> 4
torques``, ``telemetry()``. The controller sees only what the rig measures
(slipmj.control.signals.Measurements: encoder speeds, rail speed, the torque commanded,
delivered and available, the sample time) and the nominal rig data (RigInfo); never the
friction or the creep law. Keyword arguments are its gains (``--gain slip_limit=0.2`` on the
command line).
"""

from __future__ import annotations

from collections.abc import Sequence

from slipmj.control.signals import Measurements, RigInfo


class SlipVelocityLimiter:
    """Per axle: raise the torque at ``ramp`` [N m/s] while the wheel's slip velocity
    r w - R w5 stays under ``slip_limit`` [m/s]; above it, cut the torque by ``cut`` (a
    fraction) and hold it ``hold`` [s]. Knows nothing of the adhesion peak."""

    telemetry_names = ("slip_velocity_1", "slip_velocity_2", "slip_velocity_3", "slip_velocity_4")
    telemetry_units = {"slip_velocity": "m/s"}  # optional: by name or by quantity (no _<axle>)

    def __init__(
        self, slip_limit: float = 0.25, ramp: float = 2.0, cut: float = 0.4, hold: float = 0.2
    ) -> None:
        self.slip_limit = slip_limit
        self.ramp = ramp
        self.cut = cut
        self.hold = hold

    def reset(self, info: RigInfo, torque: Sequence[float]) -> None:
        self.info = info
        self.torque = [float(x) for x in torque]
        self.slip = [0.0] * 4
        self.hold_until = [0.0] * 4

    def update(self, m: Measurements) -> Sequence[float]:
        info = self.info
        for i in range(4):
            self.slip[i] = info.wheel_radius[i] * m.omega_wheel[i] - (
                info.rail_radius[i] * m.omega_rail
            )
            if self.slip[i] > self.slip_limit:
                if m.t >= self.hold_until[i]:
                    self.torque[i] *= 1.0 - self.cut
                    self.hold_until[i] = m.t + self.hold
            elif m.t >= self.hold_until[i]:
                self.torque[i] += self.ramp * m.sample_period
            # stay inside what the motor can give now (anti-windup)
            self.torque[i] = min(self.torque[i], m.torque_available[i], info.torque_max)
        return self.torque

    def telemetry(self) -> Sequence[float]:
        return self.slip
