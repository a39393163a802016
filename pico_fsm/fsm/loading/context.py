"""What the loader's steps share: the errors found, the files read, the work left for later."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from pico_fsm.config import Doc, Override, did_you_mean
from pico_fsm.errors import InputError
from pico_fsm.fsm.libraries import Catalog
from pico_fsm.fsm.library import Library
from pico_fsm.fsm.spec import StatePath

Where = tuple[str | int, ...]  # a path inside a YAML document
Defaults = dict[str, tuple[Doc, Where]]  # callable name -> where a file's ``defaults:`` give its
_NAME_RE = re.compile(r"^[A-Z][A-Za-z0-9]*$")
_BOOL_HINT = "YAML reads on/off/yes/no/true/false as booleans; quote it"


@dataclass(frozen=True)
class Scope:
    """How one file sees names: its libraries (on top of its includer's) and its defaults."""

    catalog: Catalog
    defaults: Defaults = field(default_factory=dict)


@dataclass
class RawTransition:
    """A transition as written, resolved once every state is known."""

    doc: Doc
    path: Where
    owner: StatePath  # the compound state whose file or block declares it (() = root)
    order: int
    scope: Scope  # the names as the declaring file sees them


@dataclass
class StateRef:
    """A state-valued parameter, written into ``out[key]`` once every state is known."""

    doc: Doc
    path: Where
    name: str
    owner: StatePath
    out: dict[str, Any]
    key: str


@dataclass
class Context:
    overrides: list[Override]
    errors: list[InputError] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # every file read, in order
    libraries: list[Library] = field(default_factory=list)  # every library named, once
    transitions: list[RawTransition] = field(default_factory=list)
    state_refs: list[StateRef] = field(default_factory=list)

    def err(self, doc: Doc, path: Where, message: str) -> None:
        self.errors.append(doc.error(path, message))

    def seen(self, libraries: tuple[Library, ...]) -> None:
        for lib in libraries:
            if all(lib is not known for known in self.libraries):
                self.libraries.append(lib)

    def check_keys(self, doc: Doc, path: Where, allowed: tuple[str, ...]) -> None:
        for key in doc.get(path):
            if key not in allowed:
                self.err(doc, (*path, key), f"unknown key '{key}'{did_you_mean(key, allowed)}")

    def name_value(self, doc: Doc, path: Where, what: str) -> str | None:
        value = doc.get(path)
        if isinstance(value, bool):
            self.err(doc, path, f"{what} reads as the boolean {str(value).lower()} ({_BOOL_HINT})")
            return None
        if not isinstance(value, str) or not value:
            self.err(doc, path, f"{what} must be a name, got {value!r}")
            return None
        return value

    def state_name(self, doc: Doc, path: Where) -> str | None:
        name = self.name_value(doc, path, "state name")
        if name is not None and not _NAME_RE.match(name):
            self.err(
                doc,
                path,
                f"state name '{name}' must be CamelCase letters and digits "
                "(transitions joins nested names with '_')",
            )
            return None
        return name
