"""Serial kinematic structures: records, enumeration, naming."""

from .enumerate import enumerate_structures, get_structure
from .record import Structure

__all__ = ["Structure", "enumerate_structures", "get_structure"]
