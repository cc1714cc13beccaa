"""A rig: the truth an experiment runs on, richer than any model identified from it.

A frame on a shake table, with a servo-hydraulic actuator under floor 1 on a chevron brace (active
bracing), or driving a moving mass on the top floor (:class:`~aseismic.actuators.MassDriver`), or
pulling pretensioned tendons to floor 1 through a stiff frame (:class:`~aseismic.actuators.Tendons`).
A rig has as many floors as its frame has masses (the channels ``a1``…``an``, ``x1``…, ``d1``…) and
one actuator.
Its linear physics:

- **Frame** (:class:`Frame`): floor masses, the bare modes (frequencies, damping) and their shapes
  give a full symmetric K and C in modal form, ``K = M Φ Ω² Φ' M``; a frame need not be a shear
  building, so K need not be tridiagonal.
- **Torsional mode** (:class:`TorsionalMode`): a lightly damped mode the uniaxial table excites a
  little (eccentricity) and the accelerometers see, but the centerline actuator does not. It stays
  out of every design model.
- **Actuator** (:class:`~aseismic.actuators.HydraulicActuator`, the one servo-hydraulic model):
  with the servo valve's spool lag, ``τ ḟ + f = K_f c − C_a ẋ_s`` with the valve
  command ``c`` following ``γ (u − α x_s)`` through a first-order valve, the natural velocity
  feedback ``C_a = K_f (A/k_q) α`` and the position loop through the sensor gain ``α`` (V/m), on
  the stroke x_s: floor 1 relative to the table (``x_p``, the bracing), the moving mass relative to
  floor 3 (``x_a``, the mass driver) or the tendons' frame relative to the table (``x_a``, the
  tendons). u (V) is the command into the servo amplifier. Optionally the valve
  command also subtracts the stroke's velocity, from the LVDT's signal through an analog
  differentiator (one more state), and the pressure across the piston (the force f).
- **Tendons** (:class:`~aseismic.actuators.Tendons`, the one tendon model): the actuator moves a
  frame of its own mass on the table; tendons of axial stiffness k_0 at θ join it to floor 1,
  stretched by ``x_a + cos θ · x_1``, so the reported ``f`` is their force above the
  pretension.
- **Shake table** (:class:`ShakeTable`): the slip table under displacement control, a mass on the
  servo's spring and damper. The frame's base shear loads it, so the table acceleration dips at
  the frame's resonances (shake-table–structure interaction: control–structure interaction on the
  table);
  the lab drives it through the *bare* table's compensation (:meth:`Rig.drive`), so the
  acceleration would be flat without a specimen.
- **Attachment** (:class:`CompliantAttachment`, optional): a compliant bracket between the device in the
  bracing's place and floor 1: its node ``x_n`` (relative to the table) carries ``mass`` (taken
  from floor 1's) and joins floor 1 through the spring ``stiffness``; the bracing's actuator and the
  ``floor_force`` input act on the node, and the stroke ``x_p`` reads it (a damper's LVDT that reads
  less than floor 1 is one sign of such a bracket).

:meth:`Rig.plant` is the continuous model: inputs ``drive`` (the table's displacement command, m)
and ``u`` (V); outputs the table acceleration ``xg_dd`` (m/s²), the stroke (``x_p`` or ``x_a``,
the actuator's position sensor), the floor accelerations ``a1..a3`` (m/s², absolute, with
the torsional component where the sensors sit), the mass driver's absolute acceleration ``a_m``,
the actuator force ``f`` (N), and ``x1..x3``, ``d1..d3`` (with an attachment ``x_n``) for reporting.
With ``attached=False`` the actuator is out: the bracing disconnected, the moving mass clamped to its
floor, or the tendons and their frame removed; f = 0.
"""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.actuators import HydraulicActuator, MassDriver, Tendons
from aseismic.errors import InputError, InputTypeError
from aseismic.linear_systems import matrices, resolvent_response
from aseismic.signals import index, indices, si_unit

__all__ = ["FLOORS", "FULL_SCALE_V", "CompliantAttachment", "Frame", "Rig", "Sensor", "ShakeTable", "TorsionalMode"]

FLOORS = 3
"""The floors of the seed's rigs (every preset); a rig itself has as many as its frame's masses
(:attr:`Rig.floors`)."""


def _vector(values, field: str, size: int, check) -> tuple[float, ...]:
    array = _validate.finite_array(values, field, ndim=1)
    if array.size != size:
        raise InputError(f"must hold {size} values, got {array.size}", field=field)
    return tuple(check(float(v), field) for v in array)


@dataclasses.dataclass(frozen=True)
class Frame:
    """Floor masses (kg), bare modes (Hz, damping ratios) and mode shapes (one column per mode,
    any scaling; they must be M-orthogonal)."""

    masses: tuple[float, ...]
    frequencies_hz: tuple[float, ...]
    damping: tuple[float, ...]
    shapes: tuple[tuple[float, ...], ...]

    def __post_init__(self):
        n = len(self.masses)
        _vector(self.masses, "frame.masses", n, _validate.positive)
        _vector(self.frequencies_hz, "frame.frequencies_hz", n, _validate.positive)
        _vector(self.damping, "frame.damping", n, _validate.positive)
        shapes = _validate.finite_array(self.shapes, "frame.shapes", ndim=2)
        if shapes.shape != (n, n):
            raise InputError(f"must be {n}x{n} (one column per mode), got {shapes.shape}", field="frame.shapes")
        gram = shapes.T @ np.diag(self.masses) @ shapes
        off = gram - np.diag(np.diag(gram))
        if np.max(np.abs(off)) > 1e-6 * np.max(np.abs(np.diag(gram))):
            raise InputError("must be orthogonal with respect to the masses", field="frame.shapes")

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, C, K (SI) in modal form."""
        m = np.diag(self.masses)
        shapes = np.asarray(self.shapes, float)
        shapes = shapes / np.sqrt(np.diag(shapes.T @ m @ shapes))  # mass-normalized
        omega = 2.0 * np.pi * np.asarray(self.frequencies_hz)
        left = m @ shapes
        k = left @ np.diag(omega**2) @ left.T
        c = left @ np.diag(2.0 * np.asarray(self.damping) * omega) @ left.T
        return m, (c + c.T) / 2, (k + k.T) / 2


@dataclasses.dataclass(frozen=True)
class TorsionalMode:
    """A mode of unit modal mass at ``frequency_hz`` with ``damping``: the table excites it with
    participation ``participation`` (kg^½) and the floor accelerometers see ``sensor_shape`` (kg^-½)
    of its acceleration, one number per floor."""

    frequency_hz: float
    damping: float
    participation: float
    sensor_shape: tuple[float, ...]

    def __post_init__(self):
        _validate.positive(self.frequency_hz, "torsion.frequency_hz")
        _validate.positive(self.damping, "torsion.damping")
        _validate.non_negative(self.participation, "torsion.participation")
        _validate.finite_array(self.sensor_shape, "torsion.sensor_shape", ndim=1)


@dataclasses.dataclass(frozen=True)
class CompliantAttachment:
    """A compliant attachment between the device in the bracing's place and floor 1: a spring of
    ``stiffness`` (N/m) from floor 1 to a node of ``mass`` (kg, part of floor 1's) that the device
    pushes.

    Parameters
    ----------
    stiffness : float
        The spring (N/m).
    mass : float
        The node's mass (kg), taken out of floor 1's.

    Raises
    ------
    InputError
        On ``attachment.stiffness`` or ``attachment.mass`` if not positive.

    Examples
    --------
    >>> CompliantAttachment(stiffness=2e6, mass=5.0).mass
    5.0
    """

    stiffness: float
    mass: float

    def __post_init__(self):
        _validate.positive(self.stiffness, "attachment.stiffness")
        _validate.positive(self.mass, "attachment.mass")


@dataclasses.dataclass(frozen=True)
class ShakeTable:
    """The slip table (``mass``, kg) under displacement control: the bare table's loop is second
    order at ``bandwidth_hz`` with ``damping`` (its servo spring ``mass ω²``, damper ``2 ζ mass ω``)."""

    mass: float
    bandwidth_hz: float
    damping: float

    def __post_init__(self):
        _validate.positive(self.mass, "table.mass")
        _validate.positive(self.bandwidth_hz, "table.bandwidth_hz")
        _validate.positive(self.damping, "table.damping")

    @property
    def stiffness(self) -> float:
        return self.mass * (2.0 * np.pi * self.bandwidth_hz) ** 2

    @property
    def damper(self) -> float:
        return 2.0 * self.damping * self.mass * 2.0 * np.pi * self.bandwidth_hz

    def bare_response(self, frequency_hz) -> np.ndarray:
        """Acceleration per unit displacement command of the table alone, at ``frequency_hz``."""
        s = 2j * np.pi * np.asarray(frequency_hz, float)
        return s**2 * self.stiffness / (self.mass * s**2 + self.damper * s + self.stiffness)


LAB_PISTON_AREA = np.pi * (0.0381 / 2) ** 2
"""m²: the 3.81 cm (1.5 in) bore of the laboratory's servo-hydraulic actuator."""
FULL_SCALE_V = 10.0
"""Every sensor's conditioned output spans ±10 V (the DSP's and the analyzer's input range)."""


@dataclasses.dataclass(frozen=True)
class Sensor:
    """A measurement channel: ±``span`` (SI) gives ±10 V; ``noise`` is its rms noise floor (SI)."""

    span: float
    noise: float

    def __post_init__(self):
        _validate.positive(self.span, "sensor.span")
        _validate.non_negative(self.noise, "sensor.noise")

    @property
    def gain(self) -> float:
        """Volts per SI unit."""
        return FULL_SCALE_V / self.span


@dataclasses.dataclass(frozen=True)
class Rig:
    """The frame, its torsional mode, the actuator, the table, the sensors by channel name and what
    the actuator drives: the bracing (neither part), a mass driver or tendons; optionally the
    ``attachment`` of the device in the bracing's place to floor 1 (default: rigid). Its physics is
    the module docstring's; :meth:`plant` is its continuous model.

    Parameters
    ----------
    name : str
        The rig's name (and its plant's).
    frame : Frame
        Floor masses (kg), bare modes (Hz, damping ratios) and shapes; n floors.
    torsion : TorsionalMode
        The torsional mode, its ``sensor_shape`` one number per floor.
    actuator : HydraulicActuator
        The one servo-hydraulic actuator (:class:`~aseismic.actuators.HydraulicActuator`).
    table : ShakeTable
        The slip table under displacement control.
    sensors : dict of str to Sensor
        Channel name → its sensor (span for ±10 V, noise floor; SI).
    mass_driver : MassDriver, optional
        The actuator drives this mass on floor n (:class:`~aseismic.actuators.MassDriver`).
    tendons : Tendons, optional
        The actuator pulls floor 1 through these tendons (:class:`~aseismic.actuators.Tendons`):
        stretch ``x_a + x1 cos θ``, force ``f = k0 s + c0 ṡ`` above the pretension.
    attachment : CompliantAttachment, optional
        The bracing's device joined to floor 1 through a spring (default: rigid).

    Raises
    ------
    InputError
        On ``rig.tendons`` for a rig with both a mass driver and tendons; on
        ``torsion.sensor_shape`` when it does not hold one number per floor; on ``rig.attachment``
        for an attachment that is not a :class:`CompliantAttachment`; on ``attachment.mass`` when
        it is not below floor 1's mass.

    Examples
    --------
    >>> import dataclasses, math
    >>> from aseismic.actuators import Tendons
    >>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing  # a rig to change
    >>> braced = notre_dame_bracing()
    >>> pulled = dataclasses.replace(braced, tendons=Tendons(stiffness=1.5e6, angle=math.radians(36.0),
    ...                                                      frame_mass=50.0))
    >>> braced.stroke, pulled.stroke, pulled.channels
    ('x_p', 'x_a', ('x_a', 'a1', 'a2', 'a3'))
    """

    name: str
    frame: Frame
    torsion: TorsionalMode
    actuator: HydraulicActuator
    table: ShakeTable
    sensors: dict[str, Sensor]
    mass_driver: MassDriver | None = None
    tendons: Tendons | None = None
    attachment: CompliantAttachment | None = None

    def __post_init__(self):
        if self.mass_driver is not None and self.tendons is not None:
            raise InputError("a rig has a mass driver or tendons, not both", field="rig.tendons")
        if len(self.torsion.sensor_shape) != self.floors:
            raise InputError(f"must hold one number per floor ({self.floors}), got {len(self.torsion.sensor_shape)}",
                             field="torsion.sensor_shape")
        if self.attachment is not None:
            if not isinstance(self.attachment, CompliantAttachment):
                raise InputTypeError(f"must be a CompliantAttachment, got {type(self.attachment).__name__}",
                                 field="rig.attachment")
            if self.attachment.mass >= self.frame.masses[0]:
                raise InputError(f"must be below floor 1's mass {self.frame.masses[0]:g} kg, got "
                                 f"{self.attachment.mass:g}", field="attachment.mass")

    @property
    def floors(self) -> int:
        """The frame's number of floors (its masses)."""
        return len(self.frame.masses)

    @property
    def stroke(self) -> str:
        """The actuator's stroke channel: ``x_a`` (the mass driver relative to its floor, the tendons'
        frame relative to the table) or ``x_p`` (floor 1 relative to the table, the bracing)."""
        return "x_a" if self.mass_driver is not None or self.tendons is not None else "x_p"

    @property
    def device_coordinate(self) -> str:
        """The coordinate the device between the table and floor 1 (the bracing's actuator, the
        ``floor_force`` input) pushes and its stroke reads: ``x_n`` (the attachment's node) or ``x1``."""
        return "x1" if self.attachment is None else "x_n"

    @property
    def channels(self) -> tuple[str, ...]:
        """The outputs the identification tests record (ẍa1–ẍan, one per floor): the bracing's x_p,
        the floors and f (seed L1146); the mass driver's ẍam and the floors (L1742: the LVDT only
        closes the actuator's loop); the tendons' x_a and the floors (L1351)."""
        floors = tuple(f"a{i}" for i in range(1, self.floors + 1))
        if self.tendons is not None:
            return ("x_a", *floors)
        return ("a_m", *floors) if self.mass_driver is not None else ("x_p", *floors, "f")

    def plant(self, attached: bool = True, table_locked: bool = False, floor_force: bool = False) -> ct.StateSpace:
        """The rig's continuous model (see the module docstring); ``attached``: the actuator in place
        (the bracing connected; the mass driver free to move, else its mass is clamped to its floor);
        ``table_locked``: the table held fixed (the seed's command tests, L340): its coordinate is
        removed, the drive does nothing and ``xg_dd`` is zero; ``floor_force``: one more input ``f1``
        (N), a force between the table and floor 1 pushing floor 1 (or the attachment's node) in +x
        (a device in the bracing's place; the reaction is on the table)."""
        names, mass, damping, stiffness, drive, actuator_force = self._mechanics(attached)
        if table_locked:
            keep = [i for i, name in enumerate(names) if name != "x_t"]
            mass, damping, stiffness = (x[np.ix_(keep, keep)] for x in (mass, damping, stiffness))
            drive, actuator_force, names = np.zeros(len(keep)), actuator_force[keep], [names[i] for i in keep]
        dof = len(names)
        inverse = np.linalg.inv(mass)
        states = names + [f"v_{name}" for name in names]
        a = np.block([[np.zeros((dof, dof)), np.eye(dof)], [-inverse @ stiffness, -inverse @ damping]])
        b = np.zeros((2 * dof, 2))
        b[dof:, 0] = inverse @ drive
        force_input = np.concatenate([np.zeros(dof), inverse @ actuator_force])
        if attached:
            a, b, states = self._with_actuator(a, b, force_input, states, names.index(self._stroke_coordinate))
        if floor_force:
            on_floor_1 = np.zeros(a.shape[0])
            on_floor_1[dof:2 * dof] = inverse[:, names.index(self.device_coordinate)]
            b = np.column_stack([b, on_floor_1])
        return self._outputs(a, b, states, attached, names)

    @property
    def _stroke_coordinate(self) -> str:
        return self.device_coordinate if self.stroke == "x_p" else "x_a"

    def _mechanics(self, attached: bool):
        """Coordinates q = [x_1..x_n (relative to the table), (x_a, the mass driver relative to its
        floor or the tendons' frame relative to the table), (x_n, the attachment's node relative to
        the table), x_t (table), theta (torsion)] and M, C, K, the drive's and the actuator's force
        vectors on them. Each mass enters as ``m T T'`` with T its absolute velocity per q̇; the
        node's mass comes out of floor 1's, the frame's K and C stay."""
        m, c, k = self.frame.matrices()
        n = self.floors
        driver = self.mass_driver is not None and attached
        tendons = self.tendons if attached else None
        node = [] if self.attachment is None else ["x_n"]
        names = [f"x{i}" for i in range(1, n + 1)] + (["x_a"] if driver or tendons else []) + node + ["x_t", "theta"]
        size = len(names)
        unit = {name: np.eye(size)[i] for i, name in enumerate(names)}
        mass = np.zeros((size, size))

        def add(amount, velocity):
            mass[:] += amount * np.outer(velocity, velocity)

        carried = np.diag(m).copy()
        if self.attachment is not None:
            carried[0] -= self.attachment.mass
            add(self.attachment.mass, unit["x_n"] + unit["x_t"])
        for i in range(n):
            add(carried[i], unit[f"x{i + 1}"] + unit["x_t"])
        add(self.table.mass, unit["x_t"])
        add(1.0, self.torsion.participation * unit["x_t"] + unit["theta"])
        if self.mass_driver is not None:
            top = unit[f"x{n}"] + unit["x_t"]
            add(self.mass_driver.fixed_mass, top)
            add(self.mass_driver.moving_mass, top + unit["x_a"] if driver else top)
        if tendons is not None:
            add(tendons.frame_mass, unit["x_a"] + unit["x_t"])
        damping, stiffness = np.zeros_like(mass), np.zeros_like(mass)
        damping[:n, :n], stiffness[:n, :n] = c, k
        if tendons is not None:
            added_damping, added_stiffness = tendons.matrices(unit["x_a"], unit["x1"])
            damping += added_damping
            stiffness += added_stiffness
        if driver:  # the moving mass's suspension along its stroke
            damping += self.mass_driver.damping * np.outer(unit["x_a"], unit["x_a"])
            stiffness += self.mass_driver.stiffness * np.outer(unit["x_a"], unit["x_a"])
        if self.attachment is not None:
            spring = unit["x_n"] - unit["x1"]
            stiffness += self.attachment.stiffness * np.outer(spring, spring)
        table = names.index("x_t")
        damping[table, table], stiffness[table, table] = self.table.damper, self.table.stiffness
        omega_t = 2.0 * np.pi * self.torsion.frequency_hz
        damping[-1, -1], stiffness[-1, -1] = 2.0 * self.torsion.damping * omega_t, omega_t**2
        # The bracing pushes floor 1 (or the attachment's node) against the table; the mass driver its
        # mass against floor n; the tendons' actuator their frame against the table.
        actuator_force = unit["x_a"] if driver or tendons else unit[self.device_coordinate]
        return names, mass, damping, stiffness, self.table.stiffness * unit["x_t"], actuator_force

    def _with_actuator(self, a, b, force_input, states, stroke):
        """The actuator's states (:meth:`HydraulicActuator.close_around`) appended, its loops and
        natural velocity feedback acting on the coordinate number ``stroke``."""
        size = a.shape[0]
        unit = np.eye(size)
        grown, command, added = self.actuator.close_around(a, force_input, unit[stroke], unit[size // 2 + stroke])
        inputs = np.zeros((grown.shape[0], b.shape[1]))
        inputs[:size] = b
        inputs[:, 1] = command
        return grown, inputs, [*states, *added]

    def _outputs(self, a, b, states, attached: bool, coordinates) -> ct.StateSpace:
        n = self.floors
        size = a.shape[0]
        dof = len(coordinates)
        position = {name: k for k, name in enumerate(states)}

        none = np.zeros(b.shape[1])

        def state_row(name):
            row = np.zeros(size)
            if name in position:
                row[position[name]] = 1.0
            return row

        def acceleration(name):
            if name not in coordinates:
                return np.zeros(size), none
            k = coordinates.index(name)
            return a[dof + k], b[dof + k]

        table_a, table_b = acceleration("x_t")
        twist_a, twist_b = acceleration("theta")
        rows = {"xg_dd": (table_a, table_b), self.stroke: (state_row(self._stroke_coordinate), none)}
        for i in range(1, n + 1):
            floor_a, floor_b = acceleration(f"x{i}")
            shape = self.torsion.sensor_shape[i - 1]
            rows[f"a{i}"] = (floor_a + table_a + shape * twist_a, floor_b + table_b + shape * twist_b)
        if self.mass_driver is not None:  # on the centerline: no torsion
            stroke_a, stroke_b = acceleration("x_a")
            top_a, top_b = acceleration(f"x{n}")
            rows["a_m"] = (top_a + stroke_a + table_a, top_b + stroke_b + table_b)
        rows["f"] = (self._force_row(a, states, attached, coordinates), none)
        for i in range(1, n + 1):
            rows[f"x{i}"] = (state_row(f"x{i}"), none)
        for i in range(1, n + 1):
            below = state_row(f"x{i - 1}") if i > 1 else 0.0
            rows[f"d{i}"] = (state_row(f"x{i}") - below, none)
        if self.attachment is not None:
            rows["x_n"] = (state_row("x_n"), none)
        c = np.array([row for row, _ in rows.values()])
        d = np.array([feed for _, feed in rows.values()])
        detached = (" (mass driver clamped)" if self.mass_driver is not None else
                    " (tendons removed)" if self.tendons is not None else " (bracing detached)")
        return ct.ss(a, b, c, d, inputs=["drive", "u", "f1"][: b.shape[1]], outputs=list(rows), states=states,
                     name=f"{self.name}{'' if attached else detached}")

    def _force_row(self, a, states, attached: bool, coordinates) -> np.ndarray:
        """The reported force: the actuator's, or the tendons' above their pretension."""
        row = np.zeros(a.shape[0])
        if not attached:
            return row
        if self.tendons is None:
            row[states.index("f")] = 1.0
            return row
        dof = len(coordinates)
        unit = {name: np.eye(dof)[i] for i, name in enumerate(coordinates)}
        row[:dof], row[dof:2 * dof] = self.tendons.force(unit["x_a"], unit["x1"])
        return row

    def softened(self, fraction: float) -> Rig:
        """The rig after its structure softened by ``fraction`` (seed L1460: about 1 % in the first three
        frequencies over the weeks between identification and control tests): the frame's bare
        frequencies and, with them, the tendons' stiffness (as a frequency) lowered by ``fraction``."""
        if not 0.0 <= _validate.finite_number(fraction, "fraction") < 0.5:
            raise InputError(f"must be in [0, 0.5), got {fraction:g}", field="fraction")
        keep = 1.0 - fraction
        frame = dataclasses.replace(self.frame, frequencies_hz=tuple(f * keep for f in self.frame.frequencies_hz))
        tendons = None if self.tendons is None else dataclasses.replace(self.tendons,
                                                                        stiffness=self.tendons.stiffness * keep**2)
        return dataclasses.replace(self, frame=frame, tendons=tendons)

    def calibration(self, channels) -> dict[str, dict]:
        """What each of ``channels`` holds when recorded in volts, as the record's calibration
        (:class:`~aseismic.measured.TestRecord`, written as the datasets' attributes): ``unit`` V,
        the sensor's ``sensor_unit`` (SI) and ``sensor_sensitivity`` (V per SI unit, ±10 V over
        its span) and its ``location``; the command ``u`` is V at the servo controller.

        Parameters
        ----------
        channels : iterable of str
            Channel names (those without a sensor, other than ``u``, are left out).

        Returns
        -------
        dict
            Channel → attributes.

        Examples
        --------
        >>> from aseismic.dissertation.chapter_4.rig import notre_dame_bracing
        >>> notre_dame_bracing().calibration(["a1"])["a1"]["sensor_sensitivity"]
        0.5
        """
        found = {}
        for name in channels:
            if name in self.sensors:
                found[name] = {"unit": "V", "sensor_unit": si_unit(name) or "SI",
                               "sensor_sensitivity": self.sensors[name].gain, "location": _location(name)}
            elif name == "u":
                found[name] = {"unit": "V", "location": "the actuator's command at its servo controller"}
        return found

    def volts(self, signals: dict) -> dict:
        """``signals`` (name → SI values) as their sensors' volts; channels without a sensor as given."""
        return {name: values * self.sensors[name].gain if name in self.sensors else values
                for name, values in signals.items()}

    def drive(self, acceleration: np.ndarray, fs: float) -> np.ndarray:
        """The table's displacement command that makes the *bare* table (no specimen) follow the
        periodic ``acceleration`` (sampled at ``fs``): its spectrum divided by the bare table's
        acceleration response, line by line (the mean and any line at 0 Hz are left out)."""
        values = _validate.finite_array(acceleration, "acceleration", ndim=1, min_size=2)
        spectrum = np.fft.rfft(values)
        frequency = np.fft.rfftfreq(values.size, 1.0 / _validate.positive(fs, "fs"))
        command = np.zeros_like(spectrum)
        lines = frequency > 0
        command[lines] = spectrum[lines] / self.table.bare_response(frequency[lines])
        return np.fft.irfft(command, values.size)

    def frequency_response(self, outputs, input: str, frequency_hz, attached: bool = True) -> np.ndarray:
        """The complex response of each of ``outputs`` (a list of names) to ``input`` at
        ``frequency_hz`` (outputs x frequencies), from one plant and one resolvent."""
        plant = self.plant(attached)
        rows = indices(outputs, plant.output_labels, "outputs")
        column = index(input, plant.input_labels, "input")
        s = 2j * np.pi * np.asarray(frequency_hz, float)
        a, b, c, d = matrices(plant)
        return resolvent_response(a, b[:, column], c[rows], d[rows, column], s)


_LOCATIONS = {"xg_dd": "the shake table", "x_p": "floor 1 relative to the table (the bracing's stroke)",
              "x_a": "the actuator's stroke", "a_m": "the mass driver", "f": "the actuator's load cell"}


def _location(name: str) -> str:
    """Where the sensor of channel ``name`` is."""
    if name in _LOCATIONS:
        return _LOCATIONS[name]
    return f"floor {name[1:]}" if name[:1] == "a" and name[1:].isdigit() else ""
