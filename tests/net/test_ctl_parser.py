"""The property-language parser: precedence, shortcuts, quoting, located syntax errors."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from smartloc.errors import FormulaError
from smartloc.net.ctl import FormulaLocation, names_in, parse_formula, to_text
from smartloc.net.ctl.ast import (
    BinBool,
    BinExpr,
    BoolConst,
    Compare,
    Deadlock,
    Enabled,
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
)


def marked(name: str) -> Compare:
    return Compare(PlaceRef(name), ">=", Num(1))


def test_bare_place_means_marked() -> None:
    assert parse_formula("P1") == marked("P1")


def test_linear_predicate() -> None:
    f = parse_formula("P5 + P6 + P7 + P8 == 1")
    assert f == Compare(
        BinExpr(
            "+",
            BinExpr("+", BinExpr("+", PlaceRef("P5"), PlaceRef("P6")), PlaceRef("P7")),
            PlaceRef("P8"),
        ),
        "==",
        Num(1),
    )


def test_weights_and_single_equals() -> None:
    assert parse_formula("2*P3 = P1") == Compare(
        BinExpr("*", Num(2), PlaceRef("P3")), "==", PlaceRef("P1")
    )


def test_precedence_not_and_or_implies() -> None:
    f = parse_formula("!P1 & P2 | P3 -> P4 -> P5")
    left = BinBool("|", BinBool("&", Not(marked("P1")), marked("P2")), marked("P3"))
    assert f == BinBool("->", left, BinBool("->", marked("P4"), marked("P5")))


def test_word_operators() -> None:
    assert parse_formula("not P1 and P2 or P3") == parse_formula("!P1 & P2 | P3")


def test_unary_temporal_binds_tighter_than_implies() -> None:
    assert parse_formula("AG P12 -> P9") == BinBool("->", Unary("AG", marked("P12")), marked("P9"))
    assert parse_formula("AG (P12 -> P9)") == Unary(
        "AG", BinBool("->", marked("P12"), marked("P9"))
    )


def test_event_labelled_next() -> None:
    f = parse_formula("AG AX[LocSucc] P7")
    assert f == Unary("AG", Next("A", marked("P7"), ("LocSucc",)))
    g = parse_formula("EX[LocSucc, NotObstacles] P11")
    assert isinstance(g, Next) and g.events == ("LocSucc", "NotObstacles")
    assert parse_formula("EX P1") == Next("E", marked("P1"))


def test_until() -> None:
    assert parse_formula("E[P1 U P2 & P3]") == Until(
        "E", marked("P1"), BinBool("&", marked("P2"), marked("P3"))
    )
    assert parse_formula("A[!P1 U P2]") == Until("A", Not(marked("P1")), marked("P2"))


def test_atoms_and_shortcuts() -> None:
    assert parse_formula("true & !false") == BinBool("&", BoolConst(True), Not(BoolConst(False)))
    assert parse_formula("deadlock | initial") == BinBool("|", Deadlock(), Initial())
    assert parse_formula("enabled(t5) & fireable(t6)") == BinBool(
        "&", Enabled("t5"), Fireable("t6")
    )
    assert parse_formula("safe") == Shortcut("safe")
    assert parse_formula("bounded(3)") == Shortcut("bounded", 3)
    assert parse_formula("live(t1)") == Shortcut("live", "t1")
    assert parse_formula("invariant(P1 + P2 == 1)") == Shortcut(
        "invariant", Compare(BinExpr("+", PlaceRef("P1"), PlaceRef("P2")), "==", Num(1))
    )
    assert parse_formula("reachable(P7 & P12)") == Shortcut(
        "reachable", BinBool("&", marked("P7"), marked("P12"))
    )


def test_parenthesised_sum_and_formula() -> None:
    assert parse_formula("(P1 + P2) == 1") == parse_formula("P1 + P2 == 1")
    assert parse_formula("(P1) & (P2 | P3)") == BinBool(
        "&", marked("P1"), BinBool("|", marked("P2"), marked("P3"))
    )
    assert parse_formula("((P1 + P2)) <= 2 * (P3 - 1)") == Compare(
        BinExpr("+", PlaceRef("P1"), PlaceRef("P2")),
        "<=",
        BinExpr("*", Num(2), BinExpr("-", PlaceRef("P3"), Num(1))),
    )


def test_quoted_names_escape_keywords() -> None:
    assert parse_formula('"EF" & "p-1"') == BinBool("&", marked("EF"), marked("p-1"))
    assert to_text(marked("EF")) == '"EF"'


def test_e_and_a_are_names_unless_a_bracket_follows() -> None:
    assert parse_formula("A + E == 1 & E[A U E]") == BinBool(
        "&",
        Compare(BinExpr("+", PlaceRef("A"), PlaceRef("E")), "==", Num(1)),
        Until("E", marked("A"), marked("E")),
    )


def test_names_in_reports_kinds_and_positions() -> None:
    text = "AG (P12 -> AX[LocSucc] enabled(t9)) & live(t1)"
    found = list(names_in(parse_formula(text)))
    assert ("place", "P12", text.index("P12")) in found
    assert ("event", "LocSucc", text.index("LocSucc")) in found
    assert ("transition", "t9", text.index("t9")) in found
    assert ("transition", "t1", text.index("t1")) in found


@pytest.mark.parametrize(
    ("text", "pos", "fragment"),
    [
        ("AG (P12 -> )", 11, "found ')'"),
        ("EF", 2, "found the end of the formula"),
        ("P1 +", 4, "expected a place name or a number"),
        ("E[P1 P2]", 5, "expected 'U' inside E[... U ...] but found 'P2'"),
        ("P1 + P2", 7, "expected a comparison"),
        ("P1 & & P2", 5, "found '&'"),
        ("AX[LocSucc P7", 11, "expected ']' to close the event list"),
        ("P1 $ P2", 3, "unexpected character '$'"),
        ("3", 0, "a number alone (3) is not a condition"),
        ("bounded(x)", 8, "a whole number of tokens"),
        ("A[P1 P2]", 5, "expected 'U' inside A[... U ...]"),
        ("EX[U] P1", 3, "quote"),
        ('"P1', 0, "unterminated quoted name"),
        ("(P1 & P2", 8, "expected ')' to close '('"),
        ("P1 P2", 3, "expected an operator"),
        ("2a > 1", 0, "neither a number nor a name"),
    ],
)
def test_syntax_errors_are_located(text: str, pos: int, fragment: str) -> None:
    with pytest.raises(FormulaError) as info:
        parse_formula(text)
    (diag,) = info.value.diagnostics
    assert f"at character {pos + 1}:" in diag.message
    assert fragment in diag.message + " " + diag.hint


def test_error_location_in_a_file() -> None:
    loc = FormulaLocation(
        file="nets/x.yaml",
        line=12,
        column=14,
        path=("properties", 2, "formula"),
        source="property 'crowd'",
    )
    with pytest.raises(FormulaError) as info:
        parse_formula("AG (P12 -> )", loc)
    (diag,) = info.value.diagnostics
    assert (diag.file, diag.line, diag.column) == ("nets/x.yaml", 12, 14 + 11)
    assert diag.format().startswith("nets/x.yaml:12:25: properties[2].formula: property 'crowd'")


# ---------------------------------------------------------------------- round trip (hypothesis)
names = st.sampled_from(["P1", "P2", "p_3", "A", "x.y", "EF", "q-1"])
events = st.sampled_from(["LocSucc", "Obstacles", "U"])


def exprs() -> st.SearchStrategy[object]:
    leaf = st.one_of(st.builds(Num, st.integers(0, 9)), st.builds(PlaceRef, names))
    return st.recursive(
        leaf,
        lambda sub: st.builds(BinExpr, st.sampled_from(["+", "-", "*"]), sub, sub),
        max_leaves=5,
    )


def formulas() -> st.SearchStrategy[Formula]:
    atoms = st.one_of(
        st.builds(BoolConst, st.booleans()),
        st.builds(Compare, exprs(), st.sampled_from(["==", "!=", "<=", ">=", "<", ">"]), exprs()),
        st.builds(Enabled, names),
        st.builds(Fireable, names),
        st.just(Deadlock()),
        st.just(Initial()),
        st.just(Shortcut("safe")),
        st.builds(lambda k: Shortcut("bounded", k), st.integers(0, 5)),
        st.builds(lambda t: Shortcut("live", t), names),
    )

    def extend(sub: st.SearchStrategy[Formula]) -> st.SearchStrategy[Formula]:
        return st.one_of(
            st.builds(Not, sub),
            st.builds(BinBool, st.sampled_from(["&", "|", "->", "<->"]), sub, sub),
            st.builds(Unary, st.sampled_from(["EF", "AF", "EG", "AG"]), sub),
            st.builds(
                lambda q, f, ev: Next(q, f, tuple(ev)),
                st.sampled_from(["E", "A"]),
                sub,
                st.lists(events, max_size=2),
            ),
            st.builds(Until, st.sampled_from(["E", "A"]), sub, sub),
            st.builds(lambda f: Shortcut("invariant", f), sub),
        )

    return st.recursive(atoms, extend, max_leaves=8)  # type: ignore[arg-type]


@settings(max_examples=300, deadline=None)
@given(formulas())
def test_print_then_parse_is_identity(f: Formula) -> None:
    assert parse_formula(to_text(f)) == f


def test_deep_nesting_is_a_located_error_not_a_crash() -> None:
    with pytest.raises(FormulaError, match="nests more than 60 levels"):
        parse_formula("(" * 5000 + "P1" + ")" * 5000)
    with pytest.raises(FormulaError, match="nests more than 60 levels"):
        parse_formula("!" * 5000 + "P1")
    with pytest.raises(FormulaError, match="nests more than 60 levels"):
        parse_formula("-" * 5000 + "P1 > 0")
    with pytest.raises(FormulaError, match="300 levels deep"):
        parse_formula(" & ".join(["P1"] * 300))
    # long chains within the limits parse (and '->' chains need no recursion)
    assert parse_formula(" -> ".join(["P1"] * 200)) is not None
    assert parse_formula(" & ".join(["P1"] * 200)) is not None


def test_bare_live_means_every_transition() -> None:
    assert parse_formula("live") == Shortcut("live")
    assert parse_formula("live & live(t1)") == BinBool(
        "&", Shortcut("live"), Shortcut("live", "t1")
    )
    assert to_text(Shortcut("live")) == "live"


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.sampled_from(
            [
                "P1",
                "2",
                "(",
                ")",
                "[",
                "]",
                ",",
                "!",
                "&",
                "|",
                "->",
                "<->",
                "==",
                "<=",
                "+",
                "-",
                "*",
                "EX",
                "AX",
                "EF",
                "AG",
                "E",
                "A",
                "U",
                "true",
                "live",
                "bounded",
                "enabled",
                '"',
                "$",
                " ",
            ]
        ),
        max_size=25,
    )
)
def test_garbage_never_crashes(tokens: list[str]) -> None:
    text = " ".join(tokens)
    try:
        f = parse_formula(text)
    except FormulaError as exc:
        (diag,) = exc.diagnostics
        assert "at character" in diag.message
    else:
        assert parse_formula(to_text(f)) == f
