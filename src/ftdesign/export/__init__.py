"""Exports of ftdesign robots: URDF files and roboticstoolbox-python robots."""

from .rtb import to_rtb
from .urdf import rpy_from_rotation, urdf_string, write_urdf

__all__ = ["rpy_from_rotation", "to_rtb", "urdf_string", "write_urdf"]
