"""The seed's MR damper parameter sets, converted to SI.

Each value is written in the seed's unit times the factor from :mod:`aseismic.units`, so it can be
checked against the text line by line (seed file ``000_7464e6e34ddccbef.txt``):

- ``bingham-1.5v``, ``gamota-filisko-1.5v``, ``bouc-wen-1.5v``, ``modified-bouc-wen-1.5v``: the fits
  of section 7.3 to the 2.5 Hz, 1.5 cm sinusoid at a constant 1.5 V (Fig. 7.3);
- ``table-7.2``: the generalized model of section 7.4 (Table 7.2);
- ``table-9.1``: the generalized model updated for the damper in the test structure (Table 9.1).

The hysteresis parameters gamma, beta are in cm⁻² in the seed, which is right for its n = 2 only:
``PER_CM2`` converts them. Caution on ``gamota-filisko-1.5v``: with the printed c0 = 5000 N·s/cm
the Bingham element is nearly rigid and the model gives about ±57 kN on the 2.5 Hz, 1.5 cm test,
not the ~1.8 kN of the Bingham fit with the same f_f; the printed c0 (or its unit) looks wrong, but
the preset keeps the text's number.
"""

from __future__ import annotations

from aseismic.devices.models import (
    BinghamParameters,
    BoucWenParameters,
    DamperModel,
    GamotaFiliskoParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
)
from aseismic.errors import InputError
from aseismic.units import CM, N_PER_CM, N_S_PER_CM, PER_CM2

__all__ = ["PRESETS", "PRESET_SOURCES", "preset"]

N = 1.0  # newton
PER_S = 1.0  # 1/s
PER_V = 1.0  # "per volt" of the command: SI already

_PRESETS: dict[str, DamperModel] = {
    # Section 7.3, eq. 7.2 (Fig. 7.5)
    "bingham-1.5v": BinghamParameters(
        f_f=670 * N,
        c0=50 * N_S_PER_CM,
        f0=-95 * N,
    ),
    # Section 7.3, eqs. 7.3-7.4 (Fig. 7.7)
    "gamota-filisko-1.5v": GamotaFiliskoParameters(
        f_f=670 * N,
        c0=5000 * N_S_PER_CM,
        c1=1300 * N_S_PER_CM,
        k1=5e4 * N_PER_CM,
        k2=2e6 * N_PER_CM,
        f0=-95 * N,
    ),
    # Section 7.3, eqs. 7.5-7.6 (Fig. 7.9)
    "bouc-wen-1.5v": BoucWenParameters(
        c0=50 * N_S_PER_CM,
        k0=25 * N_PER_CM,
        x0=3.8 * CM,
        alpha=880 * N_PER_CM,
        gamma=100 * PER_CM2,
        beta=100 * PER_CM2,
        A=120,
        n=2,
    ),
    # Section 7.3, eqs. 7.8-7.11 (Fig. 7.11)
    "modified-bouc-wen-1.5v": ModifiedBoucWenParameters(
        c0=53 * N_S_PER_CM,
        k0=14 * N_PER_CM,
        c1=930 * N_S_PER_CM,
        k1=5.4 * N_PER_CM,
        x0=18.9 * CM,
        alpha=963 * N_PER_CM,
        gamma=200 * PER_CM2,
        beta=200 * PER_CM2,
        A=207,
        n=2,
    ),
    # Table 7.2
    "table-7.2": GeneralizedParameters(
        c0a=21.0 * N_S_PER_CM,
        c0b=3.50 * N_S_PER_CM * PER_V,
        k0=46.9 * N_PER_CM,
        c1a=283 * N_S_PER_CM,
        c1b=2.95 * N_S_PER_CM * PER_V,
        k1=5.00 * N_PER_CM,
        x0=14.3 * CM,
        alpha_a=140 * N_PER_CM,
        alpha_b=695 * N_PER_CM * PER_V,
        gamma=363 * PER_CM2,
        beta=363 * PER_CM2,
        A=301,
        n=2,
        eta=190 * PER_S,
    ),
    # Table 9.1
    "table-9.1": GeneralizedParameters(
        c0a=8.0 * N_S_PER_CM,
        c0b=6.0 * N_S_PER_CM * PER_V,
        k0=50 * N_PER_CM,
        c1a=290 * N_S_PER_CM,
        c1b=5.0 * N_S_PER_CM * PER_V,
        k1=12 * N_PER_CM,
        x0=14.3 * CM,
        alpha_a=100 * N_PER_CM,
        alpha_b=450 * N_PER_CM * PER_V,
        gamma=363 * PER_CM2,
        beta=363 * PER_CM2,
        A=301,
        n=2,
        eta=190 * PER_S,
    ),
}

PRESETS: tuple[str, ...] = tuple(_PRESETS)
"""Names accepted by :func:`preset`."""

PRESET_SOURCES: dict[str, str] = {
    "bingham-1.5v": "seed section 7.3, Bingham fit at 1.5 V (Fig. 7.5)",
    "gamota-filisko-1.5v": "seed section 7.3, Gamota-Filisko fit at 1.5 V (Fig. 7.7)",
    "bouc-wen-1.5v": "seed section 7.3, Bouc-Wen fit at 1.5 V (Fig. 7.9)",
    "modified-bouc-wen-1.5v": "seed section 7.3, proposed (modified Bouc-Wen) fit at 1.5 V (Fig. 7.11)",
    "table-7.2": "seed Table 7.2, generalized model",
    "table-9.1": "seed Table 9.1, generalized model updated in the test structure",
}
"""Where in the seed each preset comes from."""


def preset(name: str) -> DamperModel:
    """The parameter set called ``name`` (one of :data:`PRESETS`; case and spaces ignored)."""
    key = name.strip().lower().replace(" ", "-") if isinstance(name, str) else name
    if key not in _PRESETS:
        raise InputError(f"unknown preset {name!r}; choose from {list(PRESETS)}", field="preset")
    return _PRESETS[key]
