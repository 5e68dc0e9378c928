"""YAML input files with exact locations: safe loading, duplicate keys, located pydantic errors.

Every YAML input of smartloc (nets, robot configurations, worlds, scenarios) goes through this
module, so every user sees the same kind of message::

    nets/x.yaml:12:7: transitions[2].tokens: expected an integer, got 'two' (hint: ...)

How it works: the document is *composed* with PyYAML's safe loader (libyaml's ``CSafeLoader``
when PyYAML has it, about ten times faster, else ``SafeLoader``; never the full loader; a
document libyaml refuses is parsed again with ``SafeLoader`` so syntax messages do not depend
on libyaml), the node tree is walked once to record where every key and every value starts,
and duplicate mapping keys are reported (PyYAML silently keeps the last one). The same node
tree is then constructed into plain Python values. :func:`load_model` validates those values
with a pydantic model and turns each pydantic error into a
:class:`~smartloc.errors.Diagnostic` with the file, line, column, key path, a plain-words
message and a hint (a did-you-mean for unknown keys).

Callers add their own semantic checks through the ``checks`` hook of :func:`load_model`: a
function that receives the validated instance and returns diagnostics with key paths only;
they are located the same way.

Validators of a model can refine where their error points: raise
``pydantic_core.PydanticCustomError(kind, message, {"loc_suffix": (3,)})`` and the suffix is
appended to the error's key path (e.g. to point at the third item of a list).

This module imports only :mod:`smartloc.errors`, PyYAML and pydantic.
"""

from __future__ import annotations

import difflib
import math
import re
import types
import typing
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from smartloc.errors import ConfigError, Diagnostic, InputFileError

__all__ = [
    "MAX_DEPTH",
    "MAX_EXPANDED_NODES",
    "KeyPath",
    "LocatedYaml",
    "Mark",
    "describe_value",
    "load_model",
    "load_yaml",
    "sort_diagnostics",
    "validate_located",
    "validation_diagnostics",
]

KeyPath = tuple[str | int, ...]
M = TypeVar("M", bound=BaseModel)
SemanticCheck = Callable[[M], Iterable[Diagnostic]]

_MERGE_TAG = "tag:yaml.org,2002:merge"


@dataclass(frozen=True)
class Mark:
    """Where one node of the document starts and ends.

    Attributes:
        line: 1-based line of the node's first character.
        column: 1-based column of the node's first character.
        end_line: 1-based line just after the node.
        end_column: 1-based column just after the node.
    """

    line: int
    column: int
    end_line: int
    end_column: int

    @classmethod
    def of(cls, node: yaml.Node) -> Mark:
        """The mark of a composed YAML node."""
        start, end = node.start_mark, node.end_mark
        return cls(start.line + 1, start.column + 1, end.line + 1, end.column + 1)


@dataclass(frozen=True)
class LocatedYaml:
    """A loaded YAML document and the location of every key and value in it.

    Attributes:
        data: The document as plain Python values (dicts, lists, scalars).
        filename: The file name as the user gave it, or ``None`` for in-memory text.
        values: Key path -> where the value at that path starts (``()`` is the whole document).
        keys: Key path -> where the mapping key ending that path starts (mappings only).
        duplicates: The repeated mapping keys, located (only when loaded with
            ``defer_duplicates=True``; otherwise they are raised at once). :func:`validate_located`
            reports them with the validation errors.
    """

    data: Any
    filename: str | None
    values: Mapping[KeyPath, Mark] = field(default_factory=dict)
    keys: Mapping[KeyPath, Mark] = field(default_factory=dict)
    duplicates: tuple[Diagnostic, ...] = ()

    def locate(self, path: Sequence[str | int], *, at_key: bool = False) -> tuple[int, int]:
        """Line and column (1-based) for a key path.

        Args:
            path: The key path, e.g. ``("transitions", 2, "in")``.
            at_key: Point at the key itself rather than at its value (used for unknown keys).

        Returns:
            The position of the path, or of its longest prefix present in the document when the
            path does not exist (a missing key points at the mapping that should hold it).
        """
        full = self._resolve(tuple(path))
        if at_key and full in self.keys:
            mark = self.keys[full]
            return mark.line, mark.column
        for n in range(len(full), -1, -1):
            prefix = full[:n]
            if n < len(full) and prefix in self.keys:
                # A missing child: point at the key of the mapping that should contain it.
                mark = self.keys[prefix]
                return mark.line, mark.column
            if prefix in self.values:
                mark = self.values[prefix]
                return mark.line, mark.column
        return 1, 1

    def _resolve(self, path: KeyPath) -> KeyPath:
        """Replace a text component that meets a list by the index of the equal item.

        Semantic checks name list items by value (``("transitions", 0, "in", "P7")`` for
        ``in: [P2, P7]``); this turns that into ``("transitions", 0, "in", 1)``.
        """
        out: list[str | int] = []
        cursor: Any = self.data
        for part in path:
            if isinstance(cursor, list) and isinstance(part, str) and part in cursor:
                part = cursor.index(part)
            out.append(part)
            cursor = _child(cursor, part)[1]
        return tuple(out)

    def located(self, diagnostic: Diagnostic, *, at_key: bool = False) -> Diagnostic:
        """The diagnostic with this document's file name, and line/column from its key path.

        A diagnostic that already has a line keeps it.
        """
        if diagnostic.line is not None:
            return diagnostic if diagnostic.file else replace(diagnostic, file=self.filename)
        line, column = self.locate(diagnostic.path, at_key=at_key)
        return replace(diagnostic, file=diagnostic.file or self.filename, line=line, column=column)


# --------------------------------------------------------------------------- loading


def _read_source(
    source: str | Path, filename: str | None, error_cls: type[InputFileError]
) -> tuple[str, str | None]:
    if isinstance(source, Path):
        name = filename if filename is not None else str(source)
        try:
            raw = source.read_bytes()
        except FileNotFoundError:
            raise error_cls.single(
                "file not found", file=name, hint="check the path and the current folder"
            ) from None
        except IsADirectoryError:
            raise error_cls.single(
                "is a folder, not a file", file=name, hint="give the path of a YAML file"
            ) from None
        except OSError as exc:
            raise error_cls.single(f"cannot read the file: {exc.strerror}", file=name) from None
        try:
            return raw.decode("utf-8-sig"), name
        except UnicodeDecodeError as exc:
            raise error_cls.single(
                f"not UTF-8 text (byte {exc.start} cannot be decoded)",
                file=name,
                hint="save the file as UTF-8",
            ) from None
    return source, filename


def _syntax_hint(problem: str) -> str:
    if "\\t" in problem or "tab" in problem:
        return "YAML indentation must use spaces, not tabs"
    if "mapping values are not allowed" in problem:
        return "a value containing ': ' needs quotes, or the indentation of this line is off"
    if "expected <block end>" in problem or "did not find expected" in problem:
        return "check the indentation and that brackets and quotes are closed"
    if "nesting depth" in problem:
        return "smartloc files need only a few levels; check the brackets"
    if "found undefined alias" in problem:
        return "define the anchor (&name) before using the alias (*name)"
    if "expected a single document" in problem:
        return "keep one document per file (remove the extra '---')"
    if "could not determine a constructor" in problem:
        return "custom tags (!!python/..., !tag) are not allowed; write plain YAML values"
    return "check the indentation and quoting near this position"


def _syntax_diagnostic(exc: yaml.YAMLError, filename: str | None) -> Diagnostic:
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        message = f"YAML syntax error: {problem}"
        if exc.context and exc.problem and exc.context_mark is not None:
            message += f" ({exc.context} at line {exc.context_mark.line + 1})"
        return Diagnostic(
            message=message,
            file=filename,
            line=mark.line + 1 if mark is not None else None,
            column=mark.column + 1 if mark is not None else None,
            hint=_syntax_hint(f"{problem} {exc.context or ''}"),
        )
    return Diagnostic(message=f"YAML syntax error: {exc}", file=filename)


#: Deepest nesting accepted by default (smartloc files need a handful of levels) [G].
MAX_DEPTH = 100

#: Most values a document may expand to through aliases by default (refuses "billion laughs"
#: files) [G].
MAX_EXPANDED_NODES = 1_000_000


class _TooComplexError(Exception):
    """The document is too deep or expands too much through aliases (holds the diagnostic)."""

    def __init__(self, diagnostic: Diagnostic) -> None:
        super().__init__(diagnostic.message)
        self.diagnostic = diagnostic


def _expanded_size(node: yaml.Node, memo: dict[int, int]) -> int:
    """Number of nodes of the document with every alias expanded (memoised per node)."""
    known = memo.get(id(node))
    if known is not None:
        return known
    size = 1
    if isinstance(node, yaml.SequenceNode):
        size += sum(_expanded_size(item, memo) for item in node.value)
    elif isinstance(node, yaml.MappingNode):
        size += sum(_expanded_size(k, memo) + _expanded_size(v, memo) for k, v in node.value)
    memo[id(node)] = size
    return size


class _Walker:
    """Records the marks of a composed node tree and finds duplicate keys."""

    def __init__(
        self, loader: yaml.SafeLoader, filename: str | None, limits: tuple[int, int]
    ) -> None:
        self.loader = loader
        self.max_depth = limits[0]
        self.filename = filename
        self.values: dict[KeyPath, Mark] = {}
        self.keys: dict[KeyPath, Mark] = {}
        self.problems: list[Diagnostic] = []
        self._seen: set[int] = set()

    def _key_of(self, node: yaml.Node, path: KeyPath) -> str | int | None:
        if not isinstance(node, yaml.ScalarNode):
            line, col = Mark.of(node).line, Mark.of(node).column
            self.problems.append(
                Diagnostic(
                    message="a mapping key must be a plain value, not a list or a mapping",
                    file=self.filename,
                    line=line,
                    column=col,
                    path=path,
                    hint="write keys as plain words, e.g. `name: value`",
                )
            )
            return None
        value = self.loader.construct_object(node)
        if isinstance(value, bool) or not isinstance(value, str | int):
            return str(node.value)
        return value

    def walk(self, node: yaml.Node, path: KeyPath) -> None:
        self.values[path] = Mark.of(node)
        if id(node) in self._seen:  # an alias: already walked where the anchor was defined
            return
        self._seen.add(id(node))
        if len(path) > self.max_depth:
            mark = Mark.of(node)
            raise _TooComplexError(
                Diagnostic(
                    message=f"the document is nested more than {self.max_depth} levels deep",
                    file=self.filename,
                    line=mark.line,
                    column=mark.column,
                    path=(*path[:8], "..."),
                    hint="smartloc files need only a few levels; check the brackets",
                )
            )
        if isinstance(node, yaml.SequenceNode):
            for index, item in enumerate(node.value):
                self.walk(item, (*path, index))
        elif isinstance(node, yaml.MappingNode):
            first: dict[str | int, Mark] = {}
            for key_node, value_node in node.value:
                if key_node.tag == _MERGE_TAG:
                    continue
                key = self._key_of(key_node, path)
                if key is None:
                    continue
                key_mark = Mark.of(key_node)
                if key in first:
                    self.problems.append(
                        Diagnostic(
                            message=f"duplicate key {key!r} (first given at line"
                            f" {first[key].line})",
                            file=self.filename,
                            line=key_mark.line,
                            column=key_mark.column,
                            path=(*path, key),
                            hint="remove one of them; YAML would silently keep only the last",
                        )
                    )
                    continue
                first[key] = key_mark
                self.keys[(*path, key)] = key_mark
                self.walk(value_node, (*path, key))


#: libyaml's safe loader (same safe constructor, about 10x faster) when PyYAML was built with
#: it; ``None`` otherwise. Never the full or unsafe loaders.
_FAST_LOADER: type[yaml.SafeLoader] | None = getattr(yaml, "CSafeLoader", None)


def _compose(
    text: str, name: str | None, loader_cls: type[yaml.SafeLoader], limits: tuple[int, int]
) -> tuple[yaml.Node, _Walker, Any] | None:
    """Compose, walk and construct the single document (``None`` when there is none).

    Raises:
        yaml.YAMLError: The text is not valid YAML for this loader.
    """
    loader = loader_cls(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        walker = _Walker(loader, name, limits)
        walker.walk(node, ())
        if _expanded_size(node, {}) > limits[1]:
            mark = Mark.of(node)
            raise _TooComplexError(
                Diagnostic(
                    message=f"the document expands to more than {limits[1]:,} values"
                    " through aliases",
                    file=name,
                    line=mark.line,
                    column=mark.column,
                    hint="use fewer nested aliases (*name); smartloc files are small",
                )
            )
        return node, walker, loader.construct_document(node)
    finally:
        loader.dispose()


def load_yaml(
    source: str | Path,
    *,
    filename: str | None = None,
    error_cls: type[InputFileError] = ConfigError,
    top_level_hint: str = "write `key: value` lines at the top level",
    defer_duplicates: bool = False,
    max_depth: int = MAX_DEPTH,
    max_expanded_nodes: int = MAX_EXPANDED_NODES,
) -> LocatedYaml:
    """Load one YAML document safely, with the location of every key and value.

    Args:
        source: A :class:`~pathlib.Path` to read, or the YAML text itself (a ``str``).
        filename: The name to show in messages (defaults to the path; ``None`` for text).
        error_cls: The :class:`~smartloc.errors.InputFileError` subclass to raise.
        top_level_hint: The hint shown when the file is empty or not a mapping.
        defer_duplicates: Do not raise for repeated keys; record them in
            :attr:`LocatedYaml.duplicates` (the data keeps the last value, as YAML does) so
            they are reported together with the validation errors.
        max_depth: Deepest nesting accepted (levels) [G].
        max_expanded_nodes: Most values the document may expand to through aliases [G].

    Returns:
        The document with its marks. The top level is always a mapping.

    Raises:
        InputFileError: (as ``error_cls``) the file is missing or unreadable, is not valid YAML
            (located at the parser's problem), is empty, is not a mapping at the top level, or
            repeats a key in a mapping. All duplicate keys are reported together.
    """
    text, name = _read_source(source, filename, error_cls)
    limits = (max_depth, max_expanded_nodes)
    try:
        composed = _compose(text, name, _FAST_LOADER or yaml.SafeLoader, limits)
    except _TooComplexError as exc:
        raise error_cls([exc.diagnostic]) from None
    except (yaml.YAMLError, RecursionError) as first:
        # Parse again with the pure-Python loader: its messages are the ones documented and
        # tested, whether or not libyaml is installed (and it may accept what libyaml refuses).
        try:
            composed = _compose(text, name, yaml.SafeLoader, limits)
        except yaml.YAMLError as exc:
            raise error_cls([_syntax_diagnostic(exc, name)]) from None
        except _TooComplexError as exc:
            raise error_cls([exc.diagnostic]) from None
        except RecursionError:  # the pure loader recurses once per nesting level
            if isinstance(first, yaml.YAMLError):
                raise error_cls([_syntax_diagnostic(first, name)]) from None
            raise error_cls.single(
                "the document is nested too deeply to be read",
                file=name,
                line=1,
                column=1,
                hint="smartloc files need only a few levels; check the brackets",
            ) from None
    if composed is None:
        raise error_cls.single(
            "the file is empty", file=name, line=1, column=1, hint=top_level_hint
        )
    node, walker, data = composed
    if walker.problems and not defer_duplicates:
        raise error_cls(walker.problems)
    if data is None:
        raise error_cls.single(
            "the file is empty", file=name, line=1, column=1, hint=top_level_hint
        )
    if not isinstance(data, dict):
        mark = Mark.of(node)
        hint = top_level_hint
        if isinstance(source, str) and isinstance(data, str) and data.endswith((".yaml", ".yml")):
            hint = (
                "this looks like a file name: pass a pathlib.Path to read a file (a str is"
                " YAML text)"
            )
        raise error_cls.single(
            f"the top level must be a mapping of keys, got {describe_value(data)}",
            file=name,
            line=mark.line,
            column=mark.column,
            hint=hint,
        )
    return LocatedYaml(
        data=data,
        filename=name,
        values=walker.values,
        keys=walker.keys,
        duplicates=tuple(walker.problems),
    )


# --------------------------------------------------------------------------- pydantic errors


def describe_value(value: Any) -> str:
    """A short, YAML-flavoured description of a value for messages (``'two'``, ``a list``)."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        shown = value if len(value) <= 40 else value[:37] + "..."
        return repr(shown)
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    return type(value).__name__


_TYPE_WORDS: dict[str, str] = {
    "int_type": "an integer",
    "int_parsing": "an integer",
    "int_from_float": "a whole number",
    "float_type": "a number",
    "float_parsing": "a number",
    "string_type": "a text string",
    "bool_type": "true or false",
    "bool_parsing": "true or false",
    "dict_type": "a mapping (`key: value` lines)",
    "mapping_type": "a mapping (`key: value` lines)",
    "list_type": "a list (`- item` lines or `[a, b]`)",
    "tuple_type": "a list (`- item` lines or `[a, b]`)",
    "model_type": "a mapping (`key: value` lines)",
    "model_attributes_type": "a mapping (`key: value` lines)",
    "none_required": "nothing (null)",
    "dataclass_type": "a mapping (`key: value` lines)",
}

_TYPE_HINTS: dict[str, str] = {
    "int_type": "write a whole number without quotes, e.g. 2",
    "int_parsing": "write a whole number without quotes, e.g. 2",
    "int_from_float": "write a whole number without a fraction, e.g. 2",
    "float_type": "write a number without quotes, e.g. 0.5",
    "float_parsing": "write a number without quotes, e.g. 0.5",
    "string_type": "put the value in quotes to make it text",
    "bool_type": "write true or false",
    "bool_parsing": "write true or false",
}


def _unwrap(annotation: Any) -> list[Any]:
    """The model classes and containers an annotation may hold, without Optional/Annotated."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        out: list[Any] = []
        for arg in typing.get_args(annotation):
            if arg is not type(None):
                out.extend(_unwrap(arg))
        return out
    return [annotation]


def _model_at(model_cls: type[BaseModel], path: KeyPath) -> type[BaseModel] | None:
    """The pydantic model that validates the mapping at ``path`` (``None`` if there is none)."""
    current: Any = model_cls
    for part in path:
        candidates = _unwrap(current)
        nxt: Any = None
        for cand in candidates:
            origin = typing.get_origin(cand)
            args = typing.get_args(cand)
            if isinstance(cand, type) and issubclass(cand, BaseModel) and isinstance(part, str):
                for name, info in cand.model_fields.items():
                    if part in (name, info.alias):
                        nxt = info.annotation
                        break
            elif origin in (tuple, list, Sequence) and isinstance(part, int) and args:
                nxt = args[0]
            elif origin in (dict, Mapping) and len(args) == 2:
                nxt = args[1]
            if nxt is not None:
                break
        if nxt is None:
            return None
        current = nxt
    for cand in _unwrap(current):
        if isinstance(cand, type) and issubclass(cand, BaseModel):
            return cand
    return None


def _allowed_keys(model: type[BaseModel]) -> list[str]:
    return [info.alias or name for name, info in model.model_fields.items()]


def _child(cursor: Any, part: str | int) -> tuple[bool, Any]:
    """``(True, value)`` when ``part`` is a key or index of ``cursor``, else ``(False, None)``."""
    if isinstance(cursor, Mapping) and part in cursor:
        return True, cursor[part]
    if isinstance(cursor, list) and isinstance(part, int) and 0 <= part < len(cursor):
        return True, cursor[part]
    return False, None


def _data_path(data: Any, loc: Sequence[str | int], error_type: str) -> tuple[KeyPath, bool]:
    """Map a pydantic ``loc`` to a key path of the document.

    Pydantic adds components that are not keys of the document (union member names such as
    ``int`` or ``dict[str,any]``, ``[key]`` for dict-key errors, validator names). They are
    dropped. Returns the path and whether anything was dropped.
    """
    path: list[str | int] = []
    cursor = data
    dropped = False
    for i, part in enumerate(loc):
        found, child = _child(cursor, part)
        if found:
            path.append(part)
            cursor = child
        elif error_type == "missing" and i == len(loc) - 1 and isinstance(cursor, Mapping):
            path.append(part)
        else:
            # a union member, a tag, a validator: not a key; the next part may be one of the
            # same mapping again (walls[1] -> the 'circle' member -> radius)
            dropped = True
    return tuple(path), dropped


def _at_discriminator(data: Any, path: KeyPath, err: ErrorDetails) -> KeyPath:
    """The path of the tag key (``kind``) of a tagged union's item, when the item has it."""
    key = str((err.get("ctx") or {}).get("discriminator", "")).strip("'\"")
    cursor: Any = data
    for part in path:
        found, cursor = _child(cursor, part)
        if not found:
            return path
    return (*path, key) if isinstance(cursor, Mapping) and key in cursor else path


def _plain_message(
    err: ErrorDetails, model_cls: type[BaseModel], path: KeyPath
) -> tuple[str, str, bool]:
    """Message, hint and whether it is about the key (not the value) for one pydantic error."""
    kind = err["type"]
    value = err.get("input")
    ctx: dict[str, Any] = dict(err.get("ctx") or {})
    got = describe_value(value)
    if kind == "extra_forbidden":
        key = path[-1] if path else "?"
        parent = _model_at(model_cls, path[:-1])
        hint = ""
        if parent is not None:
            allowed = _allowed_keys(parent)
            close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
            hint = (
                (f"did you mean {close[0]!r}? " if close else "")
                + "allowed keys: "
                + (", ".join(allowed))
            )
        return f"unknown key {key!r}", hint, True
    loc = err.get("loc", ())
    if kind == "missing" and loc and isinstance(loc[-1], int) and isinstance(value, list):
        # A fixed-length list with too few items ([x, y] for x, y, yaw): not a missing key.
        return (
            f"expected at least {loc[-1] + 1} items, got {len(value)}",
            _field_hint(model_cls, path),
            False,
        )
    if kind == "missing":
        key = path[-1] if path else "?"
        parent = _model_at(model_cls, path[:-1])
        hint = f"add `{key}: ...`"
        if parent is not None:
            for name, info in parent.model_fields.items():
                if key not in (name, info.alias):
                    continue
                choices = typing.get_args(info.annotation)
                if typing.get_origin(info.annotation) is typing.Literal and len(choices) == 1:
                    hint = f"add `{key}: {choices[0]}`"
                elif info.description:
                    what = info.description.rstrip(".")
                    hint += f" — {what}"
        return f"required key {key!r} is missing", hint, False
    if kind in _TYPE_WORDS:
        return f"expected {_TYPE_WORDS[kind]}, got {got}", _TYPE_HINTS.get(kind, ""), False
    if kind == "union_tag_invalid":
        tags = re.findall(r"'([^']*)'", str(ctx.get("expected_tags", "")))
        tag = ctx.get("tag")
        close = difflib.get_close_matches(str(tag), tags, n=1, cutoff=0.6)
        return (
            f"expected one of {', '.join(repr(t) for t in tags) or 'the known kinds'}, got {tag!r}",
            f"did you mean {close[0]!r}?" if close else "",
            False,
        )
    if kind in ("literal_error", "enum"):
        expected = str(ctx.get("expected", "one of the allowed values"))
        hint = ""
        if isinstance(value, str):
            allowed = re.findall(r"'([^']*)'", expected)
            close = difflib.get_close_matches(value, allowed, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}?" if close else ""
        return f"expected {expected}, got {got}", hint, False
    if kind in ("too_long", "too_short") and "actual_length" in ctx:
        bound = ctx.get("max_length" if kind == "too_long" else "min_length")
        side = "most" if kind == "too_long" else "least"
        actual = len(value) if isinstance(value, list | tuple) else ctx["actual_length"]
        message = f"expected at {side} {bound} items, got {actual}"
        return message, _field_hint(model_cls, path), False
    if kind == "string_too_short":
        return "must not be empty", "write at least one character", False
    if kind == "string_too_long":
        return f"is too long (at most {ctx.get('max_length')} characters)", "", False
    if kind in ("greater_than_equal", "greater_than", "less_than_equal", "less_than"):
        sign = {
            "greater_than_equal": ">=",
            "greater_than": ">",
            "less_than_equal": "<=",
            "less_than": "<",
        }[kind]
        bound = next(iter(ctx.values()), "?")
        return f"must be {sign} {bound}, got {got}", "", False
    if kind == "value_error":
        text = str(ctx.get("error", err["msg"]))
        return _split_hint(text)
    message = err["msg"]
    if message.startswith("Value error, "):
        message = message[len("Value error, ") :]
    msg, hint, _ = _split_hint(message)
    return msg, hint, False


def _field_hint(model_cls: type[BaseModel], path: KeyPath) -> str:
    """The description of the field at ``path`` (its units, its items), or ``""``."""
    parent = _model_at(model_cls, path[:-1]) if path else None
    if parent is None:
        return ""
    for name, info in parent.model_fields.items():
        if path[-1] in (name, info.alias) and info.description:
            return str(info.description).rstrip(".")
    return ""


def _split_hint(text: str) -> tuple[str, str, bool]:
    """Split ``"what is wrong; how to fix it"`` into message and hint."""
    what, sep, fix = text.partition("; ")
    return (what, fix, False) if sep else (text, "", False)


def _too_short_only_after_item_errors(err: ErrorDetails) -> bool:
    """A ``too_short`` that pydantic adds when items of a long-enough tuple failed.

    A variadic tuple with ``min_length`` counts only the items that validated, so one bad
    row of a one-row list also gave "expected at least 1 items, got 0". The item's own error
    says what is wrong.
    """
    if err["type"] != "too_short":
        return False
    value = err.get("input")
    bound = (err.get("ctx") or {}).get("min_length")
    return isinstance(value, list | tuple) and isinstance(bound, int) and len(value) >= bound


def validation_diagnostics(
    exc: ValidationError, doc: LocatedYaml, model_cls: type[BaseModel]
) -> list[Diagnostic]:
    """Every error of a pydantic validation as a located, plain-words diagnostic.

    Errors pydantic gives once per member of a union (``str | int | ...``) at the same place
    are merged into one diagnostic listing what is accepted.
    """
    grouped: dict[KeyPath, list[tuple[str, str, bool, bool]]] = {}
    for err in exc.errors(include_url=False):
        if _too_short_only_after_item_errors(err):
            continue
        loc = list(err["loc"])
        suffix = (err.get("ctx") or {}).get("loc_suffix")
        if isinstance(suffix, tuple | list):
            loc.extend(suffix)
        path, dropped = _data_path(doc.data, loc, err["type"])
        if err["type"] == "union_tag_invalid":
            path = _at_discriminator(doc.data, path, err)
        message, hint, at_key = _plain_message(err, model_cls, path)
        grouped.setdefault(path, []).append((message, hint, at_key, dropped))
    out: list[Diagnostic] = []
    for path, items in grouped.items():
        if len(items) > 1 and all(d for *_, d in items):
            expected = [m.partition(", got ")[0].removeprefix("expected ") for m, *_ in items]
            got = items[0][0].partition(", got ")[2]
            unique = [e.partition(" (")[0] for e in dict.fromkeys(expected)]
            if got and all(m.startswith("expected ") for m, *_ in items):
                choices = ", ".join(unique[:-1]) + f", or {unique[-1]}"
                text = f"expected {choices}, got {got}"
                hint = "write one of the accepted kinds of value"
                out.append(doc.located(Diagnostic(message=text, path=path, hint=hint)))
                continue
        seen: set[str] = set()
        for message, hint, at_key, _ in items:
            if message in seen:
                continue
            seen.add(message)
            diag = Diagnostic(message=message, path=path, hint=hint)
            out.append(doc.located(diag, at_key=at_key))
    return out


def validate_located(
    model_cls: type[M],
    doc: LocatedYaml,
    *,
    error_cls: type[InputFileError] = ConfigError,
    checks: SemanticCheck[M] | None = None,
    context: dict[str, Any] | None = None,
) -> M:
    """Validate an already loaded document (see :func:`load_model`).

    The document's deferred duplicate keys are reported with the other problems, all sorted
    by position.
    """
    not_finite = [
        doc.located(
            Diagnostic(
                f"{value} is not a finite number",
                path=path,
                hint="write a finite number (smartloc files refuse .nan and .inf)",
            )
        )
        for path, value in _non_finite_floats(doc.data, ())
    ]
    if not_finite:
        raise error_cls(sort_diagnostics([*doc.duplicates, *not_finite]))
    try:
        instance = model_cls.model_validate(doc.data, context=context)
    except ValidationError as exc:
        found = [*doc.duplicates, *validation_diagnostics(exc, doc, model_cls)]
        raise error_cls(sort_diagnostics(found)) from None
    found = list(doc.duplicates)
    if checks is not None:
        found += [doc.located(d, at_key=True) for d in checks(instance)]
    if found:
        raise error_cls(sort_diagnostics(found))
    return instance


def _non_finite_floats(data: Any, path: KeyPath) -> Iterator[tuple[KeyPath, float]]:
    """Every NaN or infinite float in a loaded document, with its key path."""
    if isinstance(data, float) and not math.isfinite(data):
        yield path, data
    elif isinstance(data, dict):
        for key, value in data.items():
            yield from _non_finite_floats(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _non_finite_floats(value, (*path, index))


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics in file order (line, column), exact repeats removed, order kept on ties."""
    seen: set[tuple[Any, ...]] = set()
    unique: list[Diagnostic] = []
    for d in diagnostics:
        key = (d.file, d.line, d.column, d.path, d.message)
        if key not in seen:
            seen.add(key)
            unique.append(d)
    return sorted(unique, key=lambda d: (d.line or 0, d.column or 0))


def load_model(
    model_cls: type[M],
    path_or_text: str | Path,
    *,
    filename: str | None = None,
    error_cls: type[InputFileError] = ConfigError,
    checks: SemanticCheck[M] | None = None,
    context: dict[str, Any] | None = None,
) -> M:
    """Load a YAML file or text and validate it with a pydantic model.

    Args:
        model_cls: The pydantic model of the whole document (``extra="forbid"`` recommended).
        path_or_text: A :class:`~pathlib.Path` to read, or the YAML text (a ``str``).
        filename: The name shown in messages (defaults to the path).
        error_cls: The :class:`~smartloc.errors.InputFileError` subclass to raise.
        checks: Optional semantic checks on the validated instance; they return diagnostics
            with key paths (and no line), which are located in the file like pydantic's
            (at the key that ends the path; a text component meeting a list names the list
            item equal to it).
            Any diagnostic returned fails the load.
        context: Passed to pydantic validators as the validation context.

    Returns:
        The validated model instance.

    Raises:
        InputFileError: (as ``error_cls``) holding every problem found, each with file, line,
            column, key path, message and hint.

    Example:
        >>> from pydantic import BaseModel, ConfigDict
        >>> class Robot(BaseModel):
        ...     model_config = ConfigDict(extra="forbid")
        ...     wheels: int
        >>> load_model(Robot, "wheels: 4\\n").wheels
        4
    """
    doc = load_yaml(path_or_text, filename=filename, error_cls=error_cls, defer_duplicates=True)
    return validate_located(model_cls, doc, error_cls=error_cls, checks=checks, context=context)
