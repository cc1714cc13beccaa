"""Laboratory timings: the stages of the chapter 4 experiment (``aseismic reproduce table-4.1``) and
those the chapter 6 experiment adds (``aseismic reproduce chapter-6``: the mass driver's
identification, a design with Kanai–Tajimi filter and roll-off, the earthquake tests from rest).

Run: ``python benchmarks/laboratory.py [RUNS]``. Prints one JSON line per stage with the median and
range of its wall time over RUNS repetitions (default 3); the closed-loop test is the one the table
reports (5 s settling plus a 40 s drive period at 1 kHz, the digital controller in the loop).
Figures are reported in the README; nothing here passes or fails on time.
"""

import json
import platform
import statistics
import sys
import time

from aseismic.dissertation.chapter_4 import experiment as chapter_4
from aseismic.dissertation.chapter_6 import experiment as chapter_6
from aseismic.lab import experiment

CONTROL_WEIGHT = 5.0e5  # about the weight the authority search settles on (the rule's limit)
MASS_DRIVER_WEIGHT = 70.0  # about controller B's calibrated weight


def timed(runs, stage):
    times, result = [], None
    for _ in range(runs):
        start = time.perf_counter()
        result = stage()
        times.append(time.perf_counter() - start)
    return result, {"runs": runs, "median_s": round(statistics.median(times), 3),
                    "min_s": round(min(times), 3), "max_s": round(max(times), 3)}


def main(runs: int) -> None:
    spec = chapter_4.spec()
    plan = spec.identification
    print(json.dumps({"machine": platform.processor() or platform.machine(), "python": platform.python_version()}))
    (rig, _), line = timed(runs, lambda: experiment.calibrate_rig(spec))
    print(json.dumps({"stage": "calibration (sensor gain and table)", **line}))
    records, line = timed(runs, lambda: experiment.identification_records(rig, plan))
    print(json.dumps({"stage": f"identification records (2 x {plan.duration:g} s at {plan.fs:g} Hz)", **line}))
    found, line = timed(runs, lambda: experiment.identify_records(records, plan))
    print(json.dumps({"stage": f"identification (H1, fits, stacking, reduction to {plan.order}, refit)", **line}))
    (drive, analog_fs, _), line = timed(runs, lambda: experiment.broadband_drive(rig, spec))
    print(json.dumps({"stage": "test drive and its level", **line}))
    design = spec.designs[0]
    controller, line = timed(runs, lambda: experiment.design_controller(found.reduced, design, CONTROL_WEIGHT))
    print(json.dumps({"stage": "H2/LQG design on the identified model", **line}))
    digital = experiment.digital_controller(controller, spec.dsp_fs)
    _, line = timed(runs, lambda: experiment.broadband_test(rig, drive, analog_fs, spec, attached=True))
    print(json.dumps({"stage": "zeroed-control test (no controller)", **line}))
    _, line = timed(runs, lambda: experiment.broadband_test(rig, drive, analog_fs, spec, attached=True,
                                                            controller=digital))
    samples = int((spec.test.settle + spec.test.period) * spec.dsp_fs)
    print(json.dumps({"stage": f"controlled test ({samples} samples, digital controller in the loop)", **line,
                      "us_per_sample": round(1e6 * line["median_s"] / samples, 1)}))


def mass_driver(runs: int) -> None:
    spec = chapter_6.spec()
    plan = spec.identification
    rig = spec.rig
    records = experiment.identification_records(rig, plan)
    found, line = timed(runs, lambda: experiment.identify_records(records, plan))
    print(json.dumps({"stage": f"mass driver: identification ({sum(plan.n_poles.values())} -> {plan.order} states)",
                      **line}))
    design = spec.designs[1]
    controller, line = timed(runs, lambda: experiment.design_controller(found.reduced, design, MASS_DRIVER_WEIGHT))
    print(json.dumps({"stage": "mass driver: H2/LQG design with Kanai-Tajimi filter and roll-off", **line}))
    passed = experiment.DesignOutcome(design, MASS_DRIVER_WEIGHT, None, None, controller,
                                      experiment.digital_controller(controller, spec.dsp_fs), None, None, True, None)
    _, line = timed(runs, lambda: experiment.earthquake_tests(rig, spec, [passed]))
    print(json.dumps({"stage": "mass driver: earthquake tests (calibration, uncontrolled, one design)", **line}))


if __name__ == "__main__":
    repetitions = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    main(repetitions)
    mass_driver(repetitions)
