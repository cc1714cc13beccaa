"""The seed's prescribed-motion tests of the MR damper (section 7.4), on the laboratory's damper
tests (:mod:`aseismic.lab.damper_tests`)."""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.devices.models import DamperModel
from aseismic.lab.damper_tests import V_MAX, damper_test, random_command, random_motion, triangle_motion
from aseismic.measured import TestRecord

__all__ = ["section_7_4_tests"]


def section_7_4_tests(model: DamperModel, noise: float = 0.02, seed: int = 0, duration: float = 4.0,
                      fs: float = 2000.0) -> dict[str, TestRecord]:
    """The three tests of the seed's section 7.4 and a fourth, held out (random motion and command
    drawn with other seeds), each ``duration`` s at ``fs`` Hz.

    The tests of Table 7.2's fit: 1) a triangular displacement with a step in the command from 0 to
    2.25 V as the piston passes mid-stroke (Fig. 7.12), 2) a random displacement at a constant
    2.25 V (Fig. 7.14), 3) random displacement and random command (Fig. 7.16).

    Parameters
    ----------
    model : DamperModel
        The damper tested.
    noise : float
        The force's white measurement noise, times its rms (≥ 0).
    seed : int
        The draw of every random motion, command and noise.
    duration : float
        Each test's length (s).
    fs : float
        The sampling rate (Hz).

    Returns
    -------
    dict of str to TestRecord
        ``step``, ``random-motion``, ``random-motion-command`` and ``held-out``.

    Raises
    ------
    InputError
        ``noise`` negative or ``seed`` out of range.
    """
    seeds = [int(s) for s in np.random.SeedSequence(_validate.integer_in(seed, 0, 2**63 - 1, "seed"))
             .generate_state(8)]
    triangle = triangle_motion(0.01, 1.0, duration, fs)
    step = np.where(triangle.time >= 0.5 * 1.0 + 0.25, V_MAX, 0.0)  # mid-stroke, going down
    motions = [random_motion(0.005, (0.1, 4.0), duration, fs, seeds[k]) for k in (0, 1, 2)]
    tests = [
        damper_test(model, triangle, step, noise, seeds[3], "step"),
        damper_test(model, motions[0], V_MAX, noise, seeds[4], "random-motion"),
        damper_test(model, motions[1], random_command(motions[1].time, (0.0, 5.0), seeds[5]), noise, seeds[6],
                    "random-motion-command"),
        damper_test(model, motions[2], random_command(motions[2].time, (0.0, 5.0), seeds[7]), noise, seeds[3] + 1,
                    "held-out"),
    ]
    return {test.name: test for test in tests}
