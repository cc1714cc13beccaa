"""Command laws for semi-active devices: what voltage to send given the desired and measured force."""

from __future__ import annotations

from dataclasses import dataclass

from aseismic._validate import non_negative, positive
from aseismic.semiactive import _kernels


@dataclass(frozen=True)
class ConstantVoltage:
    """A passive device: the command is held at ``voltage`` (passive-off: 0 V, passive-on: V_max)."""

    voltage: float

    def __post_init__(self):
        object.__setattr__(self, "voltage", non_negative(self.voltage, "voltage"))

    kind = _kernels.CONSTANT
    demand = None

    @property
    def parameter(self) -> float:
        return self.voltage


@dataclass(frozen=True)
class ClippedOptimal:
    """The clipped-optimal law of eq. 8.4: v = V_max · H((f_c − f) f).

    ``demand`` names the controller output holding the desired force f_c.
    """

    v_max: float
    demand: str = "fc"

    def __post_init__(self):
        object.__setattr__(self, "v_max", positive(self.v_max, "v_max"))

    kind = _kernels.CLIPPED_OPTIMAL

    @property
    def parameter(self) -> float:
        return self.v_max


CommandLaw = ConstantVoltage | ClippedOptimal
