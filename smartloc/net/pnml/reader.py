"""Read PNML place/transition nets: the ISO/IEC 15909-2 grammar, PIPE, Jarp and smartloc's own.

What is read (see ``docs/pnml.md``): the ``<net>`` of a ``<pnml>`` document, its pages (nested
pages too) flattened in document order; places with ``name`` (kept as the label; ids stay ids)
and ``initialMarking``; transitions with ``name``; arcs with ``inscription`` weights;
``referencePlace``/``referenceTransition`` nodes resolved (chains too) to the node they stand
for; the smartloc ``toolspecific`` blocks (events, priorities, read/inhibitor arcs, capacities,
actions, properties, description). PIPE inhibitor arcs and capacities are read too. Other tools'
``toolspecific`` blocks and graphics are ignored, never fatal.

Every problem is collected and reported at once, each with the file, line, column and element
id. Nothing is executed: the XML parse refuses DTDs and entities (:mod:`.xmltree`), and SNAKES's
pickled ``<object type="pickle">`` payloads are refused before anything else is looked at.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Literal

from pydantic import ValidationError

from smartloc.errors import Diagnostic, NetFileError
from smartloc.net.model import ActionValue, Net, Place, Transition
from smartloc.net.pnml import extensions as ext
from smartloc.net.pnml.labels import label_text, read_count
from smartloc.net.pnml.xmltree import XmlNode, parse_xml
from smartloc.net.validate import check_net

__all__ = [
    "PNML_NAMESPACE",
    "PTNET_TYPE",
    "Dialect",
    "PnmlDocument",
    "load_pnml",
    "parse_pnml",
    "read_pnml",
]

#: The namespace of the PNML 2009 grammar (used by the Model Checking Contest and smartloc).
PNML_NAMESPACE = "http://www.pnml.org/version-2009/grammar/pnml"
#: The ``type`` of a standard place/transition net.
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"

#: Which PNML flavour a file was written in.
Dialect = Literal["pnml-ptnet", "pipe", "jarp"]

_DIALECT_BY_TYPE: dict[str, Dialect] = {"P/T net": "pipe", "PTNet": "jarp"}
_DIALECT_NAMES: dict[Dialect, str] = {
    "pnml-ptnet": "standard PNML place/transition net (ISO/IEC 15909-2)",
    "pipe": "PIPE (Platform Independent Petri net Editor) P/T net",
    "jarp": "Jarp (Petri Net Plans editor) P/T net",
}
_NODE_TAGS = ("place", "transition", "referencePlace", "referenceTransition")
_IGNORED_TAGS = frozenset({"graphics", "name", "toolspecific"})


@dataclass(frozen=True)
class PnmlDocument:
    """A net read from PNML, with what the reader learnt about the file.

    Attributes:
        net: The net.
        dialect: Which flavour was read: ``pnml-ptnet`` (the standard), ``pipe`` or ``jarp``.
        warnings: Things the reader noticed but could read (the dialect, ignored tool blocks,
            summed parallel arcs), each as a located :class:`Diagnostic`.
        net_id: The ``id`` of the ``<net>`` element.
        positions: ``element id -> (line, column)`` of every place, transition and arc.
    """

    net: Net
    dialect: Dialect
    warnings: tuple[Diagnostic, ...] = ()
    net_id: str = ""
    positions: Mapping[str, tuple[int, int]] = field(default_factory=lambda: MappingProxyType({}))

    @property
    def dialect_name(self) -> str:
        """A readable name of the dialect, e.g. ``PIPE (...) P/T net``."""
        return _DIALECT_NAMES[self.dialect]


@dataclass
class _Node:
    kind: str  # "place" | "transition" | "referencePlace" | "referenceTransition"
    xml: XmlNode


@dataclass
class _Collected:
    nodes: dict[str, _Node] = field(default_factory=dict)
    arcs: list[XmlNode] = field(default_factory=list)
    arc_ids: set[str] = field(default_factory=set)
    ignored: dict[str, int] = field(default_factory=dict)
    foreign_tools: dict[str, int] = field(default_factory=dict)


class _Reader:
    def __init__(self, filename: str) -> None:
        self.filename = filename
        self.errors: list[Diagnostic] = []
        self.warnings: list[Diagnostic] = []
        #: PIPE conventions: an empty marking means 0, an arc without a value weighs 1.
        self.empty_is_default = False
        self._resolved: dict[str, tuple[str, str] | None] = {}

    # ----------------------------------------------------------------- diagnostics
    def error(
        self, node: XmlNode | None, message: str, hint: str = "", element: str | None = None
    ) -> None:
        self.errors.append(self._diag(node, message, hint, element))

    def warn(
        self, node: XmlNode | None, message: str, hint: str = "", element: str | None = None
    ) -> None:
        self.warnings.append(self._diag(node, message, hint, element))

    def _diag(
        self, node: XmlNode | None, message: str, hint: str, element: str | None
    ) -> Diagnostic:
        return Diagnostic(
            message,
            file=self.filename,
            line=node.line if node is not None else None,
            column=node.column if node is not None else None,
            hint=hint,
            element=element,
        )

    def fail(self, note: str = "") -> NetFileError:
        n = len(self.errors)
        return NetFileError(
            self.errors,
            f"{self.filename}: {n} problem{'s' if n != 1 else ''} in the PNML net{note}",
        )

    # ----------------------------------------------------------------- top level
    def choose_net(self, root: XmlNode, net_id: str | None) -> XmlNode:
        if root.tag != "pnml":
            self.error(
                root,
                f"the root element is <{root.tag}>, not <pnml>",
                'a PNML file starts with <pnml xmlns="' + PNML_NAMESPACE + '">',
            )
            raise self.fail()
        nets = root.findall("net")
        if not nets:
            self.error(root, "the <pnml> element holds no <net>", "add a <net id=... type=...>")
            raise self.fail()
        if net_id is not None:
            for candidate in nets:
                if candidate.attrib.get("id") == net_id:
                    return candidate
            ids = [n.attrib.get("id", "?") for n in nets]
            self.error(root, f"no net with id {net_id!r}", "the nets are: " + ", ".join(ids))
            raise self.fail()
        if len(nets) > 1:
            ids = [n.attrib.get("id", "?") for n in nets]
            self.error(
                nets[1],
                f"the file holds {len(nets)} nets ({', '.join(ids)}); smartloc reads one",
                "pick one with `--net-id ID` (Python: `net_id=...`), or split the file",
            )
            raise self.fail()
        return nets[0]

    def dialect(self, net: XmlNode) -> Dialect:
        net_type = net.attrib.get("type")
        if net_type is None and net.find("token") is not None:
            return "pipe"  # PIPE 5 writes no type, but declares its token classes
        if net_type is None:
            self.error(
                net,
                f"the net {net.attrib.get('id', '')!r} has no type attribute",
                f'write type="{PTNET_TYPE}" for a place/transition net',
            )
            raise self.fail()
        if net_type in _DIALECT_BY_TYPE:
            return _DIALECT_BY_TYPE[net_type]
        # The 2009 grammar's .../ptnet, and the 2004 PNML Framework's .../pntd/ptNetb.
        if net_type.rstrip("/").rsplit("/", 1)[-1].lower() in ("ptnet", "ptnetb"):
            return "pnml-ptnet"
        self.error(
            net,
            f"the net type {net_type!r} is not a place/transition net",
            f'smartloc reads P/T nets: type="{PTNET_TYPE}", PIPE "P/T net" or Jarp "PTNet"',
        )
        raise self.fail()

    # ----------------------------------------------------------------- collection
    def collect(self, net: XmlNode, out: _Collected) -> None:
        """Gather the net's objects from all pages, depth first in document order."""
        # An explicit stack, so even thousands of nested pages cannot exhaust the recursion.
        stack = [iter(net.children)]
        while stack:
            child = next(stack[-1], None)
            if child is None:
                stack.pop()
            elif child.tag == "page":
                stack.append(iter(child.children))
            else:
                self.collect_one(child, out)

    def collect_one(self, child: XmlNode, out: _Collected) -> None:
        tag = child.tag
        if tag in _NODE_TAGS or tag == "arc":
            element_id = child.attrib.get("id", "").strip()
            if not element_id:
                self.error(child, f"a <{tag}> has no id attribute", 'add id="..."')
            elif element_id in out.nodes or element_id in out.arc_ids:
                self.error(
                    child,
                    f"the id {element_id!r} is used twice",
                    "ids must be unique in the whole file",
                    element_id,
                )
            elif tag == "arc":
                out.arcs.append(child)
                out.arc_ids.add(element_id)
            else:
                out.nodes[element_id] = _Node(tag, child)
        elif tag == "toolspecific":
            tool = child.attrib.get("tool", "")
            if tool != ext.TOOL:
                out.foreign_tools[tool] = out.foreign_tools.get(tool, 0) + 1
        elif tag == "token" and self.empty_is_default:
            pass  # PIPE token classes; a marking using a second class is refused later
        elif tag not in _IGNORED_TAGS:
            out.ignored[tag] = out.ignored.get(tag, 0) + 1
        self.count_foreign(child, out)

    def count_foreign(self, node: XmlNode, out: _Collected) -> None:
        if node.tag in ("page", "toolspecific"):
            return
        for child in node.children:
            if child.tag == "toolspecific" and child.attrib.get("tool", "") != ext.TOOL:
                tool = child.attrib.get("tool", "")
                out.foreign_tools[tool] = out.foreign_tools.get(tool, 0) + 1

    def smartloc_block(self, node: XmlNode, element_id: str) -> XmlNode | None:
        blocks = [
            c
            for c in node.children
            if c.tag == "toolspecific" and c.attrib.get("tool", "") == ext.TOOL
        ]
        if len(blocks) > 1:
            self.error(
                blocks[1],
                f"{node.tag} {element_id!r} has {len(blocks)} smartloc blocks",
                'merge them into one <toolspecific tool="smartloc">',
                element_id,
            )
        return blocks[0] if blocks else None

    # ----------------------------------------------------------------- references
    def resolve(self, element_id: str, nodes: Mapping[str, _Node]) -> tuple[str, str] | None:
        """Follow reference nodes to (kind, id) of a place or transition; None on error.

        Each node is resolved once, so a broken reference is reported once however many arcs
        use it.
        """
        if element_id not in self._resolved:
            self._resolved[element_id] = self._follow(element_id, nodes)
        return self._resolved[element_id]

    def _follow(self, element_id: str, nodes: Mapping[str, _Node]) -> tuple[str, str] | None:
        chain = [element_id]
        node = nodes[element_id]
        while node.kind.startswith("reference"):
            want = "place" if node.kind == "referencePlace" else "transition"
            target = node.xml.attrib.get("ref", "").strip()
            if not target:
                self.error(
                    node.xml,
                    f"{node.kind} {chain[-1]!r} has no ref attribute",
                    f'add ref="<id of a {want}>"',
                    chain[-1],
                )
                return None
            if target in chain:
                for member in chain[chain.index(target) :]:
                    self._resolved[member] = None  # one report for the whole cycle
                cycle = " -> ".join([*chain[chain.index(target) :], target])
                self.error(
                    nodes[element_id].xml,
                    f"the references {cycle} form a cycle",
                    f"make one of them refer to a real {want}",
                    element_id,
                )
                return None
            if target not in nodes:
                close = difflib.get_close_matches(target, list(nodes), n=1)
                self.error(
                    node.xml,
                    f"{node.kind} {chain[-1]!r} refers to {target!r}, which does not exist",
                    f"did you mean {close[0]!r}?" if close else "",
                    chain[-1],
                )
                return None
            next_node = nodes[target]
            base = next_node.kind.removeprefix("reference").lower()
            if base != want:
                self.error(
                    node.xml,
                    f"{node.kind} {chain[-1]!r} refers to {target!r}, which is a {base}",
                    f"a {node.kind} must refer to a {want}",
                    chain[-1],
                )
                return None
            if target in self._resolved:
                return self._resolved[target]  # already followed (and reported if broken)
            chain.append(target)
            node = next_node
        return node.kind, chain[-1]

    # ----------------------------------------------------------------- arcs
    def arc_kind(self, arc: XmlNode, arc_id: str) -> str:
        type_node = arc.find("type")
        raw = arc.attrib.get("type", "")
        if type_node is not None:
            raw = type_node.attrib.get("value", "") or type_node.text
        value = raw.strip().lower()
        if value in ("", "normal", "regular"):
            return "normal"
        if value == "inhibitor":
            return "inhibit"
        if value in ("read", "test"):
            return "read"
        self.error(
            type_node or arc,
            f"arc {arc_id!r} has the unknown type {raw.strip()!r}",
            "use normal, inhibitor or read (test)",
            arc_id,
        )
        return "normal"


_YAML_KEY = {"inputs": "in", "outputs": "out", "read": "read", "inhibit": "inhibit"}


def _located(
    diag: Diagnostic,
    net: Net,
    positions: Mapping[str, tuple[int, int]],
    arc_positions: Mapping[tuple[str, str, str], tuple[int, int]],
    net_xml: XmlNode,
    filename: str,
) -> Diagnostic:
    """A semantic diagnostic (YAML key path) moved to the PNML element it is about."""
    path = diag.path
    where: tuple[int, int] | None = None
    if len(path) >= 2 and path[0] in ("places", "transitions") and isinstance(path[1], int):
        items = net.places if path[0] == "places" else net.transitions
        if path[1] < len(items):
            element_id = items[path[1]].id
            if path[0] == "transitions" and len(path) >= 4:
                where = arc_positions.get((element_id, str(path[2]), str(path[3])))
            where = where or positions.get(element_id)
    elif len(path) >= 2 and path[0] == "actions":
        where = positions.get(str(path[1]))
    elif diag.element is not None and path[:1] != ("properties",):
        where = positions.get(diag.element)
    line, column = where if where is not None else (net_xml.line, net_xml.column)
    return Diagnostic(
        diag.message,
        file=filename,
        line=line,
        column=column,
        path=(),
        hint=diag.hint,
        element=diag.element,
    )


def _net_name(net: XmlNode, dialect: Dialect) -> str:
    # The net's <name> is its label; the id stays an id (PIPE's "Net-One" names nothing), and
    # Jarp's default name "P/T net" names nothing either: such nets take the file's name.
    name = label_text(net)
    return "" if dialect == "jarp" and name == "P/T net" else name


def parse_pnml(
    data: bytes,
    filename: str = "<input>",
    *,
    net_id: str | None = None,
    check: bool = True,
    closure_checks: bool = True,
) -> PnmlDocument:
    """Read a PNML place/transition net from bytes.

    Args:
        data: The file content.
        filename: The name shown in messages.
        net_id: Which ``<net>`` to read when the file holds several.
        check: Run the semantic checks of :func:`smartloc.net.validate.check_net` and report
            their problems located at the element (line, column, id) in the file.
        closure_checks: Passed to :func:`~smartloc.net.validate.check_net`: turn off to read a
            plain P/T net from another tool whose unlabelled transitions are not meant as
            immediate.

    Returns:
        The net, the dialect read and the warnings.

    Raises:
        NetFileError: The XML is refused or malformed, or the net cannot be read; holds every
            problem found, each with line, column and element id.
    """
    reader = _Reader(filename)
    root = parse_xml(data, filename)
    for node in root.iter():
        if node.tag == "object" and node.attrib.get("type", "").strip().lower() == "pickle":
            reader.error(
                node,
                'refused an embedded pickled Python object (<object type="pickle">, as SNAKES'
                " writes): unpickling runs arbitrary code, smartloc never does it",
                "export the net as a plain P/T net without Python objects",
            )
            raise reader.fail()
    net_xml = reader.choose_net(root, net_id)
    dialect = reader.dialect(net_xml)
    reader.empty_is_default = dialect == "pipe"
    the_net_id = net_xml.attrib.get("id", "").strip()
    reader.warn(
        net_xml,
        f"read as {_DIALECT_NAMES[dialect]}",
        "" if dialect == "pnml-ptnet" else "names were kept as labels; ids stay ids",
        the_net_id or None,
    )
    collected = _Collected()
    reader.collect(net_xml, collected)
    net_ext = ext.NetExtension()
    block = reader.smartloc_block(net_xml, the_net_id)
    if block is not None:
        net_ext, problems = ext.parse_net_extension(block, the_net_id, filename)
        reader.errors.extend(problems)

    positions: dict[str, tuple[int, int]] = {}
    arc_positions: dict[tuple[str, str, str], tuple[int, int]] = {}
    places: list[Place] = []
    transitions_xml: list[tuple[str, XmlNode]] = []
    actions: dict[str, dict[str, ActionValue]] = {}
    t_ext: dict[str, ext.TransitionExtension] = {}
    for element_id, entry in collected.nodes.items():
        positions[element_id] = (entry.xml.line, entry.xml.column)
        if entry.kind == "place":
            place = _read_place(reader, element_id, entry.xml, dialect, actions)
            if place is not None:
                places.append(place)
        elif entry.kind == "transition":
            transitions_xml.append((element_id, entry.xml))
            tblock = reader.smartloc_block(entry.xml, element_id)
            if tblock is not None:
                parsed, problems = ext.parse_transition_extension(tblock, element_id, filename)
                reader.errors.extend(problems)
                t_ext[element_id] = parsed

    arcs: dict[str, dict[str, dict[str, int]]] = {
        tid: {"inputs": {}, "outputs": {}, "read": {}, "inhibit": {}} for tid, _ in transitions_xml
    }
    for tid, parsed in t_ext.items():
        arcs[tid]["read"].update(parsed.read)
        arcs[tid]["inhibit"].update(parsed.inhibit)
    for element_id, entry in collected.nodes.items():
        if entry.kind.startswith("reference"):
            reader.resolve(element_id, collected.nodes)  # report broken ones, used or not
    for arc in collected.arcs:
        _read_arc(reader, arc, collected.nodes, arcs, positions, arc_positions)

    for tool, count in sorted(collected.foreign_tools.items()):
        reader.warn(
            net_xml,
            f"ignored {count} toolspecific block{'s' if count != 1 else ''} of tool {tool!r}",
            "they hold editor data (colours, layout) that does not change the net",
        )
    for tag, count in sorted(collected.ignored.items()):
        reader.warn(net_xml, f"ignored {count} <{tag}> element{'s' if count != 1 else ''}")

    transitions: list[Transition] = []
    for tid, txml in transitions_xml:
        parsed = t_ext.get(tid, ext.TransitionExtension())
        try:
            transitions.append(
                Transition(
                    id=tid,
                    label=label_text(txml),
                    event=parsed.event,
                    priority=parsed.priority,
                    **{"in": arcs[tid]["inputs"], "out": arcs[tid]["outputs"]},
                    read=arcs[tid]["read"],
                    inhibit=arcs[tid]["inhibit"],
                )
            )
        except ValidationError as exc:  # pragma: no cover - values are checked above
            reader.error(txml, f"transition {tid!r} is invalid: {exc}", element=tid)
    for place_id, place_actions in net_ext.actions.items():
        actions.setdefault(place_id, {}).update(place_actions)
    if transitions and all(t.event is None for t in transitions):
        reader.warn(
            net_xml,
            "no transition has an event, so as a behaviour net every transition is immediate",
            "check it as a P/T net (smartloc analyze, smartloc verify --graph plain); a"
            " smartloc net edited in another tool gets its events back from its YAML source",
        )
    if reader.errors:
        raise reader.fail()
    try:
        net = Net(
            format=1,
            name=_net_name(net_xml, dialect),
            description=net_ext.description,
            places=tuple(places),
            transitions=tuple(transitions),
            actions=actions,
            properties=tuple(net_ext.properties),
        )
    except ValidationError as exc:  # pragma: no cover - values are checked above
        reader.error(net_xml, f"the net is invalid: {exc}")
        raise reader.fail() from None
    if check:
        problems = check_net(net, closure_checks=closure_checks)
        if problems:
            reader.errors.extend(
                _located(d, net, positions, arc_positions, net_xml, filename) for d in problems
            )
            note = ""
            if closure_checks and not check_net(net, closure_checks=False):
                note = (
                    " (only the closure checks fail: if this is a plain P/T net from another"
                    " tool, read it with closure_checks=False, CLI --plain-pt)"
                )
            raise reader.fail(note)
    return PnmlDocument(
        net=net,
        dialect=dialect,
        warnings=tuple(reader.warnings),
        net_id=the_net_id,
        positions=MappingProxyType(positions),
    )


def _read_place(
    reader: _Reader,
    place_id: str,
    node: XmlNode,
    dialect: Dialect,
    actions: dict[str, dict[str, ActionValue]],
) -> Place | None:
    tokens = read_count(
        node,
        "initialMarking",
        element_id=place_id,
        what="place",
        minimum=0,
        default=0,
        filename=reader.filename,
        empty_is_default=reader.empty_is_default,
    )
    if isinstance(tokens, Diagnostic):
        reader.errors.append(tokens)
        return None
    capacity: int | None = None
    if dialect == "pipe" and node.find("capacity") is not None:
        # PIPE: <capacity><value>0</value></capacity>, where 0 means unbounded.
        pipe_capacity = read_count(
            node,
            "capacity",
            element_id=place_id,
            what="place",
            minimum=0,
            default=0,
            filename=reader.filename,
            empty_is_default=True,
        )
        if isinstance(pipe_capacity, Diagnostic):
            reader.errors.append(pipe_capacity)
            return None
        capacity = pipe_capacity or None
    block = reader.smartloc_block(node, place_id)
    if block is not None:
        parsed, problems = ext.parse_place_extension(block, place_id, reader.filename)
        reader.errors.extend(problems)
        if parsed.capacity is not None:
            capacity = parsed.capacity
        if parsed.actions:
            actions[place_id] = parsed.actions
    return Place(id=place_id, label=label_text(node), tokens=tokens, capacity=capacity)


def _read_arc(
    reader: _Reader,
    arc: XmlNode,
    nodes: Mapping[str, _Node],
    arcs: dict[str, dict[str, dict[str, int]]],
    positions: dict[str, tuple[int, int]],
    arc_positions: dict[tuple[str, str, str], tuple[int, int]],
) -> None:
    arc_id = arc.attrib["id"].strip()
    positions[arc_id] = (arc.line, arc.column)
    ends: list[tuple[str, str]] = []
    for attr in ("source", "target"):
        end = arc.attrib.get(attr, "").strip()
        if not end:
            reader.error(
                arc,
                f"arc {arc_id!r} has no {attr} attribute",
                f'add {attr}="<id of a place or transition>"',
                arc_id,
            )
            return
        if end not in nodes:
            close = difflib.get_close_matches(end, list(nodes), n=1)
            reader.error(
                arc,
                f"arc {arc_id!r} has {attr} {end!r}, which is not a place or transition of the net",
                f"did you mean {close[0]!r}?" if close else "check the id",
                arc_id,
            )
            return
        resolved = reader.resolve(end, nodes)
        if resolved is None:
            return
        ends.append(resolved)
    (source_kind, source), (target_kind, target) = ends
    if source_kind == target_kind:
        reader.error(
            arc,
            f"arc {arc_id!r} connects two {source_kind}s ({source!r} -> {target!r})",
            "an arc goes from a place to a transition or back",
            arc_id,
        )
        return
    weight = read_count(
        arc,
        "inscription",
        element_id=arc_id,
        what="arc",
        minimum=1,
        default=1,
        filename=reader.filename,
        empty_is_default=reader.empty_is_default,
    )
    if isinstance(weight, Diagnostic):
        reader.errors.append(weight)
        return
    kind = reader.arc_kind(arc, arc_id)
    if source_kind == "place":
        place, transition = source, target
        attr = {"normal": "inputs", "read": "read", "inhibit": "inhibit"}[kind]
    else:
        place, transition = target, source
        attr = "outputs"
        if kind != "normal":
            reader.error(
                arc,
                f"the {kind} arc {arc_id!r} goes from transition {source!r} to a place",
                "read and inhibitor arcs go from a place to a transition",
                arc_id,
            )
            return
    table = arcs[transition][attr]
    arc_positions.setdefault((transition, _YAML_KEY[attr], place), (arc.line, arc.column))
    if place in table:
        if attr in ("read", "inhibit"):
            reader.error(
                arc,
                f"a second {kind} arc between {place!r} and {transition!r} ({arc_id!r})",
                "keep one arc with the weight you mean",
                arc_id,
            )
            return
        reader.warn(
            arc,
            f"arc {arc_id!r} is parallel to another arc between {place!r} and"
            f" {transition!r}; their weights were added",
            "merge them into one arc",
            arc_id,
        )
        table[place] += weight
    else:
        table[place] = weight


def read_pnml(
    path: str | Path, *, net_id: str | None = None, closure_checks: bool = True
) -> PnmlDocument:
    """Read and check a PNML file into a :class:`PnmlDocument` (net, dialect, warnings).

    A net without a ``<name>`` is named after the file (its stem), as YAML nets are.

    Args:
        path: The file.
        net_id: Which ``<net>`` to read when the file holds several.
        closure_checks: See :func:`parse_pnml`.

    Raises:
        NetFileError: The file is missing, unreadable, refused or invalid.
    """
    file = Path(path)
    try:
        data = file.read_bytes()
    except FileNotFoundError:
        raise NetFileError.single("no such file", file=str(path), hint="check the path") from None
    except OSError as exc:
        raise NetFileError.single(f"cannot read the file: {exc.strerror}", file=str(path)) from None
    doc = parse_pnml(data, str(path), net_id=net_id, closure_checks=closure_checks)
    if doc.net.name:
        return doc
    # Like a YAML net without a name, a nameless PNML net is named after its file.
    return replace(doc, net=doc.net.model_copy(update={"name": file.stem}))


def load_pnml(path: str | Path, *, net_id: str | None = None, closure_checks: bool = True) -> Net:
    """Read and check a PNML file into a :class:`~smartloc.net.model.Net`.

    Args:
        path: The file (``.pnml`` or ``.xml``), in the standard grammar, PIPE or Jarp dialect.
        net_id: Which ``<net>`` to read when the file holds several.
        closure_checks: See :func:`parse_pnml`.

    Returns:
        The net.

    Raises:
        NetFileError: The file is missing, refused or invalid (every problem, located).
    """
    return read_pnml(path, net_id=net_id, closure_checks=closure_checks).net
