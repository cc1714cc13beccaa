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
