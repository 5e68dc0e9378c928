"""The PIPE export: PIPE's dialect, same plain interleaving behaviour, losses listed."""

from __future__ import annotations

from collections import deque

from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.net.model import Net, Place, Transition
from smartloc.net.pnml import dump_pnml, parse_pnml, pipe_losses
from smartloc.net.yaml_io import load_net_yaml
from tests.conftest import REPO

Marking = tuple[int, ...]


def _reachable(net: Net, limit: int = 5000) -> set[tuple[tuple[str, int], ...]] | None:
    """Plain interleaving reachable markings (events ignored), by a tiny independent BFS."""
    ids = net.place_ids
    index = {p: i for i, p in enumerate(ids)}
    caps = [p.capacity for p in net.places]

    def enabled(m: Marking, t: Transition) -> bool:
        if any(m[index[p]] < w for p, w in (*t.inputs.items(), *t.read.items())):
            return False
        if any(m[index[p]] >= w for p, w in t.inhibit.items()):
            return False
        after = fire(m, t)
        return all(c is None or v <= c for v, c in zip(after, caps, strict=True))

    def fire(m: Marking, t: Transition) -> Marking:
        out = list(m)
        for p, w in t.inputs.items():
            out[index[p]] -= w
        for p, w in t.outputs.items():
            out[index[p]] += w
        return tuple(out)

    start = tuple(p.tokens for p in net.places)
    seen = {start}
    queue = deque([start])
    while queue:
        m = queue.popleft()
        for t in net.transitions:
            if enabled(m, t):
                n = fire(m, t)
                if n not in seen:
                    if len(seen) >= limit:
                        return None
                    seen.add(n)
                    queue.append(n)
    return {tuple(zip(ids, m, strict=True)) for m in seen}


def _pipe_view(net: Net) -> Net:
    doc = parse_pnml(dump_pnml(net, dialect="pipe").encode(), "view.xml", check=False)
    assert doc.dialect == "pipe"
    return doc.net


def test_shipped_net_has_the_same_plain_state_space_in_pipe() -> None:
    net = load_net_yaml(REPO / "nets" / "smart_localization.yaml")
    view = _pipe_view(net)
    assert view.place_ids == net.place_ids
    assert view.transition_ids == net.transition_ids
    assert all(not t.read and t.event is None for t in view.transitions)
    states = _reachable(net)
    assert states is not None and len(states) > 1
    assert _reachable(view) == states


def test_read_arcs_fold_into_input_output_pairs() -> None:
    net = Net.model_validate(
        {
            "format": 1,
            "name": "fold",
            "places": [{"id": "a", "tokens": 3}, {"id": "b", "capacity": 2}],
            "transitions": [
                {
                    "id": "t",
                    "event": "E",
                    "priority": 2,
                    "in": {"a": 1},
                    "read": {"a": 2},
                    "inhibit": {"b": 2},
                    "out": ["b"],
                },
            ],
            "actions": {"a": {"motion": "random"}},
        }
    )
    t = _pipe_view(net).transition("t")
    assert (t.inputs, t.outputs, t.inhibit) == ({"a": 2}, {"b": 1, "a": 1}, {"b": 2})
    assert _pipe_view(net).place("b").capacity == 2
    losses = pipe_losses(net)
    assert losses[0].startswith("1 event label dropped (t)")
    assert "transition priorities dropped (PIPE writes priority 1 for all)" in losses
    assert "1 read arc written as input+output arc pairs (same interleaving behaviour)" in losses
    assert "actions of 1 place(s) dropped" in losses


def test_labels_default_to_ids_in_pipe() -> None:
    net = Net(format=1, name="n", places=(Place(id="P1", tokens=1),))
    assert _pipe_view(net).place("P1").label == "P1"
    assert pipe_losses(net) == []


_ids = st.sampled_from([f"p{i}" for i in range(4)])
_arcs = st.dictionaries(_ids, st.integers(1, 2), max_size=2)


@st.composite
def _bounded_nets(draw: st.DrawFn) -> Net:
    places = [Place(id=f"p{i}", tokens=draw(st.integers(0, 2)), capacity=3) for i in range(4)]
    transitions = [
        Transition.model_validate(
            {
                "id": f"t{j}",
                "in": draw(_arcs),
                "out": draw(_arcs),
                "read": draw(_arcs),
                "inhibit": draw(_arcs),
            }
        )
        for j in range(draw(st.integers(1, 4)))
    ]
    return Net(format=1, name="r", places=tuple(places), transitions=tuple(transitions))


@settings(max_examples=40, deadline=None)
@given(_bounded_nets())
def test_pipe_view_keeps_the_plain_state_space(net: Net) -> None:
    assert _reachable(_pipe_view(net)) == _reachable(net)
