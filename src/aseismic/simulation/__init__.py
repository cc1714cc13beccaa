"""The closed-loop simulator."""

from aseismic.simulation.energy import energy_balance
from aseismic.simulation.engine import DEFAULT_STEP, CommandDriver, PlacedDevice, simulate, step_for_rate
from aseismic.simulation.modal import modal_response
from aseismic.simulation.response import Response

__all__ = ["DEFAULT_STEP", "CommandDriver", "PlacedDevice", "Response", "energy_balance", "modal_response", "simulate",
           "step_for_rate"]
