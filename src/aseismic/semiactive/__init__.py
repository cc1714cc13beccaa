"""Command laws for semi-active devices: passive, clipped-optimal, and the switching laws that turn a
device on while it removes energy (Lyapunov, maximum energy dissipation, decentralized bang-bang),
and modulated homogeneous friction."""

from aseismic.semiactive.laws import ClippedOptimal, CommandLaw, ConstantVoltage, DissipativeSwitch, ModulatedFriction

__all__ = ["ClippedOptimal", "CommandLaw", "ConstantVoltage", "DissipativeSwitch", "ModulatedFriction"]
