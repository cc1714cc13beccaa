"""Measured frequency responses as an analyzer exports them: a CSV/TSV table per excited input.

The header row names a ``frequency`` column (Hz; ``frequency_hz`` also serves) and, per output
channel ``C``, its response as ``C_re`` and ``C_im``, or as ``C_db`` (20·log10 of the magnitude)
and ``C_deg`` (phase, degrees), or as ``C_mag`` and ``C_deg``, and its coherence ``C_coh`` (0 to 1).
The responses are in the file's units (output units per input unit: V/V from an analyzer); a
channel map converts them to SI (:meth:`aseismic.io.channels.ChannelMap.response_factor`).

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "ground-frf.csv"
>>> _ = path.write_text("frequency,ACC1_db,ACC1_deg,ACC1_coh\\n1.0,20.0,90.0,0.99\\n2.0,0.0,0.0,0.98\\n")
>>> table = read_frf_table(path)
>>> np.round(table.responses["ACC1"], 6).tolist(), table.coherence["ACC1"].tolist()
([10j, (1+0j)], [0.99, 0.98])
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from aseismic.errors import InputError
from aseismic.io.tables import read_table, write_table

__all__ = ["FrfTable", "read_frf_table", "write_frf_table"]

FREQUENCY_COLUMNS = ("frequency", "frequency_hz")
FORMS = (("_re", "_im"), ("_db", "_deg"), ("_mag", "_deg"))


@dataclasses.dataclass(frozen=True)
class FrfTable:
    """The columns of an FRF table: ``frequency`` (Hz), and per channel (the columns' base name)
    its complex ``responses`` and its ``coherence``.

    Parameters
    ----------
    frequency : numpy.ndarray
        The frequencies (Hz), increasing, >= 0.
    responses : dict of str to numpy.ndarray
        Channel → its complex response at each frequency (the file's units).
    coherence : dict of str to numpy.ndarray
        Channel → its coherence at each frequency, in [0, 1].

    Examples
    --------
    >>> table = FrfTable(np.array([1.0, 2.0]), {"a1": np.array([1.0, 1j])}, {"a1": np.array([0.99, 0.98])})
    >>> sorted(table.responses), table.frequency.tolist()
    (['a1'], [1.0, 2.0])
    """

    frequency: np.ndarray
    responses: dict[str, np.ndarray]
    coherence: dict[str, np.ndarray]


def read_frf_table(path, field: str = "data") -> FrfTable:
    """The frequency responses in an analyzer's table (see the module docstring).

    Parameters
    ----------
    path : path-like
        A ``.csv``, ``.tsv`` or ``.txt`` table.
    field : str
        The config key the file came from, for the errors.

    Returns
    -------
    FrfTable
        Responses in the file's units, H = re + j·im = 10^(dB/20)·e^(j·deg·π/180).

    Raises
    ------
    InputError
        On ``field`` naming the file: no frequency column, frequencies that are not increasing and
        ≥ 0, a response without its pair or its coherence, a coherence outside [0, 1], a missing
        value.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> path = asc.write_frf_table(pathlib.Path(tempfile.mkdtemp()) / "frf.csv", [1.0, 2.0], {"a1": [1.0, 1j]},
    ...                            {"a1": [0.99, 0.98]})
    >>> table = asc.read_frf_table(path)
    >>> np.round(table.responses["a1"], 12).tolist(), table.coherence["a1"].tolist()
    ([(1+0j), 1j], [0.99, 0.98])
    """
    path = Path(path)
    columns = read_table(path, field)
    name = next((key for key in FREQUENCY_COLUMNS if key in columns), None)
    if name is None:
        raise InputError(f"{path} has no frequency column (one of {list(FREQUENCY_COLUMNS)})", field=field)
    frequency = columns.pop(name)
    for key, values in {name: frequency, **columns}.items():
        if not np.all(np.isfinite(values)):
            raise InputError(f"{path}: column {key!r} has a missing or non-finite value", field=field)
    if np.any(frequency < 0) or np.any(np.diff(frequency) <= 0):
        raise InputError(f"{path}: the frequencies must be >= 0 and increasing", field=field)
    responses, coherence, used = {}, {}, set()
    for base in sorted({key.rsplit("_", 1)[0] for key in columns if "_" in key}):
        form = next((pair for pair in FORMS if all(base + suffix in columns for suffix in pair)), None)
        if form is None:
            continue
        first, second = (columns[base + suffix] for suffix in form)
        responses[base] = first + 1j * second if form[0] == "_re" else (
            (10 ** (first / 20) if form[0] == "_db" else first) * np.exp(1j * np.radians(second)))
        if base + "_coh" not in columns:
            raise InputError(f"{path}: channel {base!r} has no coherence column {base + '_coh'!r}", field=field)
        coherence[base] = columns[base + "_coh"]
        if np.any((coherence[base] < 0) | (coherence[base] > 1)):
            raise InputError(f"{path}: coherence {base + '_coh'!r} must be within [0, 1]", field=field)
        used |= {base + suffix for suffix in (*form, "_coh")}
    unused = sorted(set(columns) - used)
    if unused or not responses:
        raise InputError(f"{path}: column(s) {unused} are no response of a channel (C_re and C_im, C_db or C_mag "
                         "and C_deg, with C_coh)", field=field)
    return FrfTable(frequency, responses, coherence)


def write_frf_table(path, frequency, responses: dict, coherence: dict, form: str = "db") -> Path:
    """Write frequency responses as a table :func:`read_frf_table` reads, atomically.

    Parameters
    ----------
    path : path-like
        A ``.csv``, ``.tsv`` or ``.txt`` file.
    frequency : array_like
        Hz, increasing.
    responses, coherence : dict
        Channel → complex responses, channel → coherence, one value per frequency.
    form : str
        ``"db"`` (``C_db``, ``C_deg``) or ``"re"`` (``C_re``, ``C_im``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        On ``form`` for another form, on ``path`` for an unwritable path.

    Examples
    --------
    >>> import pathlib, tempfile, aseismic as asc
    >>> path = asc.write_frf_table(pathlib.Path(tempfile.mkdtemp()) / "frf.csv", [1.0, 2.0], {"a1": [1.0, 1j]},
    ...                            {"a1": [0.99, 0.98]}, form="re")
    >>> path.read_text().splitlines()[0]
    'frequency,a1_re,a1_im,a1_coh'
    """
    if form not in ("db", "re"):
        raise InputError(f"must be 'db' or 're', got {form!r}", field="form")
    columns = {"frequency": np.asarray(frequency, float)}
    for name, values in responses.items():
        values = np.asarray(values, complex)
        if form == "db":
            columns |= {f"{name}_db": 20 * np.log10(np.abs(values)), f"{name}_deg": np.degrees(np.angle(values))}
        else:
            columns |= {f"{name}_re": values.real, f"{name}_im": values.imag}
        columns[f"{name}_coh"] = np.asarray(coherence[name], float)
    return write_table(path, columns)
