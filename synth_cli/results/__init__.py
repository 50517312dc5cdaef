"""The HDF5 results file: layout (every name in one place), writer and reader."""

from .record import Status, StructureResult
from .writer import ResultsWriter
from .reader import ResultsReader

__all__ = ["Status", "StructureResult", "ResultsWriter", "ResultsReader"]
