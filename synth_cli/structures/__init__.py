"""Serial kinematic structures: records, enumeration, naming."""

from .record import Structure

__all__ = ["Structure"]
