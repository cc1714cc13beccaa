"""Files only: measured test records (:class:`aseismic.measured.TestRecord`; HDF5, MATLAB .mat, the
CSV of the prototype damper tests) and identified state-space models (HDF5, .mat). Ground-motion
record files are read by :mod:`aseismic.excitation`, beside the records they make."""

from aseismic.io.damper_csv import read_damper_csv
from aseismic.io.models import read_model, write_model
from aseismic.io.records import read_tests, write_tests

__all__ = ["read_damper_csv", "read_model", "read_tests", "write_model", "write_tests"]
