"""The MR damper parameter sets of chapter 7, converted to SI, registered as damper presets
(:mod:`aseismic.dissertation.presets`).

Each value is written in the seed's unit times the factor from :mod:`aseismic.units`, so it can be
checked against the text line by line (seed file ``000_7464e6e34ddccbef.txt``):

- ``bingham-1.5v``, ``gamota-filisko-1.5v``, ``bouc-wen-1.5v``, ``modified-bouc-wen-1.5v``: the fits
  of section 7.3 to the 2.5 Hz, 1.5 cm sinusoid at a constant 1.5 V (Fig. 7.3);
- ``table-7.2``: the generalized model of section 7.4 (Table 7.2).

The hysteresis parameters gamma, beta are in cm⁻² in the seed, which is right for its n = 2 only:
``PER_CM2`` converts them. Caution on ``gamota-filisko-1.5v``: with the printed c0 = 5000 N·s/cm
the Bingham element is nearly rigid and the model gives about ±57 kN on the 2.5 Hz, 1.5 cm test,
not the ~1.8 kN of the Bingham fit with the same f_f; the printed c0 (or its unit) looks wrong, but
the preset keeps the text's number (a fit starts from :data:`GAMOTA_FILISKO_C0` instead,
:func:`fit_start`, registered as each model's damper start by :mod:`aseismic.dissertation.presets`).
"""

from __future__ import annotations

import dataclasses

from aseismic.devices.models import (
    BinghamParameters,
    BoucWenParameters,
    DamperModel,
    GamotaFiliskoParameters,
    GeneralizedParameters,
    ModifiedBoucWenParameters,
)
from aseismic.units import CM, N_PER_CM, N_S_PER_CM, PER_CM2

__all__ = ["DAMPERS", "GAMOTA_FILISKO_C0", "fit_start"]

N = 1.0  # newton
PER_S = 1.0  # 1/s
PER_V = 1.0  # "per volt" of the command: SI already

DAMPERS: dict[str, DamperModel] = {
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
}

"""The parameter sets by preset name."""

GAMOTA_FILISKO_C0 = 50 * N_S_PER_CM
"""c0 of the Gamota-Filisko start, N·s/m: the Bingham fit's own c0 at the same f_f = 670 N (the
seed prints 5000 N·s/cm, which gives forces thirty times too large). With it the model gives
±1.8 kN on the 2.5 Hz, 1.5 cm sinusoid at 1.5 V, like the seed's other 1.5 V fits (E_t 0.03
against the proposed model's fit)."""


def fit_start(model_class: str) -> DamperModel:
    """Where a fit of ``model_class`` (a parameter class's name) starts: the chapter's set of that
    class (section 7.3's fits, Table 7.2 for the generalized model), for Gamota-Filisko with c0 =
    :data:`GAMOTA_FILISKO_C0`."""
    start = next(model for model in DAMPERS.values() if type(model).__name__ == model_class)
    if isinstance(start, GamotaFiliskoParameters):
        start = dataclasses.replace(start, c0=GAMOTA_FILISKO_C0)
    return start
