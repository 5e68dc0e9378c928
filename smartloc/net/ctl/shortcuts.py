"""The property shortcuts, expanded into plain CTL.

| shortcut | meaning | expansion |
|---|---|---|
| ``safe`` | every place holds at most one token | ``AG tokens_at_most(1)`` |
| ``bounded(k)`` | every place holds at most ``k`` tokens | ``AG tokens_at_most(k)`` |
| ``deadlock_free`` | every reachable state has an edge that fires something | ``AG !deadlock`` |
| ``reversible`` | the initial state can be reached again from every state | ``AG EF initial`` |
| ``live(t)`` | ``t`` can fire again from every reachable state (L4-live) | ``AG EF fireable(t)`` |
| ``live`` | every transition is live (MCC's LIVE) | ``live(t)`` for each ``t`` (checker) |
| ``invariant(f)`` | ``f`` holds in every reachable state | ``AG f`` |
| ``reachable(f)`` | some reachable state satisfies ``f`` | ``EF f`` |
"""

from __future__ import annotations

from smartloc.net.ctl.ast import (
    BinBool,
    Deadlock,
    Fireable,
    Formula,
    Initial,
    Next,
    Not,
    Shortcut,
    TokensAtMost,
    Unary,
    Until,
)

__all__ = ["expand", "expand_shortcut"]


def expand_shortcut(s: Shortcut) -> Formula:
    """The CTL formula a single shortcut stands for (its argument expanded too).

    Args:
        s: A shortcut node from the parser.

    Returns:
        The equivalent formula without shortcuts.

    Raises:
        ValueError: An unknown shortcut name or a wrong argument (the parser prevents both).
    """
    if s.name == "safe" and s.arg is None:
        return Unary("AG", TokensAtMost(1))
    if s.name == "bounded" and isinstance(s.arg, int):
        return Unary("AG", TokensAtMost(s.arg))
    if s.name == "deadlock_free" and s.arg is None:
        return Unary("AG", Not(Deadlock()))
    if s.name == "reversible" and s.arg is None:
        return Unary("AG", Unary("EF", Initial()))
    if s.name == "live" and isinstance(s.arg, str):
        return Unary("AG", Unary("EF", Fireable(s.arg, s.pos)))
    if s.name == "live" and s.arg is None:
        return s  # needs the graph's transitions: the checker evaluates it
    if s.name in ("invariant", "reachable") and not isinstance(s.arg, int | str | None):
        return Unary("AG" if s.name == "invariant" else "EF", expand(s.arg))
    raise ValueError(f"bad shortcut {s.name}({s.arg!r})")


def expand(f: Formula) -> Formula:
    """Replace every shortcut in ``f`` by its CTL expansion."""
    if isinstance(f, Shortcut):
        return expand_shortcut(f)  # bare `live` stays (see expand_shortcut)
    if isinstance(f, Not):
        return Not(expand(f.arg))
    if isinstance(f, BinBool):
        return BinBool(f.op, expand(f.left), expand(f.right))
    if isinstance(f, Unary):
        return Unary(f.op, expand(f.arg))
    if isinstance(f, Next):
        return Next(f.quantifier, expand(f.arg), f.events, f.pos)
    if isinstance(f, Until):
        return Until(f.quantifier, expand(f.left), expand(f.right))
    return f
