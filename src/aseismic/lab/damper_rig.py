"""The MR damper rig of the seed's chapter 9: the chapter 4 frame on the shake table, its bracing
removed, and the prototype MR damper between the table and floor 1 (x_d = x_1, L2529), or with
the rig's optional :class:`~aseismic.lab.rig.CompliantAttachment` between the damper and floor 1 (a
counterfactual: x_d = x_n, the attachment's node).

- **Linear part**: :meth:`Rig.plant` with the bracing detached and a force input on floor 1
  (``floor_force``): frame (bare modes 5.88/17.5/28.3 Hz, L2554), torsional mode, the table under
  displacement control.
- **Damper** (the rig's truth): the generalized model (eqs. 7.9–7.11, 7.17–7.18) with Table 9.1's
  in-place parameters, nonlinear, its force ``f`` resisting its own positive velocity, so floor 1
  (or the attachment's node) feels ``-f`` and the table ``+f``.
- **Current driver** (:class:`CurrentDriver`): the coil (4 Ω, 40 mH, L/R = 10 ms) inside a linear
  current driver that makes 0–1 A from 0–3 V (L2025); its current loop makes the coil's current a
  first-order lag, short enough that the damper is at rheological equilibrium in < 6.5 ms.
  The damper sees the current as its equivalent command (3 V/A) through its own filter (eq. 7.18).
- **Accumulator offset x0 acts**: Table 9.1 lists x0 = 14.3 cm among the 14 parameters fitted to
  the in-place records, which include the measured force (L2603); chapter 8 removed the offset by a
  change of coordinates for its simulation only ("the essential effect was to eliminate the need
  to consider asymmetry", L2432) and chapter 9 says nothing of removing it; the nitrogen accumulator
  is physical and the force ring in series measures what the damper pushes. So the preload
  ``k1 x0`` (172 N) acts on floor 1: the rig starts at rest in the static equilibrium it gives,
  and the LVDT and the force ring read it.

:func:`simulate` runs the coupled system through the package's engine
(:func:`aseismic.simulation.simulate`) with a fixed step (:data:`STEP`): the damper a placed device
on the force input, its command a prescribed history or the DSP's clipped-optimal law, passing the
current driver (a :class:`~aseismic.simulation.CommandDriver`); the damper takes as many RK4
sub-steps of each step as its Bouc–Wen stiffness needs (the bound of
:func:`aseismic.devices.stable_step`), and the run is refused before it starts when its estimated
sub-steps exceed the package's limit (:func:`~aseismic.devices.prescribed.check_substeps`).
"""

from __future__ import annotations

import dataclasses
import math

import control as ct
import numpy as np

from aseismic import _validate
from aseismic.devices.models import GeneralizedParameters
from aseismic.digital.controller import DigitalController, matrices_only
from aseismic.errors import InputError, InputTypeError
from aseismic.excitation import GroundMotion
from aseismic.lab.rig import FLOORS, Rig
from aseismic.semiactive import ClippedOptimal, CommandLaw, PrescribedCommand
from aseismic.signals import DESIRED_FORCE, FORCE, index, indices
from aseismic.simulation import CommandDriver, PlacedDevice
from aseismic.simulation import simulate as simulate_loop

__all__ = ["STEP", "CurrentDriver", "DamperRig", "DamperRun", "simulate"]

STEP = 1e-4
"""s: the integration step. On the in-place tests halving it changes the damper force by about 1e-5
of its rms, and the loop agrees with scipy's LSODA on the same equations to 3e-5
(tests/lab/test_damper_rig.py)."""
INPUTS = ("drive", "f1")
DISPLACEMENT, VELOCITY = "x_d", "v_d"  # the damper's, the channels the engine attaches it by
VOLTS_PER_AMP = 3.0
"""The driver makes 0–1 A for 0–3 V (L2025): the command's equivalent of the coil current."""


@dataclasses.dataclass(frozen=True)
class CurrentDriver:
    """The coil (``resistance`` Ω, ``inductance`` H) in a current driver whose current loop has
    gain ``loop_gain`` (dimensionless, its transconductance times R): the current follows the
    commanded ``command / VOLTS_PER_AMP`` (clipped to [0, ``max_current``]) as a first-order lag
    of ``(L/R) / (1 + loop_gain)``."""

    resistance: float
    inductance: float
    loop_gain: float
    max_current: float

    def __post_init__(self):
        for name in ("resistance", "inductance", "max_current"):
            _validate.positive(getattr(self, name), f"driver.{name}")
        _validate.non_negative(self.loop_gain, "driver.loop_gain")

    @property
    def time_constant(self) -> float:
        """s: the current's first-order lag."""
        return self.inductance / self.resistance / (1.0 + self.loop_gain)

    def settling_time(self, fraction: float = 0.95) -> float:
        """s: the time a step of the command takes to reach ``fraction`` (0–1) of its current."""
        level = _validate.positive(fraction, "fraction")
        if level >= 1.0:
            raise InputError(f"must be below 1, got {level:g}", field="fraction")
        return -self.time_constant * math.log(1.0 - level)

    def commanded_current(self, command) -> np.ndarray:
        """A: the current the driver settles at for ``command`` (V)."""
        values = _validate.finite_array(command, "command")
        return np.clip(values / VOLTS_PER_AMP, 0.0, self.max_current)


@dataclasses.dataclass(frozen=True)
class DamperRig:
    """The frame, torsion, table and sensors of ``rig`` (its bracing detached), the ``damper``
    between table and floor 1, its ``driver`` and the largest command ``v_max`` (V)."""

    name: str
    rig: Rig
    damper: GeneralizedParameters
    driver: CurrentDriver
    v_max: float

    def __post_init__(self):
        if not isinstance(self.rig, Rig):
            raise InputTypeError(f"must be a Rig, got {type(self.rig).__name__}", field="rig")
        if not isinstance(self.damper, GeneralizedParameters):
            raise InputTypeError(f"must be a GeneralizedParameters, got {type(self.damper).__name__}", field="damper")
        if not isinstance(self.driver, CurrentDriver):
            raise InputTypeError(f"must be a CurrentDriver, got {type(self.driver).__name__}", field="driver")
        _validate.positive(self.v_max, "v_max")

    def plant(self):
        """The linear rig with the damper removed: inputs ``drive`` (m) and ``f1`` (N, on floor 1 or the
        attachment's node)."""
        plant = self.rig.plant(attached=False, floor_force=True)
        columns = indices(INPUTS, plant.input_labels, "rig.plant")
        return ct.ss(plant.A, np.asarray(plant.B)[:, columns], plant.C, np.asarray(plant.D)[:, columns],
                     inputs=list(INPUTS), outputs=plant.output_labels, states=plant.state_labels, name=self.name)

    def rest(self, command: float = 0.0) -> tuple[np.ndarray, np.ndarray, float]:
        """The plant state, damper state and current at rest under the accumulator's preload with
        ``command`` (V) held: the damper's end (floor 1 or the attachment's node) deflected by
        ``x_s = g k1 x0 / (1 + g k1)``, g its static compliance to a force on it."""
        plant = self.plant()
        a, b = np.asarray(plant.A, float), np.asarray(plant.B, float)
        per_newton = -np.linalg.solve(a, b[:, 1])
        compliance = float(per_newton[_state(plant, self.rig.device_coordinate)])
        k1, x0 = self.damper.k1, self.damper.x0
        displacement = compliance * k1 * x0 / (1.0 + compliance * k1)
        current = float(self.driver.commanded_current(command))
        state = self.damper.initial_state(displacement, VOLTS_PER_AMP * current)
        return per_newton * (-k1 * (displacement - x0)), state, current


@dataclasses.dataclass(frozen=True, eq=False)
class DamperRun:
    """A run at the integration rate ``fs``: the rig's ``channels`` (SI, truth, no sensor):
    ``xg_dd``, ``a1..a3``, ``x1..x3``, ``d1..d3``, ``x_d``, ``v_d``, the damper force ``f``, the
    command ``v`` (V), the driver's current ``i`` (A) and the damper's filtered command ``u`` (V)."""

    fs: float
    channels: dict[str, np.ndarray]

    @property
    def time(self) -> np.ndarray:
        return np.arange(next(iter(self.channels.values())).size) / self.fs


def simulate(rig: DamperRig, drive, command=0.0, step: float = STEP, control: DigitalController | None = None,
             law: CommandLaw | None = None, seed: int = 0, velocity_bound: float | None = None) -> DamperRun:
    """Run ``rig`` from rest under the table ``drive`` and a voltage ``command``, or the DSP's.

    Parameters
    ----------
    rig : DamperRig
    drive : array_like
        The table's displacement command (m), one value per ``step``.
    command : float or array_like
        The damper's voltage (V), held over each step (unused with ``control``).
    step : float
        The integration step (s).
    control : DigitalController, optional
        The DSP closing the damper's loop: inputs channels the rig measures (SI), the damper force
        ``f`` last; one output, the desired force ``fc`` (N); its period a whole number of steps;
        no converters or latency (the loop runs its matrices). Each sample reads every input about
        its value at rest (the LVDT zeroed, the piezoelectric force ring reading no static preload)
        with its sensor's noise floor.
    law : CommandLaw, optional
        The command law on the desired and the measured force; default clipped-optimal at the rig's
        V_max (eq. 8.4).
    seed : int
        The sensor noise's draw.
    velocity_bound : float, optional
        The largest velocity of floor 1 relative to the table the run can reach (m/s), for the
        work estimate (default: the bare frame's resonant bound, see ``_resonant_bound``).

    Returns
    -------
    DamperRun
        With ``control`` the channels add the desired force ``fc``.

    Raises
    ------
    InputError
        Naming the argument (``control`` for a controller that reads what the rig does not measure,
        has the wrong outputs or hardware, ``control.fs`` for a rate that does not divide the
        integration rate).
    SimulationError
        When the damper diverges or needs more RK4 sub-steps than the package's limit (field
        ``devices``, estimated before the run; ``devices[0]`` or ``devices[0].model`` during it).

    Examples
    --------
    >>> import numpy as np
    >>> from aseismic.dissertation.chapter_9.rig import notre_dame_damper
    >>> run = simulate(notre_dame_damper(), np.zeros(200), command=1.0)
    >>> run.fs, round(float(run.channels["v"][0]), 3)
    (10000.0, 1.0)
    """
    if not isinstance(rig, DamperRig):
        raise InputTypeError(f"must be a DamperRig, got {type(rig).__name__}", field="rig")
    if law is not None and not isinstance(law, CommandLaw):
        raise InputTypeError(f"must be a CommandLaw, got {type(law).__name__}", field="law")
    h = _validate.positive(step, "step")
    table = np.ascontiguousarray(_validate.finite_array(drive, "drive", ndim=1, min_size=2))
    volts = _command(command if control is None else 0.0, table.size)
    plant = rig.plant()
    s, q, current = rig.rest(float(volts[0]))
    if control is None:
        law, sensors = PrescribedCommand(volts, h), {}
    else:
        law, sensors = law or ClippedOptimal(rig.v_max), _dsp_sensors(rig, plant, control, h, s)
    bound = _resonant_bound(rig, table, h) if velocity_bound is None else velocity_bound
    driver = CommandDriver(rig.driver.time_constant, VOLTS_PER_AMP, rig.driver.max_current, current)
    damper = PlacedDevice(rig.damper, FORCE, DISPLACEMENT, VELOCITY, law, driver, q)
    run = simulate_loop(_loop_plant(rig, plant), GroundMotion(f"{rig.name} table drive", h, table),
                         excitation_input=INPUTS[0], devices=[damper], controller=control,
                         seed=_validate.integer_in(seed, 0, 2**63 - 1, "seed"), step=h, output_rate=1.0 / h,
                         initial_state=s, velocity_bound=bound, record_device_states=True, **sensors)
    names = ["xg_dd", *(f"{kind}{i}" for kind in "axd" for i in range(1, FLOORS + 1)), DISPLACEMENT, VELOCITY, FORCE]
    channels = {name: run[name] for name in names}
    channels.update(v=run[damper.command_channel], i=run[f"{FORCE}_driver"], u=run[f"{FORCE}_state2"])
    if control is not None:
        channels[DESIRED_FORCE] = run[DESIRED_FORCE]
    return DamperRun(1.0 / h, channels)


def _loop_plant(rig: DamperRig, plant) -> ct.StateSpace:
    """``plant`` as the engine runs it: the damper's force ``f`` its input (``f1 = -f``, the column
    negated), the frame's own output ``f`` left out (the DSP's ``f`` is the damper's), and the
    damper's end's displacement and velocity as outputs ``x_d``, ``v_d``."""
    coordinate, labels = rig.rig.device_coordinate, list(plant.output_labels)
    kept = [i for i, name in enumerate(labels) if name != FORCE]
    flip = np.array([1.0, -1.0])
    c, d = np.asarray(plant.C, float), np.asarray(plant.D, float) * flip
    velocity = np.eye(plant.nstates)[_state(plant, f"v_{coordinate}")]
    row = index(coordinate, labels, "rig.device_coordinate")
    return ct.ss(plant.A, np.asarray(plant.B, float) * flip, np.vstack([c[kept], c[row], velocity]),
                 np.vstack([d[kept], d[row], np.zeros(2)]), inputs=[INPUTS[0], FORCE],
                 outputs=[labels[i] for i in kept] + [DISPLACEMENT, VELOCITY], states=plant.state_labels,
                 name=rig.name)


def _dsp_sensors(rig: DamperRig, plant, control: DigitalController, step: float, rest) -> dict:
    """The engine's ``sensor_noise`` and ``sensor_offset`` for the DSP ``control`` (checked): each
    input's noise floor, and its value at rest taken off (the LVDT zeroed, the piezoelectric force
    ring reading no static preload)."""
    names = _dsp_inputs(rig, matrices_only(control, "control"))
    ratio = int(round(control.period / step))
    if ratio < 1 or abs(ratio * step / control.period - 1.0) > 1e-9:
        raise InputError(f"must divide the integration rate {1.0 / step:g} Hz by a whole number, got "
                         f"{control.fs:g}", field="control.fs")
    labels = list(plant.output_labels)
    rows = indices([rig.rig.device_coordinate if name == DISPLACEMENT else name for name in names[:-1]], labels,
                   "control.input_labels")
    read, feed = np.asarray(plant.C, float)[rows], np.asarray(plant.D, float)[rows]
    # At rest the damper pushes k1 (x - x0).
    rest_force = rig.damper.k1 * (float(rest[_state(plant, rig.rig.device_coordinate)]) - rig.damper.x0)
    offsets = np.r_[read @ rest - feed[:, 1] * rest_force, rest_force]
    return dict(sensor_noise={name: rig.rig.sensors[name].noise for name in names},
                sensor_offset=dict(zip(names, offsets.tolist())))


def _dsp_inputs(rig: DamperRig, control: DigitalController) -> list[str]:
    """The DSP's inputs, checked: channels the rig measures, the damper force last; its one output
    the desired force."""
    names = list(control.inputs)
    if list(control.outputs) != [DESIRED_FORCE] or names[-1:] != [FORCE]:
        raise InputError(f"must have the one output {DESIRED_FORCE!r} and the force {FORCE!r} as its last input",
                         field="control")
    unknown = [name for name in names if name not in rig.rig.sensors]
    if unknown:
        raise InputError(f"reads {unknown}, which the rig does not measure ({sorted(rig.rig.sensors)})",
                         field="control")
    return names


def _state(plant, name: str) -> int:
    return index(name, plant.state_labels, "rig.plant")


def _command(command, n: int) -> np.ndarray:
    if np.ndim(command) == 0:
        return np.full(n, _validate.finite_number(command, "command"))
    values = np.ascontiguousarray(_validate.finite_array(command, "command", ndim=1))
    if values.size != n:
        raise InputError(f"must have one value per drive sample ({n}), got {values.size}", field="command")
    return values


def _resonant_bound(rig: DamperRig, drive: np.ndarray, step: float) -> float:
    """The velocity of floor 1 relative to the table the run cannot exceed (m/s), for the engine's
    estimate of the damper's sub-steps: 1/(2 zeta) times the table's peak velocity, zeta the
    frame's lightest damping (217 for 0.23 %), a bare mode's resonant amplification, an upper bound
    (the damper only lowers it)."""
    return float(np.max(np.abs(np.gradient(drive, step)))) / (2.0 * min(rig.rig.frame.damping))
