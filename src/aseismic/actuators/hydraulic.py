"""The linearized servo-valve/cylinder of seed eqs. 3.5–3.8 and its stabilizing loop (eqs. 3.13–3.20).

Valve ``q = k_q c − k_c f/A`` and cylinder ``q = A ẋ + V/(2βA) ḟ`` give

    ḟ = (2β/V) (A k_q c − k_c f − A² ẋ)                                  (eq. 3.7)

whose ``−A² ẋ`` is the *natural velocity feedback*: the structure the piston pushes on moves the
piston and so changes the force. The servo loop forms the valve input from the command ``u`` and
the actuator's own displacement, velocity and force, ``c = γ (u − α x − η ẋ − δ f)`` (position,
velocity and force feedback of eqs. 3.17–3.20; unity-gain position control is α = the
displacement sensor's gain, η = δ = 0). SI units: m, N, s; commands and valve inputs in volts.

A :class:`ClosedLoopActuator` is the same position-controlled actuator known only by the three
constants of its closed-loop law (eq. 3.25 divided by 2βk_c/V), its command a displacement in m.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from aseismic._validate import non_negative, positive


class ForceLaw(NamedTuple):
    """Coefficients of a linear law in the command u, stroke x, stroke rate ẋ and force f."""

    command: float
    displacement: float
    velocity: float
    force: float


@dataclass(frozen=True)
class HydraulicActuator:
    """A hydraulic actuator under servo control.

    ``area`` A (m²), ``flow_gain`` k_q (m³/s per V of valve input), ``flow_pressure`` k_c
    (m³/s per Pa, i.e. m⁵/(N·s)), ``bulk_modulus`` β (Pa), ``volume`` V (m³); loop gains ``gain`` γ
    (V/V), ``position_feedback`` α (V/m), ``velocity_feedback`` η (V·s/m), ``force_feedback`` δ (V/N).
    """

    area: float
    flow_gain: float
    flow_pressure: float
    bulk_modulus: float
    volume: float
    gain: float
    position_feedback: float = 0.0
    velocity_feedback: float = 0.0
    force_feedback: float = 0.0

    def __post_init__(self):
        for name in ("area", "flow_gain", "flow_pressure", "bulk_modulus", "volume", "gain"):
            positive(getattr(self, name), name)
        for name in ("position_feedback", "velocity_feedback", "force_feedback"):
            non_negative(getattr(self, name), name)

    @classmethod
    def from_identified(cls, *, force_gain: float, time_constant: float, area_over_flow_gain: float,
                        displacement_gain: float, gain: float, area: float, bulk_modulus: float):
        """The actuator from the ratios the seed identifies (eqs. 3.21–3.22), unity position feedback.

        ``force_gain`` k_q A/k_c (N/V), ``time_constant`` V/(2βk_c) (s), ``area_over_flow_gain`` A/k_q
        in the sensors' volts (s: V of valve input per V/s of the displacement sensor),
        ``displacement_gain`` the displacement sensor (V/m). Only these ratios enter the dynamics:
        ``area`` and ``bulk_modulus`` merely apportion them among k_q, k_c and V.
        """
        force_gain = positive(force_gain, "force_gain")
        time_constant = positive(time_constant, "time_constant")
        displacement_gain = positive(displacement_gain, "displacement_gain")
        area, bulk_modulus = positive(area, "area"), positive(bulk_modulus, "bulk_modulus")
        flow_gain = area / (positive(area_over_flow_gain, "area_over_flow_gain") * displacement_gain)
        flow_pressure = area * flow_gain / force_gain
        return cls(area=area, flow_gain=flow_gain, flow_pressure=flow_pressure, bulk_modulus=bulk_modulus,
                   volume=2.0 * bulk_modulus * flow_pressure * time_constant, gain=positive(gain, "gain"),
                   position_feedback=displacement_gain)

    @property
    def time_constant(self) -> float:
        """τ_h = V/(2βk_c) of eq. 3.8 (s)."""
        return self.volume / (2.0 * self.bulk_modulus * self.flow_pressure)

    @property
    def force_gain(self) -> float:
        """k_q A/k_c: the blocked piston's static force per volt of valve input (N/V)."""
        return self.area * self.flow_gain / self.flow_pressure

    @property
    def velocity_damping(self) -> float:
        """A²/k_c: the force lost per unit piston velocity at low frequency (N·s/m)."""
        return self.area**2 / self.flow_pressure

    def force_rate(self) -> ForceLaw:
        """ḟ as a linear law in (u, x, ẋ, f): eq. 3.7 with the servo loop closed."""
        loop = self.force_gain * self.gain / self.time_constant
        return ForceLaw(
            command=loop,
            displacement=-loop * self.position_feedback,
            velocity=-(loop * self.velocity_feedback + self.velocity_damping / self.time_constant),
            force=-(1.0 + self.force_gain * self.gain * self.force_feedback) / self.time_constant,
        )

    def incompressible_force(self) -> ForceLaw:
        """f as a law in (u, x, ẋ) when the fluid is taken incompressible, ḟ = 0 (Model 2, eq. 3.28);
        its ``force`` coefficient is 0."""
        rate = self.force_rate()
        return ForceLaw(-rate.command / rate.force, -rate.displacement / rate.force, -rate.velocity / rate.force, 0.0)


@dataclass(frozen=True)
class ClosedLoopActuator:
    """An actuator under unity position control, by its closed-loop constants (SI units):
    ``time_constant`` · ḟ = ``stiffness`` · (u − x) − ``damping`` · ẋ − f, the command u in m.

    A :class:`HydraulicActuator` with η = δ = 0 and α = 1 V/m is one with stiffness γ k_q A/k_c,
    time constant V/(2βk_c) and damping A²/k_c; here the damping may also be 0.
    """

    stiffness: float
    time_constant: float
    damping: float

    def __post_init__(self):
        positive(self.time_constant, "time_constant")
        positive(self.stiffness, "stiffness")
        non_negative(self.damping, "damping")

    def force_rate(self) -> ForceLaw:
        """ḟ as a linear law in (u, x, ẋ, f)."""
        tau = self.time_constant
        return ForceLaw(self.stiffness / tau, -self.stiffness / tau, -self.damping / tau, -1.0 / tau)

    def incompressible_force(self) -> ForceLaw:
        """f where ḟ = 0 (Model 2); its ``force`` coefficient is 0."""
        return ForceLaw(self.stiffness, -self.stiffness, -self.damping, 0.0)
