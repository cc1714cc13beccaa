"""The tests' plane frame: the toolkit's generator (aseismic.structures.frames)."""

from aseismic.structures.frames import PlaneFrame, plane_frame

__all__ = ["PlaneFrame", "plane_frame"]
