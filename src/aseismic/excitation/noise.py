"""Band-limited Gaussian white noise as a ground-acceleration record."""

from __future__ import annotations

import numpy as np

from aseismic import _validate
from aseismic.errors import InputError
from aseismic.excitation.records import GroundMotion


def band_limited_white_noise(duration, dt, rms, band, seed, *, name="white-noise", flat: bool = False) -> GroundMotion:
    """Gaussian white noise (m/s²) limited to ``band`` = (f_lo, f_hi) Hz, of exactly ``rms`` m/s².

    Gaussian white noise from ``numpy.random.default_rng(seed)`` is transformed (real FFT), every
    frequency outside f_lo <= f <= f_hi and the mean (f = 0) are set to zero, and the inverse
    transform is scaled to the requested rms. With ``flat`` every line in the band keeps its random
    phase but gets the same amplitude (a random-phase multisine: the rms of a linear system's periodic
    response to it has no statistical scatter, which suits rms tests). The record has
    round(duration/dt) + 1 samples, so its ``duration`` is ``duration`` to within dt/2.
    0 <= f_lo < f_hi <= 1/(2 dt); ``seed`` (an int) is required and recorded in the provenance:
    the same arguments give the same record.

    Parameters
    ----------
    duration : float
        The record's length (s), at least ``dt``.
    dt : float
        The sampling interval (s), positive.
    rms : float
        The record's root-mean-square acceleration (m/s²), positive.
    band : tuple of float
        ``(f_lo, f_hi)`` (Hz), with 0 <= f_lo < f_hi <= 1/(2 dt).
    seed : int
        The random generator's seed, 0 <= seed < 2**128.
    name : str, optional
        The record's name.
    flat : bool, optional
        Give every line in the band the same amplitude (a random-phase multisine).

    Returns
    -------
    GroundMotion
        ``round(duration / dt) + 1`` samples (m/s²); the provenance records the method, seed, band
        and rms.

    Raises
    ------
    InputError
        On ``duration``, ``dt``, ``rms`` or ``seed`` when out of range; on ``band`` when it is not a
        pair in range or holds no frequency of the record's grid.

    Examples
    --------
    >>> noise = band_limited_white_noise(10.0, 0.01, 0.5, (0.5, 20.0), seed=1)
    >>> len(noise), round(float(np.sqrt(np.mean(noise.acceleration**2))), 12)
    (1001, 0.5)
    """
    duration = _validate.positive(duration, "duration")
    dt = _validate.positive(dt, "dt")
    rms = _validate.positive(rms, "rms")
    seed = _validate.integer_in(seed, 0, 2**128 - 1, "seed")
    if duration < dt:
        raise InputError(f"must be at least dt = {dt:g} s, got {duration:g} s", field="duration")
    f_lo, f_hi = _band(band, dt)
    samples = int(round(duration / dt)) + 1
    frequencies = np.fft.rfftfreq(samples, dt)
    keep = (frequencies >= f_lo) & (frequencies <= f_hi) & (frequencies > 0)
    if not keep.any():
        raise InputError(
            f"({f_lo:g}, {f_hi:g}) Hz holds no frequency of the record's grid "
            f"(spacing {frequencies[1]:g} Hz); widen the band or lengthen the record",
            field="band",
        )
    spectrum = np.fft.rfft(np.random.default_rng(seed).standard_normal(samples))
    spectrum[~keep] = 0.0
    if flat:
        spectrum[keep] = np.exp(1j * np.angle(spectrum[keep]))
    signal = np.fft.irfft(spectrum, samples)
    signal *= rms / np.sqrt(np.mean(signal**2))
    provenance = {
        "source": "band_limited_white_noise",
        "method": "numpy default_rng standard normal, FFT band-limited" + (", flat amplitudes" if flat else "")
                  + ", scaled to rms",
        "seed": seed,
        "band_hz": (f_lo, f_hi),
        "rms": rms,
        "duration": duration,
        "amplitude": 1.0,
        "time_scale": 1.0,
    }
    return GroundMotion(name, dt, signal, provenance)


def _band(band, dt) -> tuple[float, float]:
    """``band`` as (f_lo, f_hi) with 0 <= f_lo < f_hi <= Nyquist."""
    try:
        f_lo, f_hi = band
    except (TypeError, ValueError):
        raise InputError(f"must be a pair (f_lo, f_hi) in Hz, got {band!r}", field="band") from None
    f_lo, f_hi = _validate.finite_number(f_lo, "band"), _validate.finite_number(f_hi, "band")
    nyquist = 0.5 / dt
    if not 0 <= f_lo < f_hi <= nyquist:
        raise InputError(
            f"must satisfy 0 <= f_lo < f_hi <= Nyquist = {nyquist:g} Hz, got ({f_lo:g}, {f_hi:g})",
            field="band",
        )
    return f_lo, f_hi
