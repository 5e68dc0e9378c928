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
from collections.abc import Mapping
from pathlib import Path
from typing import Literal

from smartloc.net.model import ActionValue, Net
from smartloc.net.pnml import extensions as ext
from smartloc.net.pnml.layout import layout
from smartloc.net.pnml.pipe_writer import dump_pipe
from smartloc.net.pnml.reader import PNML_NAMESPACE, PTNET_TYPE

__all__ = ["WRITE_DIALECTS", "WriteDialect", "dump_pnml", "save_pnml"]

#: The dialects :func:`dump_pnml` writes.
WriteDialect = Literal["pnml-ptnet", "pipe"]
WRITE_DIALECTS: tuple[WriteDialect, ...] = ("pnml-ptnet", "pipe")

_NCNAME_BAD = re.compile(r"[^A-Za-z0-9_.\-]")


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


def dump_pnml(
    net: Net,
    *,
    dialect: WriteDialect = "pnml-ptnet",
    positions: Mapping[str, tuple[int, int]] | None = None,
) -> str:
    """The net as a PNML document.

    Args:
        net: The net to write.
        dialect: ``pnml-ptnet`` (default): the standard P/T grammar plus smartloc blocks, read
            back to an equal net. ``pipe``: PIPE's dialect, a lossy view for PIPE's editor
            (see :mod:`smartloc.net.pnml.pipe_writer` and :func:`~.pipe_losses`).
        positions: ``node id -> (x, y)`` pixels for the ``<graphics>`` of places and
            transitions; nodes missing from it (or all, when ``None``) get :func:`~.layout`'s.

    Returns:
        The XML text (UTF-8 declared), ending with a newline.

    Raises:
        ValueError: An input or output arc ends at a place the net does not have, a text holds
            a character XML cannot represent, or an action option cannot be written as JSON
            (e.g. a date or NaN).
    """
    known = set(net.place_ids)
    for transition in net.transitions:
        for kind, end, _weight in transition.arcs():
            if kind in ("in", "out") and end not in known:
                raise ValueError(
                    f"transition {transition.id!r} has an {kind} arc to {end!r}, which is not a"
                    " place of the net; a PNML arc must end at an existing place"
                )
    positions = {**layout(net), **(positions or {})}
    if dialect == "pipe":
        return dump_pipe(net, positions=positions)
    taken = {*net.place_ids, *net.transition_ids}
    net_id = _unique_id(net.name or "net", taken)
    page_id = _unique_id("page0", taken)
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


def save_pnml(net: Net, path: str | Path, *, dialect: WriteDialect = "pnml-ptnet") -> None:
    """Write the net to a PNML file (UTF-8), replacing it atomically when it exists.

    The text goes to a temporary file beside ``path`` first, so an error while writing never
    leaves a half-written net behind.

    Args:
        net: The net.
        path: The target file.
        dialect: See :func:`dump_pnml`.
    """
    target = Path(path)
    text = dump_pnml(net, dialect=dialect)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, target)
