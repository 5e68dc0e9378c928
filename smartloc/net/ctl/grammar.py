"""A recursive-descent parser for the property language (no ``eval``, no parser generator).

Grammar, loosest binding first (``->`` is right-associative, the other binary operators are
left-associative; unary operators bind tighter than every binary one, so ``AG P12 -> P9`` is
``(AG P12) -> P9`` — write ``AG (P12 -> P9)``)::

    formula    := iff
    iff        := implies ("<->" implies)*
    implies    := or ("->" implies)?
    or         := and (("|" | "||" | "or") and)*
    and        := unary (("&" | "&&" | "and") unary)*
    unary      := ("!" | "not") unary
                | ("EX" | "AX") ("[" NAME ("," NAME)* "]")? unary
                | ("EF" | "AF" | "EG" | "AG") unary
                | ("E" | "A") "[" formula "U" formula "]"
                | primary
    primary    := "(" formula ")" | "true" | "false" | "deadlock" | "initial"
                | ("enabled" | "fireable" | "live") "(" NAME ")"
                | "bounded" "(" INT ")" | ("invariant" | "reachable") "(" formula ")"
                | "safe" | "deadlock_free" | "reversible"
                | expr (("==" | "=" | "!=" | "<=" | ">=" | "<" | ">") expr)?
    expr       := term (("+" | "-") term)*
    term       := factor ("*" factor)*
    factor     := INT | NAME | "-" factor | "(" expr ")"

A bare place name is the predicate ``P >= 1`` ("P is marked"); a sum without a comparison is an
error. ``NAME`` is ``[A-Za-z_][A-Za-z0-9_.]*`` or a double-quoted string (for ids that clash
with a keyword or contain other characters, e.g. ``"A"`` or ``"p-1"``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, cast

from smartloc.errors import Diagnostic, FormulaError
from smartloc.net.ctl.ast import (
    SHORTCUTS,
    BinBool,
    BinExpr,
    BoolConst,
    Compare,
    Deadlock,
    Enabled,
    Expr,
    Fireable,
    Formula,
    Initial,
    Next,
    Not,
    Num,
    PlaceRef,
    Shortcut,
    Unary,
    Until,
    subformulas,
)

__all__ = [
    "KEYWORDS",
    "MAX_DEPTH",
    "MAX_NESTING",
    "FormulaLocation",
    "formula_depth",
    "parse_formula",
]

#: Deepest nesting of parentheses and prefix operators the parser accepts.
MAX_NESTING: int = 60

#: Deepest syntax tree accepted (long ``&``/``|`` chains nest too); deeper formulas would
#: exhaust the recursion of the checker. Split such a formula into several properties, or use
#: the ``live`` shortcut for "every transition is live".
MAX_DEPTH: int = 250

#: Words that are not names (quote a place called like one: ``"EF"``). ``E`` and ``A`` are
#: path quantifiers only when ``[`` follows, names otherwise.
KEYWORDS: frozenset[str] = frozenset(
    {"EX", "AX", "EF", "AF", "EG", "AG", "U", "true", "false", "not", "and", "or"}
    | {"deadlock", "initial", "enabled", "fireable"}
    | set(SHORTCUTS)
)

_SYMBOLS = ("<->", "->", "&&", "||", "==", "!=", "<=", ">=", "(", ")", "[", "]", ",")
_SYMBOLS_1 = ("!", "&", "|", "<", ">", "=", "+", "-", "*")
_NAME_START = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_"
_NAME_CHARS = _NAME_START + "0123456789."


@dataclass(frozen=True)
class FormulaLocation:
    """Where a formula came from, to locate its errors.

    Attributes:
        file: The file holding it (``None`` for the command line).
        line: 1-based line of the formula's text in that file.
        column: 1-based column where the formula's text starts on that line.
        path: Key path of the formula, e.g. ``("properties", 3, "formula")``.
        source: What to call the formula in messages (e.g. ``property 'safe'``).
    """

    file: str | None = None
    line: int | None = None
    column: int | None = None
    path: tuple[str | int, ...] = ()
    source: str = "formula"


@dataclass(frozen=True)
class _Token:
    kind: Literal["name", "qname", "int", "sym", "end"]
    text: str
    pos: int

    def describe(self) -> str:
        if self.kind == "end":
            return "the end of the formula"
        if self.kind == "int":
            return f"the number {self.text}"
        if self.kind in ("name", "qname"):
            return f"'{self.text}'"
        return f"'{self.text}'"


class _ParseError(Exception):
    def __init__(self, pos: int, message: str, hint: str = "") -> None:
        super().__init__(message)
        self.pos = pos
        self.message = message
        self.hint = hint


def _tokenize(text: str) -> list[_Token]:
    tokens: list[_Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if c in _NAME_START:
            j = i + 1
            while j < n and text[j] in _NAME_CHARS:
                j += 1
            tokens.append(_Token("name", text[i:j], i))
            i = j
            continue
        if c.isdigit():
            j = i + 1
            while j < n and text[j].isdigit():
                j += 1
            if j < n and text[j] in _NAME_START:
                raise _ParseError(
                    i,
                    f"'{text[i : j + 1]}...' is neither a number nor a name",
                    hint='names start with a letter or _; quote other ids, e.g. "2a"',
                )
            tokens.append(_Token("int", text[i:j], i))
            i = j
            continue
        if c == '"':
            j, out = i + 1, []
            while j < n and text[j] != '"':
                if text[j] == "\\" and j + 1 < n:
                    j += 1
                out.append(text[j])
                j += 1
            if j >= n:
                raise _ParseError(i, "unterminated quoted name", hint='close it with "')
            if not out:
                raise _ParseError(i, "empty quoted name")
            tokens.append(_Token("qname", "".join(out), i))
            i = j + 1
            continue
        for sym in _SYMBOLS:
            if text.startswith(sym, i):
                tokens.append(_Token("sym", sym, i))
                i += len(sym)
                break
        else:
            if c in _SYMBOLS_1:
                tokens.append(_Token("sym", c, i))
                i += 1
            else:
                raise _ParseError(i, f"unexpected character {c!r}")
    tokens.append(_Token("end", "", n))
    return tokens


_CMP_ALIASES = {"=": "=="}
_CMPS = ("==", "=", "!=", "<=", ">=", "<", ">")
_ATOM_START = "a place, a number, '(', '!', true, false or a CTL operator (EF, AG, E[...U...], ...)"


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0
        self.furthest: _ParseError | None = None
        self.depth = 0

    # -- token helpers
    @property
    def tok(self) -> _Token:
        return self.tokens[self.i]

    def peek(self, k: int = 1) -> _Token:
        return self.tokens[min(self.i + k, len(self.tokens) - 1)]

    def is_sym(self, *syms: str) -> bool:
        return self.tok.kind == "sym" and self.tok.text in syms

    def is_word(self, *words: str) -> bool:
        return self.tok.kind == "name" and self.tok.text in words

    def advance(self) -> _Token:
        tok = self.tok
        self.i += 1
        return tok

    def fail(self, expected: str) -> _ParseError:
        return _ParseError(self.tok.pos, f"expected {expected} but found {self.tok.describe()}")

    def expect_sym(self, sym: str, context: str = "") -> _Token:
        if not self.is_sym(sym):
            raise self.fail(f"'{sym}'" + (f" {context}" if context else ""))
        return self.advance()

    def name(self, what: str) -> _Token:
        tok = self.tok
        if tok.kind == "qname" or (tok.kind == "name" and tok.text not in KEYWORDS):
            return self.advance()
        if tok.kind == "name":
            raise _ParseError(
                tok.pos,
                f"expected {what} but found the keyword '{tok.text}'",
                hint=f'quote a name that is a keyword: "{tok.text}"',
            )
        raise self.fail(what)

    # -- grammar
    def parse(self) -> Formula:
        f = self.formula()
        if self.tok.kind != "end":
            raise self.fail("an operator (&, |, ->, <->) or the end of the formula")
        return f

    def formula(self) -> Formula:
        left = self.implies()
        while self.is_sym("<->"):
            self.advance()
            left = BinBool("<->", left, self.implies())
        return left

    def implies(self) -> Formula:
        # '->' is right-associative: collect the chain, then fold it from the right.
        parts = [self.disjunction()]
        while self.is_sym("->"):
            self.advance()
            parts.append(self.disjunction())
        out = parts[-1]
        for left in reversed(parts[:-1]):
            out = BinBool("->", left, out)
        return out

    def disjunction(self) -> Formula:
        left = self.conjunction()
        while self.is_sym("|", "||") or self.is_word("or"):
            self.advance()
            left = BinBool("|", left, self.conjunction())
        return left

    def conjunction(self) -> Formula:
        left = self.unary()
        while self.is_sym("&", "&&") or self.is_word("and"):
            self.advance()
            left = BinBool("&", left, self.unary())
        return left

    def unary(self) -> Formula:
        self.depth += 1
        try:
            if self.depth > MAX_NESTING:
                raise _ParseError(
                    self.tok.pos,
                    f"the formula nests more than {MAX_NESTING} levels deep",
                    hint="split it into several properties",
                )
            return self._unary()
        finally:
            self.depth -= 1

    def _unary(self) -> Formula:
        tok = self.tok
        if self.is_sym("!") or self.is_word("not"):
            self.advance()
            return Not(self.unary())
        if tok.kind == "name":
            if tok.text in ("EX", "AX"):
                self.advance()
                events: list[str] = []
                positions: list[int] = []
                if self.is_sym("["):
                    self.advance()
                    while True:
                        ev = self.name("an event name")
                        events.append(ev.text)
                        positions.append(ev.pos)
                        if self.is_sym(","):
                            self.advance()
                            continue
                        self.expect_sym("]", "to close the event list")
                        break
                quant = cast(Literal["E", "A"], tok.text[0])
                return Next(quant, self.unary(), tuple(events), tuple(positions))
            if tok.text in ("EF", "AF", "EG", "AG"):
                self.advance()
                op = cast(Literal["EF", "AF", "EG", "AG"], tok.text)
                return Unary(op, self.unary())
            if tok.text in ("E", "A") and self.peek().kind == "sym" and self.peek().text == "[":
                # 'E' and 'A' are path quantifiers only when '[' follows; else they are names.
                self.advance()
                self.advance()
                left = self.formula()
                if not self.is_word("U"):
                    raise self.fail(f"'U' inside {tok.text}[... U ...]")
                self.advance()
                right = self.formula()
                self.expect_sym("]", f"to close {tok.text}[... U ...]")
                return Until(cast(Literal["E", "A"], tok.text), left, right)
        return self.primary()

    def primary(self) -> Formula:
        tok = self.tok
        if tok.kind == "name":
            word = tok.text
            if word in ("true", "false"):
                self.advance()
                return BoolConst(word == "true")
            if word == "deadlock":
                self.advance()
                return Deadlock()
            if word == "initial":
                self.advance()
                return Initial()
            if word in ("enabled", "fireable"):
                self.advance()
                self.expect_sym("(", f"after '{word}' (write {word}(t1))")
                t = self.name("a transition name")
                self.expect_sym(")", f"to close {word}(...)")
                return Enabled(t.text, t.pos) if word == "enabled" else Fireable(t.text, t.pos)
            if word in SHORTCUTS:
                return self.shortcut(word)
        if self.is_sym("("):
            # '(' opens either a formula or an arithmetic expression: try the formula first and
            # fall back to an expression when a comparison or arithmetic operator follows.
            start = self.i
            try:
                self.advance()
                inner = self.formula()
                self.expect_sym(")", "to close '('")
                if not (self.is_sym(*_CMPS, "+", "-", "*")):
                    return inner
            except _ParseError as problem:
                self.remember(problem)
            self.i = start
            try:
                return self.comparison()
            except _ParseError as problem:
                self.remember(problem)
                assert self.furthest is not None
                raise self.furthest from None
        if tok.kind in ("name", "qname", "int") or self.is_sym("-"):
            if tok.kind == "name" and tok.text in KEYWORDS:
                raise self.fail(_ATOM_START)
            return self.comparison()
        raise self.fail(_ATOM_START)

    def remember(self, problem: _ParseError) -> None:
        if self.furthest is None or problem.pos >= self.furthest.pos:
            self.furthest = problem

    def shortcut(self, word: str) -> Formula:
        tok = self.advance()
        kind = SHORTCUTS[word]
        if kind is None or (word == "live" and not self.is_sym("(")):
            return Shortcut(word, None, tok.pos)  # bare `live`: every transition is live
        self.expect_sym("(", f"after '{word}'")
        arg: int | str | Formula
        if kind == "int":
            if self.tok.kind != "int":
                raise self.fail("a whole number of tokens (e.g. bounded(2))")
            arg = int(self.advance().text)
            pos = tok.pos
        elif kind == "transition":
            t = self.name("a transition name")
            arg, pos = t.text, t.pos
        else:
            arg, pos = self.formula(), tok.pos
        self.expect_sym(")", f"to close {word}(...)")
        return Shortcut(word, arg, pos)

    def comparison(self) -> Formula:
        start = self.tok
        left = self.expr()
        if self.is_sym(*_CMPS):
            op = _CMP_ALIASES.get(self.tok.text, self.tok.text)
            self.advance()
            right = self.expr()
            return Compare(left, cast(Literal["==", "!=", "<=", ">=", "<", ">"], op), right)
        if isinstance(left, PlaceRef):
            return Compare(left, ">=", Num(1))
        if isinstance(left, Num):
            raise _ParseError(
                start.pos,
                f"a number alone ({left.value}) is not a condition",
                hint="compare it, e.g. P1 == 1, or write true/false",
            )
        raise self.fail("a comparison (==, !=, <=, >=, <, >) after the sum")

    def expr(self) -> Expr:
        left = self.term()
        while self.is_sym("+", "-"):
            op = cast(Literal["+", "-"], self.advance().text)
            left = BinExpr(op, left, self.term())
        return left

    def term(self) -> Expr:
        left = self.factor()
        while self.is_sym("*"):
            self.advance()
            left = BinExpr("*", left, self.factor())
        return left

    def factor(self) -> Expr:
        self.depth += 1
        try:
            if self.depth > MAX_NESTING:
                raise _ParseError(
                    self.tok.pos,
                    f"the expression nests more than {MAX_NESTING} levels deep",
                    hint="simplify it",
                )
            return self._factor()
        finally:
            self.depth -= 1

    def _factor(self) -> Expr:
        tok = self.tok
        if tok.kind == "int":
            self.advance()
            return Num(int(tok.text))
        if self.is_sym("-"):
            self.advance()
            return BinExpr("-", Num(0), self.factor())
        if self.is_sym("("):
            self.advance()
            inner = self.expr()
            self.expect_sym(")", "to close '('")
            return inner
        place = self.name("a place name or a number")
        return PlaceRef(place.text, place.pos)


def parse_formula(text: str, location: FormulaLocation | None = None) -> Formula:
    """Parse a property formula.

    Args:
        text: The formula, e.g. ``"AG (P12 -> P9)"`` or ``"invariant(P1 + P2 == 1)"``.
        location: Where it came from, to locate errors (file, line, column, key path).

    Returns:
        The formula's syntax tree (shortcuts not yet expanded; names not yet checked).

    Raises:
        FormulaError: The text is not a formula; the diagnostic gives the character position,
            what was expected and what was found.
    """
    try:
        f = _Parser(text).parse()
    except _ParseError as problem:
        raise formula_error(text, problem.pos, problem.message, problem.hint, location) from None
    depth = formula_depth(f)
    if depth > MAX_DEPTH:
        raise formula_error(
            text,
            0,
            f"the formula is {depth} levels deep (at most {MAX_DEPTH})",
            "split it into several properties (bare `live` covers every transition)",
            location,
        )
    return f


def formula_depth(f: Formula) -> int:
    """Depth of a syntax tree (computed without recursion)."""
    deepest = 0
    stack: list[tuple[Formula, int]] = [(f, 1)]
    while stack:
        node, d = stack.pop()
        deepest = max(deepest, d)
        stack.extend((sub, d + 1) for sub in subformulas(node))
    return deepest


def formula_error(
    text: str,
    pos: int,
    message: str,
    hint: str = "",
    location: FormulaLocation | None = None,
    element: str | None = None,
) -> FormulaError:
    """A located :class:`FormulaError` for a problem at character ``pos`` of ``text``."""
    loc = location or FormulaLocation()
    column = None
    if loc.column is not None and "\n" not in text:
        column = loc.column + pos
    flat = " ".join(text.split())
    shown = text if len(flat) <= 80 else flat[:60] + "..."
    if "\n" in text:
        pointer = flat
    elif len(text) <= 80:
        pointer = f"{text[:pos]}<here>{text[pos:]}"
    else:
        before = ("..." if pos > 30 else "") + text[max(0, pos - 30) : pos]
        after = text[pos : pos + 30] + ("..." if pos + 30 < len(text) else "")
        pointer = f"{before}<here>{after}"
    diag = Diagnostic(
        message=f"{loc.source} {shown!r}: at character {pos + 1}: {message} (in: {pointer})",
        file=loc.file,
        line=loc.line,
        column=column,
        path=loc.path,
        hint=hint,
        element=element,
    )
    return FormulaError([diag])
