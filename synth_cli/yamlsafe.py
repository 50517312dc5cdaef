"""Reading YAML input files defensively: size, nesting depth and aliases are bounded.

PyYAML's safe loader resolves an alias to the same object, so a "billion laughs" document
loads quickly but explodes when walked (validation, hashing, JSON). synth's input files need
no anchors; a few are tolerated, an expanding web of them is refused with one line.
"""

from __future__ import annotations

from pathlib import Path

import yaml

MAX_BYTES = 16 * 1024 * 1024
MAX_DEPTH = 32
MAX_ALIASES = 64


class _Refused(Exception):
    pass


class _BoundedLoader(yaml.SafeLoader):
    def __init__(self, stream):
        super().__init__(stream)
        self._aliases = 0
        self._depth = 0

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise _Refused(f"more than {MAX_ALIASES} YAML aliases")
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Refused(f"nested deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def load_yaml(path, error):
    """The YAML document in `path`; every problem raises `error(message)` naming the file."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise error(f"{path}: file too large ({size} bytes; at most {MAX_BYTES})")
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise error(f"{path}: not a UTF-8 text file") from None
    except OSError as exc:
        raise error(f"{path}: cannot read ({exc.strerror or exc})") from None
    return parse_yaml(text, path, error)


def parse_yaml(text: str, path, error):
    try:
        return yaml.load(text, Loader=_BoundedLoader)  # noqa: S506 - a SafeLoader subclass
    except _Refused as exc:
        raise error(f"{path}: refused: {exc}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise error(f"{path}: {where}invalid YAML ({problem})") from None
    except RecursionError:
        raise error(f"{path}: refused: nested too deeply") from None
