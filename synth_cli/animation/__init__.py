"""`synth animate`: the robot of a result following its trajectory, drawn to scale."""

from .render import animate, frame_indices
from .shapes import Shape, robot_shapes, stored_geometry

__all__ = ["animate", "frame_indices", "Shape", "robot_shapes", "stored_geometry"]
