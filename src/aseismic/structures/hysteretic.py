"""Hysteretic (yielding) stories: a Bouc–Wen or a bilinear story spring beside the structure's
linear part.

A yielding story of initial stiffness ``k``, yield drift ``D`` and post-yield stiffness ratio ``a``
exerts ``F = a k y + (1 − a) k z`` on its floors (``y`` the story drift), with ``z`` a hysteretic
displacement bounded by ``±D`` (``F`` reaches ``k D`` at yield):

- :class:`BoucWenStory`, the smooth model of Wen (1976)::

      ż = ẏ − γ |ẏ| z |z|^(n−1) − β ẏ |z|^n,    γ + β = 1 / D^n

  where ``n`` sets how sharply it yields (large ``n`` approaches the bilinear spring);
- :class:`BilinearStory`, the bilinear spring with kinematic hardening: ``z`` is the elastic part
  of ``y``, ``ż = ẏ`` while ``|z| < D`` or the drift unloads it, ``ż = 0`` otherwise (an
  elastic–perfectly-plastic spring ``(1 − a) k`` beside the linear ``a k``: the yield surface moves
  with the plastic drift, the post-yield stiffness is ``a k``).

The linear part ``a k`` belongs in the structure's stiffness matrix; the hysteretic part
``(1 − a) k z`` is a device between the story's two floors, integrated by the compiled loop with
the devices (and by the reference path): :class:`aseismic.devices.BoucWenParameters` with
``c0 = k0 = x0 = 0``, ``α = (1 − a) k`` and ``A = 1``, or
:class:`aseismic.devices.BilinearParameters` with ``α = (1 − a) k``, ``z_max = D``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic._validate import finite_array, positive
from aseismic.devices import BilinearParameters, BoucWenParameters
from aseismic.errors import InputError

__all__ = ["BilinearStory", "BoucWenStory", "hysteretic_energy"]


@dataclass(frozen=True)
class _YieldingStory:
    """What every yielding story has: ``k``, ``D`` and ``a`` (module docstring)."""

    stiffness: float
    yield_drift: float
    post_yield_ratio: float = 0.1

    def __post_init__(self):
        positive(self.stiffness, "stiffness")
        positive(self.yield_drift, "yield_drift")
        if not 0.0 < positive(self.post_yield_ratio, "post_yield_ratio") < 1.0:
            raise InputError(f"must be between 0 and 1, got {self.post_yield_ratio:g}", field="post_yield_ratio")

    @property
    def linear_stiffness(self) -> float:
        """``a k`` (N/m), the part that goes into the structure's stiffness matrix."""
        return self.post_yield_ratio * self.stiffness

    @property
    def hysteretic_stiffness(self) -> float:
        """``(1 − a) k`` (N/m), the stiffness of the hysteretic part."""
        return (1.0 - self.post_yield_ratio) * self.stiffness


@dataclass(frozen=True)
class BoucWenStory(_YieldingStory):
    """A yielding story: ``F = a k y + (1 − a) k z`` with Bouc–Wen ``z`` (module docstring).

    Parameters
    ----------
    stiffness : float
        Initial (elastic) story stiffness ``k`` (N/m).
    yield_drift : float
        Yield drift ``D`` (m): ``z`` saturates at ``±D``.
    post_yield_ratio : float
        ``a``, post-yield over initial stiffness, 0 < a < 1 (the linear part ``a k`` keeps the
        structure's stiffness matrix positive definite).
    n : float
        Sharpness of yielding (≥ 1; 1 smooth, 10 and above nearly bilinear).
    beta_share : float
        ``β / (β + γ)``, in [−1, 1): 0.5 gives equal loading and unloading shapes (the common
        choice ``γ = β``).

    Raises
    ------
    InputError
        A value outside its range, named by its field.

    Examples
    --------
    >>> story = BoucWenStory(stiffness=2.0e6, yield_drift=0.01, post_yield_ratio=0.1)
    >>> story.linear_stiffness, story.model().alpha, round(story.model().z_max, 12)
    (200000.0, 1800000.0, 0.01)
    """

    n: float = 2.0
    beta_share: float = 0.5

    def __post_init__(self):
        super().__post_init__()
        if positive(self.n, "n") < 1.0:
            raise InputError(f"must be >= 1, got {self.n:g}", field="n")
        if not -1.0 <= self.beta_share < 1.0:
            raise InputError(f"must be in [-1, 1), got {self.beta_share:g}", field="beta_share")

    def model(self) -> BoucWenParameters:
        """The hysteretic part ``(1 − a) k z`` as a Bouc–Wen device.

        Returns
        -------
        BoucWenParameters
            ``c0 = k0 = x0 = 0``, ``α = (1 − a) k``, ``A = 1``, ``γ + β = 1 / D^n``.
        """
        scale = self.yield_drift ** (-self.n)
        return BoucWenParameters(c0=0.0, k0=0.0, x0=0.0, alpha=self.hysteretic_stiffness,
                                 gamma=(1.0 - self.beta_share) * scale, beta=self.beta_share * scale, A=1.0, n=self.n)


@dataclass(frozen=True)
class BilinearStory(_YieldingStory):
    """A bilinear yielding story with kinematic hardening: ``F = a k y + (1 − a) k z``, ``z`` the
    elastic part of the drift, bounded by ``±D`` (module docstring). Under a drift cycle of
    amplitude ``Y > D`` its force–drift loop is a parallelogram of area ``4 (1 − a) k D (Y − D)``.

    Parameters
    ----------
    stiffness : float
        Initial (elastic) story stiffness ``k`` (N/m).
    yield_drift : float
        Yield drift ``D`` (m).
    post_yield_ratio : float
        ``a``, post-yield over initial stiffness, 0 < a < 1.

    Raises
    ------
    InputError
        A value outside its range, named by its field.

    Examples
    --------
    >>> story = BilinearStory(stiffness=2.0e6, yield_drift=0.01, post_yield_ratio=0.1)
    >>> story.linear_stiffness, story.model().alpha, story.model().yield_force
    (200000.0, 1800000.0, 18000.0)
    """

    def model(self) -> BilinearParameters:
        """The hysteretic part ``(1 − a) k z`` as an elastic–perfectly-plastic device.

        Returns
        -------
        BilinearParameters
            ``α = (1 − a) k``, ``z_max = D``.
        """
        return BilinearParameters(alpha=self.hysteretic_stiffness, z_max=self.yield_drift)


def hysteretic_energy(story: BoucWenStory | BilinearStory, drift, force, time) -> float:
    """The energy a yielding story has dissipated, from its recorded drift and force.

    ``E_h = ∫ α z ẏ dt − ½ α z²`` at the end, with ``α z = F_h`` the hysteretic force (the
    device's force) and ``½ α z²`` what the hysteretic spring still stores; the linear part ``a k y``
    dissipates nothing.

    Parameters
    ----------
    story : BoucWenStory or BilinearStory
        The story.
    drift : array_like
        Its drift ``y`` (m) at ``time``.
    force : array_like
        Its hysteretic force ``α z`` (N) at ``time``.
    time : array_like
        Sample times (s).

    Returns
    -------
    float
        ``E_h`` (J), by the trapezoidal rule.

    Raises
    ------
    InputError
        Histories of unequal length.

    Examples
    --------
    An elastic cycle (``F = α y``, no yielding) dissipates nothing:

    >>> story = BoucWenStory(stiffness=1e6, yield_drift=0.1)
    >>> t = np.linspace(0, 1, 2001); y = 1e-3 * np.sin(2 * np.pi * t)
    >>> abs(hysteretic_energy(story, y, story.model().alpha * y, t)) < 1e-9
    True
    """
    drift, force, time = (finite_array(value, name, ndim=1) for value, name in
                          ((drift, "drift"), (force, "force"), (time, "time")))
    if not drift.size == force.size == time.size:
        raise InputError(f"must match drift and time ({drift.size}, {time.size}), got {force.size}", field="force")
    alpha = story.model().alpha
    work = float(np.sum(0.5 * (force[1:] + force[:-1]) * np.diff(drift)))
    return float(work - 0.5 * force[-1] ** 2 / alpha)
