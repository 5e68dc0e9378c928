"""The smartloc extensions of PNML: ``<toolspecific tool="smartloc" version="1">`` blocks.

Standard P/T PNML has no events, priorities, read or inhibitor arcs, capacities, actions or
properties. smartloc keeps them in tool-specific blocks, which every PNML tool must accept and may
ignore, so other tools still open the plain P/T net. The shape (documented in ``docs/pnml.md``)::

    <net ...>
      <toolspecific tool="smartloc" version="1">
        <description>free text</description>
        <property name="safe" graph="plain" expected="true">
          <formula>safe</formula>
          <description>why it matters</description>
        </property>
      </toolspecific>
      <page ...>
        <place id="P3">
          <toolspecific tool="smartloc" version="1">
            <capacity>1</capacity>
            <action name="motion">"random"</action>
          </toolspecific>
        </place>
        <transition id="t2">
          <toolspecific tool="smartloc" version="1">
            <event>LocSucc</event>
            <priority>2</priority>
            <read place="P9" weight="1"/>
            <inhibit place="P12" weight="1"/>
          </toolspecific>
        </transition>

Action options are JSON values (``"random"``, ``0.5``, ``{"speed": 0.3}``), read with
:func:`json.loads` (never ``eval``). Read and inhibitor arcs live only in the transition's block:
they have no standard P/T equivalent, and writing them as plain ``<arc>`` elements would give other
tools a different net.
"""

from __future__ import annotations

import difflib
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from smartloc.errors import Diagnostic
from smartloc.net.model import ActionValue, Net, Place, Property, Transition
from smartloc.net.pnml.xmltree import XmlNode

__all__ = [
    "EXTENSION_VERSION",
    "TOOL",
    "NetExtension",
    "PlaceExtension",
    "TransitionExtension",
    "net_extension_lines",
    "parse_net_extension",
    "parse_place_extension",
    "parse_transition_extension",
    "place_extension_lines",
    "transition_extension_lines",
    "xml_attr",
    "xml_text",
]

#: The ``tool`` attribute of smartloc's tool-specific blocks.
TOOL = "smartloc"
#: The ``version`` attribute this smartloc reads and writes.
EXTENSION_VERSION = "1"

_NET_CHILDREN = ("description", "property", "action")
_PLACE_CHILDREN = ("capacity", "action")
_TRANSITION_CHILDREN = ("event", "priority", "read", "inhibit")


_XML_ILLEGAL = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def xml_text(value: str) -> str:
    """Escape character data so it reads back exactly (``&``, ``<``, ``>``, carriage returns).

    Raises:
        ValueError: The text holds a character XML 1.0 cannot represent (e.g. U+0001).
    """
    bad = _XML_ILLEGAL.search(value)
    if bad is not None:
        raise ValueError(
            f"the text {value!r} holds the character U+{ord(bad.group()):04X}, which XML 1.0"
            " cannot represent; remove it"
        )
    return (
        value.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace("\r", "&#13;")
    )


def xml_attr(value: str) -> str:
    """A double-quoted attribute value that reads back exactly (white space kept)."""
    escaped = xml_text(value).replace('"', "&quot;").replace("\n", "&#10;").replace("\t", "&#9;")
    return f'"{escaped}"'


@dataclass
class NetExtension:
    """What a net-level smartloc block holds."""

    description: str = ""
    properties: list[Property] = field(default_factory=list)
    #: Actions on places that are not in the file (kept so nothing is lost; the checks flag them).
    actions: dict[str, dict[str, ActionValue]] = field(default_factory=dict)


@dataclass
class PlaceExtension:
    """What a place-level smartloc block holds."""

    capacity: int | None = None
    actions: dict[str, ActionValue] = field(default_factory=dict)


@dataclass
class TransitionExtension:
    """What a transition-level smartloc block holds."""

    event: str | None = None
    priority: int = 0
    read: dict[str, int] = field(default_factory=dict)
    inhibit: dict[str, int] = field(default_factory=dict)


class _BlockReader:
    """Shared checks for one smartloc block: version, allowed children, located diagnostics."""

    def __init__(
        self, block: XmlNode, kind: str, element_id: str, allowed: tuple[str, ...], filename: str
    ) -> None:
        self.block = block
        self.element_id = element_id
        self.owner = f"{kind} {element_id!r}"
        owner = self.owner
        self.filename = filename
        self.problems: list[Diagnostic] = []
        version = block.attrib.get("version", "")
        if version != EXTENSION_VERSION:
            self.error(
                block,
                f"smartloc block of {owner} has version {version!r}; this smartloc reads"
                f" version {EXTENSION_VERSION!r}",
                'upgrade smartloc, or write version="1"',
            )
            self.children: list[XmlNode] = []
            return
        self.children = []
        for child in block.children:
            if child.tag in allowed:
                self.children.append(child)
                continue
            close = difflib.get_close_matches(child.tag, allowed, n=1)
            hint = f"did you mean <{close[0]}>? " if close else ""
            self.error(
                child,
                f"unknown element <{child.tag}> in the smartloc block of {owner}",
                hint + "allowed: " + ", ".join(f"<{a}>" for a in allowed),
            )

    def error(self, node: XmlNode, message: str, hint: str = "") -> None:
        self.problems.append(
            Diagnostic(
                message,
                file=self.filename,
                line=node.line,
                column=node.column,
                hint=hint,
                element=self.element_id,
            )
        )

    def integer(self, node: XmlNode, raw: str, what: str, minimum: int | None) -> int | None:
        text = raw.strip()
        try:
            value = int(text)
        except ValueError:
            self.error(node, f"{what} of {self.owner} is not a whole number: {text!r}")
            return None
        if minimum is not None and value < minimum:
            self.error(node, f"{what} of {self.owner} is {value}; it must be at least {minimum}")
            return None
        return value

    def required(self, node: XmlNode, name: str) -> str | None:
        value = node.attrib.get(name)
        if value is None or not value.strip():
            self.error(
                node,
                f"<{node.tag}> in the smartloc block of {self.owner} has no {name!r} attribute",
            )
            return None
        return value

    def action(self, node: XmlNode) -> tuple[str, ActionValue] | None:
        name = self.required(node, "name")
        if name is None:
            return None
        try:
            value: Any = json.loads(node.text)
        except json.JSONDecodeError as exc:
            self.error(
                node,
                f"action {name!r} of {self.owner} is not a JSON value: {exc.msg}",
                'write the option as JSON, e.g. "random" (with quotes), 0.5, true or {"k": 1}',
            )
            return None
        if isinstance(value, list):
            self.error(node, f"action {name!r} of {self.owner} is a list; use a JSON object")
            return None
        return name, value

    def arc(self, node: XmlNode, arcs: dict[str, int]) -> None:
        place = self.required(node, "place")
        if place is None:
            return
        weight = self.integer(node, node.attrib.get("weight", "1"), f"{node.tag} weight", 1)
        if weight is None:
            return
        if place in arcs:
            self.error(node, f"{node.tag} arc from {place!r} appears twice in {self.owner}")
            return
        arcs[place] = weight


def parse_net_extension(
    block: XmlNode, net_id: str, filename: str
) -> tuple[NetExtension, list[Diagnostic]]:
    """Read the net-level smartloc block (description, properties, orphan actions)."""
    reader = _BlockReader(block, "net", net_id, _NET_CHILDREN, filename)
    out = NetExtension()
    seen_description = False
    for child in reader.children:
        if child.tag == "description":
            if seen_description:
                reader.error(child, "the smartloc block of the net has two <description>s")
            seen_description = True
            out.description = child.text
        elif child.tag == "property":
            prop = _read_property(reader, child)
            if prop is not None:
                out.properties.append(prop)
        else:
            place = reader.required(child, "place")
            action = reader.action(child)
            if place is not None and action is not None:
                out.actions.setdefault(place, {})[action[0]] = action[1]
    return out, reader.problems


def _read_property(reader: _BlockReader, node: XmlNode) -> Property | None:
    name = reader.required(node, "name")
    graph = node.attrib.get("graph", "behaviour")
    expected_raw = node.attrib.get("expected", "true").strip().lower()
    formula_node = node.find("formula")
    description_node = node.find("description")
    ok = name is not None
    if graph not in ("plain", "behaviour"):
        reader.error(node, f"property {name!r} has graph {graph!r}", "use plain or behaviour")
        ok = False
    if expected_raw not in ("true", "false"):
        reader.error(node, f"property {name!r} has expected={expected_raw!r}", "true or false")
        ok = False
    if formula_node is None or not formula_node.text.strip():
        reader.error(node, f"property {name!r} has no <formula>", "add <formula>safe</formula>")
        ok = False
    for child in node.children:
        if child.tag not in ("formula", "description"):
            reader.error(child, f"unknown element <{child.tag}> in property {name!r}")
            ok = False
    if not ok or name is None or formula_node is None:
        return None
    return Property(
        name=name,
        formula=formula_node.text.strip(),
        graph="plain" if graph == "plain" else "behaviour",
        expected=expected_raw == "true",
        description=description_node.text if description_node is not None else "",
    )


def parse_place_extension(
    block: XmlNode, place_id: str, filename: str
) -> tuple[PlaceExtension, list[Diagnostic]]:
    """Read a place's smartloc block (capacity, actions)."""
    reader = _BlockReader(block, "place", place_id, _PLACE_CHILDREN, filename)
    out = PlaceExtension()
    for child in reader.children:
        if child.tag == "capacity":
            out.capacity = reader.integer(child, child.text, "capacity", 1)
        else:
            action = reader.action(child)
            if action is not None:
                out.actions[action[0]] = action[1]
    return out, reader.problems


def parse_transition_extension(
    block: XmlNode, transition_id: str, filename: str
) -> tuple[TransitionExtension, list[Diagnostic]]:
    """Read a transition's smartloc block (event, priority, read and inhibitor arcs)."""
    reader = _BlockReader(block, "transition", transition_id, _TRANSITION_CHILDREN, filename)
    out = TransitionExtension()
    for child in reader.children:
        if child.tag == "event":
            event = child.text.strip()
            if not event:
                reader.error(child, f"empty <event> in transition {transition_id!r}")
            out.event = event or None
        elif child.tag == "priority":
            priority = reader.integer(child, child.text, "priority", None)
            out.priority = 0 if priority is None else priority
        elif child.tag == "read":
            reader.arc(child, out.read)
        else:
            reader.arc(child, out.inhibit)
    return out, reader.problems


# ---------------------------------------------------------------------------------- writing


def _open(indent: str) -> str:
    return f'{indent}<toolspecific tool="{TOOL}" version="{EXTENSION_VERSION}">'


def _json_value(value: ActionValue, where: str) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"action {where} has the value {value}, which JSON cannot hold")
    try:
        return json.dumps(value, ensure_ascii=False, allow_nan=False, sort_keys=False)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"action {where} cannot be written as JSON: {exc}") from exc


def _action_lines(
    actions: Mapping[str, ActionValue], indent: str, where: str, place_attr: str = ""
) -> list[str]:
    return [
        f"{indent}<action{place_attr} name={xml_attr(name)}>"
        f"{xml_text(_json_value(value, f'{name!r} of {where}'))}</action>"
        for name, value in actions.items()
    ]


def net_extension_lines(
    net: Net, orphan_actions: Mapping[str, Mapping[str, ActionValue]], indent: str
) -> list[str]:
    """The net-level smartloc block as lines, or no lines when there is nothing to keep."""
    inner = indent + "  "
    body: list[str] = []
    if net.description:
        body.append(f"{inner}<description>{xml_text(net.description)}</description>")
    for prop in net.properties:
        body.append(
            f"{inner}<property name={xml_attr(prop.name)} graph={xml_attr(prop.graph)}"
            f' expected="{"true" if prop.expected else "false"}">'
        )
        body.append(f"{inner}  <formula>{xml_text(prop.formula)}</formula>")
        if prop.description:
            body.append(f"{inner}  <description>{xml_text(prop.description)}</description>")
        body.append(f"{inner}</property>")
    for place, actions in orphan_actions.items():
        body.extend(_action_lines(actions, inner, f"place {place!r}", f" place={xml_attr(place)}"))
    if not body:
        return []
    return [_open(indent), *body, f"{indent}</toolspecific>"]


def place_extension_lines(
    place: Place, actions: Mapping[str, ActionValue], indent: str
) -> list[str]:
    """A place's smartloc block as lines (capacity, actions), or none when it has neither."""
    inner = indent + "  "
    body: list[str] = []
    if place.capacity is not None:
        body.append(f"{inner}<capacity>{place.capacity}</capacity>")
    body.extend(_action_lines(actions, inner, f"place {place.id!r}"))
    if not body:
        return []
    return [_open(indent), *body, f"{indent}</toolspecific>"]


def transition_extension_lines(transition: Transition, indent: str) -> list[str]:
    """A transition's smartloc block as lines, or none when it is a plain P/T transition."""
    inner = indent + "  "
    body: list[str] = []
    if transition.event is not None:
        body.append(f"{inner}<event>{xml_text(transition.event)}</event>")
    if transition.priority:
        body.append(f"{inner}<priority>{transition.priority}</priority>")
    for kind, arcs in (("read", transition.read), ("inhibit", transition.inhibit)):
        for place, weight in arcs.items():
            body.append(f'{inner}<{kind} place={xml_attr(place)} weight="{weight}"/>')
    if not body:
        return []
    return [_open(indent), *body, f"{indent}</toolspecific>"]
