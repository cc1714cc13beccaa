"""The controller as it runs on a DSP board: emulation by Tustin, the discrete controller with
its converters, latency and zero-order hold, the supervisory monitor, the experimental loop gain and
the C export. See ``docs/digital.md``."""

from aseismic.digital.controller import ControllerArrays, ControllerRun, DigitalController, matrices_only
from aseismic.digital.converters import Converter, ConverterTable, DspBoard, convert_values
from aseismic.digital.emulation import tustin
from aseismic.digital.export import PRECISIONS, export_c
from aseismic.digital.loop import ClosedLoopRun, DiscretePlant, run_closed_loop
from aseismic.digital.loop_gain import LoopGainTest, experimental_loop_gain
from aseismic.digital.monitor import LIMIT, SATURATION, Event, SupervisoryMonitor

__all__ = ["LIMIT", "PRECISIONS", "SATURATION", "ClosedLoopRun", "ControllerArrays", "ControllerRun", "Converter",
           "ConverterTable", "DigitalController", "DiscretePlant", "DspBoard", "Event", "LoopGainTest",
           "SupervisoryMonitor", "convert_values", "experimental_loop_gain", "export_c", "matrices_only",
           "run_closed_loop", "tustin"]
