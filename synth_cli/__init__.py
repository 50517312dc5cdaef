"""synth: combined structural and dimensional synthesis of serial robot manipulators."""

__version__ = "0.1.0"
