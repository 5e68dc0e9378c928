"""Conformance of a recorded run to a net, by token replay (as in process mining).

The replay starts from the net's start-up marking (the closure of the initial marking) and, for
each recorded cycle, runs the cycle's recorded events through the engine (dispatch + closure).
The marking the net allows is compared with the recorded one; the first cycle where they differ
is the run's first deviation. Like token-based replay in conformance checking, the replay then
continues from the *recorded* marking, so every later deviation is counted too, and the report
gives the fitness ``conforming cycles / cycles``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from smartloc.errors import InvalidMarkingError, LivelockError, UnknownNameError
from smartloc.net import engine
from smartloc.net.compiled import compile_net
from smartloc.net.model import Net
from smartloc.runtime.record import RunReader

__all__ = ["ConformanceReport", "Deviation", "conform_run"]


@dataclass(frozen=True)
class Deviation:
    """A cycle whose recorded marking is not what the net allows.

    Attributes:
        cycle: The recorded cycle number (-1 for the start-up marking).
        line: Line of the run record.
        events: The cycle's recorded events.
        expected: The stable marking the net reaches, ``{place: tokens}``.
        recorded: The recorded marking (``None`` when it names places the net lacks).
        fired_expected: Transitions the net fires for those events.
        fired_recorded: Transitions the record says fired.
        reason: One sentence.
    """

    cycle: int
    line: int
    events: tuple[str, ...]
    expected: dict[str, int]
    recorded: dict[str, int] | None
    fired_expected: tuple[str, ...]
    fired_recorded: tuple[str, ...]
    reason: str

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "cycle": self.cycle,
            "line": self.line,
            "events": list(self.events),
            "expected": self.expected,
            "recorded": self.recorded,
            "fired_expected": list(self.fired_expected),
            "fired_recorded": list(self.fired_recorded),
            "reason": self.reason,
        }


@dataclass(frozen=True)
class ConformanceReport:
    """The outcome of replaying a run against a net.

    Attributes:
        net: The net's name.
        cycles: Recorded cycles replayed.
        deviations: Every deviating cycle, in order.
        net_hash_matches: Whether the run's header names a net file with the same SHA-256
            (``None`` when unknown).
    """

    net: str
    cycles: int
    deviations: tuple[Deviation, ...] = field(default_factory=tuple)
    net_hash_matches: bool | None = None

    @property
    def ok(self) -> bool:
        """True when every recorded marking is the one the net allows."""
        return not self.deviations

    @property
    def first(self) -> Deviation | None:
        """The first deviation, or ``None``."""
        return self.deviations[0] if self.deviations else None

    @property
    def fitness(self) -> float:
        """Fraction of cycles that conform (1.0 for an empty run)."""
        bad = sum(1 for d in self.deviations if d.cycle >= 0)
        return 1.0 if self.cycles == 0 else (self.cycles - bad) / self.cycles

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return {
            "net": self.net,
            "ok": self.ok,
            "cycles": self.cycles,
            "fitness": self.fitness,
            "net_hash_matches": self.net_hash_matches,
            "first_deviation": None if self.first is None else self.first.to_json(),
            "deviations": len(self.deviations),
        }


def _recorded_fired(cycle: Any) -> tuple[str, ...]:
    out: list[str] = []
    for entry in cycle.get("fired") or []:
        if isinstance(entry, list) and len(entry) == 2 and isinstance(entry[1], list):
            out.extend(str(t) for t in entry[1])
    return tuple(out)


def conform_run(
    run: RunReader,
    net: Net,
    *,
    net_sha256: str | None = None,
    bound: int = engine.DEFAULT_CLOSURE_BOUND,
) -> ConformanceReport:
    """Replay a run record against a net.

    Args:
        run: The run record (:func:`smartloc.runtime.record.read_run`).
        net: The net to check against.
        net_sha256: The net file's SHA-256, compared with the header's when both are known.
        bound: Closure bound.

    Returns:
        The report; ``report.first`` is the first cycle where the recorded marking is not
        what the net allows.

    Raises:
        LivelockError: The net's closure does not terminate from its own start-up marking.
    """
    cnet = compile_net(net)
    start = engine.start(cnet, bound=bound)
    marking = start.marking
    deviations: list[Deviation] = []
    header = run.header
    hash_ok: bool | None = None
    if header is not None and net_sha256 is not None and "net_sha256" in header:
        hash_ok = header["net_sha256"] == net_sha256
    if header is not None and isinstance(header.get("start_marking"), dict):
        expected = engine.marking_to_dict(cnet, marking)
        if dict(header["start_marking"]) != expected:
            deviations.append(
                Deviation(
                    cycle=-1,
                    line=1,
                    events=(),
                    expected=expected,
                    recorded=dict(header["start_marking"]),
                    fired_expected=start.fired,
                    fired_recorded=tuple(header.get("start_fired") or ()),
                    reason="the recorded start-up marking is not the net's",
                )
            )
    for line, cycle in run.cycles:
        events = tuple(cycle["events"])
        recorded_dict = {str(k): int(v) for k, v in cycle["marking"].items() if v}
        try:
            step = engine.run_cycle(cnet, marking, events, bound=bound)
        except LivelockError as exc:
            # Only reachable from a recorded marking the net itself never produces (the
            # replay resumed there after an earlier deviation): report and resynchronise.
            deviations.append(
                Deviation(
                    cycle=int(cycle["cycle"]),
                    line=line,
                    events=events,
                    expected={},
                    recorded=recorded_dict,
                    fired_expected=exc.cycle,
                    fired_recorded=_recorded_fired(cycle),
                    reason="from the previous recorded marking the net's closure does not"
                    f" terminate ({' -> '.join(exc.cycle)})",
                )
            )
            try:
                marking = engine.marking_from_dict(cnet, recorded_dict)
            except (UnknownNameError, InvalidMarkingError):
                marking = engine.start(cnet, bound=bound).marking
            continue
        expected = engine.marking_to_dict(cnet, step.marking)
        try:
            recorded = engine.marking_from_dict(cnet, recorded_dict)
        except (UnknownNameError, InvalidMarkingError) as exc:
            deviations.append(
                Deviation(
                    cycle=int(cycle["cycle"]),
                    line=line,
                    events=events,
                    expected=expected,
                    recorded=None,
                    fired_expected=step.fired,
                    fired_recorded=_recorded_fired(cycle),
                    reason=f"the recorded marking does not fit the net: {exc}",
                )
            )
            marking = step.marking
            continue
        if recorded != step.marking:
            diff = sorted(
                p
                for p in set(expected) | set(recorded_dict)
                if expected.get(p, 0) != recorded_dict.get(p, 0)
            )
            deviations.append(
                Deviation(
                    cycle=int(cycle["cycle"]),
                    line=line,
                    events=events,
                    expected=expected,
                    recorded=recorded_dict,
                    fired_expected=step.fired,
                    fired_recorded=_recorded_fired(cycle),
                    reason="after events "
                    + (", ".join(events) or "(none)")
                    + f" the net reaches a different marking (places {', '.join(diff)} differ)",
                )
            )
            marking = recorded
        else:
            marking = step.marking
    return ConformanceReport(
        net=net.name,
        cycles=len(run.cycles),
        deviations=tuple(deviations),
        net_hash_matches=hash_ok,
    )
