"""The energy balance of a run: what the ground put in, and where it went.

In the structure's coordinates ``q`` (relative to the ground), multiplying the equation of motion
by ``q̇`` and integrating over the run gives (relative energy formulation, Uang and Bertero 1990)::

    E_input = −∫ q̇ᵀ Tᵀ M r ẍg dt = ½ q̇ᵀ M q̇ + ½ qᵀ K q + ∫ q̇ᵀ C q̇ dt + Σ_i ∫ f_i ẏ_i dt
              (input)              (kinetic)   (strain)   (damping)       (devices and yielding stories)

The last term is each device's (or hysteretic story's) work: what it dissipated plus what it
still stores. A run is accurate when the two sides agree; the integrals are taken over the
recorded samples by the trapezoidal rule, whose error grows as (ωh)² with the sample step h: record
finely (0.35 % of the input at ωh = 0.2, 100 samples a second on a 3 Hz structure).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from aseismic.errors import InputError
from aseismic.signals import GROUND_ACCELERATION

__all__ = ["energy_balance"]


def _trapezoid(rate: np.ndarray, time: np.ndarray) -> np.ndarray:
    """The running integral of ``rate`` over ``time`` (0 at the start)."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(time))])


def _coordinates(structure, response) -> tuple[np.ndarray, np.ndarray]:
    """``q`` and ``q̇`` (rows) from the named DOFs' outputs; every DOF with mass must be named."""
    named = {dof: key for key, dof in structure.dofs.items()}
    massive = [dof for dof in range(structure.n_dofs) if dof not in structure.massless]
    missing = [dof for dof in massive if dof not in named]
    if missing or structure.recovery.shape[1] != len(massive):
        raise InputError("needs every DOF with mass named in dofs (and an unreduced structure); missing rows "
                         f"{missing[:5]}", field="structure")
    q = np.array([response[f"x_{named[dof]}"] for dof in massive])
    q_dot = np.array([response[f"v_{named[dof]}"] for dof in massive])
    return q, q_dot


def energy_balance(structure, response, excitation, devices: Mapping[str, str] | None = None,
                   ground: str = GROUND_ACCELERATION) -> dict[str, np.ndarray]:
    """The energies of a run, as time histories (module docstring).

    Parameters
    ----------
    structure : aseismic.structures.LinearStructure
        The structure that ran, with every DOF that has mass named in its ``dofs``.
    response : aseismic.simulation.Response
        The run's response: ``x_NAME``, ``v_NAME`` of the DOFs, and each device's force and stroke.
    excitation : aseismic.excitation.GroundMotion
        The ground acceleration that drove it (m/s²), taken as linear between its samples.
    devices : mapping of str to str, optional
        Each device's force channel → its stroke channel (N, m).
    ground : str
        The ground input the excitation drove.

    Returns
    -------
    dict of str to numpy.ndarray
        ``input``, ``kinetic``, ``strain``, ``damping``, ``devices`` and ``balance`` (input minus
        the rest), each in J at the response's times; ``devices`` sums every device's work.

    Raises
    ------
    InputError
        A DOF with mass that is not named, an unknown channel or ground input.

    Examples
    --------
    >>> from aseismic.structures import LinearStructure
    >>> from aseismic.excitation import el_centro
    >>> from aseismic.simulation import modal_response
    >>> s = LinearStructure(mass=[100.0], stiffness=[[4e4]], modal_damping=0.05, dofs={"1": 0})
    >>> e = energy_balance(s, modal_response(s.state_space(), el_centro()), el_centro())
    >>> bool(abs(e["balance"][-1]) < 1e-2 * e["input"].max())  # 0.35 %: the trapezoids at ωh = 0.2
    True
    """
    if ground not in structure.ground:
        raise InputError(f"unknown ground input {ground!r}; have {list(structure.ground)}", field="ground")
    time = np.asarray(response.time, dtype=float)
    q, q_dot = _coordinates(structure, response)
    record_time = np.arange(len(excitation)) * excitation.dt
    ground_acceleration = np.interp(time, record_time, excitation.acceleration)
    participation = structure.participation[ground]
    energies = {
        "input": _trapezoid(-(participation @ q_dot) * ground_acceleration, time),
        "kinetic": 0.5 * np.einsum("it,ij,jt->t", q_dot, structure.mass, q_dot),
        "strain": 0.5 * np.einsum("it,ij,jt->t", q, structure.stiffness, q),
        "damping": _trapezoid(np.einsum("it,ij,jt->t", q_dot, structure.damping, q_dot), time),
        "devices": np.zeros_like(time),
    }
    for force, stroke in (devices or {}).items():
        work = 0.5 * (response[force][1:] + response[force][:-1]) * np.diff(response[stroke])
        energies["devices"] = energies["devices"] + np.concatenate([[0.0], np.cumsum(work)])
    energies["balance"] = energies["input"] - sum(energies[key] for key in ("kinetic", "strain", "damping",
                                                                            "devices"))
    return energies
