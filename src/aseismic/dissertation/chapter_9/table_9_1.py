"""Seed Table 9.1: the generalized model's parameters identified with the damper in place (ch. 9).

On the chapter 9 rig (:func:`~aseismic.dissertation.chapter_9.rig.notre_dame_damper`, whose damper *is* Table 9.1
with its current driver in front), the three in-place tests of seed 9.2.2 (0 V, 2.25 V, a step
0 → 2.25 V, the table driven by 0–20 Hz noise) are recorded through the sensors and converters,
and the package's device identification (:func:`~aseismic.identify.damper.fit_damper`, output
error from Table 7.2's parameters, n and A held) fits the generalized model to them. The fit is
judged on a held-out in-place test (another seed and excitation, a random command): E_t ≤ 0.10.
The seed's column is Table 9.1 as printed, for comparison only.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from aseismic import _validate
from aseismic.dissertation.chapter_9.rig import SOURCES, TABLE_9_1, notre_dame_damper
from aseismic.identify.damper import DamperTest, damper_norms, fit_damper
from aseismic.lab.in_place import in_place_tests
from aseismic.provenance import provenance
from aseismic.results import Row, StudyResult, Table
from aseismic.units import CM, N_PER_CM, N_S_PER_CM, PER_CM2, G

COLUMNS = ["Identified"]
FIT_TESTS = ("passive-off", "passive-on", "step")
HELD_OUT = "held-out"
E_T_LIMIT = 0.10
DETERMINED = ("c0a", "c1a", "alpha_a", "alpha_b")
"""What the in-place records determine (with the preload k1·x0): predicted within
:data:`DETERMINED_TOLERANCE` percent of the seed's, which is the rig's damper."""
DETERMINED_TOLERANCE = 5.0
_NOT_UNIQUE = "not determined by the in-place records (identified, not unique): no acceptance"
# The seed's unit of each parameter (SI per seed unit) and its label; the values come from the
# ``table-9.1`` preset, which is the seed's Table 9.1 (L2616–2625).
UNITS = {
    "c0a": (N_S_PER_CM, "N·sec/cm"), "c0b": (N_S_PER_CM, "N·sec/cm·V"), "k0": (N_PER_CM, "N/cm"),
    "c1a": (N_S_PER_CM, "N·sec/cm"), "c1b": (N_S_PER_CM, "N·sec/cm·V"), "k1": (N_PER_CM, "N/cm"),
    "x0": (CM, "cm"), "alpha_a": (N_PER_CM, "N/cm"), "alpha_b": (N_PER_CM, "N/cm·V"),
    "gamma": (PER_CM2, "cm⁻²"), "beta": (PER_CM2, "cm⁻²"), "A": (1.0, "–"), "n": (1.0, "–"), "eta": (1.0, "sec⁻¹"),
}
NOTES = {
    **{name: _NOT_UNIQUE for name in ("c0b", "k0", "c1b", "gamma", "beta")},
    "k1": "the records fix k1 (x − x0) with |x| ≪ x0: the preload k1·x0 (row below) more than k1 and x0 apart",
    "x0": "acts on the rig (lab.damper_rig); see k1",
    "A": "held at its start (the Bouc–Wen scaling redundancy)",
    "n": "held at the seed's 2",
    "eta": "the rig's command passes its current driver first (a 2 ms lag); one filter 1/η carries both",
}


@dataclass(frozen=True)
class Options:
    """``duration`` of each in-place test (s), recorded at ``fs`` (Hz), the table's ``rms``
    acceleration (m/s²), ``seed`` of every draw, ``max_evaluations`` of the fit."""

    duration: float = 4.0
    fs: float = 2000.0
    rms: float = 0.1 * G
    seed: int = 0
    max_evaluations: int = 60

    def __post_init__(self):
        _validate.integer_in(self.max_evaluations, 1, 10**5, "max_evaluations")


@functools.lru_cache(maxsize=4)
def identification(options: Options):
    """The in-place records, the fit and the held-out norms (shared by everything a run computes)."""
    rig = notre_dame_damper()
    records = in_place_tests(rig, duration=options.duration, fs=options.fs, rms=options.rms, seed=options.seed)
    tests = {name: DamperTest.from_record(record) for name, record in records.items()}
    fit = fit_damper([tests[name] for name in FIT_TESTS], max_evaluations=options.max_evaluations)
    return rig, records, fit, damper_norms(fit.model, tests[HELD_OUT])


def run(options: Options = Options(), progress=None) -> StudyResult:
    if progress is not None:
        progress("in-place tests and identification")
    rig, records, fit, held_out = identification(options)
    return StudyResult(
        name="table-9.1",
        tables=[_table(fit.model, held_out)],
        data={
            "units": "SI",
            "identified": fit.model.to_dict(),
            "start": fit.start.to_dict(),
            "rig_truth": rig.damper.to_dict(),
            "fit_norms": {name: norms._asdict() for name, norms in fit.norms.items()},
            "held_out_norms": held_out._asdict(),
            "held_out_E_t_limit": E_T_LIMIT,
            "fit": {"evaluations": fit.evaluations, "seconds": fit.seconds, "converged": fit.converged,
                    "message": fit.message},
            "driver_time_constant_s": rig.driver.time_constant,
            "driver_settling_95_s": rig.driver.settling_time(0.95),
            "records": {name: {"fs": record.fs, "samples": len(record)} for name, record in records.items()},
            "rig_sources": SOURCES[rig.name],
        },
        provenance=provenance(None, rig=rig.name, duration=options.duration, fs=options.fs, rms=options.rms,
                              seed=options.seed, fit_tests=list(FIT_TESTS), held_out=HELD_OUT,
                              start="table-7.2", max_evaluations=options.max_evaluations),
    )


def _table(model, held_out) -> Table:
    seed, values = TABLE_9_1.to_dict(), model.to_dict()
    rows = []
    for name, (unit, label) in UNITS.items():
        tolerance = DETERMINED_TOLERANCE if name in DETERMINED else None
        rows.append(Row(f"{name} ({label})", [values[name] / unit], [seed[name] / unit], tolerance=tolerance,
                        note=NOTES.get(name)))
        if name == "x0":
            rows.append(Row("k1·x0 (N)", [values["k1"] * values["x0"]], [seed["k1"] * seed["x0"]],
                            tolerance=DETERMINED_TOLERANCE,
                            note="the accumulator's preload; the seed's: Table 9.1's k1 times its x0"))
    rows.append(Row("E_t, held-out in-place test", [held_out.E_t], [None],
                    note=f"acceptance E_t ≤ {E_T_LIMIT:g} (the seed prints no E_t for Table 9.1)"))
    return Table("9.1", "Updated Parameters for the Generalized Model (identified in place)", COLUMNS, rows)
