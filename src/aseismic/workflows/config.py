"""Reading TOML configuration tables with errors that name the offending key."""

from __future__ import annotations

import difflib
import tomllib
from pathlib import Path

from aseismic import _validate
from aseismic.errors import InputError, InputTypeError


def read_toml(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="config")
    _validate.bounded_file(path, "config", _validate.MAX_CONFIG_VARIABLE, _validate.DEFAULT_MAX_CONFIG_MB)
    try:
        return tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{path} is not valid TOML ({exc})", field="config") from None


class Section:
    """A config table read key by key; unknown keys are an error when ``done()`` is called."""

    def __init__(self, table, name: str, required: bool = True):
        if table is None and not required:
            table = {}
        if not isinstance(table, dict):
            raise InputTypeError("must be a table", field=name)
        self.table, self.name, self.used = table, name, set()

    def field(self, key: str) -> str:
        """``key`` as the user wrote it: ``section.key``, or just ``key`` at the top level."""
        return f"{self.name}.{key}" if self.name else key

    def get(self, key: str, default=None, required: bool = False):
        self.used.add(key)
        if key not in self.table:
            if required:
                typo = self._close(key, set(self.table) - self.used)
                if typo:  # the key is there, mistyped: name the key as written
                    raise InputError(f"unknown key; did you mean {key!r}?", field=self.field(typo))
                raise InputError("is required", field=self.field(key))
            return default
        return self.table[key]

    def number(self, key: str, default=None, required: bool = False) -> float | None:
        """A finite number (a string, a bool or a list is not one)."""
        value = self.get(key, default, required)
        return None if value is None else _validate.finite_number(value, self.field(key))

    def names(self, key: str, default=None, required: bool = False, choices=None,
              allow_empty: bool = False) -> list[str] | None:
        """A list of distinct strings (from ``choices`` when given); not one string, not nested lists."""
        value = self.get(key, default, required)
        if value is None:
            return None
        field = self.field(key)
        if not isinstance(value, list) or not all(isinstance(name, str) for name in value):
            raise InputTypeError(f"must be a list of names, e.g. [\"a\", \"b\"], got {value!r}", field=field)
        if not value and not allow_empty:
            raise InputError("must name at least one", field=field)
        repeated = sorted({name for name in value if value.count(name) > 1})
        if repeated:
            raise InputError(f"names {repeated} more than once", field=field)
        for name in value:
            if choices is not None and name not in choices:
                raise InputError(f"unknown value {name!r}; choose from {sorted(choices)}", field=field)
        return list(value)

    def table_of_numbers(self, key: str, default=None, required: bool = False) -> dict[str, float] | None:
        """A table of name = number."""
        value = self.get(key, default, required)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise InputTypeError(f"must be a table of name = number, e.g. {{ a3 = 1.0 }}, got {value!r}",
                             field=self.field(key))
        return {name: _validate.finite_number(number, f"{self.field(key)}.{name}") for name, number in value.items()}

    def band(self, key: str, default=None, required: bool = False) -> tuple[float, float] | None:
        """A frequency band ``[f_lo, f_hi]`` in Hz, 0 <= f_lo < f_hi."""
        band = self.typed(key, list, None, required)
        if band is None:
            return default
        field = self.field(key)
        if len(band) != 2:
            raise InputError(f"must be [f_lo, f_hi] in Hz, got {band!r}", field=field)
        low, high = (_validate.non_negative(value, field) for value in band)
        if not low < high:
            raise InputError(f"must be [f_lo, f_hi] with f_lo < f_hi, got {band!r}", field=field)
        return low, high

    def typed(self, key: str, kind, default=None, required: bool = False):
        value = self.get(key, default, required)
        if value is not None and not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
            names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
            raise InputError(f"must be {names}, got {value!r}", field=self.field(key))
        return value

    def section(self, key: str, required: bool = True) -> "Section":
        return Section(self.get(key, required=required), self.field(key), required)

    def done(self) -> None:
        unknown = sorted(set(self.table) - self.used)
        if len(unknown) == 1:
            close = self._close(unknown[0], self.used - set(self.table))
            hint = f"; did you mean {close!r}?" if close else f"; known keys: {sorted(self.used)}"
            raise InputError(f"unknown key{hint}", field=self.field(unknown[0]))
        if unknown:
            hints = [f"{key!r} -> {close!r}" for key in unknown if (close := self._close(key, self.used))]
            hint = f" (did you mean {', '.join(hints)}?)" if hints else ""
            raise InputError(f"unknown key(s) {unknown}{hint}", field=self.name or "config")

    @staticmethod
    def _close(key: str, candidates) -> str | None:
        """The candidate that looks most like ``key`` (a typo of it), if any."""
        matches = difflib.get_close_matches(key, sorted(candidates), n=1, cutoff=0.75)
        return matches[0] if matches else None
