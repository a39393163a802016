"""YAML documents that remember where each value came from.

PyYAML's composed nodes carry line/column marks; we turn the node tree into plain Python values
(dicts, lists, scalars) and keep a side table from *path* (a tuple of keys and list indices) to
mark, so validation code works on plain data and can still point at ``file:line:col``.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from pico_fsm.config import limits
from pico_fsm.errors import InputError, Location

PathKey = tuple[str | int, ...]


@dataclass
class Doc:
    """A loaded YAML document: plain ``data`` plus the source mark of every value and key."""

    file: str
    data: Any
    marks: dict[PathKey, tuple[int, int]] = field(default_factory=dict)

    def where(self, path: PathKey = ()) -> Location:
        """The location of ``path``, or of its nearest ancestor that has one."""
        p = tuple(path)
        while p and p not in self.marks:
            p = p[:-1]
        line, col = self.marks.get(p, (0, 0))
        return Location(self.file, line, col)

    def error(self, path: PathKey, message: str) -> InputError:
        return InputError(self.where(path), message)

    def get(self, path: PathKey, default: Any = None) -> Any:
        node = self.data
        for key in path:
            try:
                node = node[key]
            except (KeyError, IndexError, TypeError):
                return default
        return node

    def sub(self, path: PathKey) -> Doc:
        """The part of this document below ``path``, with its marks re-rooted."""
        n = len(path)
        marks = {k[n:]: v for k, v in self.marks.items() if k[:n] == tuple(path)}
        return Doc(self.file, self.get(path), marks)


# Keys YAML 1.1 would silently turn into booleans; in a state machine they are names.
_BOOLEAN_WORDS = {"on", "off", "yes", "no", "y", "n", "true", "false"}

_TAG = "tag:yaml.org,2002:"
_MERGE = _TAG + "merge"
# Scalars we build; a timestamp stays the text it was written as (no field wants a datetime),
# `<<` or `=` as a value is that text too. Anything else (`!!binary`, `!foo`) is refused.
_SCALAR_TAGS = {_TAG + t for t in ("str", "int", "float", "bool", "null")}
_TEXT_TAGS = {_TAG + "timestamp", _MERGE, _TAG + "value"}
_COLLECTION_TAGS = {_TAG + "map", _TAG + "seq"}
_EXPONENT = re.compile(r"^[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)[eE][-+]?[0-9]+$")


def _at(file: str, mark: Any) -> Location:
    return Location(file, mark.line + 1, mark.column + 1) if mark else Location(file)


def _tag_name(tag: str) -> str:
    return "!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag


class _Composer(yaml.SafeLoader):
    """PyYAML's composer with a nesting limit (it recurses once per level)."""

    def __init__(self, text: str, file: str) -> None:
        super().__init__(text)
        self.file = file
        self.depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self.depth += 1
        try:
            if self.depth > limits.MAX_NESTING and not self.check_event(yaml.AliasEvent):
                raise InputError(
                    _at(self.file, self.peek_event().start_mark),
                    f"nested more than {limits.MAX_NESTING} levels deep",
                )
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


@dataclass
class _Builder:
    """Turns a composed node graph into plain values and marks; aliases and merges expanded."""

    file: str
    marks: dict[PathKey, tuple[int, int]] = field(default_factory=dict)
    active: list[yaml.Node] = field(default_factory=list)
    count: int = 0

    def error(self, node: yaml.Node, message: str) -> InputError:
        return InputError(_at(self.file, node.start_mark), message)

    def value(self, node: yaml.Node, path: PathKey) -> Any:
        self.count += 1
        if self.count > limits.MAX_VALUES:
            raise self.error(
                node, f"expands to more than {limits.MAX_VALUES} values (an alias bomb?)"
            )
        if len(path) > limits.MAX_NESTING:
            raise self.error(node, f"nested more than {limits.MAX_NESTING} levels deep")
        self.marks[path] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if isinstance(node, yaml.ScalarNode):
            return self.scalar(node)
        if node.tag not in _COLLECTION_TAGS:
            raise self.error(node, f"unsupported YAML tag '{_tag_name(node.tag)}'")
        if any(n is node for n in self.active):
            raise self.error(node, "recursive alias: this value contains itself")
        self.active.append(node)
        try:
            if isinstance(node, yaml.SequenceNode):
                return [self.value(v, (*path, i)) for i, v in enumerate(node.value)]
            assert isinstance(node, yaml.MappingNode)
            return self.mapping(node, path)
        finally:
            self.active.pop()

    def pairs(self, node: yaml.MappingNode) -> list[tuple[yaml.Node, yaml.Node, bool]]:
        """The (key, value, merged) pairs of a mapping, merge keys (``<<``) spliced in place.

        An explicit key wins over a merged one; of several merged mappings the first wins.
        Merged pairs keep the nodes of the anchor they came from, so their marks point there.
        """
        out: list[tuple[yaml.Node, yaml.Node, bool]] = []
        for key_node, value_node in node.value:
            if key_node.tag != _MERGE:
                out.append((key_node, value_node, False))
                continue
            if isinstance(value_node, yaml.MappingNode):
                sources = [value_node]
            elif isinstance(value_node, yaml.SequenceNode):
                sources = list(value_node.value)
            else:
                sources = []
            if not sources or not all(isinstance(s, yaml.MappingNode) for s in sources):
                bad = next((s for s in sources if not isinstance(s, yaml.MappingNode)), value_node)
                raise self.error(
                    bad, "a merge key '<<' takes a mapping or a list of mappings (*aliases)"
                )
            for src in sources:
                if src.tag not in _COLLECTION_TAGS:
                    raise self.error(src, f"unsupported YAML tag '{_tag_name(src.tag)}'")
                if any(n is src for n in self.active):
                    raise self.error(src, "recursive alias: this mapping merges itself")
                if len(self.active) > limits.MAX_NESTING:
                    raise self.error(src, f"merges nested more than {limits.MAX_NESTING} deep")
                self.active.append(src)
                try:
                    merged = self.pairs(src)
                finally:
                    self.active.pop()
                self.count += len(merged)
                if self.count > limits.MAX_VALUES:
                    raise self.error(
                        src, f"expands to more than {limits.MAX_VALUES} values (an alias bomb?)"
                    )
                out.extend((k, v, True) for k, v, _ in merged)
        return out

    def mapping(self, node: yaml.MappingNode, path: PathKey) -> dict[Any, Any]:
        keyed = [(self.key(k), k, v, merged) for k, v, merged in self.pairs(node)]
        explicit: set[Any] = set()
        for key, key_node, _, merged in keyed:
            if not merged:
                if key in explicit:
                    raise self.error(key_node, f"duplicate key '{key}'")
                explicit.add(key)
        out: dict[Any, Any] = {}
        for key, key_node, value_node, merged in keyed:
            if merged and (key in explicit or key in out):
                continue  # an explicit key or an earlier merged mapping has it
            out[key] = self.value(value_node, (*path, key))
            # Point at the key, not its value: "unknown key" and "wrong type" read best there.
            mark = key_node.start_mark
            self.marks[(*path, key)] = (mark.line + 1, mark.column + 1)
        return out

    def key(self, node: yaml.Node) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise self.error(node, "a key must be a plain value, not a list or mapping")
        key = self.scalar(node)
        if isinstance(key, bool) and node.tag == _TAG + "bool":
            raise self.error(
                node,
                f"key '{node.value}' reads as a boolean in YAML; quote it: '\"{node.value}\"'",
            )
        return key

    def scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag in _TEXT_TAGS and node.tag != _TAG + "timestamp":
            return node.value
        if node.tag == _TAG + "str" and not node.style and _EXPONENT.match(node.value):
            return float(node.value)  # 1e-3, 2E6: numbers in YAML 1.2, text in PyYAML's 1.1
        if node.tag not in _SCALAR_TAGS | _TEXT_TAGS:
            raise self.error(node, f"unsupported YAML tag '{_tag_name(node.tag)}'")
        try:
            value = yaml.constructor.SafeConstructor().construct_object(node)
        except (yaml.YAMLError, ValueError, KeyError, TypeError, AttributeError, OverflowError):
            raise self.error(
                node, f"'{_short(node.value)}' is not a valid {_tag_name(node.tag)}"
            ) from None
        return node.value if node.tag == _TAG + "timestamp" else value


def _short(text: str, n: int = 40) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "…"


_CLoader: Any = getattr(yaml, "CSafeLoader", None)


def _check_nesting(text: str, file: str) -> None:
    depth = 0
    for event in yaml.parse(text, Loader=_CLoader):
        if isinstance(event, yaml.CollectionStartEvent):
            depth += 1
            if depth > limits.MAX_NESTING:
                raise InputError(
                    _at(file, event.start_mark),
                    f"nested more than {limits.MAX_NESTING} levels deep",
                )
        elif isinstance(event, yaml.CollectionEndEvent):
            depth -= 1


def load_yaml_text(text: str, file: str) -> Doc:
    """Parse YAML ``text`` (named ``file`` in errors). Raises :class:`InputError`.

    Anchors, aliases and merge keys (``<<: *defaults``, ``<<: [*a, *b]``) are expanded: each use
    is its own copy, and its marks point where the value was written (for a merged key, in the
    anchor). Recursive aliases, alias bombs and deep nesting are one-line errors
    (:mod:`pico_fsm.config.limits`).
    """
    if len(text) > limits.MAX_TEXT_BYTES:
        raise InputError(Location(file, 1, 1), f"larger than {limits.MAX_TEXT_BYTES} bytes")
    loader: _Composer | None = None
    try:
        if _CLoader is not None:  # libyaml: 15x faster; its composer recurses in C, so the
            _check_nesting(text, file)  # nesting is checked on the (flat) event stream first
            node = yaml.compose(text, Loader=_CLoader)
        else:
            loader = _Composer(text, file)
            node = loader.get_single_node()
    except yaml.reader.ReaderError as exc:
        position = min(max(int(exc.position), 0), len(text))
        line = text.count("\n", 0, position) + 1
        col = position - (text.rfind("\n", 0, position) + 1) + 1
        what = f"#x{exc.character:04x}" if isinstance(exc.character, int) else repr(exc.character)
        raise InputError(
            Location(file, line, col), f"malformed YAML: unacceptable character {what}"
        ) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "malformed YAML"
        raise InputError(_at(file, mark), f"malformed YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise InputError(Location(file, 1, 1), f"malformed YAML: {exc}") from None
    except RecursionError:  # the nesting limit should come first; belt and braces
        raise InputError(Location(file, 1, 1), "malformed YAML: nested too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()
    if node is None:
        return Doc(file, None, {(): (1, 1)})
    builder = _Builder(file)
    data = builder.value(node, ())
    return Doc(file, data, builder.marks)


def is_file(path: str | Path) -> bool:
    """``Path.is_file`` that says False instead of raising for a name too long or with a NUL."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def read_text(path: str | Path, what: str = "a text file") -> str:
    """The text of ``path``; missing, unreadable, huge or non-UTF-8 files: :class:`InputError`."""
    p = Path(path)
    try:
        if p.stat().st_size > limits.MAX_TEXT_BYTES:
            raise InputError(
                Location(str(path), 1, 1), f"larger than {limits.MAX_TEXT_BYTES} bytes"
            )
        raw = p.read_bytes()
    except FileNotFoundError:
        raise InputError(Location(str(path)), "no such file") from None
    except IsADirectoryError:
        raise InputError(Location(str(path)), f"is a directory, expected {what}") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the path
        raise InputError(Location(str(path)), f"cannot read: {_short(str(exc), 80)}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        head = raw[: exc.start]
        line = head.count(b"\n") + 1
        col = len(head[head.rfind(b"\n") + 1 :].decode("utf-8", "replace")) + 1
        raise InputError(
            Location(str(path), line, col), f"not UTF-8 text (byte 0x{raw[exc.start]:02x})"
        ) from None


def load_yaml(path: str | Path) -> Doc:
    """Read and parse a YAML file. Missing or unreadable files are :class:`InputError`.

    The file is read every time; a text parsed before in this process (the same file name and
    the same text: every scenario case and batch episode reads the same machine files) is not
    parsed again, the caller gets a fresh copy of its document (callers edit theirs:
    ``--set`` overrides)."""
    text = read_text(path, "a YAML file")
    key = (str(path), text)
    doc = _PARSED.get(key)
    if doc is None:
        doc = load_yaml_text(text, str(path))
        if len(_PARSED) >= _PARSED_MAX:
            _PARSED.pop(next(iter(_PARSED)))
        _PARSED[key] = doc
    return Doc(doc.file, _copy(doc.data), dict(doc.marks))


# Parsed documents by (file name, text), oldest first; only their copies leave this module.
_PARSED: dict[tuple[str, str], Doc] = {}
_PARSED_MAX = 64


def _copy(value: Any) -> Any:
    """A deep copy of loaded YAML data (dicts, lists and scalars), faster than ``deepcopy``."""
    kind = type(value)
    if kind is dict:
        return {k: _copy(v) for k, v in value.items()}
    if kind is list:
        return [_copy(v) for v in value]
    if kind in (str, int, float, bool) or value is None:
        return value
    return copy.deepcopy(value)
