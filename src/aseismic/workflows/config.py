"""Reading TOML configuration tables with errors that name the offending key."""

from __future__ import annotations

import tomllib
from pathlib import Path

from aseismic.errors import InputError


def read_toml(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"no such file: {path}", field="config")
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
            raise InputError("must be a table", field=name)
        self.table, self.name, self.used = table, name, set()

    def field(self, key: str) -> str:
        """``key`` as the user wrote it: ``section.key``, or just ``key`` at the top level."""
        return f"{self.name}.{key}" if self.name else key

    def get(self, key: str, default=None, required: bool = False):
        self.used.add(key)
        if key not in self.table:
            if required:
                raise InputError("is required", field=self.field(key))
            return default
        return self.table[key]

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
        if unknown:
            raise InputError(f"unknown key(s) {unknown}", field=self.name or "config")
