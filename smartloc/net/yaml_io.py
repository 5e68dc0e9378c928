"""Net files in YAML: read with every problem located, write readable files.

Reading reports **every** problem at once: YAML syntax, duplicate keys, pydantic errors (types,
unknown keys with a did-you-mean, missing keys) and the semantic checks of
:func:`smartloc.net.validate.check_net`, each with file, line, column, key path and a hint.
When some elements are invalid, the semantic checks still run on the valid ones (ignoring arcs
to places that exist but are themselves invalid), so one pass shows the whole picture.

Writing keeps file order, writes weight-1 arcs as lists (``in: [P2]``) and others as mappings
(``in: {P2: 2}``), leaves out default values and starts with a ``yaml-language-server`` header
pointing at the JSON Schema, so editors autocomplete and check the file.
"""

from __future__ import annotations

import math
import re
import textwrap
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml
from pydantic import TypeAdapter, ValidationError

from smartloc.errors import Diagnostic, NetFileError
from smartloc.filekinds import other_kind
from smartloc.net.model import ARC_KINDS, ActionValue, Net, Place, Property, Transition
from smartloc.net.validate import check_net
from smartloc.yamlfile import LocatedYaml, load_yaml, sort_diagnostics, validation_diagnostics

__all__ = ["SCHEMA_URL", "dump_net_yaml", "flow_text", "load_net_yaml", "parse_net_yaml"]

#: Where the header of written files points the editor for the JSON Schema: the committed
#: ``docs/net.schema.json``, relative to a net in the checkout's ``nets/`` folder.
SCHEMA_URL = "../docs/net.schema.json"

_TOP_LEVEL_HINT = (
    "a net file is a mapping starting with `format: 1`, then `places:` and `transitions:`"
)

#: Characters YAML reads as line breaks.
_LINE_BREAKS = ("\n", "\r", "\x85", "\u2028", "\u2029")

_ACTIONS = TypeAdapter(dict[str, dict[str, ActionValue]])


# --------------------------------------------------------------------------- reading


_ARC_KEYS = frozenset(key for _, key in ARC_KINDS)

#: Marks, among the ids of unusable elements, one whose id could not be read.
_ANONYMOUS = "\x00anonymous"


def _valid_items(
    raw: Any, model: type[Place] | type[Transition] | type[Property]
) -> tuple[list[Any], list[int], set[int], set[str]]:
    """Validate the items of a raw list one by one, repairing those that fail.

    An item that fails is retried without the keys its errors point at (its ``id`` is never
    dropped); when that works it is *repaired* and kept, so for instance its arcs can still be
    checked against the places.

    Returns:
        The valid or repaired items, their indices in the raw list, the indices of the repaired
        ones, and the ids of the items that could not be used at all (``_ANONYMOUS`` for an
        item without a readable id).
    """
    items: list[Any] = []
    indices: list[int] = []
    repaired: set[int] = set()
    bad_ids: set[str] = set()
    if not isinstance(raw, list):
        return items, indices, repaired, bad_ids
    for i, item in enumerate(raw):
        try:
            items.append(model.model_validate(item))
            indices.append(i)
            continue
        except ValidationError as exc:
            wrong = {e["loc"][0] for e in exc.errors() if e["loc"]}
        if isinstance(item, Mapping) and "id" not in wrong and "name" not in wrong:
            try:
                items.append(
                    model.model_validate({k: v for k, v in item.items() if k not in wrong})
                )
                indices.append(i)
                repaired.add(i)
                continue
            except ValidationError:
                pass
        if isinstance(item, Mapping) and isinstance(item.get("id"), str):
            bad_ids.add(item["id"])
        else:
            bad_ids.add(_ANONYMOUS)
    return items, indices, repaired, bad_ids


def _partial_checks(data: Mapping[str, Any], *, closure_checks: bool) -> list[Diagnostic]:
    """Semantic checks on the elements that are valid alone (when the whole net is not).

    On repaired elements only the checks that do not depend on what was dropped are kept:
    the id checks of places, and the arcs of transitions.
    """
    places, place_idx, place_fixed, bad_places = _valid_items(data.get("places"), Place)
    transitions, tr_idx, tr_fixed, _ = _valid_items(data.get("transitions"), Transition)
    props, prop_idx, _, _ = _valid_items(data.get("properties"), Property)
    try:
        actions = _ACTIONS.validate_python(data.get("actions") or {})
    except ValidationError:
        actions = {}
    net = Net(
        format=1,
        places=tuple(places),
        transitions=tuple(transitions),
        actions=actions,
        properties=tuple(props),
    )
    remap = {"places": place_idx, "transitions": tr_idx, "properties": prop_idx}
    raw_places = data.get("places")
    out: list[Diagnostic] = []
    for d in check_net(net, closure_checks=closure_checks):
        path = list(d.path)
        if path == ["places"] and raw_places:
            continue  # places exist, they are just invalid (reported already)
        ids_hidden = _ANONYMOUS in bad_places or not isinstance(raw_places, list | None)
        if "unknown place" in d.message and (ids_hidden or path[-1] in bad_places):
            continue  # the place may exist but is invalid (reported already)
        if len(path) >= 2 and isinstance(path[1], int) and str(path[0]) in remap:
            path[1] = remap[str(path[0])][path[1]]
            if path[0] == "places" and path[1] in place_fixed and path[2:] != ["id"]:
                continue
            arc_check = len(path) >= 4 and path[2] in _ARC_KEYS
            if path[0] == "transitions" and path[1] in tr_fixed and not arc_check:
                continue
        out.append(Diagnostic(message=d.message, path=tuple(path), hint=d.hint, element=d.element))
    return out


def _net_from_document(doc: LocatedYaml, *, closure_checks: bool) -> Net:
    try:
        net = Net.model_validate(doc.data)
    except ValidationError as exc:
        # a robot config, a scenario, ...: the first problem says so (line 1)
        wrong_kind = other_kind(doc.data, "behaviour net", file=doc.filename)
        found = [*doc.duplicates, *validation_diagnostics(exc, doc, Net)]
        if wrong_kind is not None:
            found.append(wrong_kind)
        found += [
            doc.located(d, at_key=True)
            for d in _partial_checks(doc.data, closure_checks=closure_checks)
        ]
        raise NetFileError(sort_diagnostics(_with_elements(found, doc.data))) from None
    problems = [*doc.duplicates]
    problems += [doc.located(d, at_key=True) for d in check_net(net, closure_checks=closure_checks)]
    if problems:
        raise NetFileError(sort_diagnostics(_with_elements(problems, doc.data)))
    return net


def _with_elements(diagnostics: list[Diagnostic], data: Any) -> list[Diagnostic]:
    """Fill in the element id (place/transition id, property name) from the raw data."""
    out: list[Diagnostic] = []
    for d in diagnostics:
        path = d.path
        element = d.element
        if element is None and len(path) >= 2 and isinstance(path[1], int):
            items = data.get(path[0]) if isinstance(data, Mapping) else None
            if isinstance(items, list) and 0 <= path[1] < len(items):
                item = items[path[1]]
                key = "name" if path[0] == "properties" else "id"
                if isinstance(item, Mapping) and isinstance(item.get(key), str):
                    element = item[key]
        elif element is None and len(path) >= 2 and path[0] == "actions":
            element = str(path[1])
        out.append(d if element == d.element else replace(d, element=element))
    return out


def parse_net_yaml(text: str, filename: str | None = None, *, closure_checks: bool = True) -> Net:
    """Parse and check a net from YAML text.

    Args:
        text: The YAML text.
        filename: The name used in messages (``None``: ``<input>``).
        closure_checks: See :func:`smartloc.net.validate.check_net`.

    Returns:
        The valid net (its ``name`` is what the file says, ``""`` when absent).

    Raises:
        NetFileError: Holding every problem found, each located, sorted by position.
    """
    doc = load_yaml(
        text,
        filename=filename,
        error_cls=NetFileError,
        top_level_hint=_TOP_LEVEL_HINT,
        defer_duplicates=True,
    )
    return _net_from_document(doc, closure_checks=closure_checks)


def load_net_yaml(path: str | Path, *, closure_checks: bool = True) -> Net:
    """Read and check a YAML net file; the name defaults to the file stem.

    Args:
        path: The file.
        closure_checks: See :func:`smartloc.net.validate.check_net`.

    Raises:
        NetFileError: The file is missing, unreadable or invalid (every problem, located).
    """
    path = Path(path)
    doc = load_yaml(
        path,
        filename=str(path),
        error_cls=NetFileError,
        top_level_hint=_TOP_LEVEL_HINT,
        defer_duplicates=True,
    )
    net = _net_from_document(doc, closure_checks=closure_checks)
    if not net.name:
        net = net.model_copy(update={"name": path.stem})
    return net


# --------------------------------------------------------------------------- writing


#: Text that is a plain scalar in block and flow context alike: starts with a letter or ``_``,
#: no indicator characters (``: # , [ ] { }``), no trailing space.
_PLAIN_WORDS = re.compile(r"[A-Za-z_](?:[A-Za-z0-9_.()/ -]*[A-Za-z0-9_.()/-])?")

_RESOLVER = yaml.resolver.Resolver()


def _reads_as_text(value: str) -> bool:
    """Whether YAML reads ``value`` unquoted as text (not ``null``, ``yes``, ``true``, ...)."""
    resolve: Any = _RESOLVER.resolve  # untyped in types-PyYAML
    tag = resolve(yaml.ScalarNode, value, (True, False))
    return bool(tag == "tag:yaml.org,2002:str")


def _scalar(value: Any) -> str:
    """One scalar on one line, safe in block and flow context.

    Plain or single-quoted when PyYAML chooses so; double-quoted with escapes for text holding
    a line break (PyYAML's single-quoted style does not read back a NEL or LS character).
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str) and _PLAIN_WORDS.fullmatch(value) and _reads_as_text(value):
        return value  # fast path: ids and labels that need no quotes anywhere
    if isinstance(value, str) and any(c in value for c in _LINE_BREAKS):
        text = yaml.safe_dump(value, default_style='"', width=math.inf, allow_unicode=True)
        return text.rstrip("\n")
    text = yaml.safe_dump([value], default_flow_style=True, width=math.inf, allow_unicode=True)
    return text.rstrip("\n")[1:-1]


#: Descriptions longer than this are folded over lines of at most this width (YAML ``>-``).
_FOLD_WIDTH = 96


def _description_lines(text: str) -> list[str]:
    """``description:`` on one line, or folded (``>-``) when long and it reads back exactly.

    A folded block joins its lines with single spaces, so it is used only when that gives the
    text back (no line breaks, double spaces or surrounding blanks); else one quoted line.
    """
    single = f"description: {_scalar(text)}"
    if len(single) <= _FOLD_WIDTH:
        return [single]
    body = textwrap.wrap(
        text, width=_FOLD_WIDTH - 2, break_long_words=False, break_on_hyphens=False
    )
    block = ["description: >-", *(f"  {line}" for line in body)]
    try:
        back = yaml.safe_load("\n".join(block))
    except yaml.YAMLError:  # pragma: no cover - a wrapped plain text always parses
        return [single]
    if not isinstance(back, dict) or back.get("description") != text:
        return [single]
    return block


def flow_text(value: Any) -> str:
    """A value as YAML on one line, collections in flow style (``{motion: random}``)."""
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{_scalar(k)}: {flow_text(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(flow_text(v) for v in value) + "]"
    return _scalar(value)


def _arcs(arcs: Mapping[str, int]) -> str:
    return flow_text(list(arcs)) if all(w == 1 for w in arcs.values()) else flow_text(dict(arcs))


def _item(lines: list[str], fields: Sequence[tuple[str, str]]) -> None:
    for n, (key, text) in enumerate(fields):
        lines.append(("  - " if n == 0 else "    ") + f"{key}: {text}")


def dump_net_yaml(net: Net, *, schema: str | None = SCHEMA_URL) -> str:
    """Write a net as readable YAML that :func:`parse_net_yaml` reads back to an equal net.

    Args:
        net: The net.
        schema: The JSON Schema URL of the editor header, or ``None`` for no header.

    Returns:
        The YAML text.
    """
    lines: list[str] = []
    if schema:
        lines.append(f"# yaml-language-server: $schema={schema}")
    lines.append("format: 1")
    if net.name:
        lines.append(f"name: {_scalar(net.name)}")
    if net.description:
        lines.extend(_description_lines(net.description))
    lines.append("places:" if net.places else "places: []")
    for p in net.places:
        fields = [("id", _scalar(p.id))]
        if p.label:
            fields.append(("label", _scalar(p.label)))
        if p.tokens:
            fields.append(("tokens", str(p.tokens)))
        if p.capacity is not None:
            fields.append(("capacity", str(p.capacity)))
        _item(lines, fields)
    lines.append("transitions:" if net.transitions else "transitions: []")
    for t in net.transitions:
        fields = [("id", _scalar(t.id))]
        if t.label:
            fields.append(("label", _scalar(t.label)))
        if t.event is not None:
            fields.append(("event", _scalar(t.event)))
        if t.priority:
            fields.append(("priority", str(t.priority)))
        for attr, key in ARC_KINDS:
            arcs: Mapping[str, int] = getattr(t, attr)
            if arcs:
                fields.append((key, _arcs(arcs)))
        _item(lines, fields)
    if net.actions:
        lines.append("actions:")
        for place, acts in net.actions.items():
            lines.append(f"  {_scalar(place)}: {flow_text(acts)}")
    if net.properties:
        lines.append("properties:")
        for prop in net.properties:
            fields = [("name", _scalar(prop.name)), ("formula", _scalar(prop.formula))]
            if prop.graph != "behaviour":
                fields.append(("graph", prop.graph))
            if not prop.expected:
                fields.append(("expected", "false"))
            if prop.description:
                fields.append(("description", _scalar(prop.description)))
            _item(lines, fields)
    return "\n".join(lines) + "\n"
