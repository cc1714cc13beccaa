"""A plane moment frame as an FE program exports it: M and K over every node's (u, v, θ),
rotations without mass, the base fixed. A generator of large test structures (the tests' and
``aseismic bench``'s 20-story frame), not a frame design tool."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aseismic._validate import integer_in, positive

__all__ = ["PlaneFrame", "plane_frame"]

STEEL_E = 200e9  # Pa
COLUMN_AREA, BEAM_AREA = 0.03, 0.015  # m²
LOWER_COLUMN_I, UPPER_COLUMN_I, BEAM_I = 4.0e-3, 2.5e-3, 2.5e-3  # m⁴: heavier columns in the lower half
MAX_STORIES = MAX_BAYS = 200


@dataclass(frozen=True)
class PlaneFrame:
    """A frame's matrices and where its DOFs are: ``mass``, ``stiffness`` (kg, N/m over the
    nodes' u, v, θ), ``horizontal`` (the u DOF of every node, floor by floor), ``roof`` (the u DOF
    of the roof's first node) and ``floors`` (the u DOF of each floor's first node, upwards)."""

    mass: np.ndarray
    stiffness: np.ndarray
    horizontal: list[int]
    roof: int
    floors: list[int]


def _element(ea: float, ei: float, length: float, angle: float) -> np.ndarray:
    """The 6×6 global stiffness of a 2-D Euler–Bernoulli beam-column (u, v, θ at both ends)."""
    a, b, c, d = ea / length, 12 * ei / length**3, 6 * ei / length**2, ei / length
    local = np.array([[a, 0, 0, -a, 0, 0], [0, b, c, 0, -b, c], [0, c, 4 * d, 0, -c, 2 * d],
                      [-a, 0, 0, a, 0, 0], [0, -b, -c, 0, b, -c], [0, c, 2 * d, 0, -c, 4 * d]])
    cos, sin = np.cos(angle), np.sin(angle)
    rotation = np.zeros((6, 6))
    for block in (0, 3):
        rotation[block:block + 3, block:block + 3] = [[cos, sin, 0], [-sin, cos, 0], [0, 0, 1]]
    return rotation.T @ local @ rotation


def plane_frame(stories: int = 20, bays: int = 4, height: float = 3.6, width: float = 6.0,
                floor_mass: float = 4.0e5) -> PlaneFrame:
    """A ``stories`` × ``bays`` steel moment frame: a node at every floor and column line, 3 DOFs each.

    Columns (E = 200 GPa, A = 0.03 m², I = 4e-3 m⁴ in the lower half, 2.5e-3 m⁴ above) and beams
    (A = 0.015 m², I = 2.5e-3 m⁴) are Euler–Bernoulli elements; each floor's mass is lumped
    equally on its nodes' u and v, the rotations have none.

    Parameters
    ----------
    stories, bays : int
        Stories (1–200) and bays (1–200).
    height, width : float
        Story height and bay width (m).
    floor_mass : float
        Mass of one floor (kg).

    Returns
    -------
    PlaneFrame
        Its matrices (``3 · stories · (bays + 1)`` DOFs) and DOF indices.

    Raises
    ------
    InputError
        On a field out of range, named as above.

    Examples
    --------
    >>> frame = plane_frame(stories=20, bays=4)
    >>> frame.mass.shape, frame.roof
    ((300, 300), 285)
    """
    stories, bays = integer_in(stories, 1, MAX_STORIES, "stories"), integer_in(bays, 1, MAX_BAYS, "bays")
    height, width, floor_mass = positive(height, "height"), positive(width, "width"), positive(floor_mass, "floor_mass")
    columns = bays + 1
    n_nodes = stories * columns
    n = 3 * n_nodes

    def dofs(story: int, line: int) -> list[int] | None:  # story 0 is the fixed base
        if story == 0:
            return None
        node = (story - 1) * columns + line
        return [3 * node, 3 * node + 1, 3 * node + 2]

    stiffness = np.zeros((n, n))

    def add(first, second, ea, ei, length, angle):
        element = _element(ea, ei, length, angle)
        ends = [first, second]
        for i, end_i in enumerate(ends):
            for j, end_j in enumerate(ends):
                if end_i is not None and end_j is not None:
                    stiffness[np.ix_(end_i, end_j)] += element[3 * i:3 * i + 3, 3 * j:3 * j + 3]

    for story in range(1, stories + 1):
        column_i = LOWER_COLUMN_I if story <= stories // 2 else UPPER_COLUMN_I
        for line in range(columns):
            add(dofs(story - 1, line), dofs(story, line), STEEL_E * COLUMN_AREA, STEEL_E * column_i, height,
                np.pi / 2)
        for line in range(bays):
            add(dofs(story, line), dofs(story, line + 1), STEEL_E * BEAM_AREA, STEEL_E * BEAM_I, width, 0.0)
    mass = np.zeros((n, n))
    for node in range(n_nodes):
        mass[3 * node, 3 * node] = mass[3 * node + 1, 3 * node + 1] = floor_mass / columns
    horizontal = [3 * node for node in range(n_nodes)]
    floors = [3 * (story - 1) * columns for story in range(1, stories + 1)]
    return PlaneFrame(mass, stiffness, horizontal, floors[-1], floors)
