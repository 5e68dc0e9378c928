"""Which kind of smartloc YAML file a document is, so that a file given in the wrong place says so.

smartloc reads several kinds of YAML file: behaviour nets, robot configs, net scenarios (for
``smartloc net run --scenario``), demo scenarios (for ``smartloc demo --scenario``), simulated
worlds and figures files. Given the wrong kind, a loader used to list every key of the file as
unknown and every key of its own kind as missing. :func:`other_kind` recognises the kind from
the top-level keys, and the loaders report one located problem instead: what the file is, what
reads it, and where the kind that was expected is described.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from smartloc.errors import Diagnostic

__all__ = ["KINDS", "FileKind", "kind_of", "other_kind"]


def _cycles_with(key: str) -> Callable[[Mapping[str, Any]], bool]:
    def test(data: Mapping[str, Any]) -> bool:
        cycles = data.get("cycles")
        return isinstance(cycles, list) and any(isinstance(c, Mapping) and key in c for c in cycles)

    return test


def _any_key(*keys: str) -> Callable[[Mapping[str, Any]], bool]:
    return lambda data: any(k in data for k in keys)


@dataclass(frozen=True)
class FileKind:
    """One kind of smartloc YAML file.

    Attributes:
        name: What it is called in messages (``"behaviour net"``).
        used_by: What reads it, for the message.
        doc: The page (and section) that describes it.
        looks_like: Whether a document's top level marks it as this kind.
    """

    name: str
    used_by: str
    doc: str
    looks_like: Callable[[Mapping[str, Any]], bool]


#: The kinds, tried in this order (the first whose marks a document has is its kind).
KINDS: tuple[FileKind, ...] = (
    FileKind(
        "behaviour net",
        "`smartloc net check`, `smartloc verify` and the `net:` of a robot config",
        "docs/net-format.md",
        _any_key("places", "transitions"),
    ),
    FileKind(
        "robot config",
        "`smartloc run`, and `--config` of `smartloc demo` and `smartloc replay`",
        "docs/runtime.md, 'The robot config'",
        _any_key("localizers", "source", "monitors", "behaviours"),
    ),
    FileKind(
        "net scenario",
        "`smartloc net run --scenario`",
        "docs/engine.md, 'Scenario files'",
        _cycles_with("events"),
    ),
    FileKind(
        "figures file",
        "the `replay_figures` localizer's `path` option",
        "docs/plugins.md, 'replay'",
        _cycles_with("figures"),
    ),
    FileKind(
        "demo scenario",
        "`smartloc demo --scenario`",
        "docs/demo.md, 'The scenario file'",
        _any_key("duration_s", "crowds", "kidnaps"),
    ),
    FileKind(
        "world",
        "`smartloc world`, `smartloc sim` and the simulator source",
        "docs/simulator.md",
        _any_key("walls", "routes", "rooms", "subdivisions"),
    ),
)


def kind_of(data: Any) -> FileKind | None:
    """The kind a loaded YAML document looks like, or ``None`` when it looks like none."""
    if not isinstance(data, Mapping):
        return None
    return next((kind for kind in KINDS if kind.looks_like(data)), None)


def other_kind(data: Any, expected: str, *, file: str | None) -> Diagnostic | None:
    """A problem when a document is recognisably another kind of file than ``expected``.

    Args:
        data: The loaded document.
        expected: The name of the kind the caller reads (one of :data:`KINDS`).
        file: The file name for the diagnostic.

    Returns:
        A diagnostic at line 1 saying what the file is and where ``expected`` is described,
        or ``None`` when the document is not recognisably another kind (the caller then
        validates it and reports its own problems).
    """
    wanted = next(k for k in KINDS if k.name == expected)
    if not isinstance(data, Mapping) or wanted.looks_like(data):
        return None
    found = kind_of(data)
    if found is None:
        return None
    return Diagnostic(
        message=f"this is a {found.name} (read by {found.used_by}), not a {expected}",
        file=file,
        line=1,
        hint=f"give a {expected} here; see {wanted.doc}",
    )
