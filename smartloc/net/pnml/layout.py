"""A simple deterministic layout, so editors opening a written net show something readable."""

from __future__ import annotations

from collections import deque

from smartloc.net.model import Net

__all__ = ["layout"]


def layout(
    net: Net, *, origin: tuple[int, int] = (60, 60), spacing: tuple[int, int] = (120, 80)
) -> dict[str, tuple[int, int]]:
    """A simple layered layout: ``node id -> (x, y)`` in PNML pixels.

    Nodes are placed in columns by breadth-first distance from the initially marked places (then
    from any node not reached yet, in file order), places and transitions alternating; within a
    column, in file order. Deterministic, so the written file is stable. The origin and spacing
    are guessed defaults that look right in PIPE and most editors; pass others, or give
    :func:`~smartloc.net.pnml.dump_pnml` your own positions.

    Args:
        net: The net.
        origin: Position of the first node of the first column (pixels).
        spacing: Distance between columns and between rows (pixels).

    Returns:
        The position of every place and transition.
    """
    (x0, y0), (dx, dy) = origin, spacing
    succ: dict[str, list[str]] = {node: [] for node in (*net.place_ids, *net.transition_ids)}
    for t in net.transitions:
        for kind, place, _weight in t.arcs():
            if place not in succ:
                continue  # an arc to an unknown place (the checks report it)
            if kind == "out":
                succ[t.id].append(place)
            else:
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
        out[node] = (x0 + dx * column, y0 + dy * row)
    return out
