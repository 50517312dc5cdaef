"""`synth animate`: the robot of a result following its trajectory, drawn to scale."""

from .render import animate, frame_indices
from .shapes import Shape, design_shapes

__all__ = ["animate", "design_shapes", "frame_indices", "Shape"]
