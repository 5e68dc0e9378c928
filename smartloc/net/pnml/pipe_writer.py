"""Write a net in PIPE's PNML dialect, so it opens in PIPE (Platform Independent Petri net Editor).

PIPE reads its own flavour (``type="P/T net"``, labels in ``<value>``, token classes such as
``Default,1``), not the standard grammar's ``<text>`` labels. PIPE knows inhibitor arcs and
place capacities but no read arcs, events, smartloc priorities, actions or properties, so this
export is a *view* of the net for PIPE's editor, simulator and analysis modules:

- every transition is written as an ordinary timed transition (rate 1, priority 1): PIPE then
  explores the plain interleaving semantics, the same as smartloc's ``plain`` graph;
- read arcs become an input and an output arc of the same weight (a transition that needs
  ``max(in, read)`` tokens and gives back what it did not consume), which has exactly the same
  enabling and firing in the interleaving semantics;
- inhibitor arcs and capacities are kept as PIPE inhibitor arcs and capacities;
- events, priorities, actions, properties and the description are dropped;
  :func:`pipe_losses` lists them so the user is told.

Reading the file back with :func:`smartloc.net.pnml.load_pnml` gives that P/T view, not the
original net; keep the YAML or standard PNML file as the source.
"""

from __future__ import annotations

from collections.abc import Mapping

from smartloc.net.model import Net, Transition
from smartloc.net.pnml.extensions import xml_attr, xml_text
from smartloc.net.pnml.layout import layout

__all__ = ["dump_pipe", "pipe_arcs", "pipe_losses"]


def pipe_arcs(transition: Transition) -> tuple[dict[str, int], dict[str, int]]:
    """The input and output arcs of ``transition`` with its read arcs folded in.

    A read arc of weight ``r`` next to an input arc of weight ``i`` on the same place needs
    ``max(i, r)`` tokens and consumes ``i``: as plain arcs, input ``max(i, r)`` and an extra
    output ``max(i, r) - i``.

    Args:
        transition: The transition.

    Returns:
        ``(inputs, outputs)`` as ``{place: weight}``.
    """
    inputs = dict(transition.inputs)
    outputs = dict(transition.outputs)
    for place, r in transition.read.items():
        consumed = inputs.get(place, 0)
        need = max(consumed, r)
        inputs[place] = need
        back = need - consumed
        if back:
            outputs[place] = outputs.get(place, 0) + back
    return inputs, outputs


def pipe_losses(net: Net) -> list[str]:
    """What a PIPE export of ``net`` cannot show, one sentence each (empty when nothing)."""
    out: list[str] = []
    events = [t.id for t in net.transitions if t.event is not None]
    if events:
        out.append(
            f"{len(events)} event label{'s' if len(events) != 1 else ''} dropped"
            f" ({', '.join(events[:6])}{', ...' if len(events) > 6 else ''}): PIPE fires every"
            " enabled transition, like smartloc's plain graph"
        )
    if any(t.priority for t in net.transitions):
        out.append("transition priorities dropped (PIPE writes priority 1 for all)")
    n_read = sum(len(t.read) for t in net.transitions)
    if n_read:
        out.append(
            f"{n_read} read arc{'s' if n_read != 1 else ''} written as input+output arc pairs"
            " (same interleaving behaviour)"
        )
    if net.actions:
        out.append(f"actions of {len(net.actions)} place(s) dropped")
    if net.properties:
        out.append(
            f"{len(net.properties)} propert{'ies' if len(net.properties) != 1 else 'y'} dropped"
        )
    if net.description:
        out.append("the description dropped")
    return out


def dump_pipe(net: Net, *, positions: Mapping[str, tuple[int, int]] | None = None) -> str:
    """The net as a PIPE PNML document (see the module docstring for what is kept).

    Args:
        net: The net.
        positions: ``node id -> (x, y)`` pixels; missing nodes get :func:`~.layout`'s.

    Returns:
        The XML text.
    """
    positions = {**layout(net), **(positions or {})}
    net_id = net.name or "net"
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<pnml>",
        f'  <net id={xml_attr(net_id)} type="P/T net">',
        '    <token id="Default" enabled="true" red="0" green="0" blue="0"/>',
    ]
    offset = '<graphics><offset x="0.0" y="0.0"/></graphics>'
    for place in net.places:
        x, y = positions[place.id]
        lines += [
            f"    <place id={xml_attr(place.id)}>",
            f'      <graphics><position x="{x:.1f}" y="{y:.1f}"/></graphics>',
            f"      <name><value>{xml_text(place.label or place.id)}</value>{offset}</name>",
            f"      <initialMarking>{offset}<value>Default,{place.tokens}</value></initialMarking>",
            f"      <capacity><value>{place.capacity or 0}</value></capacity>",
            "    </place>",
        ]
    for transition in net.transitions:
        x, y = positions[transition.id]
        lines += [
            f"    <transition id={xml_attr(transition.id)}>",
            f'      <graphics><position x="{x:.1f}" y="{y:.1f}"/></graphics>',
            f"      <name><value>{xml_text(transition.label or transition.id)}</value>"
            f"{offset}</name>",
            "      <orientation><value>0</value></orientation>",
            "      <rate><value>1.0</value></rate>",
            "      <timed><value>true</value></timed>",
            "      <infiniteServer><value>false</value></infiniteServer>",
            "      <priority><value>1</value></priority>",
            "    </transition>",
        ]
    for transition in net.transitions:
        inputs, outputs = pipe_arcs(transition)
        ends = [(p, transition.id, w, "normal") for p, w in inputs.items()]
        ends += [(p, transition.id, w, "inhibitor") for p, w in transition.inhibit.items()]
        ends += [(transition.id, p, w, "normal") for p, w in outputs.items()]
        for source, target, weight, kind in ends:
            (x0, y0), (x1, y1) = positions.get(source, (0, 0)), positions.get(target, (0, 0))
            arc_id = f"{source} TO {target}" + (" (inhibitor)" if kind == "inhibitor" else "")
            lines += [
                f"    <arc id={xml_attr(arc_id)} source={xml_attr(source)}"
                f" target={xml_attr(target)}>",
                "      <graphics/>",
                f"      <inscription><value>Default,{weight}</value><graphics/></inscription>",
                "      <tagged><value>false</value></tagged>",
                f'      <arcpath id="000" x="{x0}" y="{y0}" curvePoint="false"/>',
                f'      <arcpath id="001" x="{x1}" y="{y1}" curvePoint="false"/>',
                f'      <type value="{kind}"/>',
                "    </arc>",
            ]
    lines += ["  </net>", "</pnml>", ""]
    return "\n".join(lines)
