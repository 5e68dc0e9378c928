"""Convert nets to and from SNAKES, the reference Petri-net library, and run them there.

SNAKES (the ``snakes`` package) is a coloured-net library; smartloc nets map onto its
black-token subset:

- a place with ``n`` tokens holds ``n`` ``dot`` tokens;
- an arc of weight 1 is ``Value(dot)``, weight ``w`` is ``MultiArc([Value(dot)] * w)``;
- a read arc is ``Test(<weight annotation>)`` and an inhibitor arc
  ``Inhibitor(<weight annotation>)`` (SNAKES: enabled while the place holds fewer than ``w``
  tokens); input, read and inhibitor arcs on the same place are combined into one
  ``MultiArc`` of those components (SNAKES allows one input arc per place and transition, and
  checks each component separately, which is exactly ``M >= max(pre, read)``);
- SNAKES has **no place capacity**. A capacity ``c`` of place ``p`` is encoded exactly by a
  complement place ``p#capacity`` holding ``c - M(p)`` tokens: a transition that changes ``p``
  by ``d = post - pre`` consumes ``d`` tokens of it when ``d > 0`` and gives ``-d`` back when
  ``d < 0``, so it is enabled in SNAKES exactly when ``M(p) + d <= c`` (our "capacity holds
  after firing" rule). :func:`from_snakes` folds such places back into capacities;
- events, priorities, labels and the file order go into SNAKES labels (``labels`` plugin):
  ``event``, ``priority``, ``text``, ``order`` on transitions and ``text``, ``order``,
  ``capacity``, ``complement_of`` on places. Actions, properties and the description are not
  represented in SNAKES (they have no meaning there) and are lost by a round trip.

SNAKES is the reference for tests and benchmarks, not the engine: it is far slower. Never use
``snakes.pnml`` on user files (it unpickles embedded objects).

Example:
    >>> from smartloc.net.model import Net
    >>> net = Net.model_validate({"format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B", "capacity": 1}],
    ...     "transitions": [{"id": "t", "event": "Go", "in": ["A"], "out": ["B"]}]})
    >>> pn = to_snakes(net)
    >>> from_snakes(pn) == net
    True
    >>> sorted(snakes_enabled(pn)), snakes_fire(pn, "t"), snakes_marking(pn, ("A", "B"))
    (['t'], None, (0, 1))
    >>> snakes_enabled(pn)  # B is full: its complement place B#capacity is empty
    set()
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from smartloc.errors import UserError
from smartloc.net._snakes_compat import snakes_nets
from smartloc.net.model import Net, Place, Transition

__all__ = [
    "COMPLEMENT_SUFFIX",
    "SnakesConversionError",
    "from_snakes",
    "snakes_enabled",
    "snakes_fire",
    "snakes_marking",
    "to_snakes",
]

#: Suffix of the complement places that encode capacities.
COMPLEMENT_SUFFIX = "#capacity"


class SnakesConversionError(UserError):
    """A SNAKES net uses features outside the P/T subset smartloc nets have."""


def _weight_annotation(sn: Any, w: int) -> Any:
    return sn.Value(sn.dot) if w == 1 else sn.MultiArc([sn.Value(sn.dot)] * w)


def _input_annotation(sn: Any, pre: int, read: int, inhibit: int) -> Any:
    parts: list[Any] = [sn.Value(sn.dot)] * pre
    if read > pre:  # a read arc covered by the input arc adds nothing
        parts.append(sn.Test(_weight_annotation(sn, read)))
    if inhibit:
        parts.append(sn.Inhibitor(_weight_annotation(sn, inhibit)))
    return parts[0] if len(parts) == 1 else sn.MultiArc(parts)


def to_snakes(net: Net) -> Any:
    """Build the SNAKES net of ``net``.

    Args:
        net: A validated net.

    Returns:
        A ``snakes.nets.PetriNet`` (of the ``labels``-plugin module) with the same places,
        transitions, tokens and enabling rule; capacities become complement places.
    """
    sn = snakes_nets()
    pn = sn.PetriNet(net.name)
    for order, p in enumerate(net.places):
        place = sn.Place(p.id, [sn.dot] * p.tokens)
        place.label(text=p.label, order=order, capacity=p.capacity)
        pn.add_place(place)
        if p.capacity is not None:
            comp = sn.Place(p.id + COMPLEMENT_SUFFIX, [sn.dot] * (p.capacity - p.tokens))
            comp.label(complement_of=p.id, order=order, text="", capacity=None)
            pn.add_place(comp)
    capacity = {p.id: p.capacity for p in net.places}
    for order, t in enumerate(net.transitions):
        tr = sn.Transition(t.id)
        tr.label(event=t.event, priority=t.priority, text=t.label, order=order)
        pn.add_transition(tr)
        touched = [*t.inputs, *t.read, *t.inhibit]
        for place in dict.fromkeys(touched):
            pn.add_input(
                place,
                t.id,
                _input_annotation(
                    sn, t.inputs.get(place, 0), t.read.get(place, 0), t.inhibit.get(place, 0)
                ),
            )
        for place, w in t.outputs.items():
            pn.add_output(place, t.id, _weight_annotation(sn, w))
        for place, cap in capacity.items():
            if cap is None:
                continue
            d = t.outputs.get(place, 0) - t.inputs.get(place, 0)
            if d > 0:
                pn.add_input(place + COMPLEMENT_SUFFIX, t.id, _weight_annotation(sn, d))
            elif d < 0:
                pn.add_output(place + COMPLEMENT_SUFFIX, t.id, _weight_annotation(sn, -d))
    return pn


def _count(sn: Any, ann: Any, where: str) -> int:
    """Number of black tokens a constant annotation stands for."""
    if isinstance(ann, sn.Value) and ann.value == sn.dot:
        return 1
    if isinstance(ann, sn.MultiArc) and not isinstance(ann, sn.Tuple):
        return sum(_count(sn, c, where) for c in ann._components)
    raise SnakesConversionError(
        f"{where}: annotation {ann!r} is not a black-token weight; only Value(dot) and"
        " MultiArc of Value(dot) convert to a smartloc net"
    )


def _input_parts(sn: Any, ann: Any, where: str) -> tuple[int, int, int]:
    """``(pre, read, inhibit)`` of an input annotation."""
    if isinstance(ann, sn.Inhibitor):
        if ann._condition != sn.Expression("True"):
            raise SnakesConversionError(f"{where}: inhibitor arcs with conditions do not convert")
        return 0, 0, _count(sn, ann._annotation, where)
    if isinstance(ann, sn.Test):
        return 0, _count(sn, ann._annotation, where), 0
    if isinstance(ann, sn.MultiArc) and not isinstance(ann, sn.Tuple):
        pre = read = inhibit = 0
        for c in ann._components:
            p, r, i = _input_parts(sn, c, where)
            pre, read, inhibit = pre + p, max(read, r), max(inhibit, i)
        return pre, read, inhibit
    return _count(sn, ann, where), 0, 0


def _labels(node: Any, *names: str) -> dict[str, Any]:
    # the labels plugin keeps them in ``_labels``, created on first use; plain SNAKES
    # nodes have none
    stored: dict[str, Any] = getattr(node, "_labels", None) or {}
    return {n: stored[n] for n in names if n in stored}


def from_snakes(pn: Any) -> Net:
    """Build a smartloc net from a SNAKES P/T net with black tokens.

    Places and transitions keep the order recorded by :func:`to_snakes` (SNAKES's own order
    otherwise); complement places of capacities are folded back into capacities; labels
    ``event``, ``priority`` and ``text`` are read when present.

    Args:
        pn: A ``snakes.nets.PetriNet`` (with or without the ``labels`` plugin).

    Returns:
        The net (``format: 1``, no actions or properties).

    Raises:
        SnakesConversionError: The net has coloured tokens, variables, expressions, guards
            or conditional inhibitors.
    """
    sn = snakes_nets()
    labels = _labels

    def order_key(item: tuple[int, Any]) -> tuple[int, int]:
        i, node = item
        return (labels(node, "order").get("order", i), i)

    all_places = [p for _, p in sorted(enumerate(pn.place()), key=order_key)]
    complements = {p.name for p in all_places if labels(p, "complement_of").get("complement_of")}
    places: list[Place] = []
    for p in all_places:
        if p.name in complements:
            continue
        tokens = list(p.tokens)
        if any(tok != sn.dot for tok in tokens):
            raise SnakesConversionError(
                f"place {p.name!r} holds coloured tokens; only black tokens (dot) convert"
            )
        lab = labels(p, "text", "capacity")
        places.append(
            Place(
                id=p.name,
                label=lab.get("text") or "",
                tokens=len(tokens),
                capacity=lab.get("capacity"),
            )
        )
    transitions: list[Transition] = []
    for tr in (t for _, t in sorted(enumerate(pn.transition()), key=order_key)):
        where = f"transition {tr.name!r}"
        if tr.guard != sn.Expression("True"):
            raise SnakesConversionError(f"{where}: guards do not convert")
        inputs: dict[str, int] = {}
        read: dict[str, int] = {}
        inhibit: dict[str, int] = {}
        for place, ann in tr.input():
            if place.name in complements:
                continue
            pre_w, read_w, inh_w = _input_parts(sn, ann, f"{where}, arc from {place.name!r}")
            if pre_w:
                inputs[place.name] = pre_w
            if read_w > pre_w:
                read[place.name] = read_w
            if inh_w:
                inhibit[place.name] = inh_w
        outputs = {
            place.name: _count(sn, ann, f"{where}, arc to {place.name!r}")
            for place, ann in tr.output()
            if place.name not in complements
        }
        lab = labels(tr, "event", "priority", "text")
        transitions.append(
            Transition.model_validate(
                {
                    "id": tr.name,
                    "label": lab.get("text") or "",
                    "event": lab.get("event"),
                    "priority": lab.get("priority", 0),
                    "in": inputs,
                    "out": outputs,
                    "read": read,
                    "inhibit": inhibit,
                }
            )
        )
    return Net(format=1, name=pn.name, places=tuple(places), transitions=tuple(transitions))


def snakes_enabled(pn: Any) -> set[str]:
    """Names of the transitions SNAKES finds enabled in its current marking.

    Args:
        pn: A SNAKES net built by :func:`to_snakes`.

    Returns:
        Transition names.

    Note:
        Enabledness is asked through ``Transition.modes()``: SNAKES's
        ``Transition.enabled(binding)`` ignores ``Test`` (read) arcs, whose token flow is
        empty, and would call a read arc on an empty place enabled. ``modes()`` in turn returns
        no mode for a transition without input arcs, which is always enabled in a P/T net
        (SNAKES's ``enabled`` is right there, as no read arc can be involved).
    """
    return {t.name for t in pn.transition() if _snakes_is_enabled(snakes_nets(), t)}


def _snakes_is_enabled(sn: Any, t: Any) -> bool:
    if not t.input():
        return bool(t.enabled(sn.Substitution()))
    return bool(t.modes())


def snakes_fire(pn: Any, transition: str) -> None:
    """Fire a transition of a constant-arc SNAKES net in place.

    Args:
        pn: A SNAKES net built by :func:`to_snakes`.
        transition: Its name.

    Raises:
        ValueError: SNAKES finds it disabled.
    """
    sn = snakes_nets()
    t = pn.transition(transition)
    if not _snakes_is_enabled(sn, t):
        raise ValueError(f"SNAKES: transition {transition!r} is not enabled")
    t.fire(sn.Substitution())


def snakes_marking(pn: Any, places: Sequence[str]) -> tuple[int, ...]:
    """Token counts of ``places`` (complement places excluded unless named).

    Args:
        pn: A SNAKES net.
        places: Place names, in the order wanted (e.g. ``cnet.places``).

    Returns:
        The counts, comparable to an engine :class:`~smartloc.net.engine.Marking`.
    """
    return tuple(len(pn.place(p).tokens) for p in places)
