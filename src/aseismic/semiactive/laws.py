"""Command laws for semi-active devices: what voltage to send given the desired and measured force.

A law is a :class:`CommandLaw`: a compiled law number (``kind``, see ``_kernels.py``), one
``parameter`` and the name of the controller output it reads (``demand``, None for none). A new law
adds a subclass here and a branch in ``_kernels.command``; the engine needs no change.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

from aseismic._validate import non_negative, positive
from aseismic.semiactive import _kernels
from aseismic.signals import DESIRED_FORCE


class CommandLaw(ABC):
    """The voltage a semi-active device receives at each controller sample."""

    kind: ClassVar[int]
    demand: str | None

    @property
    @abstractmethod
    def parameter(self) -> float:
        """The law's one number, as its kernel takes it."""


@dataclass(frozen=True)
class ConstantVoltage(CommandLaw):
    """A passive device: the command is held at ``voltage`` (passive-off: 0 V, passive-on: V_max)."""

    voltage: float

    kind = _kernels.CONSTANT
    demand = None

    def __post_init__(self):
        object.__setattr__(self, "voltage", non_negative(self.voltage, "voltage"))

    @property
    def parameter(self) -> float:
        return self.voltage


@dataclass(frozen=True)
class ClippedOptimal(CommandLaw):
    """The clipped-optimal law of eq. 8.4: v = V_max · H((f_c − f) f).

    ``demand`` names the controller output holding the desired force f_c.
    """

    v_max: float
    demand: str = DESIRED_FORCE

    kind = _kernels.CLIPPED_OPTIMAL

    def __post_init__(self):
        object.__setattr__(self, "v_max", positive(self.v_max, "v_max"))

    @property
    def parameter(self) -> float:
        return self.v_max
