"""Seed chapter 3, control–structure interaction: its actuator, tendon and mass driver
(:mod:`.actuators`), the three examples (:mod:`.examples`), the seed's printed tables (:mod:`.seed`)
and the study of Tables 3.2–3.7 and Figs. 3.11–3.12 (:mod:`.tables`)."""

from aseismic.dissertation.registry import register

_TABLES = {
    "3.2": "Active bracing, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.3": "Active bracing, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
    "3.4": "Active tendon, displacement weighting: rms responses of controllers 1A–3A, Figs. 3.11–3.12 (seed ch. 3)",
    "3.5": "Active tendon, acceleration weighting: rms responses of controllers 1B–3B, Figs. 3.11–3.12 (seed ch. 3)",
    "3.6": "Active mass driver, displacement weighting: rms responses of controllers 1A–3A (seed ch. 3)",
    "3.7": "Active mass driver, acceleration weighting: rms responses of controllers 1B–3B (seed ch. 3)",
}
for _name, _description in _TABLES.items():
    register(f"table-{_name}", _description, "chapter_3.tables", kind="design", table=_name)
register("chapter-3", "Control-structure interaction: Tables 3.2-3.7 and Figs. 3.11-3.12 (seed ch. 3)",
         "chapter_3.tables", kind="design")
