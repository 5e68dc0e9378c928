"""Run a net's properties on its graphs and report each verdict with a trace.

Each property (the ``properties:`` block of a net file, or a formula given on the command line)
names the graph it is checked on — ``behaviour`` (default: stable markings, event-labelled
edges, see :mod:`smartloc.net.behaviour_graph`) or ``plain`` (the interleaving reachability
graph of the P/T net, :mod:`smartloc.net.reachability`) — and the verdict it must give.
A property *passes* when the verdict is the expected one. Every property comes with a trace:
a counterexample when it fails, a witness when an existential property holds; each step is
the events dispatched (behaviour graph) or the transition fired (plain graph) and the marking
after it, starting from the initial marking.

Formulas are parsed and every name in them (places, transitions, events) is checked against
the net *before* any graph is built; all problems are reported at once, located at the
property's line in the net file.

A livelock found while building the behaviour graph (a cycle of immediate transitions) is
reported as a failed implicit property ``livelock_free`` with the path to it and the cycle.

Example:
    >>> from smartloc.resources import find_bundled_net
    >>> report = verify_file(find_bundled_net("smart_localization"))
    >>> report.passed, len(report.properties) > 5
    (True, True)
"""

from __future__ import annotations

import difflib
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from smartloc.errors import Diagnostic, FormulaError, UserError
from smartloc.net.behaviour_graph import BehaviourGraph, BehaviourOptions, build_behaviour_graph
from smartloc.net.compiled import CompiledNet, compile_net
from smartloc.net.ctl.ast import Formula, Shortcut, TokensAtMost, Unary, names_in
from smartloc.net.ctl.checker import Checker, StateSpace
from smartloc.net.ctl.checker import Path as StatePath
from smartloc.net.ctl.grammar import FormulaLocation, formula_error, parse_formula
from smartloc.net.ctl.shortcuts import expand
from smartloc.net.model import Net, Property

__all__ = [
    "GraphName",
    "GraphSummary",
    "NetReport",
    "PropertyResult",
    "TraceStep",
    "VerifyOptions",
    "check_formula_names",
    "plain_state_space",
    "property_diagnostics",
    "verify_file",
    "verify_net",
]

GraphName = Literal["plain", "behaviour"]


class VerifyOptions(BaseModel):
    """Limits and the behaviour-graph alphabet used by :func:`verify_net`.

    Attributes:
        behaviour: How the behaviour graph is built (edge alphabet, limits).
        max_states: State budget of the plain reachability graph [G].
        time_budget: Time budget of the plain reachability graph, or ``None`` [G].
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    behaviour: BehaviourOptions = Field(
        default_factory=BehaviourOptions, description="Behaviour-graph options."
    )
    max_states: int = Field(
        2_000_000, ge=1, description="Plain reachability graph: states to explore (count)."
    )
    time_budget: float | None = Field(
        None, gt=0, description="Plain reachability graph: time budget (s); none when omitted."
    )


@dataclass(frozen=True)
class TraceStep:
    """One step of a trace.

    Attributes:
        events: Events dispatched in this step (behaviour graph; empty for start-up and on the
            plain graph).
        fired: Transitions fired in this step, in order.
        marking: The marking after the step (marked places only); ``None`` when the step
            never ends (a livelock).
        livelock: The immediate transitions that keep firing, for a livelock step.
        plain: A step of the plain reachability graph: one transition fired, no event (shown
            without the ``start:`` head of a behaviour graph's start-up step).
    """

    events: tuple[str, ...]
    fired: tuple[str, ...]
    marking: dict[str, int] | None
    livelock: tuple[str, ...] = ()
    plain: bool = False

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping."""
        out: dict[str, Any] = {
            "events": list(self.events),
            "fired": list(self.fired),
            "marking": self.marking,
        }
        if self.livelock:
            out["livelock"] = list(self.livelock)
        return out

    def describe(self) -> str:
        """One line for people: ``LocSucc: t1 t5 t7 t9 -> {P1, P4, P7, P10, P11}``.

        A plain-graph step is the transition and the marking it gives: ``t3 -> {P2, P9}``.
        """
        head = "+".join(self.events) if self.events else "start"
        fired = " ".join(self.fired) if self.fired else "(nothing fires)"
        if self.plain and self.fired:
            return f"{fired} -> {'...' if self.marking is None else _marking_text(self.marking)}"
        if self.livelock:
            return f"{head}: {fired} then forever {' -> '.join(self.livelock)} -> ... (livelock)"
        if self.marking is None:
            return f"{head}: {fired} -> ..."
        marking = _marking_text(self.marking)
        if not self.events and not self.fired:
            return f"start -> {marking}"
        return f"{head}: {fired} -> {marking}"


def _marking_text(marking: dict[str, int]) -> str:
    return "{" + ", ".join(p if n == 1 else f"{p}:{n}" for p, n in marking.items()) + "}"


@dataclass(frozen=True)
class PropertyResult:
    """The verdict of one property.

    Attributes:
        name: The property name (the formula itself for an ad-hoc one).
        formula: The formula as written.
        graph: The graph it was checked on.
        holds: The verdict.
        expected: The verdict the net file expects.
        trace: Counterexample (fails) or witness (holds), from the initial marking.
        loop_start: For a lasso trace, the step the last step loops back to.
        notes: How to read the trace; why the result is inconclusive.
        conclusive: False when the graph was truncated (the verdict may be wrong).
        description: The property's description from the net file.
        seconds: Time to check it and build its trace, graph building excluded (s).
    """

    name: str
    formula: str
    graph: GraphName
    holds: bool
    expected: bool
    trace: tuple[TraceStep, ...]
    loop_start: int | None = None
    notes: tuple[str, ...] = ()
    conclusive: bool = True
    description: str = ""
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        """True when the verdict is conclusive and the expected one."""
        return self.conclusive and self.holds == self.expected

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (``name, formula, graph, holds, expected, passed, trace, ...``)."""
        return {
            "name": self.name,
            "formula": self.formula,
            "graph": self.graph,
            "holds": self.holds,
            "expected": self.expected,
            "passed": self.passed,
            "conclusive": self.conclusive,
            "trace": [s.to_dict() for s in self.trace],
            "loop_start": self.loop_start,
            "notes": list(self.notes),
            "description": self.description,
            "seconds": round(self.seconds, 6),
        }


@dataclass(frozen=True)
class GraphSummary:
    """Size of a graph that was built.

    Attributes:
        states: Number of states.
        edges: Number of edges.
        complete: False when a budget stopped the exploration.
        seconds: Time to build it (s).
    """

    states: int
    edges: int
    complete: bool
    seconds: float


@dataclass(frozen=True)
class NetReport:
    """The verification of one net.

    Attributes:
        file: The net file as the user named it (``None`` for an in-memory net).
        net: The net's name.
        properties: One result per property checked, in file order.
        graphs: The graphs built, by name.
        seconds: Total time (s).
    """

    file: str | None
    net: str
    properties: tuple[PropertyResult, ...]
    graphs: dict[str, GraphSummary] = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def passed(self) -> bool:
        """True when every property has its expected verdict."""
        return all(p.passed for p in self.properties)

    @property
    def states(self) -> int:
        """States of the behaviour graph (or of the plain graph when only that was built)."""
        for name in ("behaviour", "plain"):
            if name in self.graphs:
                return self.graphs[name].states
        return 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping: ``{"file", "net", "states", "passed", "graphs", "properties"}``."""
        return {
            "file": self.file,
            "net": self.net,
            "states": self.states,
            "passed": self.passed,
            "graphs": {
                k: {
                    "states": g.states,
                    "edges": g.edges,
                    "complete": g.complete,
                    "seconds": round(g.seconds, 6),
                }
                for k, g in self.graphs.items()
            },
            "seconds": round(self.seconds, 6),
            "properties": [p.to_dict() for p in self.properties],
        }


# --------------------------------------------------------------------------- names
def check_formula_names(
    f: Formula,
    text: str,
    cnet: CompiledNet,
    graph: GraphName,
    location: FormulaLocation | None = None,
    extra_events: Sequence[str] = (),
) -> list[Diagnostic]:
    """Every unknown place, transition or event name in a formula, located.

    Args:
        f: The parsed formula.
        text: Its source text (for positions).
        cnet: The net it refers to.
        graph: The graph it is checked on (``EX[...]`` names events on the behaviour graph,
            events or transition ids on the plain graph).
        location: Where the formula came from.
        extra_events: Events of the behaviour-graph alphabet that no transition carries.

    Returns:
        The problems (empty when every name is known).
    """
    known = {
        "place": tuple(cnet.places),
        "transition": tuple(cnet.transitions),
        "event": tuple(dict.fromkeys([*cnet.net.events, *extra_events]))
        + (tuple(cnet.transitions) if graph == "plain" else ()),
    }
    problems: list[Diagnostic] = []
    for kind, name, pos in names_in(f):
        if name in known[kind]:
            continue
        close = difflib.get_close_matches(name, known[kind], n=3, cutoff=0.5)
        hint = f"did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
        listing = ", ".join(known[kind]) or "none"
        what = f"the net has no {kind} {name!r} (its {kind}s: {listing})"
        if kind == "event" and graph == "behaviour" and name in cnet.transitions:
            what = f"{name!r} is a transition; EX[...]/AX[...] on the behaviour graph take events"
            hint = "use the plain graph for transition labels, or name the event"
        err = formula_error(text, pos, what, hint, location, element=name)
        problems.extend(err.diagnostics)
    return problems


# --------------------------------------------------------------------------- graphs
def plain_state_space(
    cnet: CompiledNet,
    options: VerifyOptions,
    progress: Callable[[str], None] | None = None,
) -> tuple[StateSpace, float]:
    """The plain reachability graph as a :class:`StateSpace` (and the seconds it took).

    Args:
        cnet: The compiled net.
        options: The state and time budgets.
        progress: Called with a one-line status while the graph grows.

    Raises:
        UnboundedNetError: The net is unbounded (Karp-Miller).
    """
    from smartloc.net.reachability import ProgressInfo, explore

    def report(info: ProgressInfo) -> None:
        if progress is not None:
            progress(
                f"plain graph: {info.states:,} states, {info.edges:,} edges,"
                f" frontier {info.frontier:,}, {info.rate:,.0f} states/s"
            )

    t0 = time.perf_counter()
    rg = explore(
        cnet,
        max_states=options.max_states,
        time_budget=options.time_budget,
        progress=report if progress is not None else None,
    )
    labels = tuple(
        frozenset({t} | ({e} if e is not None else set()))
        for t, e in zip(cnet.transitions, cnet.events, strict=True)
    )
    space = StateSpace(
        kind="plain",
        places=rg.places,
        markings=rg.markings,
        initial=np.array([0], dtype=np.int64),
        edge_src=np.asarray(rg.edge_src, dtype=np.int64),
        edge_dst=np.asarray(rg.edge_dst, dtype=np.int64),
        edge_action=np.asarray(rg.edge_transition, dtype=np.int64),
        actions=rg.transitions,
        action_labels=labels,
        edge_fired=None,
        transitions=cnet.transitions,
        events=tuple(dict.fromkeys([*cnet.net.events, *cnet.transitions])),
        complete=rg.complete,
    )
    return space, time.perf_counter() - t0


def _trace(space: StateSpace, graph: BehaviourGraph | None, path: StatePath) -> list[TraceStep]:
    places = space.places

    def marking(s: int) -> dict[str, int]:
        row = space.markings[s]
        return {p: int(n) for p, n in zip(places, row, strict=True) if n}

    if not path.states:
        return []
    first = path.states[0]
    start_fired: tuple[str, ...] = ()
    if graph is not None and first in graph.initial:
        start_fired = graph.initial_fired[graph.initial.index(first)]
    steps = [TraceStep((), start_fired, marking(first))]
    for e, s in zip(path.edges, path.states[1:], strict=True):
        if graph is not None:
            events = graph.cycles[int(graph.edge_cycle[e])]
            steps.append(TraceStep(events, graph.edge_fired[e], marking(s)))
        else:
            t = space.actions[int(space.edge_action[e])]
            steps.append(TraceStep((), (t,), marking(s), plain=True))
    return steps


#: Added to a livelock's note when no transition has an event: a P/T net from another tool.
_NO_EVENTS_NOTE = (
    "no transition of this net has an event, so every transition is immediate and the"
    " behaviour graph (stable markings between cycles) does not fit it; a plain P/T net (from"
    " PIPE, the Model Checking Contest, ...) is checked on its reachability graph: --graph"
    " plain, or `graph: plain` on the property"
)


def _livelock_results(
    graph: BehaviourGraph, space: StateSpace, *, has_events: bool = True
) -> list[PropertyResult]:
    results: list[PropertyResult] = []
    checker = Checker(space)
    for ll in graph.livelocks:
        if ll.state < 0:
            steps = [TraceStep((), ll.prefix, None, ll.cycle)]
        else:
            target = np.zeros(space.n_states, dtype=bool)
            target[ll.state] = True
            path = checker.shortest_path_to(target) or StatePath((ll.state,))
            steps = [*_trace(space, graph, path), TraceStep(ll.events, ll.prefix, None, ll.cycle)]
        where = "at start-up" if ll.state < 0 else f"on {'+'.join(ll.events)}"
        results.append(
            PropertyResult(
                name="livelock_free",
                formula="livelock_free",
                graph="behaviour",
                holds=False,
                expected=True,
                trace=tuple(steps),
                notes=(
                    f"the closure {where} never ends: immediate transitions"
                    f" {' -> '.join(ll.cycle)} keep firing; give one of them an event, an"
                    " inhibitor arc or a guard so the closure terminates",
                    *(() if has_events else (_NO_EVENTS_NOTE,)),
                ),
                description="implicit check: every closure of immediate transitions ends",
            )
        )
        break  # one livelock is enough to fix first; the others usually share its cause
    return results


# --------------------------------------------------------------------------- verification
@dataclass(frozen=True)
class _Prepared:
    prop: Property
    formula: Formula


def _bounded_claim(f: Formula) -> int | None:
    """The ``k`` of a ``safe``/``bounded(k)`` property, else ``None``."""
    if isinstance(f, Shortcut) and f.name == "safe":
        return 1
    if isinstance(f, Shortcut) and f.name == "bounded" and isinstance(f.arg, int):
        return f.arg
    e = expand(f)
    if isinstance(e, Unary) and e.op == "AG" and isinstance(e.arg, TokensAtMost):
        return e.arg.bound
    return None


def _prepare(
    props: Sequence[Property],
    cnet: CompiledNet,
    file: str | None,
    locate: Callable[[int, Property], FormulaLocation] | None,
    extra_events: Sequence[str],
) -> tuple[list[_Prepared], list[Diagnostic]]:
    prepared: list[_Prepared] = []
    problems: list[Diagnostic] = []
    for i, prop in enumerate(props):
        loc = (
            locate(i, prop)
            if locate
            else FormulaLocation(
                file=file, path=("properties", i, "formula"), source=f"property {prop.name!r}"
            )
        )
        try:
            f = parse_formula(prop.formula, loc)
        except FormulaError as exc:
            problems.extend(exc.diagnostics)
            continue
        problems.extend(check_formula_names(f, prop.formula, cnet, prop.graph, loc, extra_events))
        prepared.append(_Prepared(prop, f))
    return prepared, problems


def property_diagnostics(net: Net, *, file: str | None = None) -> list[Diagnostic]:
    """Every problem in a net's ``properties:`` formulas, without checking anything.

    For net checkers (``smartloc net check``): syntax errors and unknown place, transition and
    event names, each located (line and column when ``file`` is a YAML file, else the key
    path ``properties[i].formula``).

    Args:
        net: A valid net.
        file: The file it was read from.

    Returns:
        The diagnostics (empty when every formula is fine).
    """
    locate = None
    if file is not None and Path(file).suffix.lower() in (".yaml", ".yml"):
        locate = _yaml_locator(Path(file))
    return _prepare(net.properties, compile_net(net), file, locate, ())[1]


def verify_net(
    net: Net,
    *,
    file: str | None = None,
    properties: Sequence[Property] | None = None,
    options: VerifyOptions | None = None,
    locate: Callable[[int, Property], FormulaLocation] | None = None,
    progress: Callable[[str], None] | None = None,
) -> NetReport:
    """Check properties of a net.

    Args:
        net: A valid net.
        file: Its file name, for messages and the report.
        properties: The properties to check (default: the net's own ``properties:``).
        options: Limits and the behaviour-graph alphabet.
        locate: Where property ``i`` is written (for located errors); by default only the
            key path ``properties[i].formula`` is given.
        progress: Called with a one-line status as the work proceeds (for a live display).

    Returns:
        One result per property (plus ``livelock_free`` when a livelock was found).

    Raises:
        FormulaError: A formula does not parse or names an unknown place, transition or
            event (every problem, located).
        UnknownNameError: The behaviour-graph alphabet names an unknown event.
    """
    t_start = time.perf_counter()
    opts = options or VerifyOptions()
    props = tuple(net.properties if properties is None else properties)
    cnet = compile_net(net)
    alphabet = opts.behaviour.cycles or ()
    extra = [e for c in alphabet for e in c]

    prepared, problems = _prepare(props, cnet, file, locate, extra)
    if problems:
        raise FormulaError(problems)

    graphs: dict[str, GraphSummary] = {}
    results: list[PropertyResult] = []
    behaviour: tuple[BehaviourGraph, StateSpace, Checker] | None = None
    plain: tuple[StateSpace, Checker] | UserError | None = None

    def behaviour_graph() -> tuple[BehaviourGraph, StateSpace, Checker]:
        nonlocal behaviour
        if behaviour is None:
            t0 = time.perf_counter()
            if progress is not None:
                progress("building the behaviour graph")
            g = build_behaviour_graph(cnet, opts.behaviour)
            space = g.state_space()
            behaviour = (g, space, Checker(space))
            graphs["behaviour"] = GraphSummary(
                g.n_states, g.n_edges, g.complete, time.perf_counter() - t0
            )
            results.extend(_livelock_results(g, space, has_events=bool(cnet.net.events)))
        return behaviour

    def plain_graph() -> tuple[StateSpace, Checker] | UserError:
        nonlocal plain
        if plain is None:
            try:
                space, seconds = plain_state_space(cnet, opts, progress)
            except UserError as exc:
                plain = exc
                return plain
            plain = (space, Checker(space))
            graphs["plain"] = GraphSummary(space.n_states, space.n_edges, space.complete, seconds)
        return plain

    if any(p.prop.graph == "behaviour" for p in prepared):
        behaviour_graph()
    for item in prepared:
        prop, f = item.prop, item.formula
        if progress is not None:
            progress(f"checking {prop.name}")
        graph_obj: BehaviourGraph | None = None
        if prop.graph == "behaviour":
            graph_obj, space, checker = behaviour_graph()
        else:
            got = plain_graph()
            if isinstance(got, UserError):
                results.append(_plain_failure(prop, f, got, cnet))
                continue
            space, checker = got
        t_check = time.perf_counter()
        ex = checker.explain(f)
        check_seconds = time.perf_counter() - t_check
        notes = list(ex.notes)
        conclusive = space.complete
        if not conclusive:
            notes.append(
                f"the {prop.graph} graph was truncated after {space.n_states} states; the"
                " verdict may be wrong (raise the state budget)"
            )
        if graph_obj is not None and graph_obj.livelocks:
            notes.append("the behaviour graph leaves out the cycles that livelock (see above)")
        if graph_obj is not None and not graph_obj.initial:
            conclusive = False
            notes.append("the start-up closure never ends: there is no stable marking to check")
        results.append(
            PropertyResult(
                name=prop.name,
                formula=prop.formula,
                graph=prop.graph,
                holds=ex.holds,
                expected=prop.expected,
                trace=tuple(_trace(space, graph_obj, ex.path)),
                loop_start=ex.path.loop_start,
                notes=tuple(notes),
                conclusive=conclusive,
                description=prop.description,
                seconds=check_seconds,
            )
        )
    return NetReport(
        file=file,
        net=net.name,
        properties=tuple(results),
        graphs=graphs,
        seconds=time.perf_counter() - t_start,
    )


def _pump_trace(
    cnet: CompiledNet, place: str, prefix: Sequence[str], pump: Sequence[str], k: int
) -> tuple[TraceStep, ...]:
    """Replay ``prefix`` then ``pump`` until ``place`` holds more than ``k`` tokens.

    Falls back to a single summary step when the sequence does not replay on its own (a
    Karp-Miller witness may need other places pumped first).
    """
    from smartloc.errors import TransitionNotEnabledError
    from smartloc.net.engine import fire, initial_marking, marking_to_dict

    m = initial_marking(cnet)
    steps = [TraceStep((), (), marking_to_dict(cnet, m))]
    col = cnet.place_index[place]
    try:
        for t in prefix:
            m = fire(cnet, m, t)
            steps.append(TraceStep((), (t,), marking_to_dict(cnet, m), plain=True))
        rounds = 0
        while m[col] <= k and pump and rounds <= k + 1 and len(steps) < 1000:
            for t in pump:
                m = fire(cnet, m, t)
                steps.append(TraceStep((), (t,), marking_to_dict(cnet, m), plain=True))
            rounds += 1
    except TransitionNotEnabledError:
        return (TraceStep((), (*prefix, *pump, *pump), None, plain=True),)
    return tuple(steps)


def _plain_failure(prop: Property, f: Formula, exc: UserError, cnet: CompiledNet) -> PropertyResult:
    """A plain-graph property when the graph cannot be built (unbounded net, limits)."""
    from smartloc.errors import UnboundedNetError

    k = _bounded_claim(f)
    if isinstance(exc, UnboundedNetError) and k is not None:
        place, prefix, pump, _ = exc.witnesses[0]
        return PropertyResult(
            name=prop.name,
            formula=prop.formula,
            graph=prop.graph,
            holds=False,
            expected=prop.expected,
            trace=_pump_trace(cnet, place, prefix, pump, k),
            notes=(
                f"the net is unbounded: {place} grows without limit when"
                f" [{' '.join(pump)}] repeats after [{' '.join(prefix)}] (Karp-Miller)",
            ),
            description=prop.description,
        )
    return PropertyResult(
        name=prop.name,
        formula=prop.formula,
        graph=prop.graph,
        holds=False,
        expected=prop.expected,
        trace=(),
        notes=(f"the plain reachability graph could not be built: {exc}",),
        conclusive=False,
        description=prop.description,
    )


def _yaml_locator(path: Path) -> Callable[[int, Property], FormulaLocation]:
    """Locate ``properties[i].formula`` in a YAML net file (line and column of the text)."""
    from smartloc.errors import NetFileError
    from smartloc.yamlfile import load_yaml

    doc = load_yaml(path, filename=str(path), error_cls=NetFileError)
    lines = path.read_text(encoding="utf-8").splitlines()

    def locate(i: int, prop: Property) -> FormulaLocation:
        key = ("properties", i, "formula")
        mark = doc.values.get(key)
        line = column = None
        if mark is not None:
            line, column = mark.line, mark.column
            text = lines[line - 1] if 0 < line <= len(lines) else ""
            if column - 1 < len(text) and text[column - 1] in "\"'":
                column += 1
            if mark.end_line != mark.line:
                column = None
        return FormulaLocation(
            file=str(path),
            line=line,
            column=column,
            path=key,
            source=f"property {prop.name!r}",
        )

    return locate


def _looks_like_a_name(text: str) -> bool:
    """A bare identifier that is not a keyword or shortcut (so not a formula on its own)."""
    from smartloc.net.ctl.grammar import KEYWORDS

    word = text.strip()
    return word.isidentifier() and word not in KEYWORDS


def verify_file(
    path: str | Path,
    *,
    select: Sequence[str] = (),
    adhoc_graph: GraphName = "behaviour",
    options: VerifyOptions | None = None,
    progress: Callable[[str], None] | None = None,
) -> NetReport:
    """Load a net file (YAML or PNML) and check its properties.

    Args:
        path: The net file.
        select: Property names or formulas to check instead of all of the file's; an entry
            that is not a property name is checked as a formula on ``adhoc_graph``, expected
            to hold.
        adhoc_graph: Graph for ad-hoc formulas.
        options: Limits and the behaviour-graph alphabet.
        progress: Called with a one-line status as the work proceeds.

    Returns:
        The report.

    Raises:
        NetFileError: The file cannot be read or is not a valid net (located problems).
        FormulaError: A formula is malformed or names something the net does not have.
    """
    from smartloc.net.io import load_net

    p = Path(path)
    net = load_net(p)
    locate = _yaml_locator(p) if p.suffix.lower() in (".yaml", ".yml") else None
    if not select:
        return verify_net(net, file=str(p), options=options, locate=locate, progress=progress)
    by_name = {prop.name: prop for prop in net.properties}
    chosen: list[Property] = []
    adhoc: dict[int, Property] = {}
    for entry in select:
        if entry in by_name:
            chosen.append(by_name[entry])
        elif _looks_like_a_name(entry) and entry not in net.place_ids:
            close = difflib.get_close_matches(entry, list(by_name), n=3, cutoff=0.6)
            listing = ", ".join(by_name) or "none"
            raise FormulaError(
                [
                    Diagnostic(
                        message=f"--property {entry!r}: the net has no property or place of"
                        f" that name (its properties: {listing})",
                        file=str(p),
                        hint=f"did you mean {' or '.join(repr(c) for c in close)}?"
                        if close
                        else "give a property name from the net file or a formula",
                        element=entry,
                    )
                ]
            )
        else:
            adhoc[len(chosen)] = Property(name=entry, formula=entry, graph=adhoc_graph)
            chosen.append(adhoc[len(chosen)])
    index_in_file = {prop.name: i for i, prop in enumerate(net.properties)}

    def locate_selected(i: int, prop: Property) -> FormulaLocation:
        if i in adhoc:
            return FormulaLocation(file="<command line>", source="--property")
        if locate is not None:
            return locate(index_in_file[prop.name], prop)
        j = index_in_file[prop.name]
        return FormulaLocation(
            file=str(p), path=("properties", j, "formula"), source=f"property {prop.name!r}"
        )

    return verify_net(
        net,
        file=str(p),
        properties=chosen,
        options=options,
        locate=locate_selected,
        progress=progress,
    )
