"""Helpers shared by the CTL tests: hand-made Kripke structures and a naive reference checker."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from smartloc.net.ctl.ast import (
    BinBool,
    BinExpr,
    BoolConst,
    Compare,
    Deadlock,
    Expr,
    Formula,
    Initial,
    Next,
    Not,
    Num,
    PlaceRef,
    Unary,
    Until,
)
from smartloc.net.ctl.checker import StateSpace


def kripke(
    labels: Sequence[str],
    edges: Sequence[tuple[int, int] | tuple[int, int, str]],
    initial: Sequence[int] = (0,),
    props: Sequence[str] = ("p", "q", "r"),
) -> StateSpace:
    """A Kripke structure: ``labels[s]`` lists the propositions true in state ``s``
    (e.g. ``"pq"``); each proposition is a 0/1 'place'. Edges may carry an action name."""
    markings = np.array([[1 if p in lab else 0 for p in props] for lab in labels], dtype=np.int64)
    actions: list[str] = []
    edge_action = []
    for e in edges:
        name = e[2] if len(e) == 3 else "tau"  # type: ignore[misc]
        if name not in actions:
            actions.append(name)
        edge_action.append(actions.index(name))
    return StateSpace(
        kind="kripke",
        places=tuple(props),
        markings=markings.reshape(len(labels), len(props)),
        initial=np.array(initial, dtype=np.int64),
        edge_src=np.array([e[0] for e in edges], dtype=np.int64),
        edge_dst=np.array([e[1] for e in edges], dtype=np.int64),
        edge_action=np.array(edge_action, dtype=np.int64),
        actions=tuple(actions),
        action_labels=tuple(frozenset({a}) for a in actions),
        transitions=tuple(actions),
        events=tuple(dict.fromkeys([*actions, "a", "b"])),
    )


def _expr(space: StateSpace, e: Expr, s: int) -> int:
    if isinstance(e, Num):
        return e.value
    if isinstance(e, PlaceRef):
        return int(space.markings[s, space.places.index(e.name)])
    a, b = _expr(space, e.left, s), _expr(space, e.right, s)
    return a + b if e.op == "+" else a - b if e.op == "-" else a * b


def naive_sat(space: StateSpace, f: Formula) -> set[int]:
    """Textbook fixpoint iteration over Python sets: the independent reference.

    Maximal-path semantics: a deadlock state has no successor; EX is false there, AX true,
    EG holds at a deadlock satisfying the argument.
    """
    n = space.n_states
    states = set(range(n))
    succ: dict[int, list[tuple[int, str]]] = {s: [] for s in states}
    for src, dst, act in zip(space.edge_src, space.edge_dst, space.edge_action, strict=True):
        succ[int(src)].append((int(dst), space.actions[int(act)]))

    def step_ok(s: int, events: tuple[str, ...], target: set[int], exists: bool) -> bool:
        nxt = [d for d, a in succ[s] if set(events) <= space.action_labels[space.actions.index(a)]]
        if exists:
            return any(d in target for d in nxt)
        return all(d in target for d in nxt)

    if isinstance(f, BoolConst):
        return states if f.value else set()
    if isinstance(f, Compare):
        ops = {
            "==": lambda a, b: a == b,
            "!=": lambda a, b: a != b,
            "<=": lambda a, b: a <= b,
            ">=": lambda a, b: a >= b,
            "<": lambda a, b: a < b,
            ">": lambda a, b: a > b,
        }
        return {s for s in states if ops[f.op](_expr(space, f.left, s), _expr(space, f.right, s))}
    if isinstance(f, Deadlock):
        return {s for s in states if not succ[s]}
    if isinstance(f, Initial):
        return {int(s) for s in space.initial}
    if isinstance(f, Not):
        return states - naive_sat(space, f.arg)
    if isinstance(f, BinBool):
        a, b = naive_sat(space, f.left), naive_sat(space, f.right)
        if f.op == "&":
            return a & b
        if f.op == "|":
            return a | b
        if f.op == "->":
            return (states - a) | b
        return {s for s in states if (s in a) == (s in b)}
    if isinstance(f, Next):
        arg = naive_sat(space, f.arg)
        return {s for s in states if step_ok(s, f.events, arg, f.quantifier == "E")}
    if isinstance(f, Unary):
        arg = naive_sat(space, f.arg)
        if f.op in ("EF", "AF"):
            z: set[int] = set()
            while True:
                if f.op == "EF":
                    new = arg | {s for s in states if any(d in z for d, _ in succ[s])}
                else:
                    new = arg | {s for s in states if succ[s] and all(d in z for d, _ in succ[s])}
                if new == z:
                    return z
                z = new
        z = set(states)
        while True:
            if f.op == "EG":
                new = arg & {s for s in states if not succ[s] or any(d in z for d, _ in succ[s])}
            else:
                new = arg & {s for s in states if all(d in z for d, _ in succ[s])}
            if new == z:
                return z
            z = new
    if isinstance(f, Until):
        a, b = naive_sat(space, f.left), naive_sat(space, f.right)
        z = set()
        while True:
            if f.quantifier == "E":
                new = b | (a & {s for s in states if any(d in z for d, _ in succ[s])})
            else:
                new = b | (a & {s for s in states if succ[s] and all(d in z for d, _ in succ[s])})
            if new == z:
                return z
            z = new
    raise TypeError(f)


__all__ = ["BinExpr", "kripke", "naive_sat"]
