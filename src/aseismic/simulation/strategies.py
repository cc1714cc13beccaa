"""Control strategies for a shear building with one MR damper, run through the engine (seed ch. 8).

The library behind the chapter 8 comparison, ``aseismic simulate`` and the benchmarks.

Strategies: ``none`` (uncontrolled), ``passive-off`` (0 V), ``passive-on`` (V_max),
``clipped-optimal`` (H2/LQG from accelerations with the law of eq. 8.4) and ``ideal-active``
(an ideal actuator driven by an H2/LQG design whose control weight is tuned so its peak force
equals the clipped-optimal peak force, as the seed compares them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from aseismic._validate import integer_in, one_of, positive
from aseismic.design import lqg_controller, match_authority
from aseismic.devices.models import DamperModel
from aseismic.digital.controller import DigitalController
from aseismic.errors import DesignError, InputError, SimulationError
from aseismic.excitation import GroundMotion
from aseismic.semiactive import ClippedOptimal, ConstantVoltage
from aseismic.signals import DESIRED_FORCE, FORCE, GROUND_ACCELERATION, floor_names
from aseismic.simulation.engine import DEFAULT_OUTPUT_RATE, PlacedDevice, simulate, step_for_rate
from aseismic.simulation.response import Response
from aseismic.structures import ShearBuilding

STRATEGIES = ("none", "passive-off", "passive-on", "clipped-optimal", "ideal-active")
IDEAL_ACTIVE_R_RANGE = (1e-14, 1e2)
# The seed weights the ideal active design's top-floor acceleration and displacement without giving
# the ratio. In units of ω1⁴ (which makes both terms alike in the first mode, ẍ ≈ ω1² x) we tried the
# decades 0, 0.01, …, 1000 on Table 8.1; 10 reproduces the seed's ideal-active column best (within
# 11%; at 1 the drifts are 36–43% too small, at 100 the accelerations 27–46% too large). This is a
# calibrated choice, not a derivation.
IDEAL_ACTIVE_DISPLACEMENT_WEIGHT = 10.0


@dataclass(frozen=True)
class SemiActiveSetup:
    """Everything a strategy comparison needs. Defaults follow the seed's chapter 8 example.

    ``measurements`` default to every floor's absolute acceleration and the damper displacement;
    ``weights`` to the top floor's acceleration (Q33 = 1 of eq. 8.8). The ideal active design weights
    the top floor's acceleration and displacement (the seed does not give the ratio): by default
    displacement by 10·ω1⁴ (see ``IDEAL_ACTIVE_DISPLACEMENT_WEIGHT``).
    """

    building: ShearBuilding
    excitation: GroundMotion
    damper: DamperModel
    floor: int = 1
    v_max: float = 2.25
    measurements: tuple[str, ...] | None = None
    weights: dict[str, float] | None = None
    r: float = 1e-17
    noise_ratio: float = 50.0
    fs: float = 1000.0
    ideal_active_weights: dict[str, float] | None = None
    sensor_noise: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    step: float | None = None  # default: the largest up to DEFAULT_STEP that divides the sample period

    def __post_init__(self):
        if not isinstance(self.building, ShearBuilding):
            raise InputError("must be a ShearBuilding", field="building")
        if not isinstance(self.excitation, GroundMotion):
            raise InputError("must be a GroundMotion", field="excitation")
        integer_in(self.floor, 1, self.building.n, "floor")
        positive(self.v_max, "v_max")
        positive(self.fs, "fs")
        if self.step is None:
            object.__setattr__(self, "step", step_for_rate(self.fs))
        positive(self.step, "step")
        positive(self.r, "r")
        positive(self.noise_ratio, "noise_ratio")
        outputs = self.building.state_space().output_labels
        for name in self.measured():
            one_of(name, outputs, "measurements")
        weight_sets = {"weights": self.regulated(), "ideal_active_weights": self.ideal_active_regulated()}
        for field_name, weights in weight_sets.items():
            for name, value in weights.items():
                one_of(name, outputs, field_name)
                positive(value, f"{field_name}.{name}")

    @property
    def top(self) -> int:
        return self.building.n

    def measured(self) -> list[str]:
        if self.measurements is not None:
            return list(self.measurements)
        return floor_names("a", self.top) + [f"d{self.floor}"]

    def regulated(self) -> dict[str, float]:
        return dict(self.weights) if self.weights is not None else {f"a{self.top}": 1.0}

    def ideal_active_regulated(self) -> dict[str, float]:
        if self.ideal_active_weights is not None:
            return dict(self.ideal_active_weights)
        omega1 = 2 * np.pi * self.building.natural_frequencies_hz()[0]
        return {f"a{self.top}": 1.0, f"x{self.top}": IDEAL_ACTIVE_DISPLACEMENT_WEIGHT * omega1**4}


@dataclass(frozen=True)
class StrategyRun:
    """One strategy's response, and the design behind it (None for passive cases)."""

    strategy: str
    response: Response
    design: object | None = None


class StrategyRunner:
    """Builds and simulates each strategy of a setup; shared by the comparison and the benchmarks."""

    def __init__(self, setup: SemiActiveSetup):
        self.setup = setup
        self.plant = setup.building.state_space({FORCE: setup.floor})

    def simulate(self, **kwargs) -> Response:
        return simulate(**self.arguments(**kwargs))

    def arguments(self, **kwargs) -> dict:
        """``simulate``'s arguments for this setup and ``kwargs`` (devices, controller, ...), as
        ``simulate_many`` takes a run."""
        s = self.setup
        return dict(plant=self.plant, excitation=s.excitation, excitation_input=GROUND_ACCELERATION, step=s.step,
                    sensor_noise=s.sensor_noise, seed=s.seed, output_rate=self.output_rate(), **kwargs)

    def output_rate(self) -> float:
        """Histories at 1 kHz where that is a whole number of steps, else at the controller's rate."""
        steps = 1.0 / (DEFAULT_OUTPUT_RATE * self.setup.step)
        whole = steps >= 1 and abs(steps - round(steps)) < 1e-9 * steps
        return DEFAULT_OUTPUT_RATE if whole else self.setup.fs

    def damper(self, law) -> PlacedDevice:
        floor = self.setup.floor
        return PlacedDevice(self.setup.damper, FORCE, f"d{floor}", f"d{floor}_dot", law)

    def controller(self, design) -> DigitalController:
        """``design``'s continuous controller sampled by zero-order hold at the setup's rate."""
        return DigitalController(design.controller, fs=self.setup.fs, method="zoh")

    def design(self, weights: dict[str, float], r: float):
        s = self.setup
        return lqg_controller(self.plant, measurements=s.measured(), control=FORCE, disturbance=GROUND_ACCELERATION,
                              weights=weights, control_weight=r, noise_ratio=s.noise_ratio)

    def passive_arguments(self, voltage: float) -> dict:
        return self.arguments(devices=[self.damper(ConstantVoltage(voltage))])

    def passive(self, voltage: float) -> StrategyRun:
        name = "passive-on" if voltage > 0 else "passive-off"
        return StrategyRun(name, simulate(**self.passive_arguments(voltage)))

    def clipped_optimal_design(self):
        return self.design(self.setup.regulated(), self.setup.r)

    def clipped_optimal_arguments(self, design) -> dict:
        return self.arguments(devices=[self.damper(ClippedOptimal(self.setup.v_max, DESIRED_FORCE))],
                              controller=self.controller(design))

    def clipped_optimal(self, design=None) -> StrategyRun:
        """The clipped-optimal run with ``design`` (default: designed on this setup's model)."""
        design = self.clipped_optimal_design() if design is None else design
        return StrategyRun("clipped-optimal", simulate(**self.clipped_optimal_arguments(design)), design)

    def ideal_active(self, r: float) -> StrategyRun:
        design = self.design(self.setup.ideal_active_regulated(), r)
        response = self.simulate(controller=self.controller(design), direct={FORCE: DESIRED_FORCE})
        return StrategyRun("ideal-active", response, design)

    def ideal_active_matching(self, peak_force: float) -> StrategyRun:
        def peak(r: float) -> float | None:
            try:
                return self.ideal_active(r).response.peaks([FORCE])[FORCE]
            except SimulationError:  # the sampled loop went unstable
                return None

        high, low = IDEAL_ACTIVE_R_RANGE[1], IDEAL_ACTIVE_R_RANGE[0]
        found = match_authority(peak, peak_force, start=high, stop=low, relative_tolerance=1e-3)
        if not found.reached:
            raise DesignError(f"no stable ideal active design reaches the peak force {peak_force:.4g} N",
                              field="ideal_active_weights")
        return self.ideal_active(found.weight)


def run_strategies(setup: SemiActiveSetup, strategies=STRATEGIES,
                   progress: Callable[[str], None] | None = None) -> dict[str, StrategyRun]:
    """Run each strategy; returns strategy name → StrategyRun, in the order asked.

    ``progress`` is called with a strategy's name before it runs.
    """
    strategies = list(strategies)
    if not strategies:
        raise InputError("needs at least one strategy", field="strategies")
    for name in strategies:
        one_of(name, STRATEGIES, "strategies")
    runner, runs = StrategyRunner(setup), {}
    steps = {
        "none": lambda: StrategyRun("none", runner.simulate()),
        "passive-off": lambda: runner.passive(0.0),
        "passive-on": lambda: runner.passive(setup.v_max),
        "clipped-optimal": runner.clipped_optimal,
    }
    for name in strategies:
        if progress:
            progress(name)
        if name == "ideal-active":
            clipped = runs.get("clipped-optimal") or runner.clipped_optimal()
            runs[name] = runner.ideal_active_matching(clipped.response.peaks([FORCE])[FORCE])
        else:
            runs[name] = steps[name]()
    return runs


def summary_channels(n: int) -> list[str]:
    """The channels reported for an n-story building: x1…xn, d1…dn, a1…an, f."""
    return [f"{p}{i}" for p in "xda" for i in range(1, n + 1)] + [FORCE]


def summarize(run: StrategyRun, n: int) -> dict:
    """Peaks and rms of the summary channels (SI); an uncontrolled run has no force channel."""
    channels = [c for c in summary_channels(n) if c in run.response.channels]
    return {"peaks": run.response.peaks(channels), "rms": run.response.rms(channels)}
