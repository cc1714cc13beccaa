"""Simulated time histories with named channels, and their peak and rms summaries."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aseismic.errors import InputError


@dataclass(frozen=True)
class Response:
    """Time histories of a simulation: ``time`` (s) and ``channels`` (name → array, SI)."""

    time: np.ndarray
    channels: dict[str, np.ndarray]
    provenance: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.channels:
            raise InputError(f"no channel {name!r}; have {sorted(self.channels)}", field="channel")
        return self.channels[name]

    def peaks(self, names=None) -> dict[str, float]:
        """Largest absolute value of each channel."""
        return {name: float(np.max(np.abs(self[name]))) for name in (names or self.channels)}

    def rms(self, names=None) -> dict[str, float]:
        """Root mean square of each channel over the run."""
        return {name: float(np.sqrt(np.mean(self[name] ** 2))) for name in (names or self.channels)}
