"""Exports of optimized robots for other tools."""
