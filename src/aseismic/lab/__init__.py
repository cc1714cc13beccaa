"""The virtual laboratory: rigs that are the truth an experiment runs on, and the tests run on them.

A rig is richer than the models identified from it; what it emits is what a real laboratory's
acquisition system writes (:class:`~aseismic.measured.TestRecord`), so identification and
everything after it read lab records and real records through the same code.

- :mod:`~aseismic.lab.testbed`: shake-table tests of a known linear plant (exact periodic response,
  sensor noise, the acquisition chain of :mod:`aseismic.measure`); the CSI bracing plant;
- :mod:`~aseismic.lab.damper_tests`: prescribed-motion tests of an MR damper;
- :mod:`~aseismic.lab.rig`: rigs of any number of floors (frame, torsional mode, actuator, shake
  table, sensors; bracing, mass driver or tendons), :mod:`~aseismic.lab.rig_file` as TOML files,
  :mod:`~aseismic.lab.presets` by name; :mod:`~aseismic.lab.calibrate`: a rig's unknown numbers;
- :mod:`~aseismic.lab.records`, :mod:`~aseismic.lab.closed_loop`, :mod:`~aseismic.lab.experiment`:
  the identification tests, the closed-loop tests and the experimental procedure as a spec;
  :mod:`~aseismic.lab.controlled`: the controlled structure's modes and the disconnected-sensor
  test; :mod:`~aseismic.lab.revised`: a revised model and its closed-loop simulation;
- :mod:`~aseismic.lab.damper_rig`: an MR damper between the table and floor 1;
  :mod:`~aseismic.lab.in_place`: its in-place device tests;
  :mod:`~aseismic.lab.damper_structure`: its structure identification;
  :mod:`~aseismic.lab.damper_design`: the design and integrated models and the clipped-optimal
  designs on them; :mod:`~aseismic.lab.damper_experiment`: the controlled tests;
  :mod:`~aseismic.lab.semiactive_experiment`: that procedure as a spec.
"""

from aseismic.lab.damper_tests import (
    damper_test,
    random_command,
    random_motion,
    scaled_motion,
    triangle_motion,
)
from aseismic.lab.testbed import csi_bracing_plant, periodic_response, shake_table_test

__all__ = [
    "csi_bracing_plant",
    "damper_test",
    "periodic_response",
    "random_command",
    "random_motion",
    "scaled_motion",
    "shake_table_test",
    "triangle_motion",
]
