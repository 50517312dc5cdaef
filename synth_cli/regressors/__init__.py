"""Regressor stacks of a kinematic design over a trajectory, and their HDF5 cache."""

from .stack import RegressorStack, compute_stack, stack_key
from .cache import CacheWarning, RegressorCache, default_cache_dir, regressor_stack

__all__ = ["RegressorStack", "compute_stack", "stack_key", "CacheWarning", "RegressorCache",
           "default_cache_dir", "regressor_stack"]
