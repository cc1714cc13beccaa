"""The seed's three actuator configurations as mechanisms (section 3.3), rebuilt from their
equations of motion (the printed matrices of eqs. 3.26, 3.36 and 3.46 lost signs and terms).

* Active bracing (eq. 3.23): the actuator, on a rigid brace from the ground, pushes floor 1; its
  stroke is x1. Under a higher floor i the brace stands on floor i − 1 and the stroke is the drift
  ``di = xi − x(i−1)``.
* Active tendons (eqs. 3.33–3.34, :class:`Tendons`): the actuator moves a frame of mass m0 that
  pulls floor 1 through tendons at angle θ; the tendon stretch is ``xp + x1 cos θ``; the stroke is
  ``xp``.
* Active mass driver (eqs. 3.43–3.44): the actuator pushes the moving mass against the floor it
  rides on; the stroke is ``xp = x2 − x1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic._validate import finite_number, non_negative, positive
from aseismic.actuators.mechanism import Mechanism
from aseismic.errors import InputError, InputTypeError
from aseismic.structures import ShearBuilding


def _shear_building(building) -> None:
    if not isinstance(building, ShearBuilding):
        raise InputTypeError(f"must be a ShearBuilding, got {type(building).__name__}", field="building")


def active_bracing(building: ShearBuilding, floor: int = 1) -> Mechanism:
    """A shear building with the actuator braced under ``floor``: to the ground under floor 1
    (eq. 3.23), else to floor ``floor − 1``, which it pushes back; a higher floor's stroke is the
    extra output ``d<floor>`` (the drift), its rate ``d<floor>_dot``.

    The mechanism is ``M ẍ + C ẋ + K x = b f − M 1 ẍg`` with the building's M, C, K and
    ``b = e_floor − e_(floor−1)`` (``b = e_1`` under floor 1): the actuator's force f (N) pushes
    floor ``floor`` in the positive direction and the floor below back, and its stroke ``b'x`` is
    ``x1`` (m) under floor 1, else the drift ``x_floor − x_(floor−1)``.

    Parameters
    ----------
    building : ShearBuilding
        The n-story building (kg, N·s/m, N/m).
    floor : int
        The floor (1-based, 1 ≤ floor ≤ n) the actuator pushes; default 1.

    Returns
    -------
    Mechanism
        Named ``<building.name>-active-bracing``, coordinates ``x1 … xn`` (m, relative to the
        ground), stroke ``x1`` and rate ``v1`` under floor 1, else the extra outputs ``d<floor>``
        (m) and ``d<floor>_dot`` (m/s).

    Raises
    ------
    InputError
        On ``building`` when it is not a :class:`~aseismic.structures.ShearBuilding`; on ``floor``
        when it is not an integer in 1 … n.

    Examples
    --------
    >>> from aseismic.structures import ShearBuilding, story_stiffness
    >>> building = ShearBuilding(mass=[100.0, 100.0], damping=[[0.0, 0.0], [0.0, 0.0]],
    ...                          stiffness=story_stiffness([2e5, 1e5]))
    >>> braced = active_bracing(building, floor=2)
    >>> braced.stroke, braced.force.tolist()  # the drift x2 − x1; f pushes floor 2 and floor 1 back
    ('d2', [-1.0, 1.0])
    """
    _shear_building(building)
    coordinates = tuple(f"x{i}" for i in range(1, building.n + 1))
    force = -building.device_location(floor)  # +1 on the floor, −1 on the one below: also the drift
    if floor == 1:
        stroke, rate, outputs = "x1", "v1", {}
    else:
        stroke, rate = f"d{floor}", f"d{floor}_dot"
        outputs = {stroke: (force, np.zeros(building.n)), rate: (np.zeros(building.n), force)}
    return Mechanism(f"{building.name}-active-bracing", coordinates, building.mass, building.damping,
                     building.stiffness, force, stroke=stroke, stroke_rate=rate, outputs=outputs)


def building_alone(building: ShearBuilding) -> Mechanism:
    """The shear building with the bracing removed: nothing pushes it (its ``f`` input is unused).

    ``M ẍ + C ẋ + K x = −M 1 ẍg``: the mechanism of :func:`active_bracing` under floor 1 with
    ``b = 0``, its stroke ``x1`` and rate ``v1`` kept so that the models of
    :mod:`aseismic.actuators` still build (the uncontrolled reference).

    Parameters
    ----------
    building : ShearBuilding
        The n-story building (kg, N·s/m, N/m).

    Returns
    -------
    Mechanism
        Named ``building.name``, coordinates ``x1 … xn`` (m), force direction zero.

    Raises
    ------
    InputError
        On ``building`` when it is not a :class:`~aseismic.structures.ShearBuilding`.

    Examples
    --------
    >>> from aseismic.structures import ShearBuilding
    >>> alone = building_alone(ShearBuilding(mass=[1000.0], damping=[[0.0]], stiffness=[[1.0e6]]))
    >>> alone.force.tolist(), alone.natural_frequencies_hz().round(3).tolist()  # Hz
    ([0.0], [5.033])
    """
    bracing = active_bracing(building)
    return Mechanism(building.name, bracing.coordinates, bracing.mass, bracing.damping, bracing.stiffness,
                     np.zeros(building.n), stroke="x1", stroke_rate="v1")


@dataclass(frozen=True)
class Tendons:
    """Active tendons (seed Fig. 3.10, chs. 3 and 5): the actuator moves a frame that pulls floor 1
    through pretensioned tendons; SI units.

    The tendons, of axial ``stiffness`` k0 and ``damping`` c0 (all tendons together), run at
    ``angle`` θ to the horizontal from the frame (``frame_mass`` m0, with the actuator's rod and
    piston) to floor 1. With x_p the frame's and x1 floor 1's displacement (relative to the ground)
    they stretch by, and pull with (their force above the pretension),

        s = x_p + x1 cos θ,    f0 = k0 s + c0 ṡ.

    :meth:`mechanism` puts them under a shear building (eqs. 3.33–3.34), :meth:`grounded` holds
    their frame; the lab's rigs (:class:`aseismic.lab.rig.Rig`) take the same tendons.

    Parameters
    ----------
    stiffness : float
        k0 (N/m) of all tendons along their axis, positive.
    angle : float
        θ (rad), 0 ≤ θ < π/2: the tendons' angle to the horizontal.
    frame_mass : float
        m0 (kg): the frame, the actuator's rod and piston, positive.
    damping : float
        c0 (N·s/m) of all tendons together, ≥ 0; default 0.

    Raises
    ------
    InputError
        Naming the field: ``tendons.stiffness`` or ``tendons.frame_mass`` when not positive,
        ``tendons.damping`` when negative, ``tendons.angle`` when outside [0, π/2) (an
        :class:`~aseismic.errors.InputTypeError` where a field is not a number).

    Examples
    --------
    >>> import numpy as np
    >>> from aseismic.structures import ShearBuilding
    >>> tendons = Tendons(stiffness=2e5, angle=np.radians(36.0), frame_mass=5.0)
    >>> building = ShearBuilding(mass=[[100.0]], damping=[[50.0]], stiffness=[[1e5]])
    >>> tendons.mechanism(building).outputs["f0"][0].round(3).tolist()  # f0 per (xp, x1), N/m
    [200000.0, 161803.399]
    >>> round(float(tendons.grounded(building).stiffness[0, 0]))  # k + k0 cos²θ (N/m)
    230902
    """

    stiffness: float
    angle: float
    frame_mass: float
    damping: float = 0.0

    def __post_init__(self):
        positive(self.stiffness, "tendons.stiffness")
        positive(self.frame_mass, "tendons.frame_mass")
        non_negative(self.damping, "tendons.damping")
        if not 0.0 <= finite_number(self.angle, "tendons.angle") < np.pi / 2:
            raise InputError(f"must be in [0, π/2) rad, got {self.angle:g}", field="tendons.angle")

    def stretch(self, frame, floor) -> np.ndarray:
        """The stretch ``s = x_p + x1 cos θ`` (m).

        Parameters
        ----------
        frame, floor : array_like of float
            x_p and x1 (m), or their coefficients over some coordinates (unit vectors give the
            stretch per coordinate), of one shape.

        Returns
        -------
        numpy.ndarray
            s, of that shape.

        Examples
        --------
        >>> Tendons(stiffness=1e6, angle=0.0, frame_mass=10.0).stretch([1.0, 0.0], [0.0, 1.0]).tolist()
        [1.0, 1.0]
        """
        return np.asarray(frame, float) + np.cos(self.angle) * np.asarray(floor, float)

    def force(self, frame, floor) -> tuple[np.ndarray, np.ndarray]:
        """The force ``f0 = k0 s + c0 ṡ`` as its coefficients on displacements and on velocities.

        Parameters
        ----------
        frame, floor : array_like of float
            The coefficients of x_p and of x1 over the coordinates (unit vectors), of one shape.

        Returns
        -------
        tuple of numpy.ndarray
            ``(k0 s, c0 s)`` (N/m, N·s/m): f0 per coordinate and per coordinate rate.

        Examples
        --------
        >>> Tendons(stiffness=1e6, angle=0.0, frame_mass=10.0, damping=5.0).force([1.0], [0.0])
        (array([1000000.]), array([5.]))
        """
        s = self.stretch(frame, floor)
        return self.stiffness * s, self.damping * s

    def matrices(self, frame, floor) -> tuple[np.ndarray, np.ndarray]:
        """The damping and stiffness the tendons add to the coordinates: ``c0 s s'`` and ``k0 s s'``.

        Parameters
        ----------
        frame, floor : array_like of float, shape (n,)
            The coefficients of x_p and of x1 over the n coordinates (unit vectors; a zero
            ``frame`` holds the frame).

        Returns
        -------
        tuple of numpy.ndarray, shape (n, n)
            C0 (N·s/m) and K0 (N/m).

        Examples
        --------
        >>> damping, stiffness = Tendons(stiffness=1e6, angle=0.0, frame_mass=10.0).matrices([1.0, 0.0], [0.0, 1.0])
        >>> stiffness.tolist()
        [[1000000.0, 1000000.0], [1000000.0, 1000000.0]]
        """
        s = self.stretch(frame, floor)
        outer = np.outer(s, s)
        return self.damping * outer, self.stiffness * outer

    def mechanism(self, building: ShearBuilding) -> Mechanism:
        """The tendons pulling floor 1 of ``building``, their frame pushed by the actuator
        (eqs. 3.33–3.34 for one story):

            m0 ẍp + f0 = f − m0 ẍg,    M ẍ + C ẋ + K x + f0 cos θ e1 = −M 1 ẍg.

        Parameters
        ----------
        building : ShearBuilding
            The n-story building (kg, N·s/m, N/m).

        Returns
        -------
        Mechanism
            Named ``<building.name>-active-tendon``, coordinates ``xp`` (the frame, the stroke,
            rate ``vp``) and ``x1 … xn`` (m, relative to the ground); the force pushes the frame;
            extra output ``f0`` (N), the tendons' force (Fig. 3.12).

        Raises
        ------
        InputError
            On ``building`` when it is not a :class:`~aseismic.structures.ShearBuilding`.

        Examples
        --------
        >>> from aseismic.structures import ShearBuilding
        >>> tendons = Tendons(stiffness=2e5, angle=0.6, frame_mass=5.0)
        >>> tendons.mechanism(ShearBuilding([[100.0]], [[50.0]], [[1e5]])).coordinates
        ('xp', 'x1')
        """
        _shear_building(building)
        n = building.n
        unit = np.eye(n + 1)
        mass, damping, stiffness = (np.zeros((n + 1, n + 1)) for _ in range(3))
        mass[0, 0] = self.frame_mass
        mass[1:, 1:], damping[1:, 1:], stiffness[1:, 1:] = building.mass, building.damping, building.stiffness
        added_damping, added_stiffness = self.matrices(unit[0], unit[1])
        return Mechanism(
            f"{building.name}-active-tendon", ("xp", *(f"x{i}" for i in range(1, n + 1))), mass,
            damping + added_damping, stiffness + added_stiffness, force=unit[0], stroke="xp", stroke_rate="vp",
            outputs={"f0": self.force(unit[0], unit[1])},
        )

    def grounded(self, building: ShearBuilding) -> Mechanism:
        """``building`` with the tendons' frame held (x_p = 0; the seed's uncontrolled case):
        ``M ẍ + (C + c0 cos²θ e1 e1') ẋ + (K + k0 cos²θ e1 e1') x = −M 1 ẍg``.

        Parameters
        ----------
        building : ShearBuilding
            The n-story building (kg, N·s/m, N/m).

        Returns
        -------
        Mechanism
            Named ``<building.name>-tendons-grounded``, coordinates ``x1 … xn`` (m), stroke ``x1``
            and rate ``v1``, force direction zero (nothing pushes).

        Raises
        ------
        InputError
            On ``building`` when it is not a :class:`~aseismic.structures.ShearBuilding`.

        Examples
        --------
        >>> from aseismic.structures import ShearBuilding
        >>> tendons = Tendons(stiffness=2e5, angle=0.0, frame_mass=5.0)
        >>> tendons.grounded(ShearBuilding([[100.0]], [[50.0]], [[1e5]])).stiffness.tolist()  # N/m
        [[300000.0]]
        """
        _shear_building(building)
        n = building.n
        added_damping, added_stiffness = self.matrices(np.zeros(n), np.eye(n)[0])
        return Mechanism(f"{building.name}-tendons-grounded", tuple(f"x{i}" for i in range(1, n + 1)), building.mass,
                         building.damping + added_damping, building.stiffness + added_stiffness,
                         force=np.zeros(n), stroke="x1", stroke_rate="v1")


@dataclass(frozen=True)
class MassDriver:
    """An active mass driver (seed Fig. 3.13, ch. 6): the actuator pushes its ``moving_mass`` against
    the floor it rides on, which carries the driver's ``fixed_mass``; the moving mass rides on a
    suspension of ``stiffness`` k2 and ``damping`` c2 along the stroke ``xp = x_m − x_floor``
    (eqs. 3.43–3.44).

    Parameters
    ----------
    moving_mass : float
        m (kg): the piston, rod and the mass it moves.
    fixed_mass : float
        The cylinder and mounts (kg), carried by the floor; default 0 (counted in the floor's mass).
    stiffness : float
        k2 (N/m), default 0.
    damping : float
        c2 (N·s/m), default 0.

    Raises
    ------
    InputError
        Naming the field (``mass_driver.moving_mass``, …) for a non-positive moving mass or a
        negative fixed mass, stiffness or damping.

    Examples
    --------
    >>> from aseismic.structures import ShearBuilding
    >>> driver = MassDriver(moving_mass=5.0, stiffness=2e3)
    >>> driver.mechanism(ShearBuilding([[250.0]], [[50.0]], [[5e5]])).coordinates
    ('x1', 'x2')
    """

    moving_mass: float
    fixed_mass: float = 0.0
    stiffness: float = 0.0
    damping: float = 0.0

    def __post_init__(self):
        positive(self.moving_mass, "mass_driver.moving_mass")
        for name in ("fixed_mass", "stiffness", "damping"):
            non_negative(getattr(self, name), f"mass_driver.{name}")

    def mechanism(self, building: ShearBuilding) -> Mechanism:
        """The driver on the top floor of ``building`` (eqs. 3.43–3.44 for one story).

        Parameters
        ----------
        building : ShearBuilding
            n floors; the driver's fixed mass is added to floor n.

        Returns
        -------
        Mechanism
            Coordinates ``x1..xn`` (the floors) and ``x<n+1>`` (the moving mass), relative to the
            ground; the force pushes the moving mass against floor n; extra outputs the stroke
            ``xp = x<n+1> − xn`` and its rate ``vp``.

        Raises
        ------
        InputError
            On ``building`` for something that is not a ShearBuilding.

        Examples
        --------
        >>> from aseismic.structures import ShearBuilding
        >>> building = ShearBuilding([[250.0]], [[50.0]], [[5e5]])
        >>> mechanism = MassDriver(moving_mass=5.0, stiffness=2e3).mechanism(building)
        >>> mechanism.stroke, mechanism.mass.diagonal().tolist()  # kg: the floor, the moving mass
        ('xp', [250.0, 5.0])
        """
        _shear_building(building)
        n = building.n
        stroke = np.zeros(n + 1)
        stroke[n - 1], stroke[n] = -1.0, 1.0
        spring = np.outer(stroke, stroke)
        mass, damping, stiffness = (np.zeros((n + 1, n + 1)) for _ in range(3))
        mass[:n, :n], damping[:n, :n], stiffness[:n, :n] = building.mass, building.damping, building.stiffness
        mass[n - 1, n - 1] += self.fixed_mass
        mass[n, n] = self.moving_mass
        return Mechanism(
            f"{building.name}-active-mass-driver", tuple(f"x{i}" for i in range(1, n + 2)), mass,
            damping + self.damping * spring, stiffness + self.stiffness * spring,
            force=stroke, stroke="xp", stroke_rate="vp",
            outputs={"xp": (stroke, np.zeros(n + 1)), "vp": (np.zeros(n + 1), stroke)},
        )
