"""Issue 24's fault of the second measured damper test, to append to a record (a helper module of
the tests, not a test: ``from fault_patterns import with_fault``)."""

import numpy as np

ONSET_CLASSES = ("burst", "step", "flat", "derivative", "saturated")
FAULT_SAMPLES = 479  # the onset's 250 samples (83 ms at 3004.8 Hz) and the load cell's 229 at its rail


def with_fault(channels: dict, onset: int, classes=("burst", "step", "flat", "saturated")) -> dict:
    """Issue 24's fault of the second measured damper test, from sample ``onset`` of ``channels``
    (SI: ``x`` m, ``xdot`` m/s, ``f`` N; others carried) for FAULT_SAMPLES samples, the record
    cut there: ``burst``, the velocity to 15 times its rms within 5 samples and back over 15;
    ``step``, the displacement up by 1.5 cm within 9 samples; ``flat``, the displacement held and
    the velocity at 0 while the force swings by ±2 kN at 40 Hz (250 samples from the onset);
    ``derivative``, the velocity three times what the displacement does for 150 samples;
    ``saturated``, the load cell at 4545.45 N for the 229 samples after the swing."""
    end = onset + FAULT_SAMPLES
    out = {name: np.array(values[:end], dtype=float) for name, values in channels.items()}
    x, v, f = out["x"], out["xdot"], out["f"]
    if x.size < end:
        raise ValueError("the record is too short for the fault")
    rms = float(np.sqrt(np.mean(v[:onset] ** 2)))
    if "burst" in classes:
        v[onset:onset + 15] = 15 * rms * np.sin(np.pi * np.arange(15) / 15)
    if "step" in classes:
        x[onset:] += 0.015 * np.clip(np.arange(end - onset) / 9, 0.0, 1.0)
    if "derivative" in classes:
        v[onset:onset + 150] *= 3.0
    if "flat" in classes:
        x[onset + 9:onset + 250] = x[onset + 9]
        v[onset + 15:onset + 250] = 0.0
        f[onset + 9:onset + 250] = 2000.0 * np.sin(2 * np.pi * 40.0 * np.arange(241) / 3004.8)
    if "saturated" in classes:
        f[onset + 250:end] = 4545.45
    return out
