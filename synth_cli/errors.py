"""The one exception hierarchy of synth.

Library code raises these; the CLI turns every `SynthError` into one line on stderr and exit
status 2. Messages name the file, the key and the problem.
"""


class SynthError(Exception):
    """Root of all errors synth reports to the user."""


class ConfigError(SynthError, ValueError):
    """A task file, option or chain description is invalid."""


class CatalogError(SynthError, ValueError):
    """A motor, gear or tube catalog is invalid."""


class SolveError(SynthError, RuntimeError):
    """A numerical step could not be carried out."""


class CacheError(SynthError, OSError):
    """A cache entry or results file is unreadable or inconsistent."""


class WriteError(SynthError, OSError):
    """A results file or shard could not be written (a full disk, an I/O error)."""


class CacheWarning(UserWarning):
    """A cache entry was unusable (damaged, foreign, incomplete) and has been rebuilt."""


def did_you_mean(word, choices) -> str:
    """' (did you mean X?)' for the closest of `choices`, or ''."""
    import difflib

    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""
