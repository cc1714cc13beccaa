"""A plane steel moment frame as an FE program exports it: M and K over every node's (u, v, θ),
rotations without mass, the base fixed. A test model, not part of the package."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Frame:
    mass: np.ndarray
    stiffness: np.ndarray
    horizontal: list[int]  # the u DOF of every node, floor by floor
    roof: int  # the u DOF of the roof's first node
    floors: list[int]  # the u DOF of each floor's first node, from the first floor up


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
                floor_mass: float = 4.0e5) -> Frame:
    """``stories`` × ``bays`` frame: nodes at every floor and column line, 3 DOFs each."""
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
        column_i = 4.0e-3 if story <= stories // 2 else 2.5e-3  # m⁴: heavier columns below
        for line in range(columns):
            add(dofs(story - 1, line), dofs(story, line), 200e9 * 0.03, 200e9 * column_i, height, np.pi / 2)
        for line in range(bays):
            add(dofs(story, line), dofs(story, line + 1), 200e9 * 0.015, 200e9 * 2.5e-3, width, 0.0)
    mass = np.zeros((n, n))
    for node in range(n_nodes):
        mass[3 * node, 3 * node] = mass[3 * node + 1, 3 * node + 1] = floor_mass / columns
    horizontal = [3 * node for node in range(n_nodes)]
    floors = [3 * (story - 1) * columns for story in range(1, stories + 1)]
    return Frame(mass, stiffness, horizontal, floors[-1], floors)
