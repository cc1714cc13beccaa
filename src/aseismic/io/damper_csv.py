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
    ``screen``: as for :func:`aseismic.io.records.read_tests`.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file (the module gives its columns and units).
    screen : callable, optional
        ``screen(name, fs, channels) -> channels``, applied to the channels in SI.

    Returns
    -------
    TestRecord
        Channels ``x`` (m), ``xdot`` (m/s), ``v`` (V, the excited input) and ``f`` (N) at the file's
        ``fs`` (Hz).

    Raises
    ------
    InputError
        On ``data`` naming the file when it is missing, empty, not a CSV table, lacks a column,
        has fewer than two rows, a value that is not a number or no positive ``fs``.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "sine.csv"
    >>> _ = path.write_text("t,D,V,Y,F,fs,\\n0.0,0.0,1.0,0.0,10.0,100,\\n0.01,0.01,1.0,0.0,12.0,,\\n")  # cm, cm/s, V, N
    >>> record = asc.read_damper_csv(path)
    >>> record.name, record.fs, record.channels["x"].tolist()
    ('sine', 100.0, [0.0, 0.0001])
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="data")
    if path.stat().st_size == 0:
        raise InputError(f"{path} is empty (0 bytes)", field="data")
    try:
        table = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8", invalid_raise=True)
    except (ValueError, UnicodeDecodeError, IndexError, StopIteration) as exc:
        raise InputError(f"{path} is not a CSV table ({' '.join(str(exc).split())})", field="data") from None
    names = table.dtype.names or ()
    missing = [column for column in (*COLUMNS, "fs") if column not in names]
    if missing:
        raise InputError(f"{path} lacks column(s) {missing}; expected t, D, V, Y, F, fs", field="data")
    table = np.atleast_1d(table)
    if table.size < 2:
        raise InputError(f"{path} has {table.size} data row(s); a test needs at least 2", field="data")
    for column in COLUMNS:
        bad = np.flatnonzero(~np.isfinite(table[column]))
        if bad.size:
            raise InputError(f"{path}: column {column} of data row {bad[0] + 1} (line {bad[0] + 2}) is not a number",
                             field="data")
    fs = float(table["fs"][0])
    if not np.isfinite(fs) or fs <= 0:
        raise InputError(f"{path}: the fs column's first data row must hold the sample rate (Hz) > 0", field="data")
    channels = {channel: table[column] * factor for column, (channel, factor) in COLUMNS.items()}
    if screen is not None:
        channels = screen(path.stem, fs, channels)
    return TestRecord(path.stem, fs, "v", channels)
