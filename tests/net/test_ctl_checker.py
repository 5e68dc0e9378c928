"""The CTL checker on hand-made Kripke structures with answers worked out by hand."""

from __future__ import annotations

import numpy as np
import pytest

from smartloc.net.ctl import Checker, Path, StateSpace, parse_formula
from tests.net.ctl_helpers import kripke


def sat(space: StateSpace, text: str) -> list[int]:
    return [int(s) for s in np.flatnonzero(Checker(space).sat(parse_formula(text)))]


def assert_valid_path(space: StateSpace, path: Path) -> None:
    """Every edge of the path exists and joins consecutive states."""
    assert len(path.edges) == len(path.states) - 1
    for i, e in enumerate(path.edges):
        assert int(space.edge_src[e]) == path.states[i]
        assert int(space.edge_dst[e]) == path.states[i + 1]
    if path.loop_start is not None:
        assert path.states[-1] == path.states[path.loop_start]


# 0(p) -> 1(p) -> 2(q) -> 2 ; 0 -> 3() deadlock ; 1 -> 1
CHAIN = kripke(["p", "p", "q", ""], [(0, 1), (1, 2), (2, 2), (0, 3), (1, 1)])


@pytest.mark.parametrize(
    ("formula", "expected"),
    [
        ("p", [0, 1]),
        ("EX q", [1, 2]),
        ("AX q", [2, 3]),  # 3 is a deadlock: AX vacuously true
        ("EX true", [0, 1, 2]),
        ("deadlock", [3]),
        ("EF q", [0, 1, 2]),
        ("AF q", [2]),  # 1 can loop on itself forever; 0 can stop in the deadlock 3
        ("EG p", [0, 1]),  # 1 -> 1 forever
        ("EG !q", [0, 1, 3]),  # 3: the maximal path stops there
        ("AG !q", [3]),
        ("E[p U q]", [0, 1, 2]),
        ("A[p U q]", [2]),
        ("AG EF q", [1, 2]),
        ("EF deadlock", [0, 3]),
        ("initial", [0]),
    ],
)
def test_chain_by_hand(formula: str, expected: list[int]) -> None:
    assert sat(CHAIN, formula) == expected


def test_labelled_next() -> None:
    # 0 -a-> 1(p), 0 -b-> 2(), 1 -a-> 1, 2 -b-> 2
    space = kripke(["", "p", ""], [(0, 1, "a"), (0, 2, "b"), (1, 1, "a"), (2, 2, "b")])
    assert sat(space, "EX[a] p") == [0, 1]
    assert sat(space, "AX[a] p") == [0, 1, 2]  # 2 has no a-edge: vacuous
    assert sat(space, "AX[b] p") == [1]
    assert sat(space, "AX p") == [1]
    assert sat(space, "EX[a, b] true") == []


def test_arithmetic_and_bounds() -> None:
    space = StateSpace(
        kind="kripke",
        places=("A", "B"),
        markings=np.array([[2, 0], [1, 1], [0, 2], [0, 3]]),
        initial=np.array([0]),
        edge_src=np.array([0, 1, 2]),
        edge_dst=np.array([1, 2, 3]),
        edge_action=np.array([0, 0, 0]),
        actions=("t",),
        action_labels=(frozenset({"t"}),),
    )
    assert sat(space, "A + B == 2") == [0, 1, 2]
    assert sat(space, "2*A - B >= 1") == [0, 1]
    assert sat(space, "A <= 2 & B <= 2") == [0, 1, 2]
    checker = Checker(space)
    assert not checker.holds(parse_formula("bounded(2)"))
    assert checker.holds(parse_formula("bounded(3)"))
    assert not checker.holds(parse_formula("safe"))
    assert checker.holds(parse_formula("reachable(B == 3)"))
    assert not checker.holds(parse_formula("invariant(A + B == 2)"))
    assert not checker.holds(parse_formula("deadlock_free"))


def test_ag_counterexample_is_a_shortest_path() -> None:
    # Two ways to the bad state 4: 0-1-2-3-4 and 0-5-4 (shorter).
    space = kripke(
        ["", "", "", "", "q", ""],
        [(0, 1), (1, 2), (2, 3), (3, 4), (0, 5), (5, 4), (4, 4)],
    )
    ex = Checker(space).explain(parse_formula("AG !q"))
    assert not ex.holds
    assert ex.path.states == (0, 5, 4)
    assert_valid_path(space, ex.path)


def test_ef_witness_and_failure_note() -> None:
    space = kripke(["", "", "q"], [(0, 1), (1, 2), (2, 2)])
    ex = Checker(space).explain(parse_formula("EF q"))
    assert ex.holds and ex.path.states == (0, 1, 2)
    ex2 = Checker(space).explain(parse_formula("EF r"))
    assert not ex2.holds
    assert ex2.path.states == (0,)
    assert ex2.notes == ("no state reachable from the last state shown satisfies r",)


def test_nested_counterexample_ag_ax_labelled() -> None:
    # LocSucc from state 2 does not lead to p: the counterexample goes 0 -> 2 then LocSucc.
    space = kripke(
        ["p", "p", "", ""],
        [(0, 1, "LocSucc"), (0, 2, "Other"), (1, 1, "LocSucc"), (2, 3, "LocSucc"), (3, 0, "Other")],
    )
    ex = Checker(space).explain(parse_formula("AG AX[LocSucc] p"))
    assert not ex.holds
    assert ex.path.states == (0, 2, 3)
    assert space.actions[int(space.edge_action[ex.path.edges[-1]])] == "LocSucc"
    assert_valid_path(space, ex.path)


def test_af_counterexample_is_a_lasso() -> None:
    space = kripke(["", "", "q"], [(0, 1), (1, 0), (0, 2), (2, 2)])
    ex = Checker(space).explain(parse_formula("AF q"))
    assert not ex.holds
    assert ex.path.loop_start is not None
    assert 2 not in ex.path.states
    assert_valid_path(space, ex.path)
    assert any("loops back" in n for n in ex.notes)


def test_eg_witness_ending_in_deadlock() -> None:
    space = kripke(["p", "p", ""], [(0, 1), (0, 2)])
    ex = Checker(space).explain(parse_formula("EG p"))
    assert ex.holds
    assert ex.path.states == (0, 1) and ex.path.loop_start is None
    assert any("deadlock" in n for n in ex.notes)


def test_au_counterexample_reaching_a_bad_state() -> None:
    # A[p U q]: 0(p) -> 1() violates (neither p nor q).
    space = kripke(["p", "", "q"], [(0, 1), (0, 2), (1, 1), (2, 2)])
    ex = Checker(space).explain(parse_formula("A[p U q]"))
    assert not ex.holds
    assert ex.path.states == (0, 1)


def test_implication_counterexample_shows_the_failing_consequent() -> None:
    space = kripke(["p", "", "pq"], [(0, 1), (1, 2), (2, 2)])
    ex = Checker(space).explain(parse_formula("p -> AG p"))
    assert not ex.holds
    assert ex.path.states == (0, 1)


def test_several_initial_states_all_must_hold() -> None:
    space = kripke(["p", ""], [(0, 0), (1, 1)], initial=(0, 1))
    ex = Checker(space).explain(parse_formula("p"))
    assert not ex.holds and ex.path.states == (1,)


def test_satisfaction_sets_are_cached_and_read_only() -> None:
    checker = Checker(CHAIN)
    f = parse_formula("EF q")
    a = checker.sat(f)
    assert checker.sat(parse_formula("EF q")) is a
    with pytest.raises(ValueError):
        a[0] = False


def test_unknown_names_in_direct_api_use() -> None:
    from smartloc.errors import UnknownNameError

    checker = Checker(CHAIN)
    with pytest.raises(UnknownNameError, match="no place 'x'"):
        checker.holds(parse_formula("EF x"))
    with pytest.raises(UnknownNameError, match="no event 'zz'"):
        checker.holds(parse_formula("EX[zz] p"))
    with pytest.raises(UnknownNameError, match="did you mean 'tau'"):
        checker.holds(parse_formula("fireable(tauu)"))


def test_eg_lasso_is_short() -> None:
    # 0 -> 1 -> 2 -> 3 -> 1 is a long loop found first in edge order; 0 -> 4 -> 4 is shorter.
    space = kripke(["p"] * 5, [(0, 1), (1, 2), (2, 3), (3, 1), (0, 4), (4, 4)])
    ex = Checker(space).explain(parse_formula("EG p"))
    assert ex.holds
    assert ex.path.states == (0, 4, 4) and ex.path.loop_start == 1
    assert_valid_path(space, ex.path)


def test_lasso_with_a_cycle_of_two() -> None:
    space = kripke(["", "", "", "q"], [(0, 1), (1, 2), (2, 1), (0, 3), (3, 3)])
    ex = Checker(space).explain(parse_formula("AF q"))
    assert not ex.holds
    assert ex.path.states == (0, 1, 2, 1) and ex.path.loop_start == 1
    assert_valid_path(space, ex.path)


def test_bare_live_is_every_transition_live() -> None:
    # a loops on 0 and 1; b leads 0 -> 1 once and can never fire again
    space = kripke(["", ""], [(0, 0, "a"), (0, 1, "b"), (1, 1, "a")])
    checker = Checker(space)
    assert checker.holds(parse_formula("live(a)"))
    assert not checker.holds(parse_formula("live(b)"))
    ex = checker.explain(parse_formula("live"))
    assert not ex.holds
    assert "transition b is not live" in ex.notes
    assert ex.path.states == (0, 1)  # the path to where b can no longer fire


def test_deepest_accepted_formula_checks_without_recursion_errors() -> None:
    from smartloc.net.ctl.grammar import MAX_DEPTH

    text = " & ".join(["EF p"] * (MAX_DEPTH - 2))  # depth MAX_DEPTH - 1; negated: MAX_DEPTH
    checker = Checker(CHAIN)
    f = parse_formula(text)
    assert checker.holds(f)
    assert checker.explain(parse_formula("!(" + text + ")")).path.states[0] == 0


def test_counterexample_from_the_best_initial_state() -> None:
    # Both initial states fail AG !q; from 1 the q state is one step away, from 0 three.
    space = kripke(["", "", "", "", "q"], [(0, 2), (2, 3), (3, 4), (1, 4), (4, 4)], initial=(0, 1))
    ex = Checker(space).explain(parse_formula("AG !q"))
    assert ex.path.states == (1, 4)
