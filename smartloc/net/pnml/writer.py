"""Write a net as standard PNML (2009 grammar, P/T net type, one page) with smartloc blocks.

The output opens in any PNML tool as the plain P/T net (places, transitions, normal arcs with
their weights, initial marking, names, and a simple layered layout so editors show something).
Everything else the model holds (events, priorities, read and inhibitor arcs, capacities,
actions, properties, description) goes in ``<toolspecific tool="smartloc" version="1">`` blocks
(:mod:`.extensions`), so :func:`smartloc.net.pnml.load_pnml` reads back an equal net.
"""

from __future__ import annotations

import os
import re
from collections import deque
from pathlib import Path

from smartloc.net.model import ActionValue, Net
from smartloc.net.pnml import extensions as ext
from smartloc.net.pnml.reader import PNML_NAMESPACE, PTNET_TYPE

__all__ = ["dump_pnml", "layout", "save_pnml"]

_X0, _Y0, _DX, _DY = 60, 60, 120, 80
_NCNAME_BAD = re.compile(r"[^A-Za-z0-9_.\-]")


def layout(net: Net) -> dict[str, tuple[int, int]]:
    """A simple layered layout: ``node id -> (x, y)`` in PNML pixels.

    Nodes are placed in columns by breadth-first distance from the initially marked places (then
    from any node not reached yet, in file order), places and transitions alternating; within a
    column, in file order. Deterministic, so the written file is stable.

    Args:
        net: The net.

    Returns:
        The position of every place and transition.
    """
    succ: dict[str, list[str]] = {node: [] for node in (*net.place_ids, *net.transition_ids)}
    for t in net.transitions:
        for kind, place, _weight in t.arcs():
            if kind == "out":
                succ[t.id].append(place)
            elif place in succ:
                succ[place].append(t.id)
    layer: dict[str, int] = {}
    sources = [p.id for p in net.places if p.tokens]
    for start in [*sources, *succ]:
        if start in layer:
            continue
        # The marked places start together in column 0; later components also start there.
        batch = sources if start in sources else [start]
        queue = deque(batch)
        for node in batch:
            layer[node] = 0
        while queue:
            node = queue.popleft()
            for nxt in succ[node]:
                if nxt not in layer:
                    layer[nxt] = layer[node] + 1
                    queue.append(nxt)
    rows: dict[int, int] = {}
    out: dict[str, tuple[int, int]] = {}
    for node in succ:
        column = layer[node]
        row = rows.get(column, 0)
        rows[column] = row + 1
        out[node] = (_X0 + _DX * column, _Y0 + _DY * row)
    return out


def _unique_id(wanted: str, taken: set[str]) -> str:
    candidate = _NCNAME_BAD.sub("_", wanted) or "net"
    if not (candidate[0].isalpha() or candidate[0] == "_"):
        candidate = "n_" + candidate
    base, n = candidate, 1
    while candidate in taken:
        n += 1
        candidate = f"{base}_{n}"
    taken.add(candidate)
    return candidate


def _name_lines(label: str, indent: str) -> list[str]:
    if not label:
        return []
    return [f"{indent}<name><text>{ext.xml_text(label)}</text></name>"]


def dump_pnml(net: Net) -> str:
    """The net as a PNML document (standard P/T grammar plus smartloc blocks).

    Args:
        net: The net to write.

    Returns:
        The XML text (UTF-8 declared), ending with a newline.

    Raises:
        ValueError: An action option cannot be written as JSON (e.g. a date or NaN).
    """
    taken = {*net.place_ids, *net.transition_ids}
    net_id = _unique_id(net.name or "net", taken)
    page_id = _unique_id("page0", taken)
    positions = layout(net)
    place_ids = set(net.place_ids)
    orphan_actions: dict[str, dict[str, ActionValue]] = {
        place: acts for place, acts in net.actions.items() if place not in place_ids
    }

    lines = [
        '<?xml version="1.0" encoding="utf-8"?>',
        f'<pnml xmlns="{PNML_NAMESPACE}">',
        f'  <net id={ext.xml_attr(net_id)} type="{PTNET_TYPE}">',
        *_name_lines(net.name, "    "),
        *ext.net_extension_lines(net, orphan_actions, "    "),
        f"    <page id={ext.xml_attr(page_id)}>",
    ]
    ind = "      "
    for place in net.places:
        x, y = positions[place.id]
        lines.append(f"{ind}<place id={ext.xml_attr(place.id)}>")
        lines.extend(_name_lines(place.label, ind + "  "))
        lines.append(f'{ind}  <graphics><position x="{x}" y="{y}"/></graphics>')
        if place.tokens:
            lines.append(f"{ind}  <initialMarking><text>{place.tokens}</text></initialMarking>")
        lines.extend(ext.place_extension_lines(place, net.actions.get(place.id, {}), ind + "  "))
        lines.append(f"{ind}</place>")
    for transition in net.transitions:
        x, y = positions[transition.id]
        lines.append(f"{ind}<transition id={ext.xml_attr(transition.id)}>")
        lines.extend(_name_lines(transition.label, ind + "  "))
        lines.append(f'{ind}  <graphics><position x="{x}" y="{y}"/></graphics>')
        lines.extend(ext.transition_extension_lines(transition, ind + "  "))
        lines.append(f"{ind}</transition>")
    for transition in net.transitions:
        ends = [(p, transition.id, w) for p, w in transition.inputs.items()]
        ends += [(transition.id, p, w) for p, w in transition.outputs.items()]
        for source, target, weight in ends:
            arc_id = _unique_id(f"{source}-{target}", taken)
            lines.append(
                f"{ind}<arc id={ext.xml_attr(arc_id)} source={ext.xml_attr(source)}"
                f" target={ext.xml_attr(target)}>"
            )
            lines.append(f"{ind}  <inscription><text>{weight}</text></inscription>")
            lines.append(f"{ind}</arc>")
    lines += ["    </page>", "  </net>", "</pnml>", ""]
    return "\n".join(lines)


def save_pnml(net: Net, path: str | Path) -> None:
    """Write the net to a PNML file (UTF-8), replacing it atomically when it exists.

    The text goes to a temporary file beside ``path`` first, so an error while writing never
    leaves a half-written net behind.

    Args:
        net: The net.
        path: The target file.
    """
    target = Path(path)
    text = dump_pnml(net)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)
