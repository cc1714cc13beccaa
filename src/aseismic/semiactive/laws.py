"""Command laws for semi-active devices: what voltage to send given the desired and measured force.

A law is a :class:`CommandLaw`: a compiled law number (``kind``, see ``_kernels.py``), one
``parameter`` and the name of the controller output it reads (``demand``, None for none). A new law
adds a subclass here and a branch in ``_kernels.command``; the engine needs no change.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from aseismic._validate import finite_array, non_negative, positive
from aseismic.semiactive import _kernels
from aseismic.signals import DESIRED_FORCE


class CommandLaw(ABC):
    """The voltage a semi-active device receives at each controller sample.

    A subclass sets ``kind`` (its branch in the compiled ``_kernels.command``), ``demand`` (the
    controller output it reads, or None) and the property ``parameter`` (its one number).

    Examples
    --------
    >>> import aseismic as asc
    >>> [isinstance(law, asc.CommandLaw) for law in (asc.ConstantVoltage(0.0), asc.ClippedOptimal(2.25))]
    [True, True]
    """

    kind: ClassVar[int]
    demand: str | None

    @property
    @abstractmethod
    def parameter(self) -> float:
        """The law's one number, as its kernel takes it."""


@dataclass(frozen=True)
class ConstantVoltage(CommandLaw):
    """A passive device: the command is held at ``voltage``, ``v = V`` (passive-off: 0 V,
    passive-on: V_max).

    Parameters
    ----------
    voltage : float
        The command (V), >= 0.

    Raises
    ------
    InputError
        On ``voltage`` when negative or not finite.

    Examples
    --------
    >>> ConstantVoltage(2.25).parameter, ConstantVoltage(0.0).demand is None
    (2.25, True)
    """

    voltage: float

    kind = _kernels.CONSTANT
    demand = None

    def __post_init__(self):
        object.__setattr__(self, "voltage", non_negative(self.voltage, "voltage"))

    @property
    def parameter(self) -> float:
        return self.voltage


@dataclass(frozen=True)
class _FullOrNothing(CommandLaw):
    """A law that sends ``v_max`` or 0 V, reading the controller output ``demand``."""

    v_max: float
    demand: str

    def __post_init__(self):
        object.__setattr__(self, "v_max", positive(self.v_max, "v_max"))

    @property
    def parameter(self) -> float:
        return self.v_max


@dataclass(frozen=True)
class ClippedOptimal(_FullOrNothing):
    """The clipped-optimal law of eq. 8.4: ``v = V_max H((f_c − f) f)``, H the Heaviside step.

    The command is V_max when the desired force ``f_c`` goes beyond the measured force ``f`` in the
    direction ``f`` acts, ``(f_c − f) f > 0``, and 0 V otherwise (also at f = 0: a damper at rest
    stays off until it carries force).

    Parameters
    ----------
    v_max : float
        V_max, the largest command (V), positive.
    demand : str, optional
        The controller output holding the desired force f_c (N).

    Raises
    ------
    InputError
        On ``v_max`` when not positive.

    Examples
    --------
    >>> law = ClippedOptimal(v_max=2.25)
    >>> law.parameter, law.demand
    (2.25, 'fc')
    """

    v_max: float
    demand: str = DESIRED_FORCE

    kind = _kernels.CLIPPED_OPTIMAL


@dataclass(frozen=True)
class DissipativeSwitch(_FullOrNothing):
    """Full voltage while the device removes energy: ``v = V_max · H(s f)``, H(0) = 0.

    ``s`` is the controller output named ``demand``: the signal whose product with the measured
    force ``f`` is the device's term in the derivative of a Lyapunov function, so the law turns the
    device on exactly when that term is negative. The laws of the literature differ in ``s``
    (:mod:`aseismic.design.switching` builds each): the Lyapunov law, ``s = −B_iᵀ P ẑ``
    (Leitmann 1994); maximum energy dissipation, ``s`` the device's stroke rate; decentralized
    bang-bang, ``s`` the absolute velocity across the device (McClamroch and Gavin 1995); all as
    compared by Jansen and Dyke (2000).

    Parameters
    ----------
    v_max : float
        The voltage when on (V, > 0).
    demand : str
        The controller output holding ``s``.

    Raises
    ------
    InputError
        ``v_max`` not positive (field ``v_max``).

    Examples
    --------
    >>> import numpy as np
    >>> from aseismic.semiactive import _kernels
    >>> law, memory = DissipativeSwitch(2.25, demand="s_f1"), np.zeros(_kernels.MEMORY_SIZE)
    >>> [_kernels.command(law.kind, law.parameter, s, f, memory) for s, f in [(0.1, 50.0), (-0.1, 50.0), (0.0, 50.0)]]
    [2.25, 0.0, 0.0]
    """

    kind = _kernels.DISSIPATIVE


@dataclass(frozen=True)
class ModulatedFriction(_FullOrNothing):
    """Modulated homogeneous friction (Inaudi 1997; Jansen and Dyke 2000): the device is on while its
    force is below a friction force proportional to the last extremum of its deformation,
    ``v = V_max · H(g_n |P[Δ]| − |f|)``.

    ``P[Δ]`` is the most recent local extremum of the deformation ``Δ`` (zero before the first), so
    the friction level follows the size of the last excursion, as a friction damper whose normal
    force tracks it would. The controller output ``demand`` holds ``s = g_n Δ``
    (:func:`aseismic.design.switching.deformation_demands`); the kernel keeps ``P`` between samples.

    Parameters
    ----------
    v_max : float
        The voltage when on (V, > 0).
    demand : str
        The controller output holding ``g_n Δ`` (N).

    Raises
    ------
    InputError
        ``v_max`` not positive (field ``v_max``).

    Examples
    --------
    The deformation rises to 2 mm and turns back: from then on the law asks for ``g_n · 2 mm``
    (here 20 N) and turns the device on while its force is smaller.

    >>> import numpy as np
    >>> from aseismic.semiactive import _kernels
    >>> law, memory = ModulatedFriction(2.25, demand="s_f1"), np.zeros(_kernels.MEMORY_SIZE)
    >>> signals = [0.0, 10.0, 20.0, 15.0, 5.0]  # g_n Δ with g_n = 10 N/mm
    >>> [_kernels.command(law.kind, law.parameter, s, 12.0, memory) for s in signals]
    [0.0, 0.0, 0.0, 2.25, 2.25]
    """

    kind = _kernels.MODULATED_FRICTION


@dataclass(frozen=True, eq=False)
class PrescribedCommand(CommandLaw):
    """A command history given in advance (open loop): ``v(t) = values[⌊t / dt⌋]``, each value held
    for ``dt``, the last one beyond the history's end.

    The engine reads the history at each controller sample (at every integration step in a loop
    without a controller), so a history sampled at that rate is passed on value for value.

    Parameters
    ----------
    values : array_like of float, shape (n,)
        The commands (V), finite; a device's driver (:class:`~aseismic.simulation.CommandDriver`)
        clips them to its range, a device without one sees them as they are.
    dt : float
        How long each value is held (s), positive.

    Raises
    ------
    InputError
        On ``values`` when not a finite one-dimensional array, on ``dt`` when not positive.

    Examples
    --------
    >>> law = PrescribedCommand([0.0, 2.25, 1.0], dt=0.01)
    >>> law.at([0.0, 0.015, 0.5]).tolist(), law.parameter
    ([0.0, 2.25, 1.0], 2.25)
    """

    values: np.ndarray
    dt: float

    kind = _kernels.PRESCRIBED
    demand = None

    def __post_init__(self):
        values = finite_array(self.values, "values", ndim=1).copy()
        values.setflags(write=False)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "dt", positive(self.dt, "dt"))

    @property
    def parameter(self) -> float:
        """The largest command (V): what the engine's estimate of a device's sub-steps takes."""
        return float(np.max(self.values))

    def at(self, times) -> np.ndarray:
        """The commands (V) held at ``times`` (s, an array)."""
        steps = np.floor(finite_array(times, "times", min_size=0) / self.dt + 1e-9).astype(np.int64)
        return self.values[np.clip(steps, 0, self.values.size - 1)]
