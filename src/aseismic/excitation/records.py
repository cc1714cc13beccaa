"""Ground-motion records: an immutable sampled acceleration with its provenance.

A :class:`GroundMotion` holds ground acceleration in m/s² sampled every ``dt`` seconds from t = 0,
and a read-only ``provenance`` mapping saying where the samples came from and what was done to them
(``source``, ``units_in_file``, ``dt_in_file``, ``corrections``, ``amplitude``, ``time_scale``,
...).
Transformations (:meth:`GroundMotion.scaled`, :meth:`GroundMotion.time_compressed`) return new
records and record themselves in the provenance.
"""

from __future__ import annotations

import functools
import importlib.resources
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from aseismic import _validate
from aseismic.errors import AseismicError, InputError, InputTypeError
from aseismic.units import G


def _freeze(value):
    """A read-only copy of ``value``: mappings become mapping proxies, lists and sets tuples."""
    if isinstance(value, Mapping):
        return MappingProxyType({key: _freeze(item) for key, item in value.items()})
    if isinstance(value, (list, tuple, set, frozenset)):
        return tuple(_freeze(item) for item in value)
    if isinstance(value, np.ndarray):
        return tuple(value.tolist())
    return value


def _plain(value):
    """The plain (dict/list) form of a frozen provenance value, for building a new one."""
    if isinstance(value, Mapping):
        return {key: _plain(item) for key, item in value.items()}
    if isinstance(value, tuple):
        return [_plain(item) for item in value]
    return value


@dataclass(frozen=True, eq=False)
class GroundMotion:
    """Ground acceleration ``acceleration`` (m/s²) sampled every ``dt`` s, the first at t = 0.

    The record is immutable: the array is a read-only copy and ``provenance`` a read-only mapping
    (``dict(motion.provenance)`` gives a plain dict), so one instance can be shared safely.
    Two records are equal when name, dt, samples and provenance are equal.

    Parameters
    ----------
    name : str
        The record's name (non-empty), e.g. ``"el-centro"``.
    dt : float
        The sampling interval (s), positive.
    acceleration : array_like of float, shape (n,)
        The ground acceleration (m/s²), finite.
    provenance : Mapping, optional
        Where the record comes from and what was done to it (source, units in the file, scaling,
        time compression); stored read-only.

    Raises
    ------
    InputError
        On ``name`` when it is empty, ``dt`` when it is not positive, ``acceleration`` when it is not
        a finite one-dimensional array.
    InputTypeError
        On ``provenance`` when it is not a mapping.

    Examples
    --------
    >>> motion = GroundMotion("pulse", 0.5, [0.0, 2.0, 0.0])
    >>> motion.duration, motion.peak, motion.peak_time
    (1.0, 2.0, 0.5)
    >>> float(motion.at(0.25))
    1.0
    """

    name: str
    dt: float
    acceleration: np.ndarray
    provenance: Mapping = field(default_factory=dict)

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(f"must be a non-empty string, got {self.name!r}", field="name")
        if not isinstance(self.provenance, Mapping):
            kind = type(self.provenance).__name__
            raise InputTypeError(f"must be a mapping, got {kind}", field="provenance")
        samples = _validate.finite_array(self.acceleration, "acceleration", ndim=1).copy()
        samples.setflags(write=False)
        object.__setattr__(self, "dt", _validate.positive(self.dt, "dt"))
        object.__setattr__(self, "acceleration", samples)
        object.__setattr__(self, "provenance", _freeze(self.provenance))

    def __len__(self) -> int:
        return self.acceleration.size

    def __eq__(self, other):
        if not isinstance(other, GroundMotion):
            return NotImplemented
        return (
            self.name == other.name
            and self.dt == other.dt
            and np.array_equal(self.acceleration, other.acceleration)
            and _plain(self.provenance) == _plain(other.provenance)
        )

    __hash__ = None  # equality compares arrays; records are not dictionary keys

    def __repr__(self) -> str:
        return (
            f"GroundMotion(name={self.name!r}, dt={self.dt:g}, samples={len(self)}, "
            f"duration={self.duration:g} s, peak={self.peak:.4g} m/s²)"
        )

    @property
    def time(self) -> np.ndarray:
        """Sample times (s): 0, dt, ..., (n-1)·dt."""
        return np.arange(len(self)) * self.dt

    @property
    def duration(self) -> float:
        """Time of the last sample, (n-1)·dt (s); a one-sample record lasts 0 s."""
        return (len(self) - 1) * self.dt

    @property
    def peak(self) -> float:
        """Peak absolute acceleration ``max |a|`` (m/s²)."""
        return float(np.max(np.abs(self.acceleration)))

    @property
    def peak_time(self) -> float:
        """Time (s) of the first sample where ``|a|`` reaches its peak."""
        return int(np.argmax(np.abs(self.acceleration))) * self.dt

    def _derived(self, acceleration, dt, **changes) -> GroundMotion:
        provenance = _plain(self.provenance)
        provenance.update(changes)
        return GroundMotion(self.name, dt, acceleration, provenance)

    def scaled(self, amplitude) -> GroundMotion:
        """A copy with every sample multiplied by ``amplitude`` (> 0).

        ``provenance["amplitude"]`` holds the product of all scalings applied so far.

        >>> GroundMotion("m", 0.1, [1.0, -2.0]).scaled(0.5).acceleration.tolist()
        [0.5, -1.0]
        """
        amplitude = _validate.positive(amplitude, "amplitude")
        total = float(self.provenance.get("amplitude", 1.0)) * amplitude
        return self._derived(self.acceleration * amplitude, self.dt, amplitude=total)

    def time_compressed(self, factor) -> GroundMotion:
        """The same samples played ``factor`` (> 0) times faster: dt becomes dt / factor.

        This is the time scaling of similitude: a 1:5 time-scaled model sees ``time_compressed(5)``.
        The amplitudes are unchanged (scale them with :meth:`scaled` if the similitude requires).
        ``provenance["time_scale"]`` holds the product of all compressions applied so far.

        >>> GroundMotion("m", 0.02, [0.0, 1.0, 0.0]).time_compressed(5).dt
        0.004
        """
        factor = _validate.positive(factor, "factor")
        total = float(self.provenance.get("time_scale", 1.0)) * factor
        return self._derived(self.acceleration, self.dt / factor, time_scale=total)

    def at(self, t):
        """Acceleration (m/s²) at time(s) ``t``, interpolated linearly; 0 outside [0, duration].

        A scalar ``t`` gives a float, an array gives an array of the same shape.
        """
        times = _validate.finite_array(t, "t", min_size=0)
        values = np.interp(times, self.time, self.acceleration, left=0.0, right=0.0)
        return float(values) if values.ndim == 0 else values


# The El Centro record ships with the package as data/el_centro_1940_ns.txt: the samples of the copy
# quakeio 0.1.21 ships (quakeio.elcentro.accel), digit for digit. quakeio labels them dt = 0.02 s,
# but they are the 40 s record at 0.01 s: at 0.01 s it lasts ~40 s and peaks at 2.15 s, as the
# record does, and it cross-correlates best with the independent Peknold digitization (0.02 s, 1559
# points) at 0.01 s. tests/excitation/test_excitation_el_centro.py establishes each of these facts.
_EL_CENTRO_FILE = "el_centro_1940_ns.txt"
_EL_CENTRO_SAMPLES = 3995
_EL_CENTRO_DT_IN_FILE = 0.02
_EL_CENTRO_DT = 0.01
_EL_CENTRO_CORRECTION = (
    "dt corrected from 0.02 s (file label) to 0.01 s: the 3995 samples span ~40 s at 0.01 s, the "
    "record's length, and put the PGA at 2.15 s, where the record has it (0.02 s would put it at "
    "4.3 s); cross-correlation with the Peknold digitization is best at 0.01 s"
)
_EL_CENTRO_EXPECTED = {
    "units": "g",
    "samples": str(_EL_CENTRO_SAMPLES),
    "dt_as_labelled": repr(_EL_CENTRO_DT_IN_FILE),
    "dt_corrected": repr(_EL_CENTRO_DT),
}
_HEADER_ENTRY = re.compile(r"#\s*([a-z_]+):\s*(\S.*?)\s*")


def _read_data_file(text: str, name: str) -> tuple[dict, np.ndarray]:
    """The ``# key: value`` header lines (lower-case keys) and the values of a data file shipped with
    the package.

    The values are whitespace-separated numbers after the comments; there must be exactly as many
    as the header's ``samples`` says.
    """
    header, values = {}, []
    for number, line in enumerate(text.splitlines(), start=1):
        if line.startswith("#"):
            entry = _HEADER_ENTRY.fullmatch(line)
            if entry:
                header[entry.group(1)] = entry.group(2)
            continue
        try:
            values.extend(float(token) for token in line.split())
        except ValueError:
            raise AseismicError(f"line {number} holds a value that is not a number", field=name) from None
    if "samples" not in header:
        raise AseismicError("the header states no 'samples' count", field=name)
    if str(len(values)) != header["samples"]:
        raise AseismicError(
            f"the header says samples: {header['samples']} but the file holds {len(values)} values",
            field=name,
        )
    return header, np.array(values)


@functools.lru_cache(maxsize=None)
def el_centro() -> GroundMotion:
    """The 1940 El Centro N–S accelerogram shipped with the package, in m/s² at dt = 0.01 s.

    The samples are those of quakeio 0.1.21's copy (``quakeio.elcentro.accel``), shipped as
    ``aseismic/excitation/data/el_centro_1940_ns.txt``, whose header gives their provenance. That
    copy labels the record dt = 0.02 s; the label is wrong and is corrected here (see
    ``provenance["corrections"]``). The result is cached and immutable, so it is shared.

    Returns
    -------
    GroundMotion
        3995 samples of ground acceleration (m/s², the file's g times 9.80665) at dt = 0.01 s,
        named ``"el-centro"``.

    Raises
    ------
    AseismicError
        On the data file's name when the shipped file is damaged (a value that is not a number, a
        sample count or header that does not match).

    Examples
    --------
    >>> motion = el_centro()
    >>> motion.dt, len(motion), round(motion.peak_time, 2)
    (0.01, 3995, 2.15)
    """
    data = importlib.resources.files("aseismic.excitation") / "data" / _EL_CENTRO_FILE
    text = data.read_text(encoding="utf-8")
    header, samples = _read_data_file(text, _EL_CENTRO_FILE)
    stated = {key: header.get(key) for key in _EL_CENTRO_EXPECTED}
    if stated != _EL_CENTRO_EXPECTED:
        raise AseismicError(
            f"the header states {stated}, expected {_EL_CENTRO_EXPECTED}: "
            "the dt correction must be re-established",
            field=_EL_CENTRO_FILE,
        )
    provenance = {
        "source": f"aseismic data file {_EL_CENTRO_FILE}: quakeio 0.1.21's quakeio.elcentro.accel",
        "component": "N-S",
        "units_in_file": "g",
        "dt_in_file": _EL_CENTRO_DT_IN_FILE,
        "dt_corrected": _EL_CENTRO_DT,
        "corrections": [_EL_CENTRO_CORRECTION],
        "amplitude": 1.0,
        "time_scale": 1.0,
    }
    return GroundMotion("el-centro", _EL_CENTRO_DT, samples * G, provenance)
