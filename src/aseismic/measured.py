"""Measured records: what a test on a rig or in a real laboratory yields.

A test is one experiment: a set of equally sampled channels (one 1-D array each, SI, named in the
signal vocabulary of :mod:`aseismic.signals`), the sample rate ``fs`` (Hz) and the name of the
input that was ``excited``. Files of tests are read and written by :mod:`aseismic.io`.

>>> record = TestRecord("ground", 100.0, "xg_dd", {"xg_dd": [0.0, 1.0, 0.0], "a1": [0.0, 0.5, 1.0]})
>>> len(record), record.time.tolist()
(3, [0.0, 0.01, 0.02])
"""

from __future__ import annotations

import dataclasses

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError

__all__ = ["RESERVED", "TestRecord"]

RESERVED = ("fs", "excited")
"""Attribute names of a test in its files; no channel may take them."""


@dataclasses.dataclass(frozen=True, eq=False)
class TestRecord:
    """One test: ``channels`` (name → 1-D float array of equal length), ``fs`` (Hz), and the name
    of the ``excited`` input channel (empty when the test has no single excited input)."""

    __test__ = False  # not a pytest test class

    name: str
    fs: float
    excited: str
    channels: dict[str, np.ndarray]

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
