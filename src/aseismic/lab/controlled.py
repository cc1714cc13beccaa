"""What a controller does to the rig beyond one test: the damping of the controlled structure's
modes and the disconnected-sensor test.

- :func:`controlled_modes`: the closed loop of the rig and a continuous controller (in its sensors'
  volts) from the table's drive; for each structural mode, the closed-loop pole near it that
  dominates the floors' transfer functions (the largest peak, |residue| / |Re λ|), as the
  closed-loop transfer functions show it. The DSP's sampling and delay are left out.
- :func:`disconnected_sensor_tests`: the broadband test of a design with each of its feedback
  channels in turn reading zero (its column of the controller removed).
"""

from __future__ import annotations

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.lab.closed_loop import RigRun
from aseismic.lab.experiment import (
    DesignOutcome,
    ExperimentSpec,
    broadband_drive,
    broadband_test,
    digital_controller,
)
from aseismic.lab.rig import Rig
from aseismic.linear_systems import matrices
from aseismic.signals import index, indices

__all__ = ["controlled_modes", "disconnected_sensor_tests", "without_channel"]

FLOORS = ("a1", "a2", "a3")


def controlled_modes(rig: Rig, controller: ct.StateSpace | None, frequencies_hz) -> list[tuple[float, float]]:
    """(frequency Hz, damping ratio) of the closed loop's pole that carries each structural mode
    near ``frequencies_hz`` (within a factor 1.6), with ``controller`` (inputs: measured channels in
    volts, output u) or none (u = 0)."""
    targets = _validate.finite_array(frequencies_hz, "frequencies_hz", ndim=1, min_size=1)
    a, b, c = _closed_loop(rig, controller)
    values, vectors = np.linalg.eig(a)
    left = np.linalg.solve(vectors, b)
    peaks = np.abs(c @ vectors).sum(axis=0) * np.abs(left) / np.maximum(np.abs(values.real), 1e-12)
    frequency = np.abs(values) / (2 * np.pi)
    found = []
    for target in targets:
        near = np.flatnonzero((values.imag > 0) & (frequency > target / 1.6) & (frequency < target * 1.6))
        if near.size == 0:
            raise InputError(f"no closed-loop mode near {target:g} Hz", field="frequencies_hz")
        best = near[np.argmax(peaks[near])]
        found.append((float(frequency[best]), float(-values[best].real / abs(values[best]))))
    return found


def _closed_loop(rig: Rig, controller):
    """A, the drive's B and the floors' C of the rig closed by ``controller`` (u = C_k x_k + D_k y)."""
    plant = rig.plant(attached=True)
    outputs = list(plant.output_labels)
    a_p, b_p, c_p = (np.asarray(m, float) for m in (plant.A, plant.B, plant.C))
    floors = c_p[indices(FLOORS, outputs, "rig")]
    if controller is None:
        return a_p, b_p[:, 0], floors
    names = list(controller.input_labels)
    unknown = [name for name in names if name not in rig.sensors]
    if unknown:
        raise InputError(f"reads {unknown}, which the rig does not measure", field="controller")
    gains = np.array([rig.sensors[name].gain for name in names])[:, None]
    measured = gains * c_p[[outputs.index(name) for name in names]]
    feed = gains[:, 0] * np.asarray(plant.D, float)[[outputs.index(name) for name in names]][:, 0]
    a_k, b_k, c_k, d_k = matrices(controller)
    b_u = b_p[:, 1:2]
    a = np.block([[a_p + b_u @ d_k @ measured, b_u @ c_k], [b_k @ measured, a_k]])
    b = np.concatenate([b_p[:, 0] + (b_u @ d_k @ feed[:, None])[:, 0], b_k @ feed])
    return a, b, np.hstack([floors, np.zeros((len(FLOORS), a_k.shape[0]))])


def without_channel(controller: ct.StateSpace, channel: str) -> ct.StateSpace:
    """``controller`` reading zero on ``channel`` (its input column removed from B and D)."""
    column = index(channel, controller.input_labels, "channel")
    b, d = np.array(controller.B, float), np.array(controller.D, float)
    b[:, column], d[:, column] = 0.0, 0.0
    return ct.ss(controller.A, b, controller.C, d, inputs=list(controller.input_labels),
                 outputs=list(controller.output_labels), states=list(controller.state_labels),
                 name=f"{controller.name} without {channel}")


def disconnected_sensor_tests(rig: Rig, spec: ExperimentSpec, design: DesignOutcome) -> dict[str, RigRun]:
    """The broadband test of ``design`` on ``rig`` with each feedback channel in turn reading zero,
    by channel (the same drive as the experiment's broadband tests)."""
    if not design.passed:
        raise InputError("failed the loop-gain rule and was not run", field=f"design.{design.spec.name}")
    drive, analog_fs, _ = broadband_drive(rig, spec)
    runs = {}
    for channel in design.controller.input_labels:
        digital = digital_controller(without_channel(design.controller, channel), spec)
        runs[channel] = broadband_test(rig, drive, analog_fs, spec, attached=True, controller=digital)
    return runs
