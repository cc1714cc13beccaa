"""Unit conversions. The package works in SI inside; these factors convert at the boundary.

Multiply a value in the named unit by the factor to get SI.
"""

G = 9.80665  # m/s² per g
CM = 0.01  # m per cm
CM_PER_S2 = 0.01  # m/s² per cm/s²
INCH = 0.0254  # m per inch
LBF = 4.4482216152605  # N per pound-force
N_PER_CM = 100.0  # N/m per N/cm
N_S_PER_CM = 100.0  # N·s/m per N·s/cm
PER_CM2 = 1.0e4  # 1/m² per 1/cm²

ACCELERATION_UNITS = {"g": G, "m/s2": 1.0, "cm/s2": CM_PER_S2}


def acceleration_factor(units: str) -> float:
    """Factor that turns an acceleration in ``units`` ("g", "m/s2", "cm/s2") into m/s²."""
    from aseismic.errors import InputError

    key = units.strip().lower().replace("²", "2").replace("^", "")
    if key not in ACCELERATION_UNITS:
        raise InputError(
            f"unknown acceleration unit {units!r}; use one of {sorted(ACCELERATION_UNITS)}",
            field="units",
        )
    return ACCELERATION_UNITS[key]


UNITS = {
    "g": (G, "m/s2"), "m/s2": (1.0, "m/s2"), "cm/s2": (CM_PER_S2, "m/s2"), "mm/s2": (1e-3, "m/s2"),
    "in/s2": (INCH, "m/s2"),
    "m/s": (1.0, "m/s"), "cm/s": (CM, "m/s"), "mm/s": (1e-3, "m/s"), "in/s": (INCH, "m/s"),
    "m": (1.0, "m"), "cm": (CM, "m"), "mm": (1e-3, "m"), "in": (INCH, "m"),
    "N": (1.0, "N"), "kN": (1e3, "N"), "lbf": (LBF, "N"), "kip": (1e3 * LBF, "N"),
    "V": (1.0, "V"), "mV": (1e-3, "V"),
}
"""Unit name → (factor to SI, the SI unit): the units a channel map may name."""


def unit_factor(unit: str, field: str = "unit") -> tuple[float, str]:
    """The factor that turns a value in ``unit`` into SI, and the SI unit.

    Parameters
    ----------
    unit : str
        One of :data:`UNITS` (``"g"``, ``"m/s2"``, ``"cm/s2"``, ``"in/s2"``, ``"m"``, ``"cm"``,
        ``"mm"``, ``"in"``, ``"N"``, ``"kN"``, ``"lbf"``, ``"V"``, ...); ``²`` and ``^2`` are read
        as ``2``.
    field : str
        The input's name in the error.

    Returns
    -------
    (float, str)
        ``factor`` with value_SI = factor · value, and the SI unit's name.

    Raises
    ------
    InputError
        On ``field``, for a unit not in :data:`UNITS`.

    Examples
    --------
    >>> unit_factor("cm/s²")
    (0.01, 'm/s2')
    """
    from aseismic.errors import InputError

    key = unit.strip().replace("²", "2").replace("^", "") if isinstance(unit, str) else unit
    if key not in UNITS:
        raise InputError(f"unknown unit {unit!r}; use one of {list(UNITS)}", field=field)
    return UNITS[key]
