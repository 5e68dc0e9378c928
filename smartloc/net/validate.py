"""Semantic checks of a net, whatever it was read from (YAML, PNML or built in Python).

The pydantic model checks each element on its own (types, non-negative tokens, weights >= 1);
:func:`check_net` checks the net as a whole and returns every problem as a
:class:`~smartloc.errors.Diagnostic` with a key path (``transitions[2].in.P7``), the element id
and a hint. File readers locate those paths in the file; :func:`ensure_valid` raises them as one
:class:`~smartloc.errors.NetFileError`.

Every check is an error (a net with any of them is refused). The rules, in plain words:

- ids are unique among places, among transitions, and between places and transitions (property
  formulas name both), and contain no whitespace; the net has at least one place;
- every arc and every action names an existing place (with a did-you-mean);
- a place's capacity is at least its initial tokens;
- an event transition has at least one arc (else dispatching its event does nothing);
- an immediate transition (no event) that, once enabled, stays enabled fires forever in the
  closure (a livelock): one whose firing takes no tokens away from any place (outputs >= inputs
  place by place; e.g. no arcs at all, only read arcs, or outputs equal to inputs), unless a
  place it fills has a capacity or an inhibitor arc of the transition that eventually stops
  it. These *closure checks* can be turned off for plain P/T nets from other tools
  (``closure_checks=False``);
- a read arc and an input arc on the same place: the transition needs ``max(read, in)``
  tokens and consumes ``in``. With ``read <= in`` the read arc adds nothing and is refused as
  redundant; with ``read > in`` it is meaningful (need more than you take) and allowed;
- an inhibitor arc of weight ``n`` enables the transition only while the place holds fewer
  than ``n`` tokens (``n = 1`` is the classical zero test). When the same transition needs at
  least ``n`` tokens there (input or read arc), it can never fire: refused;
- an output arc that puts more tokens into a place than its capacity (net of what the
  transition takes) makes the transition dead: refused;
- property names are unique;
- token counts, capacities, arc weights and priorities are at most 2^31 - 1 in size (the
  engine counts in 64-bit integers).
"""

from __future__ import annotations

import difflib
from collections import Counter

from smartloc.errors import Diagnostic, NetFileError
from smartloc.net.model import Net, Transition

__all__ = ["check_net", "ensure_valid"]


def _did_you_mean(name: str, known: list[str]) -> str:
    close = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
    if close:
        return f"did you mean {' or '.join(repr(c) for c in close)}?"
    if not known:
        return "the net has no places; add one under `places`"
    shown = ", ".join(known[:12]) + (", ..." if len(known) > 12 else "")
    return f"known places: {shown}"


def _check_ids(net: Net) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    if not net.places:
        out.append(
            Diagnostic(
                "the net has no places",
                path=("places",),
                hint="add at least one place, e.g. `places: [{id: P1, tokens: 1}]`",
            )
        )
    first_place: dict[str, int] = {}
    for i, place in enumerate(net.places):
        if any(c.isspace() for c in place.id):
            out.append(
                Diagnostic(
                    f"place id {place.id!r} contains whitespace",
                    path=("places", i, "id"),
                    element=place.id,
                    hint="use letters, digits and _ only, e.g. P_start",
                )
            )
        if place.id in first_place:
            out.append(
                Diagnostic(
                    f"duplicate place id {place.id!r} (also places[{first_place[place.id]}])",
                    path=("places", i, "id"),
                    element=place.id,
                    hint="every place needs its own id; rename one of them",
                )
            )
        else:
            first_place[place.id] = i
    first_transition: dict[str, int] = {}
    for i, tr in enumerate(net.transitions):
        if any(c.isspace() for c in tr.id):
            out.append(
                Diagnostic(
                    f"transition id {tr.id!r} contains whitespace",
                    path=("transitions", i, "id"),
                    element=tr.id,
                    hint="use letters, digits and _ only, e.g. t_start",
                )
            )
        if tr.id in first_transition:
            out.append(
                Diagnostic(
                    f"duplicate transition id {tr.id!r} (also"
                    f" transitions[{first_transition[tr.id]}])",
                    path=("transitions", i, "id"),
                    element=tr.id,
                    hint="every transition needs its own id; rename one of them",
                )
            )
        else:
            first_transition[tr.id] = i
        if tr.id in first_place:
            out.append(
                Diagnostic(
                    f"id {tr.id!r} is used by both a place (places[{first_place[tr.id]}]) and"
                    " this transition",
                    path=("transitions", i, "id"),
                    element=tr.id,
                    hint="places and transitions share one name space (property formulas"
                    " name both); rename one of them",
                )
            )
        if tr.event is not None and any(c.isspace() for c in tr.event):
            out.append(
                Diagnostic(
                    f"event name {tr.event!r} contains whitespace",
                    path=("transitions", i, "event"),
                    element=tr.id,
                    hint="event names are single words, e.g. LocSucc",
                )
            )
    return out


def _check_closure(i: int, tr: Transition, capacity: dict[str, int | None]) -> list[Diagnostic]:
    """An immediate transition that, once enabled, stays enabled: it fires forever.

    Firing changes place ``p`` by ``out(p) - in(p)``. When no place loses tokens, every input
    and read arc stays covered after firing; only a place that *gains* tokens can then stop
    the transition, through a capacity or an inhibitor arc on it. Without either, the closure
    never ends once the transition is enabled.
    """
    places = set(tr.inputs) | set(tr.outputs)
    change = {p: tr.outputs.get(p, 0) - tr.inputs.get(p, 0) for p in places}
    if any(c < 0 for c in change.values()):
        return []  # it uses up tokens: it stops
    gaining = [p for p, c in change.items() if c > 0]
    if any(capacity.get(p) is not None or p in tr.inhibit for p in gaining):
        return []  # a capacity or an inhibitor on a place it fills stops it
    if not (tr.inputs or tr.read or tr.inhibit):
        message = (
            f"immediate transition {tr.id!r} is always enabled: with no input, read or"
            " inhibitor arc it fires forever in the closure"
        )
        hint = "give it an `event`, or an `in`, `read` or `inhibit` arc that guards it"
        path: tuple[str | int, ...] = ("transitions", i, "id")
    elif not gaining:
        message = (
            f"immediate transition {tr.id!r} leaves the marking unchanged (its outputs equal"
            " its inputs), so once enabled it fires forever in the closure"
        )
        hint = (
            "use a `read` arc to test a place without consuming it, or give the transition"
            " an `event`"
        )
        path = ("transitions", i, "out") if tr.outputs else ("transitions", i, "id")
    else:
        message = (
            f"immediate transition {tr.id!r} never takes more tokens than it gives back, so"
            " once enabled it stays enabled and fires forever in the closure"
        )
        hint = (
            "let it consume a token it does not give back, put a capacity or an inhibitor"
            " arc on a place it fills, or give it an `event`"
        )
        path = ("transitions", i, "out")
    return [Diagnostic(message, path=path, element=tr.id, hint=hint)]


def _check_arcs(net: Net, *, closure_checks: bool) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    known = list(dict.fromkeys(net.place_ids))
    known_set = set(known)
    capacity = {p.id: p.capacity for p in net.places}
    for i, tr in enumerate(net.transitions):
        for kind, place, _weight in tr.arcs():
            if place not in known_set:
                out.append(
                    Diagnostic(
                        f"{kind} arc to unknown place {place!r}",
                        path=("transitions", i, kind, place),
                        element=tr.id,
                        hint=_did_you_mean(place, known),
                    )
                )
        has_guard = bool(tr.inputs or tr.read or tr.inhibit)
        if tr.event is not None and not has_guard and not tr.outputs:
            out.append(
                Diagnostic(
                    f"event transition {tr.id!r} has no arcs, so its event does nothing",
                    path=("transitions", i, "id"),
                    element=tr.id,
                    hint="connect it to places with `in`, `out`, `read` or `inhibit`, or remove it",
                )
            )
        if closure_checks and tr.event is None:
            out.extend(_check_closure(i, tr, capacity))
        for place, r in tr.read.items():
            w = tr.inputs.get(place)
            if w is not None and r <= w:
                out.append(
                    Diagnostic(
                        f"read arc to {place!r} is redundant: the input arc already needs"
                        f" {w} token{'s' if w != 1 else ''} there",
                        path=("transitions", i, "read", place),
                        element=tr.id,
                        hint="remove the read arc (a read weight above the input weight"
                        " means 'need more than you take' and is allowed)",
                    )
                )
        for place, n in tr.inhibit.items():
            need = max(tr.inputs.get(place, 0), tr.read.get(place, 0))
            if need >= n:
                out.append(
                    Diagnostic(
                        f"transition {tr.id!r} can never fire: it needs {need} token"
                        f"{'s' if need != 1 else ''} in {place!r} but its inhibitor arc"
                        f" allows only fewer than {n}",
                        path=("transitions", i, "inhibit", place),
                        element=tr.id,
                        hint="raise the inhibitor weight above the tokens it needs, or"
                        " remove one of the arcs",
                    )
                )
        for place, w in tr.outputs.items():
            cap = capacity.get(place)
            if cap is not None and w - tr.inputs.get(place, 0) > cap:
                out.append(
                    Diagnostic(
                        f"transition {tr.id!r} can never fire: it puts {w} tokens into"
                        f" {place!r} whose capacity is {cap}",
                        path=("transitions", i, "out", place),
                        element=tr.id,
                        hint="lower the output weight or raise the place's capacity",
                    )
                )
    return out


def _check_places(net: Net) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    for i, place in enumerate(net.places):
        if place.capacity is not None and place.tokens > place.capacity:
            out.append(
                Diagnostic(
                    f"place {place.id!r} starts with {place.tokens} tokens but its capacity"
                    f" is {place.capacity}",
                    path=("places", i, "capacity"),
                    element=place.id,
                    hint=f"raise the capacity to at least {place.tokens} or lower `tokens`",
                )
            )
    known = list(dict.fromkeys(net.place_ids))
    for place_id in net.actions:
        if place_id not in known:
            out.append(
                Diagnostic(
                    f"action on unknown place {place_id!r}",
                    path=("actions", place_id),
                    element=place_id,
                    hint=_did_you_mean(place_id, known),
                )
            )
    return out


#: Largest token count, capacity, arc weight or |priority| a net may hold: the engine and the
#: analyses count in 64-bit integers, and sums of a few such numbers must not overflow.
MAX_COUNT = 2**31 - 1


def _too_large(what: str, value: int, path: tuple[str | int, ...], element: str) -> Diagnostic:
    return Diagnostic(
        f"{what} {value} is more than smartloc can count (at most {MAX_COUNT:,})",
        path=path,
        element=element,
        hint=f"use a number of at most {MAX_COUNT} (2^31 - 1)",
    )


def _check_sizes(net: Net) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    for i, place in enumerate(net.places):
        if place.tokens > MAX_COUNT:
            path: tuple[str | int, ...] = ("places", i, "tokens")
            out.append(_too_large("initial tokens", place.tokens, path, place.id))
        if place.capacity is not None and place.capacity > MAX_COUNT:
            path = ("places", i, "capacity")
            out.append(_too_large("capacity", place.capacity, path, place.id))
    for i, tr in enumerate(net.transitions):
        if abs(tr.priority) > MAX_COUNT:
            path = ("transitions", i, "priority")
            out.append(_too_large("priority (magnitude)", abs(tr.priority), path, tr.id))
        for kind, arc_place, weight in tr.arcs():
            if weight > MAX_COUNT:
                path = ("transitions", i, kind, arc_place)
                what = f"{kind} arc weight for {arc_place!r}"
                out.append(_too_large(what, weight, path, tr.id))
    return out


def _check_properties(net: Net) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    counts = Counter(p.name for p in net.properties)
    seen: set[str] = set()
    for i, prop in enumerate(net.properties):
        if counts[prop.name] > 1 and prop.name in seen:
            out.append(
                Diagnostic(
                    f"duplicate property name {prop.name!r}",
                    path=("properties", i, "name"),
                    element=prop.name,
                    hint="property names appear in reports and JUnit files; make them unique",
                )
            )
        seen.add(prop.name)
    return out


def check_net(net: Net, *, closure_checks: bool = True) -> list[Diagnostic]:
    """Every semantic problem of a net (see the module docstring for the rules).

    Args:
        net: The net, from any source.
        closure_checks: Also refuse immediate transitions that would fire forever in the
            closure (once enabled they stay enabled). These matter only when
            the net *runs*; turn them off to analyse a plain P/T net from another tool, whose
            unlabelled transitions are not meant as immediate.

    Returns:
        The problems, in the order ids, places and actions, arcs, properties; each with a key
        path in the YAML layout, the element id and a hint. Empty when the net is valid.

    Example:
        >>> from smartloc.net.model import Net
        >>> net = Net.model_validate({"format": 1, "places": [{"id": "P1"}],
        ...     "transitions": [{"id": "t1", "event": "Go", "in": ["P2"]}]})
        >>> [d.format() for d in check_net(net)]
        ["<input>: transitions[0].in.P2: in arc to unknown place 'P2' (hint: did you mean 'P1'?)"]
    """
    return [
        *_check_ids(net),
        *_check_sizes(net),
        *_check_places(net),
        *_check_arcs(net, closure_checks=closure_checks),
        *_check_properties(net),
    ]


def ensure_valid(net: Net, file: str | None = None, *, closure_checks: bool = True) -> Net:
    """Return the net unchanged when :func:`check_net` finds nothing; raise otherwise.

    Args:
        net: The net to check.
        file: The file it came from, put into every diagnostic.
        closure_checks: See :func:`check_net`.

    Raises:
        NetFileError: Holding every problem found.
    """
    problems = check_net(net, closure_checks=closure_checks)
    if problems:
        if file is not None:
            problems = [
                Diagnostic(
                    message=d.message,
                    file=d.file or file,
                    line=d.line,
                    column=d.column,
                    path=d.path,
                    hint=d.hint,
                    element=d.element,
                )
                for d in problems
            ]
        raise NetFileError(problems)
    return net
