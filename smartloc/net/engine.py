"""The token engine: pure functions from (net, marking, event) to (marking, fired transitions).

Semantics (DESIGN.md section 4, normative):

- A transition ``t`` is *enabled* in marking ``M`` when ``M >= pre(t)`` and ``M >= read(t)``
  component-wise, ``M(p) < inhibit(t)(p)`` for every inhibitor arc, and every capacity still
  holds after firing. Firing gives ``M' = M - pre(t) + post(t)``; firing a disabled transition
  raises :class:`~smartloc.errors.TransitionNotEnabledError`.
- **Dispatch** of an event: every transition labelled with it fires at most once, highest
  priority first, then file order, re-checking enabledness just before each firing (a disabled
  one is skipped, an event nobody listens to changes nothing).
- **Closure**: immediate (unlabelled) transitions fire, highest priority first then file order,
  the first enabled one each time, until none is enabled. A closure longer than ``bound``
  firings is a livelock (:class:`~smartloc.errors.LivelockError` names the repeating cycle).
- A runtime cycle dispatches its events in order, each followed by a closure; start-up is the
  closure of the initial marking.

Markings are immutable tuples of token counts in compiled place order, so they hash, compare
and serve as graph nodes. The per-step path uses the sparse arc tuples precomputed in
:class:`~smartloc.net.compiled.CompiledNet` and plain Python integers (no numpy: for nets of
this size it is slower per step).

Example:
    >>> from smartloc.net.model import Net
    >>> from smartloc.net.compiled import compile_net
    >>> net = Net.model_validate({
    ...     "format": 1,
    ...     "places": [{"id": "A", "tokens": 1}, {"id": "B"}, {"id": "C"}],
    ...     "transitions": [
    ...         {"id": "go", "event": "Go", "in": ["A"], "out": ["B"]},
    ...         {"id": "auto", "in": ["B"], "out": ["C"]},
    ...     ],
    ... })
    >>> cnet = compile_net(net)
    >>> step = run_cycle(cnet, start(cnet).marking, ["Go"])
    >>> step.fired, marking_to_dict(cnet, step.marking)
    (('go', 'auto'), {'C': 1})
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from smartloc.errors import (
    InvalidMarkingError,
    LivelockError,
    TransitionNotEnabledError,
    UnknownNameError,
)
from smartloc.net.compiled import UNBOUNDED, CompiledNet

__all__ = [
    "DEFAULT_CLOSURE_BOUND",
    "MEMO_LIMIT",
    "Marking",
    "Step",
    "check_events",
    "close",
    "dispatch",
    "enabled",
    "fire",
    "initial_marking",
    "is_enabled",
    "is_stable",
    "marking_from_dict",
    "marking_from_places",
    "marking_to_dict",
    "run_cycle",
    "start",
    "why_disabled",
]

#: Default maximum number of firings of one closure before it is called a livelock [G].
DEFAULT_CLOSURE_BOUND: int = 1000

#: Most cycles :func:`run_cycle` memoises per compiled net (then it stops adding).
MEMO_LIMIT: int = 10_000


class Marking(tuple[int, ...]):
    """An immutable marking: token counts in compiled place order (``cnet.places``).

    It is a tuple, so it hashes, compares equal to a plain tuple with the same counts and can be
    used as a dictionary key or a graph node. Build it with :func:`marking_from_dict`,
    :func:`initial_marking` or ``Marking((1, 0, ...))``.
    """

    __slots__ = ()

    def __repr__(self) -> str:
        return f"Marking({tuple.__repr__(self)})"


def _new_marking(tokens: list[int]) -> Marking:
    return tuple.__new__(Marking, tokens)


@dataclass(frozen=True)
class Step:
    """The result of a dispatch, a closure or a whole cycle.

    Attributes:
        marking: The marking reached (stable after :func:`close`, :func:`run_cycle` and
            :func:`start`).
        fired: Every transition fired, in firing order.
        by_event: Per dispatched event, in dispatch order, the transitions fired by its
            dispatch and then by its closure; ``None`` stands for a closure no event caused
            (start-up, or :func:`close` called alone).
    """

    marking: Marking
    fired: tuple[str, ...]
    by_event: tuple[tuple[str | None, tuple[str, ...]], ...]

    @property
    def events(self) -> tuple[str | None, ...]:
        """The events of :attr:`by_event`, in order."""
        return tuple(e for e, _ in self.by_event)


# ---------------------------------------------------------------------------------------------
# names and markings


def _did_you_mean(name: str, choices: Iterable[str]) -> str:
    close_matches = difflib.get_close_matches(name, list(choices), n=3, cutoff=0.5)
    if not close_matches:
        return ""
    return "; did you mean " + " or ".join(repr(c) for c in close_matches) + "?"


def _transition_index(cnet: CompiledNet, t: str | int) -> int:
    if isinstance(t, int):
        if not 0 <= t < len(cnet.transitions):
            raise UnknownNameError(
                f"transition index {t} is out of range (the net has"
                f" {len(cnet.transitions)} transitions)"
            )
        return t
    try:
        return cnet.transition_index[t]
    except KeyError:
        raise UnknownNameError(
            f"the net has no transition {t!r}{_did_you_mean(t, cnet.transitions)}"
        ) from None


def _place_index(cnet: CompiledNet, place: str) -> int:
    try:
        return cnet.place_index[place]
    except KeyError:
        raise UnknownNameError(
            f"the net has no place {place!r}{_did_you_mean(place, cnet.places)}"
        ) from None


def initial_marking(cnet: CompiledNet) -> Marking:
    """The initial marking of the net (before the start-up closure).

    Args:
        cnet: The compiled net.

    Returns:
        The tokens of each place as written in the net file.
    """
    return _new_marking([int(x) for x in cnet.initial])


def marking_from_dict(cnet: CompiledNet, tokens: Mapping[str, int]) -> Marking:
    """Build a marking from ``{place: tokens}``; places not named hold no token.

    Args:
        cnet: The compiled net.
        tokens: Token counts by place id, e.g. ``{"P1": 1, "P4": 1}``.

    Returns:
        The marking.

    Raises:
        UnknownNameError: A place id is not in the net (the message suggests close names).
        InvalidMarkingError: A count is negative, not an integer, or above the capacity.
    """
    out = [0] * len(cnet.places)
    for place, n in tokens.items():
        i = _place_index(cnet, place)
        if isinstance(n, bool) or not isinstance(n, int):
            raise InvalidMarkingError(f"place {place!r}: token count must be an integer, got {n!r}")
        if n < 0:
            raise InvalidMarkingError(f"place {place!r}: token count must be >= 0, got {n}")
        cap = int(cnet.capacity[i])
        if cap != UNBOUNDED and n > cap:
            raise InvalidMarkingError(f"place {place!r} holds {n} tokens but its capacity is {cap}")
        out[i] = n
    return _new_marking(out)


def marking_from_places(cnet: CompiledNet, places: Iterable[str]) -> Marking:
    """Build a marking with one token in each named place (``["P2", "P3"]``).

    A place named twice holds two tokens.

    Args:
        cnet: The compiled net.
        places: Place ids.

    Returns:
        The marking.

    Raises:
        UnknownNameError: A place id is not in the net.
        InvalidMarkingError: A place would hold more tokens than its capacity.
    """
    counts: dict[str, int] = {}
    for p in places:
        counts[p] = counts.get(p, 0) + 1
    return marking_from_dict(cnet, counts)


def marking_to_dict(cnet: CompiledNet, m: Sequence[int]) -> dict[str, int]:
    """The marked places of ``m`` as ``{place: tokens}``, in place order.

    Args:
        cnet: The compiled net.
        m: A marking.

    Returns:
        Only the places holding at least one token.
    """
    return {p: n for p, n in zip(cnet.places, m, strict=True) if n}


def check_events(cnet: CompiledNet, events: Iterable[str]) -> None:
    """Fail when an event name is not used by any transition of the net.

    The engine itself ignores such events (a monitor may raise events a net does not use);
    this check is for names a user typed.

    Args:
        cnet: The compiled net.
        events: Event names.

    Raises:
        UnknownNameError: An event is unknown; the message lists the net's events and the
            closest names.
    """
    known = cnet.net.events
    for e in events:
        if e not in cnet.by_event:
            raise UnknownNameError(
                f"the net has no transition for event {e!r}{_did_you_mean(e, known)}"
                f" (its events are: {', '.join(known) or 'none'})"
            )


# ---------------------------------------------------------------------------------------------
# enabledness and firing (index-based fast path)


def _enabled_ix(cnet: CompiledNet, m: Sequence[int], t: int) -> bool:
    need, inhibit, capacity, _ = cnet.fast_arcs[t]
    for p, w in need:
        if m[p] < w:
            return False
    for p, w in inhibit:
        if m[p] >= w:
            return False
    for p, limit in capacity:  # noqa: SIM110 - a loop is faster than all()
        if m[p] > limit:
            return False
    return True


def _fire_ix(cnet: CompiledNet, m: Sequence[int], t: int) -> Marking:
    out = list(m)
    for p, d in cnet.change_arcs[t]:
        out[p] += d
    return _new_marking(out)


def _check_length(cnet: CompiledNet, m: Sequence[int]) -> None:
    if len(m) != len(cnet.places):
        raise InvalidMarkingError(
            f"the marking has {len(m)} entries but the net has {len(cnet.places)} places"
        )


def is_enabled(cnet: CompiledNet, m: Sequence[int], t: str | int) -> bool:
    """Whether transition ``t`` may fire in ``m`` (ignoring its event label).

    Args:
        cnet: The compiled net.
        m: A marking.
        t: Transition id or index.

    Returns:
        True when every input and read arc is covered, every inhibitor place is below its
        threshold and every capacity holds after firing.
    """
    _check_length(cnet, m)
    return _enabled_ix(cnet, m, _transition_index(cnet, t))


def enabled(cnet: CompiledNet, m: Sequence[int]) -> tuple[str, ...]:
    """All transitions enabled in ``m`` (event-labelled and immediate), in file order.

    Args:
        cnet: The compiled net.
        m: A marking.

    Returns:
        Transition ids.
    """
    _check_length(cnet, m)
    return tuple(
        cnet.transitions[t] for t in range(len(cnet.transitions)) if _enabled_ix(cnet, m, t)
    )


def why_disabled(cnet: CompiledNet, m: Sequence[int], t: str | int) -> str:
    """Explain why ``t`` is not enabled in ``m``.

    Args:
        cnet: The compiled net.
        m: A marking.
        t: Transition id or index.

    Returns:
        Every reason, ``"; "``-separated (e.g. ``"P1 holds 0 tokens, the input arc needs
        1"``), or ``""`` when ``t`` is enabled.
    """
    _check_length(cnet, m)
    ti = _transition_index(cnet, t)
    reasons: list[str] = []
    for p, w in cnet.need_arcs[ti]:
        if m[p] < w:
            pre, read = int(cnet.pre[ti, p]), int(cnet.read[ti, p])
            kind = "input arc" if pre >= read else "read arc"
            reasons.append(f"{cnet.places[p]} holds {m[p]} token(s), the {kind} needs {w}")
    for p, w in cnet.inhibit_arcs[ti]:
        if m[p] >= w:
            reasons.append(
                f"{cnet.places[p]} holds {m[p]} token(s), the inhibitor arc allows fewer than {w}"
            )
    for p, limit in cnet.capacity_arcs[ti]:
        if m[p] > limit:
            after = m[p] + int(cnet.change[ti, p])
            reasons.append(
                f"{cnet.places[p]} would hold {after} token(s) after firing,"
                f" above its capacity {int(cnet.capacity[p])}"
            )
    return "; ".join(reasons)


def fire(cnet: CompiledNet, m: Sequence[int], t: str | int) -> Marking:
    """Fire transition ``t`` in ``m`` (ignoring its event label).

    Args:
        cnet: The compiled net.
        m: A marking.
        t: Transition id or index.

    Returns:
        ``m - pre(t) + post(t)``.

    Raises:
        TransitionNotEnabledError: ``t`` is not enabled in ``m``; the message says why.
    """
    _check_length(cnet, m)
    ti = _transition_index(cnet, t)
    if not _enabled_ix(cnet, m, ti):
        raise TransitionNotEnabledError(cnet.transitions[ti], why_disabled(cnet, m, ti))
    return _fire_ix(cnet, m, ti)


# ---------------------------------------------------------------------------------------------
# dispatch, closure, cycle


def _dispatch_ix(cnet: CompiledNet, m: list[int], event: str, fired: list[int]) -> None:
    """Dispatch ``event`` on the token list ``m`` in place, appending what fires."""
    fast = cnet.fast_arcs
    for t in cnet.by_event.get(event, ()):
        need, inhibit, capacity, change = fast[t]
        for p, w in need:
            if m[p] < w:
                break
        else:
            for p, w in inhibit:
                if m[p] >= w:
                    break
            else:
                for p, limit in capacity:
                    if m[p] > limit:
                        break
                else:
                    for p, d in change:
                        m[p] += d
                    fired.append(t)


def _close_ix(cnet: CompiledNet, m: list[int], fired: list[int], bound: int) -> int:
    """Close the token list ``m`` in place; returns the number of immediate firings.

    Each round fires the first enabled transition of ``immediate_order`` (the enabledness
    test is inlined: this loop is the engine's hot path).
    """
    order = cnet.immediate_order
    fast = cnet.fast_arcs
    count = 0
    while True:
        for t in order:
            need, inhibit, capacity, change = fast[t]
            for p, w in need:
                if m[p] < w:
                    break
            else:
                for p, w in inhibit:
                    if m[p] >= w:
                        break
                else:
                    for p, limit in capacity:
                        if m[p] > limit:
                            break
                    else:
                        if count >= bound:  # a firing beyond the bound: livelock
                            raise LivelockError(_livelock_cycle(cnet, m, bound), bound)
                        for p, d in change:
                            m[p] += d
                        fired.append(t)
                        count += 1
                        break
        else:
            return count


def _livelock_cycle(cnet: CompiledNet, m: Sequence[int], bound: int) -> tuple[str, ...]:
    """Continue the (deterministic) closure from ``m`` until a marking repeats.

    Returns the transitions fired between the two occurrences of the repeated marking. When
    no marking repeats within ``bound`` more firings (tokens grow without limit), the shortest
    period of the transitions fired is reported instead.
    """
    order = cnet.immediate_order
    seen: dict[tuple[int, ...], int] = {tuple(m): 0}
    trail: list[int] = []
    for _ in range(max(bound, 1)):
        for t in order:
            if _enabled_ix(cnet, m, t):
                m = _fire_ix(cnet, m, t)
                trail.append(t)
                break
        else:  # the closure ends after all, beyond the bound: report the firings past it
            break
        key = tuple(m)
        if key in seen:
            return tuple(cnet.transitions[t] for t in trail[seen[key] :])
        seen[key] = len(trail)
    return tuple(cnet.transitions[t] for t in _shortest_period(trail))


def _shortest_period(trail: list[int]) -> list[int]:
    n = len(trail)
    for k in range(1, n // 2 + 1):
        if trail[n - k :] == trail[n - 2 * k : n - k]:
            return trail[n - k :]
    return trail[-min(n, 20) :]


def _names(cnet: CompiledNet, fired: list[int]) -> tuple[str, ...]:
    names = cnet.transitions
    return tuple(names[t] for t in fired)


def dispatch(cnet: CompiledNet, m: Sequence[int], event: str) -> Step:
    """Dispatch one event: each enabled transition labelled ``event`` fires once.

    Transitions are tried highest priority first, then in file order, and enabledness is
    re-checked before each, so an earlier firing may disable a later one. No closure is run.

    Args:
        cnet: The compiled net.
        m: A marking.
        event: The event name; an event no transition carries changes nothing.

    Returns:
        The marking after the dispatch (possibly vanishing) and the transitions fired.
    """
    _check_length(cnet, m)
    fired: list[int] = []
    out = list(m)
    _dispatch_ix(cnet, out, event, fired)
    names = _names(cnet, fired)
    return Step(_new_marking(out), names, ((event, names),))


def close(cnet: CompiledNet, m: Sequence[int], *, bound: int = DEFAULT_CLOSURE_BOUND) -> Step:
    """Fire immediate transitions until none is enabled (run to completion).

    Each round fires the first enabled immediate transition in ``cnet.immediate_order``
    (highest priority first, then file order).

    Args:
        cnet: The compiled net.
        m: A marking.
        bound: Maximum number of firings before the closure is called a livelock.

    Returns:
        The stable marking reached and the transitions fired, as one ``None`` entry of
        ``by_event``.

    Raises:
        LivelockError: More than ``bound`` firings; the error names the repeating cycle.
    """
    _check_length(cnet, m)
    fired: list[int] = []
    out = list(m)
    _close_ix(cnet, out, fired, bound)
    names = _names(cnet, fired)
    return Step(_new_marking(out), names, ((None, names),))


def run_cycle(
    cnet: CompiledNet,
    m: Sequence[int],
    events: Iterable[str],
    *,
    bound: int = DEFAULT_CLOSURE_BOUND,
    memo: bool = True,
) -> Step:
    """One runtime cycle: for each event in order, dispatch it, then close.

    The result depends only on ``(m, events)``, so it is memoised in ``cnet.cycle_memo``
    (a lazily built table of the behaviour graph, at most :data:`MEMO_LIMIT` entries): a
    cycle seen before costs one dictionary lookup and returns the same (immutable)
    :class:`Step`.

    Args:
        cnet: The compiled net.
        m: A marking, normally the previous cycle's stable marking (a vanishing one is
            closed after the first event's dispatch).
        events: The cycle's events, in the order the monitors raised them; with none,
            ``m`` is returned unchanged (use :func:`close` to close a marking).
        bound: Closure bound (see :func:`close`).
        memo: Use and fill the memo (``False`` always computes, e.g. to time the engine).

    Returns:
        The cycle's stable marking, every transition fired, and the firings per event.

    Raises:
        LivelockError: A closure did not terminate.
    """
    evs = events if isinstance(events, tuple) else tuple(events)
    if memo:
        key = (m if isinstance(m, tuple) else tuple(m), evs)
        hit = cnet.cycle_memo.get(key)
        if hit is not None and hit[1] <= bound:
            return hit[0]  # type: ignore[no-any-return]
    _check_length(cnet, m)
    cur = list(m)
    names = cnet.transitions
    all_fired: list[str] = []
    per_event: list[tuple[str | None, tuple[str, ...]]] = []
    stable = False
    longest = 0
    for event in evs:
        fired: list[int] = []
        _dispatch_ix(cnet, cur, event, fired)
        if fired or not stable:  # an unchanged stable marking needs no closure
            longest = max(longest, _close_ix(cnet, cur, fired, bound))
            stable = True
        ids = tuple(names[t] for t in fired)
        all_fired.extend(ids)
        per_event.append((event, ids))
    step = Step(_new_marking(cur), tuple(all_fired), tuple(per_event))
    if memo and len(cnet.cycle_memo) < MEMO_LIMIT:
        cnet.cycle_memo[key] = (step, longest)
    return step


def start(cnet: CompiledNet, *, bound: int = DEFAULT_CLOSURE_BOUND) -> Step:
    """Start-up: the closure of the initial marking.

    Args:
        cnet: The compiled net.
        bound: Closure bound (see :func:`close`).

    Returns:
        The first stable marking, with a single ``None`` entry in ``by_event``.
    """
    return close(cnet, initial_marking(cnet), bound=bound)


def is_stable(cnet: CompiledNet, m: Sequence[int]) -> bool:
    """Whether no immediate transition is enabled in ``m`` (the marking is observable).

    Args:
        cnet: The compiled net.
        m: A marking.

    Returns:
        True for a stable (tangible) marking, False for a vanishing one.
    """
    _check_length(cnet, m)
    return not any(_enabled_ix(cnet, m, t) for t in cnet.immediate_order)
