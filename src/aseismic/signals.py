"""The signal vocabulary: the names that connect plants, devices, controllers and records.

Linear systems carry these names on their inputs and outputs, measured records on their channels,
and everything is connected by name. Floor-indexed names count floors from 1 (the first story):

- ``xg_dd``: ground acceleration (m/s²), the disturbance input;
- ``u``: a command (an actuator's displacement command, m; a damper's voltage, V);
- ``f``: a device's force on the structure (N), an input of the plant and a measured channel;
- ``fc``: the desired force a controller computes (N), what command laws act on;
- ``x<i>``, ``v<i>``: floor displacement (m) and velocity (m/s) relative to the ground;
- ``d<i>``, ``d<i>_dot``: interstory drift (m) and its rate (m/s);
- ``a<i>``: absolute floor acceleration (m/s²).

:func:`index` and :func:`indices` find names in a system's labels, raising the package's error
that names the field.

>>> floor_names("a", 3)
['a1', 'a2', 'a3']
>>> indices(["a3", "xg_dd"], ["xg_dd", "a1", "a3"], "measurements")
[2, 0]
"""

from __future__ import annotations

from collections.abc import Sequence

from aseismic.errors import InputError

GROUND_ACCELERATION = "xg_dd"
COMMAND = "u"
FORCE = "f"
DESIRED_FORCE = "fc"


def floor_names(prefix: str, n: int) -> list[str]:
    """``prefix1 … prefixn``: one name per floor."""
    return [f"{prefix}{i}" for i in range(1, n + 1)]


def indices(names: Sequence[str], available: Sequence[str], field: str) -> list[int]:
    """Position of each of ``names`` in ``available``; an unknown name is an InputError on ``field``."""
    available = list(available)
    missing = [name for name in names if name not in available]
    if missing:
        raise InputError(f"unknown signal(s) {missing}; available: {available}", field=field)
    return [available.index(name) for name in names]


def index(name: str, available: Sequence[str], field: str) -> int:
    """Position of ``name`` in ``available``; see :func:`indices`."""
    return indices([name], available, field)[0]


_SI_UNITS = {"xg_dd": "m/s2", "a_m": "m/s2", "x_p": "m", "x_a": "m", "x_n": "m", "x": "m", "xdot": "m/s",
             "f": "N", "fc": "N"}
_SI_PREFIXES = (("a", "m/s2"), ("x", "m"), ("d", "m"), ("v", "m/s"), ("f", "N"))


def si_unit(name: str) -> str | None:
    """The SI unit of the signal ``name`` of the vocabulary (see the module docstring), or None
    where the name does not fix it (a command ``u``, a damper's voltage ``v``, an unknown name).

    Parameters
    ----------
    name : str
        A signal name: ``xg_dd``, ``a3``, ``x_p``, ``d2_dot``, ``f``, ...

    Returns
    -------
    str or None
        ``"m/s2"``, ``"m"``, ``"m/s"`` or ``"N"``.

    Examples
    --------
    >>> si_unit("a3"), si_unit("d2_dot"), si_unit("x_p"), si_unit("u")
    ('m/s2', 'm/s', 'm', None)
    """
    if name in _SI_UNITS:
        return _SI_UNITS[name]
    if name.startswith("d") and name.endswith("_dot") and name[1:-4].isdigit():
        return "m/s"
    return next((unit for prefix, unit in _SI_PREFIXES if name[:1] == prefix and name[1:].isdigit()), None)
