"""Files only: measured test records (:class:`aseismic.measured.TestRecord`; HDF5, MATLAB .mat,
CSV/TSV tables with a header, a folder of them with an index, the CSV of the prototype damper
tests), an analyzer's measured frequency responses, drive signals as plain text for a table
controller, channel maps that turn a laboratory's columns into the package's signals in SI, and
identified state-space models (HDF5, .mat), and an FE model's matrices (text, .npy, .mat,
HDF5). Ground-motion record files are read by
:mod:`aseismic.excitation`, beside the records they make."""

from aseismic.io.channels import Channel, ChannelMap, read_channel_map
from aseismic.io.damper_csv import read_damper_csv
from aseismic.io.drives import read_drive, write_drive
from aseismic.io.frf import FrfTable, read_frf_table, write_frf_table, write_frf_uff
from aseismic.io.matrices import read_matrix
from aseismic.io.models import read_model, write_model
from aseismic.io.records import read_test, read_tests, write_tests
from aseismic.io.tables import read_table, write_table

__all__ = ["Channel", "ChannelMap", "FrfTable", "read_channel_map", "read_damper_csv", "read_drive",
           "read_frf_table", "read_matrix", "read_model", "read_table", "read_test", "read_tests", "write_drive",
           "write_frf_table", "write_frf_uff", "write_model", "write_table", "write_tests"]
