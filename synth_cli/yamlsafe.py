"""Reading YAML input files defensively: size, nesting depth and aliases are bounded.

PyYAML's safe loader resolves an alias to the same object, so a "billion laughs" document
loads quickly but explodes when walked (validation, hashing, JSON). synth's input files need
no anchors; a few are tolerated, an expanding web of them is refused with one line.

Documents are parsed and composed by libyaml where PyYAML has it (`yaml.CSafeLoader`, about
6x faster than the pure-Python loader on the shipped catalogs), the node graph is checked for
the same bounds, and PyYAML's own SafeConstructor builds the objects (the same objects as the
pure-Python loader: tests/test_yamlsafe.py). Anything libyaml or the bounds reject is parsed
again by the pure-Python loader, so every error and refusal message is its one.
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


_CLoader = getattr(yaml, "CSafeLoader", None)


def _check_bounds(root) -> None:
    """The bounds `_BoundedLoader` enforces while composing, on a composed node graph: an
    alias is a second reference to a node (its subtree is not walked again), the depth is
    compose_node's nesting (the document's node at 1)."""
    aliases, seen, stack = 0, set(), [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise _Refused(f"nested deeper than {MAX_DEPTH} levels")
        if id(node) in seen:
            aliases += 1
            if aliases > MAX_ALIASES:
                raise _Refused(f"more than {MAX_ALIASES} YAML aliases")
            continue
        seen.add(id(node))
        if isinstance(node, yaml.SequenceNode):
            stack.extend((child, depth + 1) for child in reversed(node.value))
        elif isinstance(node, yaml.MappingNode):
            stack.extend((child, depth + 1) for pair in reversed(node.value)
                         for child in reversed(pair))


def _load_c(text: str):
    """The document through libyaml (None: empty); raises on anything the fast path does
    not take (then the pure-Python loader decides)."""
    loader = _CLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_bounds(node)
        return loader.construct_document(node)
    finally:
        loader.dispose()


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
    if _CLoader is not None:
        try:
            return _load_c(text)
        except Exception:  # noqa: BLE001 - the pure-Python loader reports it (or takes it)
            pass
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
