"""The seed's Tables 3.2–3.7 as printed, for comparison only (cm, cm/s², N; None for a dash).

Known misprints are kept as printed and discussed where they are compared (docs/chapter-3.md):
Table 3.3's Controller 1B σẍa1 (212.6, where 2B has 39.22 and the text calls them "very close")
and Case 2 Controller 2B σx3 (2.562e-1, below its σx2); Table 3.4's Controller 2A σx (3.692e-2,
ten times what its σa and σẍa imply); Table 3.5's Controller 3B accelerations (14.84 and 16.47,
where the text says 3B has little effect at low authority and increases the acceleration at high).
"""

from __future__ import annotations

from dataclasses import dataclass

from aseismic.units import CM

SECTIONS = ("(a) nominal configurations", "Case 1: low authority controller", "Case 2: high authority controller")
UNCONTROLLED, ZEROED = "Uncontrolled", "Zeroed control"


@dataclass(frozen=True)
class SeedTable:
    """One printed table: rows by label, values in column order."""

    name: str
    title: str
    nominal: dict[str, list]
    cases: tuple[dict[str, list], dict[str, list]]


DASH = [None] * 7
BRACING_NOMINAL = {UNCONTROLLED: [3.478e-1, 7.087e-1, 9.058e-1, 249.6, 199.1, 243.2, None],
                   ZEROED: [3.104e-2, 2.720e-1, 4.234e-1, 159.6, 138.0, 152.7, 2668]}
TENDON_NOMINAL = {UNCONTROLLED: [4.295e-2, None, 34.73, None], ZEROED: [2.748e-2, 3.065e-3, 21.18, 299.4]}
AMD_NOMINAL = {UNCONTROLLED: [6.787e-2, None, 140.1, None]}

TABLES = {
    "3.2": SeedTable("3.2", "Comparison of RMS Responses for Active Bracing System with Weighting on the Relative "
                     "Displacements", BRACING_NOMINAL, (
                         {"1A": [5.077e-2, 1.135e-1, 1.783e-1, 269.7, 126.8, 101.5, 2687],
                          "2A": [4.140e-2, 1.400e-1, 2.183e-1, 268.2, 143.3, 114.2, 2687],
                          "3A": [2.982e-2, 2.677e-1, 4.178e-1, 164.5, 137.7, 151.7, 2687]},
                         {"1A": [6.528e-2, 8.669e-2, 1.456e-1, 415.0, 141.3, 109.0, 3802],
                          "2A": [5.169e-2, 1.217e-1, 1.924e-1, 431.8, 159.3, 118.2, 3802],
                          "3A": DASH})),
    "3.3": SeedTable("3.3", "Comparison of RMS Responses for Active Bracing System with Weighting on the Absolute "
                     "Accelerations", BRACING_NOMINAL, (
                         {"1B": [2.560e-1, 3.462e-1, 3.746e-1, 212.6, 33.86, 41.33, 2687],
                          "2B": [2.550e-1, 3.439e-1, 3.716e-1, 39.22, 33.63, 40.79, 2687],
                          "3B": [1.442e-1, 2.437e-1, 3.256e-1, 141.2, 105.3, 108.6, 2687]},
                         {"1B": [3.416e-1, 4.366e-1, 4.567e-1, 32.46, 30.20, 35.43, 3802],
                          "2B": [3.404e-1, 4.364e-1, 2.562e-1, 34.47, 29.97, 34.95, 3802],
                          "3B": [2.568e-1, 3.426e-1, 3.988e-1, 138.2, 103.7, 106.5, 3802]})),
    "3.4": SeedTable("3.4", "Comparison of RMS Values of Controlled Responses for the Active Tendon System with "
                     "Weighting on the Relative Displacement", TENDON_NOMINAL, (
                         {"1A": [3.752e-3, 2.457e-2, 12.5, 575.4], "2A": [3.692e-2, 4.900e-2, 21.74, 575.4],
                          "3A": [3.710e-2, 9.324e-3, 33.63, 575.4]},
                         {"1A": [2.744e-3, 2.687e-2, 12.7, 1829], "2A": [None] * 4,
                          "3A": [1.111e-1, 3.484e-2, 104.0, 1829]})),
    "3.5": SeedTable("3.5", "Comparison of RMS Values of Controlled Responses for the Active Tendon System with "
                     "Weighting on the Absolute Acceleration", TENDON_NOMINAL, (
                         {"1B": [3.748e-2, 6.871e-2, 3.686, 575.4], "2B": [3.722e-2, 6.845e-2, 3.736, 575.4],
                          "3B": [3.043e-2, 5.653e-2, 14.84, 575.4]},
                         {"1B": [1.091e-1, 2.111e-1, 2.606, 1829], "2B": [1.077e-1, 2.086e-1, 2.770, 1829],
                          "3B": [1.058e-1, 2.061e-1, 16.47, 1829]})),
    "3.6": SeedTable("3.6", "Comparison of RMS Values of Controlled Responses for the AMD Model with Weighting on "
                     "the Relative Displacement", AMD_NOMINAL, (
                         {"1A": [4.321e-2, 1.094e-1, 86.49, 27.15], "2A": [5.509e-2, 5.100e-2, 110.1, 27.15],
                          "3A": [5.255e-2, 7.173e-2, 104.1, 27.15]},
                         {"1A": [3.353e-2, 1.866e-1, 67.51, 46.84], "2A": [None] * 4,
                          "3A": [4.229e-2, 1.463e-1, 83.01, 46.84]})),
    "3.7": SeedTable("3.7", "Comparison of RMS Values of Controlled Responses for the AMD Model with Weighting on "
                     "the Absolute Acceleration", AMD_NOMINAL, (
                         {"1B": [4.181e-2, 1.197e-1, 83.26, 27.15], "2B": [4.181e-2, 1.196e-1, 83.06, 27.15],
                          "3B": [5.936e-2, 4.338e-2, 117.7, 27.15]},
                         {"1B": [3.272e-2, 2.004e-1, 64.85, 46.84], "2B": [3.277e-2, 1.999e-1, 64.92, 46.84],
                          "3B": [4.663e-2, 1.113e-1, 91.92, 46.84]})),
}

# Ground-acceleration spectral densities (two-sided) of the three examples, cm²/s³ as printed.
SPECTRAL_DENSITY_CM = {"active-bracing": 1.53, "active-tendon": 0.2568, "active-mass-driver": 3.83}
SPECTRAL_DENSITY = {name: value * CM**2 for name, value in SPECTRAL_DENSITY_CM.items()}  # m²/s³
