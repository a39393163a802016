"""Step 1: read a machine file or an included one, and the names it brings (libraries, defaults)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pico_fsm.config import Doc, apply_overrides, did_you_mean, limits, load_yaml
from pico_fsm.config.yamldoc import is_file
from pico_fsm.errors import InputError
from pico_fsm.fsm.libraries import Catalog, LibraryError, LookupProblem, load_library
from pico_fsm.fsm.library import KINDS, Library
from pico_fsm.fsm.loading.context import Context, Defaults, Scope, Where

LibraryRef = Library | str  # a Library, or what a ``library:`` entry may say


def read_file(ctx: Context, path: Path) -> Doc | None:
    """The file's document with the overrides applied; None (and an error) when unusable."""
    try:
        doc = load_yaml(path)
        apply_overrides(doc, ctx.overrides, path.stem)
    except InputError as exc:
        ctx.errors.append(exc)
        return None
    ctx.files.append(str(path))
    if not isinstance(doc.data, dict):
        ctx.err(doc, (), "a machine file must be a mapping with 'states' and 'initial'")
        return None
    return doc


def include_target(ctx: Context, doc: Doc, path: Where, stack: Sequence[Path]) -> Path | None:
    """The file an ``include`` names, checked (exists, no cycle, not too deep); ``stack`` holds
    the resolved files being read, outermost first."""
    rel = doc.get(path)
    if not isinstance(rel, str):
        ctx.err(doc, path, f"include must be a file name, got {rel!r}")
        return None
    here = Path(doc.file).parent
    if "\0" in rel or not is_file(here / rel):  # one line, never an OSError
        ctx.err(doc, path, f"included file '{rel[:80]}' not found next to {Path(doc.file).name}")
        return None
    if len(stack) >= limits.MAX_INCLUDE_DEPTH:  # one line, never a RecursionError
        ctx.err(doc, path, f"includes nested more than {limits.MAX_INCLUDE_DEPTH} files deep")
        return None
    target = here / rel
    if target.resolve() in stack:
        ctx.err(doc, path, f"'{rel}' includes itself")
        return None
    return target


def command_line_scope(ctx: Context, refs: Sequence[LibraryRef]) -> Scope:
    """The names ``--library`` brings, under every file's own."""
    found: list[Library] = []
    for ref in refs:
        try:
            found.append(load_library(ref))
        except LibraryError as exc:
            ctx.errors.append(InputError("--library", str(exc)))
    return Scope(Catalog.of(found))


def file_scope(ctx: Context, doc: Doc, outer: Scope) -> Scope:
    """The names a file sees: the libraries it lists on top of ``outer``'s, and its defaults."""
    refs = doc.data.get("library", [])
    paths: list[Where] = [("library",)]
    if isinstance(refs, list):
        paths = [("library", i) for i in range(len(refs))]
    else:
        refs = [refs]
    found: list[Library] = []
    for ref, where in zip(refs, paths, strict=True):
        try:
            found.append(load_library(ref, Path(doc.file).parent))
        except LibraryError as exc:
            ctx.err(doc, where, str(exc))
    catalog = outer.catalog.plus(found)
    ctx.seen(catalog.libraries)
    return Scope(catalog, file_defaults(ctx, doc, catalog))


def file_defaults(ctx: Context, doc: Doc, catalog: Catalog) -> Defaults:
    """``defaults:``: callable name -> where its parameters for this file are written."""
    raw = doc.data.get("defaults")
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        ctx.err(doc, ("defaults",), "defaults must map callable names to their parameters")
        return {}
    out: Defaults = {}
    for name, params in raw.items():
        if not any(_known(catalog, kind, name) for kind in KINDS):
            every = [n for kind in KINDS for n in catalog.known(kind)]
            ctx.err(
                doc,
                ("defaults", name),
                f"defaults for unknown callable '{name}'{did_you_mean(str(name), every)}",
            )
        elif not isinstance(params, dict):
            ctx.err(doc, ("defaults", name), f"defaults of '{name}' must be a mapping")
        else:
            out[str(name)] = (doc, ("defaults", name))
    return out


def _known(catalog: Catalog, kind: str, name: str) -> bool:
    try:
        catalog.lookup(kind, name)
    except LookupProblem:
        return False
    return True
