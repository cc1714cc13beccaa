"""Simulated time histories with named channels, and their peak and rms summaries."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aseismic.errors import InputError


@dataclass(frozen=True)
class Response:
    """Time histories of a simulation: ``time`` (s) and ``channels`` (name → array, SI).

    ``response[name]`` is a channel (an :class:`~aseismic.errors.InputError` on ``channel`` for a
    name it lacks); :meth:`peaks` gives ``max |x(t)|`` and :meth:`rms` ``sqrt(mean x(t)²)`` of
    each channel over the samples.

    Parameters
    ----------
    time : numpy.ndarray, shape (samples,)
        The recorded instants (s), from 0.
    channels : dict of str to numpy.ndarray
        Channel name → its values at ``time``, each in its SI unit (m, m/s, m/s², N; V for a
        device's ``<input>_command``).
    provenance : dict, optional
        How the run was made (the excitation's name, the step, the seed, …); default empty.

    Examples
    --------
    >>> import numpy as np
    >>> response = Response(np.arange(3) * 0.01, {"x1": np.array([0.0, -0.02, 0.01])})  # s, m
    >>> response.peaks(), round(response.rms()["x1"], 6)
    ({'x1': 0.02}, 0.01291)
    """

    time: np.ndarray
    channels: dict[str, np.ndarray]
    provenance: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.channels:
            raise InputError(f"no channel {name!r}; have {sorted(self.channels)}", field="channel")
        return self.channels[name]

    def finite(self, name: str) -> np.ndarray:
        """Channel ``name``, checked finite: a nan or inf in it is an InputError naming the channel
        and the time of its first one (a summary that skipped it would look right and be wrong)."""
        values = np.asarray(self[name], dtype=float)
        if values.size == 0:
            raise InputError("is empty; its peak and rms are undefined", field=f"channels.{name}")
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            when = f" at t = {self.time[bad[0]]:.6g} s" if bad[0] < len(self.time) else ""
            raise InputError(f"holds {bad.size} non-finite value(s) ({values[bad[0]]} first{when}); its peak and "
                             "rms are undefined", field=f"channels.{name}")
        return values

    def peaks(self, names=None) -> dict[str, float]:
        """Largest absolute value of each channel; a non-finite value raises (:meth:`finite`).

        >>> Response(np.arange(3.0), {"x": np.array([0.0, -2.0, 1.0])}).peaks()
        {'x': 2.0}
        """
        return {name: float(np.max(np.abs(self.finite(name)))) for name in (names or self.channels)}

    def rms(self, names=None) -> dict[str, float]:
        """Root mean square of each channel over the run; a non-finite value raises (:meth:`finite`)."""
        return {name: _rms(self.finite(name)) for name in (names or self.channels)}


def _rms(values: np.ndarray) -> float:
    """sqrt(mean(values²)); where the squares overflow (|values| near 1e154 and above), the same of
    values scaled by their peak, times the peak (the plain sum first: it is every result as before)."""
    with np.errstate(over="ignore"):
        plain = float(np.sqrt(np.mean(values**2)))
    if np.isfinite(plain):
        return plain
    peak = float(np.max(np.abs(values)))
    return peak * float(np.sqrt(np.mean((values / peak) ** 2)))
