"""The CSV layout of the prototype MR damper tests (shared ``mr-damper/ranran_50.csv``).

Comma-separated with a header row (a trailing comma allowed) naming the columns ``t`` (s), ``D``
(cm), ``V`` (cm/s, computed from D), ``Y`` (V, the command to the current driver), ``F`` (N) and
``fs`` (Hz, in the first data row only); other columns (``A``, the actuator acceleration) are
ignored. The samples are uniform at ``fs`` (the ``t`` column is rounded), so the record's times are
``n / fs``. The result is a :class:`~aseismic.measured.TestRecord` in SI with the channels of a
prescribed-motion test: ``x`` (m), ``xdot`` (m/s), ``v`` (V, as measured: it dips slightly below
zero, and the damper models see ``max(v, 0)``) and ``f`` (N).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aseismic.errors import InputError
from aseismic.measured import TestRecord
from aseismic.units import CM

__all__ = ["read_damper_csv", "COLUMNS"]

COLUMNS = {"D": ("x", CM), "V": ("xdot", CM), "Y": ("v", 1.0), "F": ("f", 1.0)}
"""CSV column → (channel, factor to SI)."""


def read_damper_csv(path, screen=None) -> TestRecord:
    """The damper test in ``path``; the test is named after the file (``ranran_50``).
    ``screen``: as for :func:`aseismic.io.records.read_tests`."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="data")
    try:
        table = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    except ValueError as exc:
        raise InputError(f"{path} is not a CSV table ({exc})", field="data") from None
    names = table.dtype.names or ()
    missing = [column for column in (*COLUMNS, "fs") if column not in names]
    if missing:
        raise InputError(f"{path.name} lacks column(s) {missing}; expected t, D, V, Y, F, fs", field="data")
    fs = float(table["fs"][0]) if table.size else float("nan")
    channels = {channel: table[column] * factor for column, (channel, factor) in COLUMNS.items()}
    if screen is not None:
        channels = screen(path.stem, fs, channels)
    return TestRecord(path.stem, fs, "v", channels)
