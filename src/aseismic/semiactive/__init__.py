"""Command laws for semi-active devices (clipped-optimal first)."""

from aseismic.semiactive.laws import ClippedOptimal, CommandLaw, ConstantVoltage

__all__ = ["ClippedOptimal", "CommandLaw", "ConstantVoltage"]
