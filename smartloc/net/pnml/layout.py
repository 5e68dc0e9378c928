"""A simple deterministic layout, so editors opening a written net show something readable."""

from __future__ import annotations

from collections import deque

from smartloc.net.model import Net

__all__ = ["layout"]

_X0, _Y0, _DX, _DY = 60, 60, 120, 80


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
