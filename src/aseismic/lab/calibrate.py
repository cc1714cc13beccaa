"""Calibration of a rig where a number is not known: one number per unknown, each to one measured
(or published) value, found by a bracketed root search and reported (:class:`Calibration`).

- :func:`calibrate_sensor_gain`: the position-sensor gain g_x sets the actuator's loop stiffness and
  oil-column stiffness together; it is set so one attached peak of ẍg → ẍa1 (u = 0) falls at a
  given frequency.
- :func:`calibrate_table`: the shake table's loop bandwidth sets how much the table's acceleration
  dips at the frame's resonances; it is set so one uncontrolled rms response to a flat (for the
  bare table) drive of a given measured rms matches a given value.

Everything else the rig does is then a prediction.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.optimize

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.lab.rig import Rig

__all__ = ["Calibration", "attached_peaks", "calibrate_sensor_gain", "calibrate_table", "flat_drive_rms",
           "local_maxima"]

_PEAK_GRID = np.linspace(1.0, 100.0, 19801)


@dataclasses.dataclass(frozen=True)
class Calibration:
    """``parameter`` set to ``value`` so that ``target`` reached ``achieved`` (the seed: ``printed``)."""

    parameter: str
    value: float
    unit: str
    target: str
    printed: float
    achieved: float

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def line(self) -> str:
        return (f"calibrated {self.parameter} = {self.value:.4g} {self.unit}: {self.target} "
                f"{self.achieved:.4g} (seed {self.printed:g})")


def local_maxima(frequency_hz, magnitude) -> np.ndarray:
    """The frequencies of a sampled magnitude's interior local maxima."""
    magnitude = np.asarray(magnitude)
    inner = np.flatnonzero((magnitude[1:-1] > magnitude[:-2]) & (magnitude[1:-1] > magnitude[2:])) + 1
    return np.asarray(frequency_hz)[inner]


def attached_peaks(rig: Rig, frequency_hz=_PEAK_GRID, output: str = "a1") -> np.ndarray:
    """Frequencies (Hz) of the local maxima of |ẍg → ``output``| with the bracing attached, u = 0."""
    response, table = rig.frequency_response([output, "xg_dd"], "drive", frequency_hz)
    return local_maxima(frequency_hz, np.abs(response / table))


def calibrate_sensor_gain(rig: Rig, peak_hz: float, peak: int, bracket=(1.0, 100.0)) -> tuple[Rig, Calibration]:
    """``rig`` with the position-sensor gain that puts attached peak number ``peak`` (0-based) at
    ``peak_hz``."""
    target = _validate.positive(peak_hz, "peak_hz")
    number = _validate.integer_in(peak, 0, 20, "peak")

    def with_gain(gain):
        return dataclasses.replace(rig, actuator=rig.actuator.with_sensor_gain(float(gain)))

    def miss(log_gain):
        peaks = attached_peaks(with_gain(np.exp(log_gain)))
        if peaks.size <= number:
            raise InputError(f"the rig has {peaks.size} attached peaks, fewer than peak {number + 1}",
                             field="calibrate.peak")
        return peaks[number] - target

    gain = float(np.exp(_root(miss, np.log(bracket), "calibrate.peak_hz")))
    found = with_gain(gain)
    return found, Calibration("actuator.position_feedback", gain, "V/m", f"attached peak {number + 1} of ẍg → ẍa1 (Hz)",
                              target, float(attached_peaks(found)[number]))


def flat_drive_rms(rig: Rig, outputs, level: float, lines_hz, attached: bool = False) -> dict[str, float]:
    """Rms of ``outputs`` when the table's measured acceleration has rms ``level`` under a drive whose
    bare-table acceleration is flat over the spectral lines ``lines_hz`` (exact for a periodic drive
    of equal-amplitude lines)."""
    lines = _validate.finite_array(lines_hz, "lines_hz", ndim=1, min_size=1)
    names = list(outputs)
    per_bare = np.abs(rig.frequency_response(["xg_dd", *names], "drive", lines, attached)
                      / rig.table.bare_response(lines))
    rms = np.sqrt(np.mean(per_bare**2, axis=1))
    return {name: float(level * value / rms[0]) for name, value in zip(names, rms[1:])}


def calibrate_table(rig: Rig, output: str, rms: float, level: float, lines_hz,
                    bracket=(3.0, 300.0)) -> tuple[Rig, Calibration]:
    """``rig`` with the table bandwidth that makes the uncontrolled (bracing detached) rms of
    ``output`` equal ``rms`` at a measured table rms ``level`` (see :func:`flat_drive_rms`)."""
    goal = _validate.positive(rms, "rms")

    def with_bandwidth(bandwidth):
        return dataclasses.replace(rig, table=dataclasses.replace(rig.table, bandwidth_hz=float(bandwidth)))

    def miss(log_bandwidth):
        found = flat_drive_rms(with_bandwidth(np.exp(log_bandwidth)), [output], level, lines_hz)[output]
        return np.log(found / goal)

    bandwidth = float(np.exp(_root(miss, np.log(bracket), "calibrate.uncontrolled")))
    found = with_bandwidth(bandwidth)
    achieved = flat_drive_rms(found, [output], level, lines_hz)[output]
    return found, Calibration("table.bandwidth_hz", bandwidth, "Hz", f"uncontrolled rms {output}", goal, achieved)


def _root(function, bracket, field: str) -> float:
    low, high = bracket
    if np.sign(function(low)) == np.sign(function(high)):
        raise InputError(f"no value in [{np.exp(low):g}, {np.exp(high):g}] reaches the target", field=field)
    return scipy.optimize.brentq(function, low, high, xtol=1e-10, rtol=1e-10)
