"""Measured frequency responses as an analyzer exports them: a CSV/TSV table per excited input.

The header row names a ``frequency`` column (Hz; ``frequency_hz`` also serves) and, per output
channel ``C``, its response as ``C_re`` and ``C_im``, or as ``C_db`` (20·log10 of the magnitude)
and ``C_deg`` (phase, degrees), or as ``C_mag`` and ``C_deg``, and its coherence ``C_coh`` (0 to 1).
The responses are in the file's units (output units per input unit: V/V from an analyzer); a
channel map converts them to SI (:meth:`aseismic.io.channels.ChannelMap.response_factor`).

A universal file (``.uff``, ``.unv``; read and written with the optional ``pyuff``,
``pip install 'aseismic[uff]'``) serves as well: its datasets 58 of function type 4 (frequency
response function) and 6 (coherence), one pair per response channel, the channel named by the
record's response entity name (``ACC1``), every record of one file the response to one reference
(the excited input) on one abscissa (Hz). Other datasets (units, headers, other function types)
are ignored. ASCII and binary records are read; an ASCII record holds its frequencies to 6
significant digits (the format's E13.5), which moves a lightly damped mode's fit by up to 0.01 dB
(``tests/workflows/test_lab_files.py``), so :func:`write_frf_uff` writes binary records (58b,
doubles).

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "ground-frf.csv"
>>> _ = path.write_text("frequency,ACC1_db,ACC1_deg,ACC1_coh\\n1.0,20.0,90.0,0.99\\n2.0,0.0,0.0,0.98\\n")
>>> table = read_frf_table(path)
>>> np.round(table.responses["ACC1"], 6).tolist(), table.coherence["ACC1"].tolist()
([10j, (1+0j)], [0.99, 0.98])
"""

from __future__ import annotations

import dataclasses
import gc
import warnings
from pathlib import Path

import numpy as np

from aseismic.atomic import atomic_file
from aseismic.errors import InputError
from aseismic.io.tables import read_table, write_table

__all__ = ["FrfTable", "read_frf_table", "write_frf_table", "write_frf_uff"]

FREQUENCY_COLUMNS = ("frequency", "frequency_hz")
UFF_SUFFIXES = (".uff", ".unv")
FRF_FUNCTION, COHERENCE_FUNCTION = 4, 6
"""The function types of a universal file's dataset 58 that :func:`read_frf_table` reads."""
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
        A ``.csv``, ``.tsv`` or ``.txt`` table, or a ``.uff``/``.unv`` universal file.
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
        value; for a universal file also pyuff missing, a file pyuff cannot read, no frequency
        response, a channel twice, responses to several references or on several abscissae.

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
    if path.suffix.lower() in UFF_SUFFIXES:
        return _read_uff(path, field)
    columns = read_table(path, field)
    name = next((key for key in FREQUENCY_COLUMNS if key in columns), None)
    if name is None:
        raise InputError(f"{path} has no frequency column (one of {list(FREQUENCY_COLUMNS)})", field=field)
    frequency = columns.pop(name)
    for key, values in {name: frequency, **columns}.items():
        if not np.all(np.isfinite(values)):
            raise InputError(f"{path}: column {key!r} has a missing or non-finite value", field=field)
    _check_frequency(frequency, path, field)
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
        coherence[base] = _checked_coherence(columns[base + "_coh"], f"coherence {base + '_coh'!r}", path, field)
        used |= {base + suffix for suffix in (*form, "_coh")}
    unused = sorted(set(columns) - used)
    if unused or not responses:
        raise InputError(f"{path}: column(s) {unused} are no response of a channel (C_re and C_im, C_db or C_mag "
                         "and C_deg, with C_coh)", field=field)
    return FrfTable(frequency, responses, coherence)


def _check_frequency(frequency: np.ndarray, path: Path, field: str) -> None:
    if np.any(frequency < 0) or np.any(np.diff(frequency) <= 0):
        raise InputError(f"{path}: the frequencies must be >= 0 and increasing", field=field)


def _checked_coherence(values: np.ndarray, what: str, path: Path, field: str) -> np.ndarray:
    if np.any((values < 0) | (values > 1)):
        raise InputError(f"{path}: {what} must be within [0, 1]", field=field)
    return values


def _pyuff(field: str):
    try:
        import pyuff
    except ImportError:
        raise InputError("universal files need the optional pyuff (pip install 'aseismic[uff]')",
                         field=field) from None
    return pyuff


def _read_uff(path: Path, field: str) -> FrfTable:
    """The frequency responses and coherences of a universal file's datasets 58."""
    pyuff = _pyuff(field)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field=field)
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as exc:  # pyuff raises bare Exceptions on a damaged file
        raise InputError(f"{path} is not a universal file pyuff can read ({exc})", field=field) from None
    records = [item for item in ([sets] if isinstance(sets, dict) else sets) if item.get("type") == 58]
    kinds = {FRF_FUNCTION: {}, COHERENCE_FUNCTION: {}}
    references, abscissa = set(), None
    for record in records:
        if record.get("func_type") not in kinds:
            continue
        name, found = str(record["rsp_ent_name"]).strip(), kinds[record["func_type"]]
        if name in found:
            raise InputError(f"{path}: channel {name!r} has two records of function type {record['func_type']}",
                             field=field)
        references.add(str(record["ref_ent_name"]).strip())
        x = np.asarray(record["x"], float)
        if abscissa is None:
            abscissa = x
        elif x.shape != abscissa.shape or not np.allclose(x, abscissa, rtol=1e-9, atol=0.0):
            raise InputError(f"{path}: the records of channel {name!r} are on another abscissa", field=field)
        found[name] = np.asarray(record["data"])
    responses, coherence = kinds[FRF_FUNCTION], kinds[COHERENCE_FUNCTION]
    if not responses:
        raise InputError(f"{path} has no frequency response (dataset 58, function type 4)", field=field)
    if len(references) > 1:
        raise InputError(f"{path} holds responses to several references {sorted(references)}: give one file per "
                         "excited input", field=field)
    missing = sorted(set(responses) - set(coherence))
    if missing:
        raise InputError(f"{path}: channel(s) {missing} have no coherence (dataset 58, function type 6)", field=field)
    if not all(np.all(np.isfinite(values)) for values in (abscissa, *responses.values(), *coherence.values())):
        raise InputError(f"{path}: a record has a missing or non-finite value", field=field)
    _check_frequency(abscissa, path, field)
    return FrfTable(abscissa, {name: values.astype(complex) for name, values in responses.items()},
                    {name: _checked_coherence(np.real(coherence[name]).astype(float), f"the coherence of {name!r}",
                                              path, field) for name in responses})


def write_frf_uff(path, frequency, responses: dict, coherence: dict, reference: str) -> Path:
    """Write frequency responses as a universal file :func:`read_frf_table` reads: per channel a
    dataset 58 of function type 4 (the response) and one of type 6 (its coherence), binary (58b:
    every number a double, so the frequencies read back exactly).

    Parameters
    ----------
    path : path-like
        A ``.uff`` or ``.unv`` file (replaced if it exists).
    frequency : array_like
        Hz, increasing, ≥ 0.
    responses, coherence : dict
        Channel (the records' response entity name, at most 10 characters) → complex responses,
        channel → coherence, one value per frequency.
    reference : str
        The excited input's name (the reference entity name).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        On ``path`` for another suffix or an unwritable path, ``responses`` when empty or a
        channel's values do not match ``frequency``, ``coherence`` for a channel without one,
        ``frequency`` when not increasing, pyuff missing (``path``).

    Examples
    --------
    With pyuff installed:

    >>> import pathlib, tempfile
    >>> path = write_frf_uff(pathlib.Path(tempfile.mkdtemp()) / "ground.uff", [0.0, 1.0, 2.0],
    ...                      {"ACC1": [1.0, 1j, -1.0]}, {"ACC1": [1.0, 0.99, 0.98]}, "TABLE_ACC")  # doctest: +SKIP
    >>> table = read_frf_table(path)  # doctest: +SKIP
    >>> table.responses["ACC1"].tolist(), table.coherence["ACC1"].tolist()  # doctest: +SKIP
    ([(1+0j), 1j, (-1+0j)], [1.0, 0.99, 0.98])
    """
    path = Path(path)
    if path.suffix.lower() not in UFF_SUFFIXES:
        raise InputError(f"must end in one of {list(UFF_SUFFIXES)}, got {path.name!r}", field="path")
    pyuff = _pyuff("path")
    frequency = np.asarray(frequency, float)
    _check_frequency(frequency, path, "frequency")
    if not responses:
        raise InputError("must hold at least one channel", field="responses")
    sets = []
    for name, values in responses.items():
        if name not in coherence:
            raise InputError(f"has no coherence for channel {name!r}", field="coherence")
        for function, data in ((FRF_FUNCTION, np.asarray(values, complex)),
                               (COHERENCE_FUNCTION, np.asarray(coherence[name], float))):
            if data.shape != frequency.shape:
                raise InputError(f"channel {name!r} has {data.size} values for {frequency.size} frequencies",
                                 field="responses")
            sets.append(pyuff.prepare_58(binary=1, func_type=function, id1=f"{name} / {reference}",
                                         rsp_ent_name=name, rsp_node=1, rsp_dir=1, ref_ent_name=reference,
                                         ref_node=1, ref_dir=1, data=data, x=frequency, abscissa_spacing=0,
                                         abscissa_spec_data_type=18, ordinate_spec_data_type=12,
                                         orddenom_spec_data_type=13))
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_file(path, "path") as temporary:
        temporary.unlink(missing_ok=True)
        with warnings.catch_warnings():  # pyuff 2.5 leaves its binary writer's files to the collector
            warnings.simplefilter("ignore", ResourceWarning)
            pyuff.UFF(str(temporary)).write_sets(sets, mode="add")  # its overwrite mode writes binary sets as text
            gc.collect()
    return path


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
