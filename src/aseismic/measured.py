"""Measured records: what a test on a rig or in a real laboratory yields.

A test is one experiment: a set of equally sampled channels (one 1-D array each, SI, named in the
signal vocabulary of :mod:`aseismic.signals`), the sample rate ``fs`` (Hz) and the name of the
input that was ``excited``; optionally, per channel, what it holds (``calibration``: its ``unit``
and where it came from: the sensor's sensitivity, the file's column, its location). Files of tests
are read and written by :mod:`aseismic.io`, the calibration as each dataset's attributes.

>>> record = TestRecord("ground", 100.0, "xg_dd", {"xg_dd": [0.0, 1.0, 0.0], "a1": [0.0, 0.5, 1.0]})
>>> len(record), record.time.tolist()
(3, [0.0, 0.01, 0.02])
"""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError

__all__ = ["RESERVED", "Drive", "TestRecord"]

RESERVED = ("fs", "excited")
"""Attribute names of a test in its files; no channel may take them."""


@dataclasses.dataclass(frozen=True, eq=False)
class TestRecord:
    """One test: ``channels`` (name → 1-D float array of equal length), ``fs`` (Hz), the name
    of the ``excited`` input channel (empty when the test has no single excited input) and
    ``calibration``: for some or all channels a table of text or number attributes (``unit``, the
    unit the values are in; ``location``, ``column``, ``sensor_unit``, ``sensor_sensitivity``...),
    written beside each dataset and read back (see :mod:`aseismic.io.channels`).

    Parameters
    ----------
    name : str
        The test's name.
    fs : float
        The sampling rate (Hz), positive.
    excited : str
        The excited input channel, or ``""``.
    channels : dict of str to array_like
        Channel name → its samples, finite, one-dimensional, at least two, all of one length (SI
        units unless the channel's ``unit`` says otherwise).
    calibration : dict of str to dict, optional
        Channel name → its attributes (text or numbers).

    Raises
    ------
    InputError
        On ``tests.<name>.fs`` when not positive, ``tests.<name>`` when there are no channels or
        their lengths differ, ``tests.<name>.<channel>`` for a reserved name or unusable samples,
        ``tests.<name>.excited`` when that channel is missing, ``tests.<name>.calibration.<channel>``
        for a channel the record lacks or an attribute that is neither text nor a finite number.
    InputTypeError
        On ``tests.<name>.calibration`` (or one channel's entry) when it is not a table.

    Examples
    --------
    >>> import numpy as np
    >>> record = TestRecord("sweep", 200.0, "xg_dd", {"xg_dd": np.zeros(400), "a1": np.ones(400)})
    >>> len(record), record.fs, float(record["a1"][0])
    (400, 200.0, 1.0)
    """

    __test__ = False  # not a pytest test class

    name: str
    fs: float
    excited: str
    channels: dict[str, np.ndarray]
    calibration: dict[str, dict] = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        field = f"tests.{self.name}"
        object.__setattr__(self, "fs", _validate.positive(self.fs, f"{field}.fs"))
        if not self.channels:
            raise InputError("has no channels", field=field)
        channels = {}
        for key, values in self.channels.items():
            if key in RESERVED:
                raise InputError(f"{key!r} is an attribute, not a channel name", field=f"{field}.{key}")
            channels[key] = _validate.finite_array(values, f"{field}.{key}", ndim=1, min_size=2)
        lengths = {key: values.size for key, values in channels.items()}
        if len(set(lengths.values())) > 1:
            raise InputError(f"channels have unequal lengths {lengths}", field=field)
        if self.excited and self.excited not in channels:
            raise InputError(f"excited channel {self.excited!r} is missing; channels are {sorted(channels)}",
                             field=f"{field}.excited")
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "calibration", _calibration(self.calibration, channels, field))

    def __len__(self) -> int:
        return next(iter(self.channels.values())).size

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.channels:
            raise InputError(f"no channel {name!r}; have {sorted(self.channels)}", field=f"tests.{self.name}")
        return self.channels[name]

    @property
    def time(self) -> np.ndarray:
        """Sample times from 0 (s)."""
        return np.arange(len(self)) / self.fs


def _calibration(table, channels, field: str) -> dict[str, dict]:
    """``table`` checked: channel → {attribute: text or finite number}."""
    if not isinstance(table, dict):
        raise InputTypeError(f"must be a table channel → attributes, got {table!r}", field=f"{field}.calibration")
    checked = {}
    for key, attributes in table.items():
        where = f"{field}.calibration.{key}"
        if key not in channels:
            raise InputError(f"names no channel; channels are {sorted(channels)}", field=where)
        if not isinstance(attributes, dict):
            raise InputTypeError(f"must be a table of attributes, got {attributes!r}", field=where)
        checked[key] = {name: value if isinstance(value, str) else _validate.finite_number(value, f"{where}.{name}")
                        for name, value in attributes.items()}
    return checked


@dataclasses.dataclass(frozen=True, eq=False)
class Drive:
    """The drive signal of one test, as a table or actuator controller plays it: ``values`` (1-D,
    in ``unit``) at ``fs`` (Hz), the ``test`` it drives and what the ``signal`` is (``"table
    displacement command"``, ``"actuator command"``).

    Parameters
    ----------
    test, signal, unit : str
        The test's name, what the values command, their unit (``"m"``, ``"V"``).
    fs : float
        Sample rate (Hz), > 0.
    values : array_like
        At least two finite values.

    Raises
    ------
    InputError
        On ``drive.<name>`` for an empty name, a rate that is not > 0, values that are not finite.

    Examples
    --------
    >>> Drive("ground", "table displacement command", "m", 1000.0, [0.0, 1e-3, 0.0]).duration
    0.003
    """

    test: str
    signal: str
    unit: str
    fs: float
    values: np.ndarray

    def __post_init__(self):
        for key in ("test", "signal", "unit"):
            if not isinstance(getattr(self, key), str) or not getattr(self, key).strip():
                raise InputError(f"must be a non-empty string, got {getattr(self, key)!r}", field=f"drive.{key}")
        object.__setattr__(self, "fs", _validate.positive(self.fs, "drive.fs"))
        object.__setattr__(self, "values", _validate.finite_array(self.values, "drive.values", ndim=1, min_size=2))

    @property
    def duration(self) -> float:
        """Seconds the drive lasts: samples / fs."""
        return self.values.size / self.fs
