"""Command laws for semi-active devices: passive, clipped-optimal, and the switching laws that turn a
device on while it removes energy (Lyapunov, maximum energy dissipation, decentralized bang-bang),
modulated homogeneous friction, and a command history given in advance."""

from aseismic.semiactive.laws import (
    ClippedOptimal,
    CommandLaw,
    ConstantVoltage,
    DissipativeSwitch,
    ModulatedFriction,
    PrescribedCommand,
)

__all__ = ["ClippedOptimal", "CommandLaw", "ConstantVoltage", "DissipativeSwitch", "ModulatedFriction",
           "PrescribedCommand"]
