"""Where a config's measured records come from: ``data`` files, or ``[[test]]`` entries with one
file each, read through a channel map (``channels = "channels.toml"`` or inline ``[[channel]]``
tables). ``identify`` and ``identify-device`` read their records with this; ``identify`` may
instead take an analyzer's measured responses, one table per input (``[[frf]]`` entries with
``input``, ``file`` and ``averages``; :mod:`aseismic.io.frf`).

A config gives one of::

    data = "tests.h5"                # or a list of files; HDF5, .mat, a folder with index.csv

    channels = "channels.toml"       # optional: a channel map (or [[channel]] tables inline)
    [[test]]
    name = "ground"
    file = "ground.csv"              # CSV/TSV with a header row, .mat or HDF5, one test
    fs = 1000.0                      # Hz (where the file does not say)
    excited = "xg_dd"                # the package's name of the excited input
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from aseismic._validate import integer_in, positive
from aseismic.errors import InputError
from aseismic.io.channels import ChannelMap, read_channel_map
from aseismic.io.frf import read_frf_table
from aseismic.io.records import read_test, read_tests
from aseismic.workflows.config import Section

__all__ = ["FrfEntry", "FrfSource", "RecordSource", "TestEntry", "load_frfs", "load_source"]


@dataclasses.dataclass(frozen=True)
class TestEntry:
    """One ``[[test]]`` entry: the test's name, its file, ``fs`` (Hz) and ``excited`` when given, and
    where it was written (``test[0]``)."""

    __test__ = False  # not a pytest test class

    name: str
    file: Path
    fs: float | None
    excited: str | None
    field: str


@dataclasses.dataclass(frozen=True)
class RecordSource:
    """A config's records: ``files`` (several tests each) or ``entries`` (one test each), and the
    channel map they are read through (None: as stored)."""

    files: tuple[Path, ...] = ()
    entries: tuple[TestEntry, ...] = ()
    channels: ChannelMap | None = None

    def __str__(self) -> str:
        return ", ".join(str(path) for path in (*self.files, *(entry.file for entry in self.entries)))

    def read(self, make_screen) -> tuple[dict, dict]:
        """The records by test name (unique across the files) and each test's faults.

        Parameters
        ----------
        make_screen : callable
            ``make_screen()`` → a :class:`~aseismic.measure.faults.Screen` for the next file (it
            may return the same one every time).

        Returns
        -------
        (dict, dict)
            Test name → TestRecord; test name → list of faults found.

        Raises
        ------
        InputError
            About ``data`` (a file's faults, a test in two files), ``test[k].file``/``.fs``/``.excited``
            for an entry's, ``channel[k].column`` for a column the map names and a file lacks.
        """
        records, faults, origin = {}, {}, {}
        for path, read in self._readers():
            screen = make_screen()
            for name, record in read(screen).items():
                if name in records:
                    raise InputError(f"test {name!r} is in both {origin[name]} and {path}", field="data")
                records[name], origin[name] = record, path
                faults[name] = screen.faults.get(name, []) if screen is not None else []
        if self.channels is not None and self.entries:
            found = {channel for record in records.values() for channel in record.channels}
            self.channels.require(found, f"any of the test files ({self})")
        return records, faults

    def _readers(self):
        for path in self.files:
            yield path, lambda screen, path=path: read_tests(path, screen, self.channels)
        for entry in self.entries:
            yield entry.file, lambda screen, entry=entry: {entry.name: self._read_entry(entry, screen)}

    def _read_entry(self, entry: TestEntry, screen):
        try:
            return read_test(entry.file, entry.name, entry.fs, entry.excited, self.channels, screen, require=False)
        except InputError as exc:
            if exc.field == "data":
                raise exc.with_field(f"{entry.field}.file") from None
            key = (exc.field or "").removeprefix(f"tests.{entry.name}.")
            if key in ("fs", "excited"):
                raise exc.with_field(f"{entry.field}.{key}") from None
            raise


def load_source(root: Section, config: Path) -> RecordSource:
    """The records a config names (see the module docstring); paths are relative to the config.

    Parameters
    ----------
    root : Section
        The config's top level (``data``, ``test``, ``channels``, ``channel`` are read from it).
    config : Path
        The config file.

    Returns
    -------
    RecordSource

    Raises
    ------
    InputError
        Naming the key: ``data`` and ``[[test]]`` both or neither given, ``channels`` and
        ``[[channel]]`` both, a bad entry (``test[1].fs``), a bad channel (``channel[2].unit``).
    """
    base = config.parent
    data, tests = root.get("data"), root.get("test")
    if (data is None) == (tests is None):
        raise InputError("give one of data (a file, or a list) and [[test]] entries (one file each)",
                         field="data" if data is not None else "test")
    channels = _channel_map(root, base)
    if data is not None:
        files = [data] if isinstance(data, str) else data
        if not isinstance(files, list) or not files or not all(isinstance(item, str) for item in files):
            raise InputError(f"must be a file name or a non-empty list of file names, got {data!r}", field="data")
        return RecordSource(files=tuple(_path(base, item) for item in files), channels=channels)
    return RecordSource(entries=_entries(tests, base), channels=channels)


def _path(base: Path, name: str) -> Path:
    return Path(name) if Path(name).is_absolute() else base / name


def _channel_map(root: Section, base: Path) -> ChannelMap | None:
    file, inline = root.get("channels"), root.get("channel")
    if file is not None and inline is not None:
        raise InputError("give one of channels (a file) and [[channel]] tables", field="channels")
    if inline is not None:
        return ChannelMap.from_tables(inline)
    if file is None:
        return None
    if not isinstance(file, str):
        raise InputError(f"must be the name of a channel map file, got {file!r}", field="channels")
    return read_channel_map(_path(base, file))


def _entries(tables, base: Path) -> tuple[TestEntry, ...]:
    if not isinstance(tables, list) or not tables or not all(isinstance(table, dict) for table in tables):
        raise InputError("must be one or more [[test]] tables", field="test")
    entries, names = [], set()
    for k, table in enumerate(tables):
        section = Section(table, f"test[{k}]")
        name = section.typed("name", str, required=True)
        if name in names:
            raise InputError(f"names test {name!r} twice", field=section.field("name"))
        names.add(name)
        file = section.typed("file", str, required=True)
        fs = section.get("fs")
        entry = TestEntry(name, _path(base, file), None if fs is None else positive(fs, section.field("fs")),
                          section.typed("excited", str), section.name)
        section.done()
        entries.append(entry)
    return tuple(entries)


WINDOWS = ("none", "hann")


@dataclasses.dataclass(frozen=True)
class FrfEntry:
    """One ``[[frf]]`` entry: the excited ``input``, the analyzer's table, its ``averages``, where
    it was written (``frf[0]``) and the ``window`` of the analyzer's segments (``"hann"``, whose
    leakage the refit then models, or None)."""

    input: str
    file: Path
    averages: int
    field: str
    window: str | None = None


@dataclasses.dataclass(frozen=True)
class FrfSource:
    """Measured frequency responses, one table per input (:mod:`aseismic.io.frf`), and the
    channel map that names their columns and scales them to SI (None: named and scaled as the
    package's signals)."""

    entries: tuple[FrfEntry, ...]
    channels: ChannelMap | None = None

    def __str__(self) -> str:
        return ", ".join(str(entry.file) for entry in self.entries)

    def responses(self, inputs, outputs) -> dict:
        """The measured responses of ``outputs`` to each of ``inputs``, in SI.

        Returns
        -------
        dict
            Input → :class:`~aseismic.measure.transfer.FrequencyResponse` (no window: measured
            otherwise than by :func:`~aseismic.measure.transfer.estimate_transfer`).

        Raises
        ------
        InputError
            On ``inputs`` for an input no entry measures, ``frf[k].file`` for a table's faults or an
            output it lacks, ``frf[k].input`` for an input the channel map lacks.
        """
        from aseismic.measure.transfer import FrequencyResponse

        by_input = {entry.input: entry for entry in self.entries}
        found = {}
        for name in inputs:
            if name not in by_input:
                raise InputError(f"no [[frf]] entry measures input {name!r} (they measure {sorted(by_input)})",
                                 field="inputs")
            entry = by_input[name]
            table = read_frf_table(entry.file, f"{entry.field}.file")
            rows, coherence = [], []
            for output in outputs:
                column = output if self.channels is None else self.channels.channel(output, "outputs").column
                if column not in table.responses:
                    raise InputError(f"{entry.file} has no response of {column!r} (it has {sorted(table.responses)})",
                                     field=f"{entry.field}.file")
                factor = 1.0 if self.channels is None else self.channels.response_factor(output, name,
                                                                                         f"{entry.field}.input")
                rows.append(table.responses[column] * factor)
                coherence.append(table.coherence[column])
            found[name] = FrequencyResponse(name, tuple(outputs), table.frequency, np.array(rows), np.array(coherence),
                                            averages=entry.averages, window=entry.window)
        return found


def load_frfs(root: Section, config: Path) -> FrfSource:
    """The ``[[frf]]`` entries of a config (``input``, ``file``, ``averages`` default 1,
    ``window`` ``"hann"`` or ``"none"``, the default) and its channel map.

    Raises
    ------
    InputError
        Naming the key: ``frf`` beside ``data`` or ``[[test]]``, an entry's bad key (``frf[1].input``).
    """
    if root.get("data") is not None or root.get("test") is not None:
        raise InputError("give measured responses ([[frf]]) or records (data, [[test]]), not both", field="frf")
    tables = root.get("frf")
    if not isinstance(tables, list) or not tables or not all(isinstance(table, dict) for table in tables):
        raise InputError("must be one or more [[frf]] tables", field="frf")
    entries = []
    for k, table in enumerate(tables):
        section = Section(table, f"frf[{k}]")
        name = section.typed("input", str, required=True)
        if name in {entry.input for entry in entries}:
            raise InputError(f"measures input {name!r} again", field=section.field("input"))
        file = _path(config.parent, section.typed("file", str, required=True))
        averages = integer_in(section.get("averages", 1), 1, 10**6, section.field("averages"))
        window = section.typed("window", str, "none")
        if window not in WINDOWS:
            raise InputError(f"must be one of {list(WINDOWS)}, got {window!r}", field=section.field("window"))
        section.done()
        entries.append(FrfEntry(name, file, averages, section.name, None if window == "none" else window))
    return FrfSource(tuple(entries), _channel_map(root, config.parent))
