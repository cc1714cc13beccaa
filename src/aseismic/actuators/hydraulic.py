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

import numpy as np

from aseismic._validate import non_negative, positive
from aseismic.errors import InputError

MINERAL_OIL_BULK_MODULUS = 1.38e9
"""Pa: the bulk modulus of a hydraulic mineral oil (200,000 psi), without entrained air."""

def _grown(a, force_input, extra: int, force: int) -> tuple[np.ndarray, np.ndarray]:
    """``a`` with ``extra`` zero states appended, the force state (index ``force``) driving
    ``force_input``; and a zero command column."""
    n = a.shape[0]
    grown = np.zeros((n + extra, n + extra))
    grown[:n, :n] = a
    grown[:n, force] = force_input
    return grown, np.zeros(n + extra)


def _law_closed_around(law, a, force_input, stroke, rate) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """The force state ``f`` of a :class:`ForceLaw` ḟ appended to ``q̇ = a q + force_input f``."""
    n = a.shape[0]
    grown, command = _grown(a, force_input, 1, n)
    grown[n, :n] = law.displacement * stroke + law.velocity * rate
    grown[n, n] = law.force
    command[n] = law.command
    return grown, command, ["f"]


class ForceLaw(NamedTuple):
    """Coefficients of a linear law in the command u, stroke x, stroke rate ẋ and force f:
    ``y = command · u + displacement · x + velocity · ẋ + force · f``.

    :meth:`HydraulicActuator.force_rate` and :meth:`ClosedLoopActuator.force_rate` give ``y = ḟ``
    (eq. 3.7 with the servo loop closed; each coefficient in N/s per unit of its variable);
    the ``incompressible_force`` methods give ``y = f`` (Model 2, eq. 3.28; ``force`` is then 0).
    The command u is in V for a :class:`HydraulicActuator`, in m for a :class:`ClosedLoopActuator`.

    Parameters
    ----------
    command : float
        Per unit of u: N/(s·V) or N/V for a hydraulic actuator, N/(s·m) or N/m for a closed-loop one.
    displacement : float
        Per unit of the stroke x: N/(s·m) in ḟ, N/m in f.
    velocity : float
        Per unit of the stroke rate ẋ: N/m in ḟ, N·s/m in f.
    force : float
        Per unit of f: 1/s in ḟ (−1/τ without force feedback), 0 in f.

    Examples
    --------
    >>> law = ForceLaw(command=1e8, displacement=-1e8, velocity=0.0, force=-100.0)
    >>> law.force, law._fields
    (-100.0, ('command', 'displacement', 'velocity', 'force'))
    """

    command: float
    displacement: float
    velocity: float
    force: float


@dataclass(frozen=True)
class HydraulicActuator:
    """A hydraulic actuator under servo control (eqs. 3.5–3.20), optionally with the lab's valve lag
    and analog differentiator.

    The force obeys eq. 3.7, ``τ ḟ + f = K_f c − C_a ẋ`` with ``K_f = A k_q/k_c``,
    ``τ = V/(2βk_c)`` and ``C_a = A²/k_c``; the servo loop forms the valve command
    ``c* = γ (u − α x − η v − δ f)`` (eqs. 3.17–3.20), where ``v`` is the stroke rate ẋ, or, with
    ``differentiator_hz`` ω_d/2π > 0, the output of an analog differentiator of the position
    signal, ``v = ω_d (x − z)``, ``ż = ω_d (x − z)``. The valve follows its command at once
    (``c = c*``, eq. 3.5) or, with ``valve_bandwidth_hz`` > 0, through the spool's first-order lag
    ``τ_v ċ + c = c*``, ``τ_v = 1/(2π valve_bandwidth_hz)``.

    Parameters
    ----------
    area : float
        Piston area A (m²).
    flow_gain : float
        k_q (m³/s per V of valve input).
    flow_pressure : float
        k_c (m³/s per Pa, i.e. m⁵/(N·s)).
    bulk_modulus : float
        β (Pa).
    volume : float
        V (m³): the oil under compression.
    gain : float
        γ (V/V): the servo amplifier's loop gain.
    position_feedback : float
        α (V/m): the position sensor's gain in the loop (0: open loop).
    velocity_feedback : float
        η (V·s/m).
    force_feedback : float
        δ (V/N): the pressure across the piston.
    valve_bandwidth_hz : float
        The spool's first-order corner (Hz); 0 (default): an ideal valve.
    differentiator_hz : float
        The analog differentiator's corner (Hz) the velocity feedback passes (a state where η > 0);
        0 (default): the ideal rate ẋ.

    Raises
    ------
    InputError
        Naming the field (``actuator.area``, …) for a non-positive A, k_q, k_c, β, V or γ, or a
        negative feedback gain or corner.

    Examples
    --------
    >>> a = HydraulicActuator.from_identified(force_gain=55603.0, time_constant=0.015,  # N/V, s
    ...     area_over_flow_gain=0.15, displacement_gain=39.37, gain=2.5, area=1.14e-3, bulk_modulus=1.38e9)
    >>> round(a.time_constant, 4), round(a.force_gain)  # τ (s) and K_f (N/V) of eqs. 3.21-3.22
    (0.015, 55603)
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
    valve_bandwidth_hz: float = 0.0
    differentiator_hz: float = 0.0

    def __post_init__(self):
        for name in ("area", "flow_gain", "flow_pressure", "bulk_modulus", "volume", "gain"):
            positive(getattr(self, name), f"actuator.{name}")
        for name in ("position_feedback", "velocity_feedback", "force_feedback", "valve_bandwidth_hz",
                     "differentiator_hz"):
            non_negative(getattr(self, name), f"actuator.{name}")

    @classmethod
    def from_identified(cls, *, force_gain: float, time_constant: float, area_over_flow_gain: float,
                        displacement_gain: float, gain: float, area: float, bulk_modulus: float,
                        **options) -> HydraulicActuator:
        """The actuator from the ratios the seed identifies (eqs. 3.21–3.22), unity position feedback.

        Only these ratios enter the dynamics: ``area`` and ``bulk_modulus`` merely apportion them
        among k_q = A/((A/k_q) α), k_c = A k_q/K_f and V = 2βk_cτ.

        Parameters
        ----------
        force_gain : float
            K_f = k_q A/k_c (N/V).
        time_constant : float
            τ = V/(2βk_c) (s).
        area_over_flow_gain : float
            A/k_q in the position sensor's volts (s: V of valve input per V/s of the sensor).
        displacement_gain : float
            α, the position sensor's gain (V/m).
        gain : float
            γ (V/V).
        area, bulk_modulus : float
            A (m²) and β (Pa).
        **options
            Any further field (``velocity_feedback``, ``force_feedback``, ``valve_bandwidth_hz``,
            ``differentiator_hz``).

        Returns
        -------
        HydraulicActuator

        Raises
        ------
        InputError
            Naming the argument that is not positive.

        Examples
        --------
        >>> a = HydraulicActuator.from_identified(force_gain=5.56e4, time_constant=0.015,
        ...     area_over_flow_gain=0.15, displacement_gain=7.0, gain=2.5, area=1e-3, bulk_modulus=1.38e9)
        >>> round(a.velocity_damping / (5.56e4 * 0.15 * 7.0), 12)  # C_a = K_f (A/k_q) α
        1.0
        """
        force_gain = positive(force_gain, "force_gain")
        time_constant = positive(time_constant, "time_constant")
        displacement_gain = positive(displacement_gain, "displacement_gain")
        area, bulk_modulus = positive(area, "area"), positive(bulk_modulus, "bulk_modulus")
        flow_gain = area / (positive(area_over_flow_gain, "area_over_flow_gain") * displacement_gain)
        flow_pressure = area * flow_gain / force_gain
        return cls(area=area, flow_gain=flow_gain, flow_pressure=flow_pressure, bulk_modulus=bulk_modulus,
                   volume=2.0 * bulk_modulus * flow_pressure * time_constant, gain=positive(gain, "gain"),
                   position_feedback=displacement_gain, **options)

    def with_sensor_gain(self, displacement_gain: float) -> HydraulicActuator:
        """The same actuator as identified in its position sensor's volts (K_f, τ, A/k_q and η per
        V/s of the sensor), read through a sensor of ``displacement_gain``: the loop stiffness
        K_f γ α and the natural velocity feedback C_a = K_f (A/k_q) α scale with α.

        Parameters
        ----------
        displacement_gain : float
            The new α (V/m).

        Returns
        -------
        HydraulicActuator

        Raises
        ------
        InputError
            On ``displacement_gain`` if it is not positive, on ``actuator.position_feedback`` if the
            actuator has no position loop to rescale.

        Examples
        --------
        >>> a = HydraulicActuator.from_identified(force_gain=55603.0, time_constant=0.015,  # N/V, s
        ...     area_over_flow_gain=0.15, displacement_gain=39.37, gain=2.5, area=1.14e-3, bulk_modulus=1.38e9)
        >>> round(a.with_sensor_gain(2 * a.position_feedback).velocity_damping / a.velocity_damping, 12)
        2.0
        """
        if self.position_feedback <= 0:
            raise InputError("must be positive to rescale the position sensor", field="actuator.position_feedback")
        scale = positive(displacement_gain, "displacement_gain") / self.position_feedback
        return HydraulicActuator.from_identified(
            force_gain=self.force_gain, time_constant=self.time_constant,
            area_over_flow_gain=self.area / (self.flow_gain * self.position_feedback),
            displacement_gain=displacement_gain, gain=self.gain, area=self.area, bulk_modulus=self.bulk_modulus,
            velocity_feedback=self.velocity_feedback * scale, force_feedback=self.force_feedback,
            valve_bandwidth_hz=self.valve_bandwidth_hz, differentiator_hz=self.differentiator_hz)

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

    @property
    def _differentiated(self) -> bool:
        """Whether the velocity feedback passes the analog differentiator (a state of its own)."""
        return self.differentiator_hz > 0 and self.velocity_feedback > 0

    @property
    def loop_stiffness(self) -> float:
        """K_f γ α (N/m): the static stiffness of the position loop."""
        return self.force_gain * self.gain * self.position_feedback

    def force_rate(self) -> ForceLaw:
        """ḟ as a linear law in (u, x, ẋ, f): eq. 3.7 with the servo loop closed.

        Returns
        -------
        ForceLaw
            ``ḟ = command u + displacement x + velocity ẋ + force f`` (SI, u in V).

        Raises
        ------
        InputError
            On ``actuator.valve_bandwidth_hz`` or ``actuator.differentiator_hz`` (with η > 0) when
            set: their states make ḟ no law in (u, x, ẋ, f) (:meth:`close_around` includes them).

        Examples
        --------
        >>> a = HydraulicActuator.from_identified(force_gain=55603.0, time_constant=0.015,  # N/V, s
        ...     area_over_flow_gain=0.15, displacement_gain=39.37, gain=2.5, area=1.14e-3, bulk_modulus=1.38e9)
        >>> law = a.force_rate()
        >>> round(-1.0 / law.force, 4)  # τ (s), no force feedback
        0.015
        """
        for name, state in (("valve_bandwidth_hz", self.valve_bandwidth_hz > 0),
                            ("differentiator_hz", self._differentiated)):
            if state:
                raise InputError("must be 0 for a force law in (u, x, ẋ, f); use close_around",
                                 field=f"actuator.{name}")
        loop = self.force_gain * self.gain / self.time_constant
        return ForceLaw(
            command=loop,
            displacement=-loop * self.position_feedback,
            velocity=-(loop * self.velocity_feedback + self.velocity_damping / self.time_constant),
            force=-(1.0 + self.force_gain * self.gain * self.force_feedback) / self.time_constant,
        )

    def incompressible_force(self) -> ForceLaw:
        """f as a law in (u, x, ẋ) when the fluid is taken incompressible, ḟ = 0 (Model 2, eq. 3.28);
        its ``force`` coefficient is 0.

        Returns
        -------
        ForceLaw

        Raises
        ------
        InputError
            As :meth:`force_rate`.

        Examples
        --------
        >>> a = HydraulicActuator.from_identified(force_gain=55603.0, time_constant=0.015,  # N/V, s
        ...     area_over_flow_gain=0.15, displacement_gain=39.37, gain=2.5, area=1.14e-3, bulk_modulus=1.38e9)
        >>> round(a.incompressible_force().command / (a.force_gain * a.gain), 12)  # f = K_f γ u at rest
        1.0
        """
        rate = self.force_rate()
        return ForceLaw(-rate.command / rate.force, -rate.displacement / rate.force, -rate.velocity / rate.force, 0.0)

    def close_around(self, a: np.ndarray, force_input: np.ndarray, stroke: np.ndarray,
                     rate: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
        """The actuator closed around a linear mechanical system ``q̇ = a q + force_input f``: its
        states appended to q, ``(spool c, if a valve lag), f, (z, if a differentiator)``.

        With an ideal valve and no differentiator the force row is :meth:`force_rate` (eq. 3.7 with
        the loop closed); otherwise the class docstring's valve command, spool and differentiator.

        Parameters
        ----------
        a : ndarray, shape (n, n)
            The mechanical system's state matrix.
        force_input : ndarray, shape (n,)
            What the actuator's force f (N) adds to q̇.
        stroke, rate : ndarray, shape (n,)
            The rows that read the stroke x (m) and its rate ẋ (m/s) from q.

        Returns
        -------
        a : ndarray, shape (n + k, n + k)
            The closed system's state matrix.
        b : ndarray, shape (n + k,)
            Its column for the command u (V).
        states : list of str
            The k added states' names: ``"spool"``, ``"f"``, ``"z"``.

        Examples
        --------
        >>> import numpy as np
        >>> actuator = HydraulicActuator.from_identified(force_gain=55603.0, time_constant=0.015,  # N/V, s
        ...     area_over_flow_gain=0.15, displacement_gain=39.37, gain=2.5, area=1.14e-3, bulk_modulus=1.38e9)
        >>> a, b, states = actuator.close_around(np.zeros((2, 2)), np.zeros(2), np.eye(2)[0], np.eye(2)[1])
        >>> states, a.shape
        (['f'], (3, 3))
        """
        lagged, filtered = self.valve_bandwidth_hz > 0, self._differentiated
        if not (lagged or filtered):
            return _law_closed_around(self.force_rate(), a, force_input, stroke, rate)
        n = a.shape[0]
        names = (["spool"] if lagged else []) + ["f"] + (["z"] if filtered else [])
        index = {name: n + k for k, name in enumerate(names)}
        grown, command = _grown(a, force_input, len(names), index["f"])
        valve = self._valve_command(grown, index, stroke, rate)
        tau = self.time_constant
        grown[index["f"], :n] = -self.velocity_damping / tau * rate
        grown[index["f"], index["f"]] = -1.0 / tau
        if lagged:
            lag = 1.0 / (2.0 * np.pi * self.valve_bandwidth_hz)
            grown[index["spool"]] += self.gain / lag * valve
            grown[index["spool"], index["spool"]] -= 1.0 / lag
            grown[index["f"], index["spool"]] = self.force_gain / tau
            command[index["spool"]] = self.gain / lag
        else:
            grown[index["f"]] += self.force_gain * self.gain / tau * valve
            command[index["f"]] = self.force_gain * self.gain / tau
        return grown, command, names

    def _valve_command(self, grown: np.ndarray, index: dict, stroke: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The valve command c*/γ as a row over the closed system's states, ``u`` aside: −α x − δ f
        − η v, with v = ẋ or the differentiator's ω_d (x − z), whose row ``ż`` it fills in ``grown``."""
        n = stroke.size
        valve = np.zeros(grown.shape[0])
        valve[:n] = -self.position_feedback * stroke
        valve[index["f"]] = -self.force_feedback
        if "z" in index:
            corner = 2.0 * np.pi * self.differentiator_hz
            grown[index["z"], :n], grown[index["z"], index["z"]] = corner * stroke, -corner
            valve[:n] -= self.velocity_feedback * corner * stroke
            valve[index["z"]] = self.velocity_feedback * corner
        else:
            valve[:n] -= self.velocity_feedback * rate
        return valve


@dataclass(frozen=True)
class ClosedLoopActuator:
    """An actuator under unity position control, by its closed-loop constants (SI units):
    ``time_constant`` · ḟ = ``stiffness`` · (u − x) − ``damping`` · ẋ − f, the command u in m
    (eq. 3.25 divided by 2βk_c/V).

    A :class:`HydraulicActuator` with η = δ = 0 and α = 1 V/m is one with stiffness γ k_q A/k_c,
    time constant V/(2βk_c) and damping A²/k_c; here the damping may also be 0.

    Parameters
    ----------
    stiffness : float
        K = γ k_q A/k_c (N/m): the force per metre of command u − x the loop settles to, positive.
    time_constant : float
        τ = V/(2βk_c) (s), positive.
    damping : float
        C_a = A²/k_c (N·s/m): the natural velocity feedback, ≥ 0.

    Raises
    ------
    InputError
        On ``stiffness`` or ``time_constant`` when not positive, on ``damping`` when negative (an
        :class:`~aseismic.errors.InputTypeError` where one is not a number).

    Examples
    --------
    >>> act = ClosedLoopActuator(stiffness=1e6, time_constant=0.01, damping=2e3)
    >>> act.force_rate()  # ḟ = (K (u − x) − C_a ẋ − f)/τ
    ForceLaw(command=100000000.0, displacement=-100000000.0, velocity=-200000.0, force=-100.0)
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

    def close_around(self, a: np.ndarray, force_input: np.ndarray, stroke: np.ndarray,
                     rate: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[str]]:
        """The actuator's force state appended to ``q̇ = a q + force_input f``, ḟ by :meth:`force_rate`
        (see :meth:`HydraulicActuator.close_around`; here the command column is per m of u).

        Parameters
        ----------
        a : ndarray, shape (n, n)
        force_input, stroke, rate : ndarray, shape (n,)

        Returns
        -------
        a : ndarray, shape (n + 1, n + 1)
        b : ndarray, shape (n + 1,)
        states : list of str
            ``["f"]``.

        Examples
        --------
        >>> import numpy as np
        >>> act = ClosedLoopActuator(stiffness=1e6, time_constant=0.01, damping=0.0)
        >>> act.close_around(np.zeros((2, 2)), np.zeros(2), np.eye(2)[0], np.eye(2)[1])[1][-1]
        np.float64(100000000.0)
        """
        return _law_closed_around(self.force_rate(), a, force_input, stroke, rate)
