"""The abstract syntax of the property language: marking predicates and CTL formulas.

Every node is a frozen dataclass, so formulas are hashable values (the checker caches the
satisfaction set of each sub-formula) and compare by structure. Nodes that name a place, a
transition or an event keep the character offset of the name in the source text (``pos``,
excluded from equality) so an unknown name is reported at its column.

:func:`to_text` prints a formula back in the concrete syntax of :mod:`smartloc.net.ctl.grammar`;
``parse_formula(to_text(f)) == f`` for every formula.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Literal

__all__ = [
    "COMPARISONS",
    "SHORTCUTS",
    "Atom",
    "BinBool",
    "BinExpr",
    "BoolConst",
    "Compare",
    "Deadlock",
    "Enabled",
    "Expr",
    "Fireable",
    "Formula",
    "Initial",
    "Next",
    "Not",
    "Num",
    "PlaceRef",
    "Shortcut",
    "TokensAtMost",
    "Unary",
    "Until",
    "names_in",
    "subformulas",
    "to_text",
]

#: Comparison operators of marking predicates.
COMPARISONS: tuple[str, ...] = ("==", "!=", "<=", ">=", "<", ">")

#: Shortcut names and the kind of argument each takes (``None``: no argument).
SHORTCUTS: dict[str, Literal["int", "transition", "formula"] | None] = {
    "safe": None,
    "deadlock_free": None,
    "reversible": None,
    "bounded": "int",
    "live": "transition",
    "invariant": "formula",
    "reachable": "formula",
}


# --------------------------------------------------------------------------- expressions
@dataclass(frozen=True)
class Num:
    """An integer constant in a marking expression."""

    value: int


@dataclass(frozen=True)
class PlaceRef:
    """The number of tokens in a place."""

    name: str
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class BinExpr:
    """``left op right`` with ``op`` one of ``+``, ``-``, ``*``."""

    op: Literal["+", "-", "*"]
    left: Expr
    right: Expr


#: A marking expression: integers, token counts, sums, differences and products.
Expr = Num | PlaceRef | BinExpr


# --------------------------------------------------------------------------- formulas
@dataclass(frozen=True)
class BoolConst:
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class Compare:
    """A marking predicate ``left op right``, e.g. ``P5 + P6 + P7 + P8 == 1``.

    A bare place name ``P1`` is parsed as ``P1 >= 1``.
    """

    left: Expr
    op: Literal["==", "!=", "<=", ">=", "<", ">"]
    right: Expr


@dataclass(frozen=True)
class Enabled:
    """``enabled(t)``: transition ``t`` is enabled in the marking (engine semantics)."""

    transition: str
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Fireable:
    """``fireable(t)``: some edge leaving the state fires ``t``.

    On the plain graph this is the same as ``enabled(t)``; on the behaviour graph it means some
    cycle (events, dispatch and closure) from this stable marking fires ``t``.
    """

    transition: str
    pos: int = field(default=0, compare=False)


@dataclass(frozen=True)
class Deadlock:
    """``deadlock``: no edge leaving the state fires any transition."""


@dataclass(frozen=True)
class Initial:
    """``initial``: the state is an initial state of the graph."""


@dataclass(frozen=True)
class TokensAtMost:
    """Every place holds at most ``bound`` tokens (the body of ``bounded(k)`` and ``safe``)."""

    bound: int


@dataclass(frozen=True)
class Not:
    """``!f``."""

    arg: Formula


@dataclass(frozen=True)
class BinBool:
    """``left op right`` with ``op`` one of ``&``, ``|``, ``->``, ``<->``."""

    op: Literal["&", "|", "->", "<->"]
    left: Formula
    right: Formula


@dataclass(frozen=True)
class Unary:
    """``EF f``, ``AF f``, ``EG f`` or ``AG f``."""

    op: Literal["EF", "AF", "EG", "AG"]
    arg: Formula


@dataclass(frozen=True)
class Next:
    """``EX f`` / ``AX f``, optionally along edges whose label holds ``events``.

    ``EX[LocSucc] f``: some edge whose label contains ``LocSucc`` leads to a state satisfying
    ``f``. With several names (``AX[LocSucc, Obstacles] f``) the edge label must contain all.
    """

    quantifier: Literal["E", "A"]
    arg: Formula
    events: tuple[str, ...] = ()
    pos: tuple[int, ...] = field(default=(), compare=False)


@dataclass(frozen=True)
class Until:
    """``E[left U right]`` / ``A[left U right]``."""

    quantifier: Literal["E", "A"]
    left: Formula
    right: Formula


@dataclass(frozen=True)
class Shortcut:
    """A named property (``safe``, ``bounded(2)``, ``live(t5)``, ``invariant(P1 + P2 == 1)``).

    Expanded into plain CTL by :func:`smartloc.net.ctl.shortcuts.expand`.
    """

    name: str
    arg: int | str | Formula | None = None
    pos: int = field(default=0, compare=False)


#: Atomic formulas (no sub-formula).
Atom = BoolConst | Compare | Enabled | Fireable | Deadlock | Initial | TokensAtMost

#: Any formula of the property language.
Formula = Atom | Not | BinBool | Unary | Next | Until | Shortcut


def subformulas(f: Formula) -> Iterator[Formula]:
    """Yield the direct sub-formulas of ``f``."""
    if isinstance(f, Not | Unary | Next):
        yield f.arg
    elif isinstance(f, BinBool | Until):
        yield f.left
        yield f.right
    elif isinstance(f, Shortcut) and not isinstance(f.arg, int | str | None):
        yield f.arg


def _expr_names(e: Expr) -> Iterator[tuple[str, str, int]]:
    if isinstance(e, PlaceRef):
        yield "place", e.name, e.pos
    elif isinstance(e, BinExpr):
        yield from _expr_names(e.left)
        yield from _expr_names(e.right)


def names_in(f: Formula) -> Iterator[tuple[str, str, int]]:
    """Yield ``(kind, name, pos)`` for every name the formula uses.

    ``kind`` is ``"place"``, ``"transition"`` or ``"event"``; ``pos`` is the character offset in
    the source text.
    """
    if isinstance(f, Compare):
        yield from _expr_names(f.left)
        yield from _expr_names(f.right)
    elif isinstance(f, Enabled | Fireable):
        yield "transition", f.transition, f.pos
    elif isinstance(f, Next):
        positions = f.pos or (0,) * len(f.events)
        for name, pos in zip(f.events, positions, strict=True):
            yield "event", name, pos
    elif isinstance(f, Shortcut) and f.name == "live" and isinstance(f.arg, str):
        yield "transition", f.arg, f.pos
    for sub in subformulas(f):
        yield from names_in(sub)


# --------------------------------------------------------------------------- printing
_NAME_OK = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.")


def _name(name: str) -> str:
    from smartloc.net.ctl.grammar import KEYWORDS

    if name and name not in KEYWORDS and not name[0].isdigit() and set(name) <= _NAME_OK:
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _expr_text(e: Expr, parent: int = 0) -> str:
    if isinstance(e, Num):
        return str(e.value) if e.value >= 0 else f"(0 - {-e.value})"
    if isinstance(e, PlaceRef):
        return _name(e.name)
    if e.op == "-" and e.left == Num(0):
        return "-" + _expr_text(e.right, 3)
    prec = 2 if e.op == "*" else 1
    text = f"{_expr_text(e.left, prec)} {e.op} {_expr_text(e.right, prec + 1)}"
    return f"({text})" if prec < parent else text


_BOOL_PREC = {"<->": 1, "->": 2, "|": 3, "&": 4}


def to_text(f: Formula, parent: int = 0) -> str:
    """Print a formula in the concrete syntax (minimal parentheses)."""
    text: str
    prec = 9
    if isinstance(f, BoolConst):
        text = "true" if f.value else "false"
    elif isinstance(f, Compare):
        if f.op == ">=" and isinstance(f.left, PlaceRef) and f.right == Num(1):
            text = _name(f.left.name)
        else:
            text = f"{_expr_text(f.left)} {f.op} {_expr_text(f.right)}"
            prec = 7
    elif isinstance(f, Enabled):
        text = f"enabled({_name(f.transition)})"
    elif isinstance(f, Fireable):
        text = f"fireable({_name(f.transition)})"
    elif isinstance(f, Deadlock):
        text = "deadlock"
    elif isinstance(f, Initial):
        text = "initial"
    elif isinstance(f, TokensAtMost):
        text = f"tokens_at_most({f.bound})"
    elif isinstance(f, Not):
        text = "!" + to_text(f.arg, 8)
        prec = 8
    elif isinstance(f, BinBool):
        prec = _BOOL_PREC[f.op]
        # '->' is right-associative, the others left-associative.
        lp, rp = (prec + 1, prec) if f.op == "->" else (prec, prec + 1)
        text = f"{to_text(f.left, lp)} {f.op} {to_text(f.right, rp)}"
    elif isinstance(f, Unary):
        text = f"{f.op} {to_text(f.arg, 8)}"
        prec = 8
    elif isinstance(f, Next):
        label = "[" + ", ".join(_name(e) for e in f.events) + "]" if f.events else ""
        text = f"{f.quantifier}X{label} {to_text(f.arg, 8)}"
        prec = 8
    elif isinstance(f, Until):
        text = f"{f.quantifier}[{to_text(f.left)} U {to_text(f.right)}]"
    else:
        if f.arg is None:
            text = f.name  # also bare `live`
        elif isinstance(f.arg, int):
            text = f"{f.name}({f.arg})"
        elif isinstance(f.arg, str):
            text = f"{f.name}({_name(f.arg)})"
        else:
            text = f"{f.name}({to_text(f.arg)})"
    return f"({text})" if prec < parent else text
