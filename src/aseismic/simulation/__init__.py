"""The closed-loop simulator."""

from aseismic.simulation.engine import DEFAULT_STEP, PlacedDevice, simulate, step_for_rate
from aseismic.simulation.response import Response

__all__ = ["DEFAULT_STEP", "PlacedDevice", "Response", "simulate", "step_for_rate"]
