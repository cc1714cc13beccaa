"""The controller as it runs on the DSP (seed 2.4): emulation by Tustin, the discrete controller with
its converters, latency and zero-order hold, the supervisory monitor, the experimental loop gain and
the C export. See ``docs/digital.md``."""

from aseismic.digital.controller import ControllerArrays, ControllerRun, DigitalController, matrices_only
from aseismic.digital.converters import (
    SEED_TOTAL_DELAY_S,
    Converter,
    ConverterTable,
    convert_values,
    seed_converters,
    seed_latency,
)
from aseismic.digital.emulation import tustin
from aseismic.digital.export import PRECISIONS, export_c
from aseismic.digital.loop import ClosedLoopRun, DiscretePlant, run_closed_loop
from aseismic.digital.loop_gain import LoopGainTest, experimental_loop_gain
from aseismic.digital.monitor import LIMIT, SATURATION, Event, SupervisoryMonitor

__all__ = ["LIMIT", "PRECISIONS", "SATURATION", "SEED_TOTAL_DELAY_S", "ClosedLoopRun", "ControllerArrays",
           "ControllerRun", "Converter", "ConverterTable", "DigitalController", "DiscretePlant", "Event",
           "LoopGainTest", "SupervisoryMonitor", "convert_values", "experimental_loop_gain", "export_c",
           "matrices_only", "run_closed_loop", "seed_converters", "seed_latency", "tustin"]
