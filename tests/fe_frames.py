"""The tests' plane frame: the toolkit's generator (aseismic.structures.frames)."""

from aseismic.structures.frames import Frame, plane_frame

__all__ = ["Frame", "plane_frame"]
