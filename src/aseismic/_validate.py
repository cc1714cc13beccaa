"""Checks at the package boundary. Each raises InputError naming the field."""

from __future__ import annotations

import math
import os

import numpy as np

from aseismic.errors import InputError, InputTypeError, SimulationError

DIVERGENCE_LIMIT = 1e30
"""A state or force beyond this magnitude (in its SI unit), far above any physical value and far
below the float overflow (1.8e308), is a diverged run: the compiled loops check their states and
forces against it as they go (``aseismic._kernels.first_diverged``) and stop there."""


def finite_array(value, field: str, ndim: int | None = None, min_size: int = 1) -> np.ndarray:
    """``value`` as a float array: finite, of ``ndim`` dimensions, with at least ``min_size`` elements."""
    if _holds_text(value):
        raise InputTypeError(f"must be numeric, got text {value!r}", field=field)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputTypeError(f"must be numeric ({exc})", field=field) from None
    if ndim is not None and array.ndim != ndim:
        raise InputError(f"must have {ndim} dimension(s), got shape {array.shape}", field=field)
    if array.size < min_size:
        raise InputError(f"must have at least {min_size} value(s), got {array.size}", field=field)
    if not np.all(np.isfinite(array)):
        bad = int(np.flatnonzero(~np.isfinite(array.ravel()))[0])
        raise InputError(f"must be finite; element {bad} is {array.ravel()[bad]}", field=field)
    return array


def _holds_text(value) -> bool:
    """Whether ``value`` is or contains a string (numpy would read "5" as 5.0; a config must not)."""
    if isinstance(value, (str, bytes)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "USO" and any(isinstance(v, (str, bytes)) for v in value.ravel())
    if isinstance(value, (list, tuple)):
        return any(_holds_text(v) for v in value)
    return False


def finite_number(value, field: str) -> float:
    """``value`` as a finite float (a bool or a string is not a number)."""
    if isinstance(value, (bool, str, bytes)):
        raise InputTypeError(f"must be a number, got {value!r}", field=field)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputTypeError(f"must be a number, got {value!r}", field=field) from None
    if not math.isfinite(number):
        raise InputError(f"must be finite, got {number}", field=field)
    return number


def positive(value, field: str) -> float:
    """``value`` as a finite float > 0."""
    number = finite_number(value, field)
    if number <= 0:
        raise InputError(f"must be > 0, got {number:g}", field=field)
    return number


def non_negative(value, field: str) -> float:
    """``value`` as a finite float >= 0."""
    number = finite_number(value, field)
    if number < 0:
        raise InputError(f"must be >= 0, got {number:g}", field=field)
    return number


def one_of(value, choices, field: str) -> str:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        raise InputError(f"unknown value {value!r}; choose from {sorted(choices)}", field=field)
    return value


def integer_in(value, low: int, high: int, field: str) -> int:
    """``value`` as an int with low <= value <= high."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise InputError(f"must be an integer, got {value!r}", field=field)
    if not low <= int(value) <= high:
        raise InputError(f"must be between {low} and {high}, got {value}", field=field)
    return int(value)


def environment_limit(variable: str, default: float) -> float:
    """A work limit a user can raise: the number in environment variable ``variable`` (> 0), else
    ``default``; anything else there is an InputError naming the variable."""
    text = os.environ.get(variable, "").strip()
    if not text:
        return default
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"must be a number, got {text!r}", field=variable) from None
    return positive(value, variable)


MAX_FILE_VARIABLE, DEFAULT_MAX_FILE_MB = "ASEISMIC_MAX_FILE_MB", 256.0
"""The largest data file (record, test file, model, its HDF5 datasets) read into memory, MB: a
10⁶-sample record is about 20 MB; a text file takes several times its size once parsed."""
MAX_CONFIG_VARIABLE, DEFAULT_MAX_CONFIG_MB = "ASEISMIC_MAX_CONFIG_MB", 16.0
"""The largest config file read, MB (the examples are a few kB)."""
MAX_STATES_VARIABLE, DEFAULT_MAX_STATES = "ASEISMIC_MAX_STATES", 1000.0
"""The most states of a structure's model (two per floor of a shear building): 500 floors; above it
the checks and the state-space model alone take minutes."""


def bounded_size(size: float, what: str, field: str, variable: str = MAX_FILE_VARIABLE,
                 default: float = DEFAULT_MAX_FILE_MB) -> None:
    """Refuse ``size`` bytes of ``what`` above the limit in MB (``variable`` raises it) before it is read."""
    limit = environment_limit(variable, default) * 1e6
    if size > limit:
        raise InputError(f"{what} is {size / 1e6:.4g} MB, above the limit {limit / 1e6:.4g} MB; it is not read "
                         f"(raise the limit with {variable})", field=field)


def bounded_file(path, field: str, variable: str = MAX_FILE_VARIABLE, default: float = DEFAULT_MAX_FILE_MB):
    """``path``, refused by its size on disk (:func:`bounded_size`) before it is loaded."""
    bounded_size(os.path.getsize(path), str(path), field, variable, default)
    return path


def diverged(what: str, time: float, field: str, hint: str = "try a smaller step") -> SimulationError:
    """The error of a run stopped because ``what`` (a device's force, a named state) became
    non-finite or exceeded :data:`DIVERGENCE_LIMIT` at ``time`` (s), about ``field``."""
    return SimulationError(f"{what} became non-finite or exceeded {DIVERGENCE_LIMIT:g} at t = {time:.6g} s: "
                           f"the run diverged; {hint}", field=field)
